/* The man pages as man prints them: every JSON example must come out as
 * JSON, so that it can be copied into a scene file. An example is a line
 * whose first character that is not blank is '{', and the lines after it
 * up to the brace that closes it (man's own macros used to eat the
 * double quotes of such lines). Run from the project root; skipped, with
 * a line that says so, where man or col is not installed. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <cJSON.h>
#include "scanlit.h"
#include "testpng.h"
#include "testsuite.h"

/* The page as `man -l` prints it 100 columns wide, overstrikes removed,
 * into buf. UTF-8 is asked for, where a typographic quote or minus would
 * show. */
static void render(const char *page, char *buf, size_t size)
{
    char cmd[512];
    size_t n;
    FILE *p;
    snprintf(cmd, sizeof cmd, "LC_ALL=C.UTF-8 MANWIDTH=100 man -l %s 2>/dev/null | col -b", page);
    p = popen(cmd, "r");
    ck_assert_ptr_nonnull(p);
    n = fread(buf, 1, size - 1, p);
    buf[n] = '\0';
    ck_assert_int_eq(pclose(p), 0);
    ck_assert_uint_lt(n, size - 1);
    ck_assert_uint_gt(n, 1000);
}

/* The end of the JSON value that starts with the brace at s: after the
 * bracket that balances it (strings stepped over), or the end of the
 * text when none does. */
static const char *value_end(const char *s)
{
    int depth = 0, in_string = 0;
    for (; *s; s++) {
        if (in_string) {
            if (*s == '\\' && s[1]) s++;
            else if (*s == '"') in_string = 0;
        } else if (*s == '"') {
            in_string = 1;
        } else if (*s == '{' || *s == '[') {
            depth++;
        } else if ((*s == '}' || *s == ']') && --depth == 0) {
            return s + 1;
        }
    }
    return s;
}

/* The next example at or after line: a line whose first character that
 * is not blank is '{'; its start, with *end after the value. NULL when
 * there is none. */
static const char *next_example(const char *line, const char **end)
{
    for (; *line; line += strcspn(line, "\n"), line += *line == '\n') {
        const char *start = line + strspn(line, " \t");
        if (*start != '{') continue;
        *end = value_end(start);
        return start;
    }
    return NULL;
}

/* Parses every example of the page; returns how many there are. */
static int check_examples(const char *page)
{
    static char text[1 << 18];
    const char *start, *end = text;
    int n = 0;
    render(page, text, sizeof text);
    while ((start = next_example(end, &end))) {
        cJSON *v = cJSON_ParseWithLength(start, (size_t)(end - start));
        ck_assert_msg(v != NULL, "%s: an example is not JSON:\n%.*s", page, (int)(end - start),
                      start);
        cJSON_Delete(v);
        n++;
    }
    return n;
}

/* Renders the example scene text (len bytes) small, its paths resolved
 * against base: it must load without error and render. */
static void render_example(const char *where, const char *text, size_t len, const char *base)
{
    static const char *const small[] = {"render.width=32", "render.height=24",
                                        "render.samples=1"};
    sl_load_options opt;
    char msg[2048] = "";
    sl_diag d;
    sl_error e;
    sl_scene *s;
    size_t j;
    memset(&opt, 0, sizeof opt);
    opt.sets = small;
    opt.nsets = 3;
    sl_diag_init(&d);
    s = sl_scene_load_string(where, text, len, base, &opt, &d);
    if (sl_diag_errors(&d)) sl_error_format(&d.items[0], msg, sizeof msg);
    ck_assert_msg(s && sl_diag_errors(&d) == 0, "%s: %s\n%.*s", where, msg, (int)len, text);
    for (j = 0; j < sl_scene_job_count(s); j++) {
        sl_image *im = sl_render(s, j, 1, NULL, NULL, &e);
        ck_assert_msg(im != NULL, "%s: job %zu: %s", where, j + 1, e.message);
        sl_image_free(im);
    }
    sl_scene_free(s);
    sl_diag_free(&d);
}

