/* The paths of a tree's values as overrides name them (js_paths): object
 * keys, and array elements that are objects by their "name" when they
 * have one, else by their index (json_set.c reads both). */
#include <stdio.h>
#include <string.h>
#include "json.h"

/* The path being walked, in buf, and where each one goes. */
typedef struct path_walk {
    char buf[1024];
    void (*fn)(void *ctx, const char *path);
    void *ctx;
} path_walk;

/* Reports the path in w->buf (len bytes) when it is not the root, then
 * the paths below v. A path too long for buf is left out with what is
 * below it. */
static void walk(path_walk *w, const cJSON *v, size_t len)
{
    const cJSON *m;
    size_t i = 0;
    if (len) w->fn(w->ctx, w->buf);
    cJSON_ArrayForEach(m, v) {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(m, "name");
        char index[24];
        const char *comp = m->string;
        int n;
        if (cJSON_IsArray(v)) {
            snprintf(index, sizeof index, "%zu", i++);
            if (!cJSON_IsObject(m)) continue; /* a vector, a face: one value */
            comp = cJSON_IsString(name) ? name->valuestring : index;
        }
        n = snprintf(w->buf + len, sizeof w->buf - len, "%s%s", len ? "." : "", comp);
        if (n > 0 && (size_t)n < sizeof w->buf - len) walk(w, m, len + (size_t)n);
        w->buf[len] = '\0';
    }
}

void js_paths(const cJSON *root, void (*fn)(void *ctx, const char *path), void *ctx)
{
    path_walk w;
    w.buf[0] = '\0';
    w.fn = fn;
    w.ctx = ctx;
    walk(&w, root, 0);
}
