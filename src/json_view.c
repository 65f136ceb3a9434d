/* Copy-on-write views of a cJSON tree (js_): a job that overrides one
 * value of a scene sees the scene's tree through references and owns only
 * the nodes on the way to what it changed, so a 6 MB inline mesh is never
 * copied for a job that changes the sample count. */
#include <string.h>
#include "json.h"
#include "json_text.h"

/* A node standing for v: a reference to v's members when v is a
 * container, a copy when it is a plain value. NULL when out of memory. */
static cJSON *stand_in(const cJSON *v)
{
    if (cJSON_IsObject(v)) return cJSON_CreateObjectReference(v->child);
    if (cJSON_IsArray(v)) return cJSON_CreateArrayReference(v->child);
    return cJSON_Duplicate(v, 0);
}

/* A container of v's kind whose members stand in for v's. */
static cJSON *shallow_copy(const cJSON *v)
{
    cJSON *copy = cJSON_IsArray(v) ? cJSON_CreateArray() : cJSON_CreateObject();
    const cJSON *m;
    if (!copy) return NULL;
    for (m = v->child; m; m = m->next) {
        cJSON *s = stand_in(m);
        cJSON_bool ok = s && (cJSON_IsArray(v) ? cJSON_AddItemToArray(copy, s)
                                                : cJSON_AddItemToObject(copy, m->string, s));
        if (!ok) {
            cJSON_Delete(s);
            cJSON_Delete(copy);
            return NULL;
        }
    }
    return copy;
}

cJSON *js_view(const cJSON *root)
{
    return shallow_copy(root);
}

int js_is_shared(const cJSON *v, const cJSON *original)
{
    if (!v || !original) return !v && !original;
    return (v->type & cJSON_IsReference) && v->child == original->child;
}

/* Replaces member comp (an index in an array) of parent, a reference,
 * by a shallow copy; returns the copy, or NULL when out of memory (parent
 * unchanged). The replacing calls by name and index give the copy its
 * key, which replacing by pointer would not. */
static cJSON *own(cJSON *parent, cJSON *child, const char *comp, size_t index)
{
    cJSON *copy = shallow_copy(child);
    cJSON_bool ok;
    if (!copy) return NULL;
    ok = cJSON_IsArray(parent) ? cJSON_ReplaceItemInArray(parent, (int)index, copy)
                               : js_replace(parent, comp, copy);
    if (!ok) {
        cJSON_Delete(copy);
        return NULL;
    }
    return copy;
}

int js_own_path(cJSON *root, const char *path)
{
    cJSON *node = root;
    char comp[256];
    while (*path && node) {
        size_t n = strcspn(path, ".");
        size_t index = 0;
        cJSON *child;
        if (n >= sizeof comp) return 0;
        memcpy(comp, path, n);
        comp[n] = '\0';
        if (cJSON_IsArray(node))
            child = js_parse_index(comp, n, &index) ? cJSON_GetArrayItem(node, (int)index) : NULL;
        else
            child = cJSON_GetObjectItemCaseSensitive(node, comp);
        if (!child) return 0;
        if ((child->type & cJSON_IsReference) && !(child = own(node, child, comp, index)))
            return -1;
        node = child;
        path += n + (path[n] == '.');
    }
    return 0;
}