/* Renders every example of text that is a whole scene (it has objects);
 * returns how many there were. */
static int render_examples(const char *where, const char *text, const char *base)
{
    const char *start, *end = text;
    int n = 0;
    while ((start = next_example(end, &end))) {
        cJSON *v = cJSON_ParseWithLength(start, (size_t)(end - start));
        if (v && cJSON_GetObjectItemCaseSensitive(v, "objects")) {
            render_example(where, start, (size_t)(end - start), base);
            n++;
        }
        cJSON_Delete(v);
    }
    return n;
}

/* Whether ../shared, where the examples' models are, is there. */
static int have_models(void)
{
    struct stat st;
    return stat("../shared/models/stanford-bunny.obj", &st) == 0;
}

/* The whole scenes of the scene format's page (their models under
 * ../shared) and of the README (paths from the project root) render. */
START_TEST(example_scenes_render)
{
    static char text[1 << 18];
    render("man/scanlit-scene.5", text, sizeof text);
    ck_assert_int_ge(render_examples("man/scanlit-scene.5", text, "../shared/"), 2);
    tp_slurp("README.md", text, sizeof text);
    ck_assert_uint_lt(strlen(text), sizeof text - 1);
    ck_assert_int_ge(render_examples("README.md", text, "."), 2);
}
END_TEST

/* The primitives, files and inline meshes, a job list, keys, a job's
 * overrides, the meshes and objects example and the whole scene. */
START_TEST(scene_format_examples_are_json)
{
    ck_assert_int_ge(check_examples("man/scanlit-scene.5"), 13);
}
END_TEST

/* The scene a mesh file is rendered with. */
START_TEST(command_examples_are_json)
{
    ck_assert_int_ge(check_examples("man/scanlit.1"), 1);
}
END_TEST

/* Whether name( stands in text as a whole name. */
static int names(const char *text, const char *name)
{
    const char *at = text;
    while ((at = strstr(at, name)) != NULL) {
        if (at == text || !(at[-1] == '_' || (at[-1] >= 'a' && at[-1] <= 'z'))) return 1;
        at++;
    }
    return 0;
}

/* Every function the header exports has its synopsis line in scanlit(3):
 * a function added to the API and not to its page fails here. */
START_TEST(every_api_function_is_in_the_library_page)
{
    static char header[1 << 17], page[1 << 17];
    const char *p = header;
    char name[128];
    int n = 0;
    tp_slurp("include/scanlit.h", header, sizeof header);
    tp_slurp("man/scanlit.3", page, sizeof page);
    while ((p = strstr(p, "SL_API ")) != NULL) {
        const char *paren = strchr(p, '('), *start = paren;
        p += 7;
        if (!paren) break;
        while (start > p && (start[-1] == '_' || (start[-1] >= 'a' && start[-1] <= 'z') ||
                             (start[-1] >= '0' && start[-1] <= '9')))
            start--;
        if (start == paren || strncmp(start, "sl_", 3) != 0) continue;
        snprintf(name, sizeof name, "%.*s(", (int)(paren - start), start);
        if (!names(page, name)) ck_abort_msg("%s) is not in man/scanlit.3", name);
        n++;
    }
    ck_assert_int_ge(n, 25);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("docs");
    ts_add(s, "every_api_function_is_in_the_library_page",
           every_api_function_is_in_the_library_page, 0);
    if (system("command -v man >/dev/null 2>&1 && command -v col >/dev/null 2>&1") != 0) {
        ts_skip("scene_format_examples_are_json", 1, "man or col is not installed");
        ts_skip("command_examples_are_json", 1, "man or col is not installed");
    } else {
        ts_add(s, "scene_format_examples_are_json", scene_format_examples_are_json, 0);
        ts_add(s, "command_examples_are_json", command_examples_are_json, 0);
        if (have_models())
            ts_add(s, "example_scenes_render", example_scenes_render, 60);
        else
            ts_skip("example_scenes_render", 1, "../shared/models not found");
    }
    return ts_run(s);
}
