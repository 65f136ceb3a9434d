/* Overrides (js_): PATH=VALUE applied to a cJSON tree, all or nothing, and
 * the path in the tree that one sets. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "json.h"
#include "json_text.h"
#include "mem.h"

/* Where an override goes: into parent, replacing the array element old,
 * appended to the array (old NULL), or under key, the first of nkeys
 * NUL-separated keys of which all but the last are new objects. */
typedef struct set_target {
    cJSON *parent;
    cJSON *old;
    const char *key;
    size_t nkeys;
} set_target;

/* The JSON type of v in words, for messages. */
static const char *type_name(const cJSON *v)
{
    if (cJSON_IsNumber(v)) return "a number";
    if (cJSON_IsString(v)) return "a string";
    if (cJSON_IsBool(v)) return "a boolean";
    if (cJSON_IsNull(v)) return "null";
    if (cJSON_IsArray(v)) return "an array";
    return cJSON_IsObject(v) ? "an object" : "nothing";
}

/* The first n bytes of path, or a name for the root when n is 0. */
static void prefix_name(char *buf, size_t size, const char *path, size_t n)
{
    if (n == 0) snprintf(buf, size, "the top level");
    else snprintf(buf, size, "%.*s", (int)n, path);
}

/* The "name" of an array element that is an object, or NULL. */
static const char *element_name(const cJSON *e)
{
    const cJSON *n = cJSON_IsObject(e) ? cJSON_GetObjectItemCaseSensitive(e, "name") : NULL;
    return cJSON_IsString(n) ? n->valuestring : NULL;
}

/* The element of array that comp names, with its index: a decimal index
 * (below the size), or when comp is not one the first element whose
 * "name" is comp. NULL when there is none. */
static cJSON *find_element(const cJSON *array, const char *comp, size_t *index)
{
    cJSON *e;
    if (js_parse_index(comp, strlen(comp), index))
        return cJSON_GetArrayItem(array, (int)*index);
    *index = 0;
    cJSON_ArrayForEach(e, array) {
        if (element_name(e) && strcmp(element_name(e), comp) == 0) break;
        ++*index;
    }
    return e;
}

/* No element of array is named comp, the component of path that ends at
 * byte end and starts at byte at; suggests the nearest name. */
static int name_fault(const cJSON *array, const char *path, size_t at,
                      size_t end, const char *comp, sl_error *err)
{
    size_t n = 0, size = (size_t)cJSON_GetArraySize(array);
    const char **names = size ? mem_malloc(size * sizeof *names) : NULL;
    const char *guess = NULL;
    const cJSON *e;
    char where[256], whole[256], hint[300] = "";
    if (names) {
        cJSON_ArrayForEach(e, array)
            if (element_name(e)) names[n++] = element_name(e);
        guess = js_suggest(comp, names, n);
    }
    if (guess) snprintf(hint, sizeof hint, " (did you mean '%s'?)", guess);
    mem_free(names);
    prefix_name(where, sizeof where, path, at ? at - 1 : 0);
    prefix_name(whole, sizeof whole, path, end);
    return err_set(err, "--set", 0, 0, whole, "%s: no object named '%s' in %s%s",
                   whole, comp, where, hint);
}

/* Steps from array to the element comp (a component of path starting at
 * byte at): an index below the size, or the name of an element. The last
 * component may also be the index one past the end, to append (*child
 * NULL). */
static int array_step(cJSON *array, const char *path, size_t at,
                      const char *comp, int last, cJSON **child,
                      sl_error *err)
{
    size_t size = (size_t)cJSON_GetArraySize(array), n = strlen(comp), index;
    char where[256], whole[256];
    if ((*child = find_element(array, comp, &index)) != NULL) return 0;
    if (!js_parse_index(comp, n, &index))
        return name_fault(array, path, at, at + n, comp, err);
    if (last && index == size) return 0;
    prefix_name(where, sizeof where, path, at ? at - 1 : 0);
    prefix_name(whole, sizeof whole, path, at + n);
    return err_set(err, "--set", 0, 0, whole, "%s: no such element (%s has %zu)",
                   whole, where, size);
}

/* Walks the components of path (comps: a copy split at each '.') from
 * root to where the value goes, changing nothing. */
static int find_target(cJSON *root, const char *path, char *comps,
                       size_t ncomps, set_target *tg, sl_error *err)
{
    cJSON *node = root, *child = NULL;
    char *c = comps, where[256];
    size_t k;
    for (k = 0; k < ncomps; k++, c += strlen(c) + 1, node = child) {
        int last = k + 1 == ncomps;
        size_t at = (size_t)(c - comps);
        tg->parent = node;
        if (cJSON_IsObject(node)) {
            child = cJSON_GetObjectItemCaseSensitive(node, c);
            if (last || !child) {
                tg->key = c;
                tg->nkeys = ncomps - k;
                return 0;
            }
        } else if (cJSON_IsArray(node)) {
            if (array_step(node, path, at, c, last, &child, err) < 0) return -1;
            if (last) {
                tg->old = child;
                return 0;
            }
        } else {
            prefix_name(where, sizeof where, path, at ? at - 1 : 0);
            return err_set(err, "--set", 0, 0, at ? where : "",
                           "%s: is %s, not an object", where, type_name(node));
        }
    }
    return 0;
}

/* Components are looked up as js_set's walk looks them up, each written
 * into out before it is looked up (out holds it NUL-terminated), then
 * replaced by the element's index when it named an element. */
int js_resolve_path(const cJSON *root, const char *assignment, char *out,
                    size_t size)
{
    const cJSON *node = root, *child;
    const char *p = assignment, *end = strchr(assignment, '=');
    size_t len = 0, n, index;
    int fits = size > 0;
    for (; fits && node && end && p < end; p += n + (p[n] == '.')) {
        size_t at = len + (len > 0);
        char *comp = out + at;
        n = strcspn(p, ".=");
        if (!(fits = at + n < size)) break;
        memcpy(comp, p, n);
        comp[n] = '\0';
        if (!cJSON_IsArray(node))
            child = cJSON_GetObjectItemCaseSensitive(node, comp);
        else if ((child = find_element(node, comp, &index)) != NULL)
            fits = (size_t)snprintf(comp, size - at, "%zu", index) < size - at;
        if (!fits) break;
        if (len) out[len] = '.';
        len = at + strlen(comp);
        node = child;
    }
    if (size) out[len] = '\0';
    return fits ? 0 : -1;
}

/* Wraps value in new objects for the keys after the first of the chain:
 * for a.b.c it returns {"b": {"c": value}}. Returns NULL, with value
 * freed, when memory runs out. */
static cJSON *wrap(const char *key, size_t nkeys, cJSON *value)
{
    cJSON *top, *cur, *inner;
    if (nkeys == 1) return value;
    top = cur = cJSON_CreateObject();
    for (key += strlen(key) + 1; cur && --nkeys > 1; key += strlen(key) + 1) {
        inner = cJSON_CreateObject();
        if (inner && !cJSON_AddItemToObject(cur, key, inner)) {
            cJSON_Delete(inner);
            inner = NULL;
        }
        cur = inner;
    }
    if (!cur || !cJSON_AddItemToObject(cur, key, value)) {
        cJSON_Delete(top);
        cJSON_Delete(value);
        return NULL;
    }
    return top;
}

/* Puts value where tg says. Returns 0, or -1 (out of memory) with value
 * freed and the tree unchanged. */
static int apply(const set_target *tg, cJSON *value)
{
    cJSON_bool ok;
    if (!tg->key)
        ok = tg->old ? cJSON_ReplaceItemViaPointer(tg->parent, tg->old, value)
                     : cJSON_AddItemToArray(tg->parent, value);
    else if (tg->nkeys == 1 && cJSON_GetObjectItemCaseSensitive(tg->parent, tg->key))
        ok = js_replace(tg->parent, tg->key, value);
    else
        ok = (value = wrap(tg->key, tg->nkeys, value)) != NULL &&
             cJSON_AddItemToObject(tg->parent, tg->key, value);
    if (!ok) cJSON_Delete(value);
    return ok ? 0 : -1;
}

/* The key is cJSON's block, as cJSON_Delete frees it. */
int js_replace(cJSON *obj, const char *key, cJSON *value)
{
    cJSON *old = cJSON_GetObjectItemCaseSensitive(obj, key);
    size_t n = strlen(key) + 1;
    char *k = old ? cJSON_malloc(n) : NULL;
    if (!k) return 0;
    memcpy(k, key, n);
    if (!(value->type & cJSON_StringIsConst)) cJSON_free(value->string);
    value->string = k;
    value->type &= ~cJSON_StringIsConst;
    return cJSON_ReplaceItemViaPointer(obj, old, value) ? 1 : 0;
}

/* Whether the n bytes of s start the way only JSON does: an array, an
 * object, a string, a number or a literal (a whole word). */
static int looks_like_json(const char *s, size_t n)
{
    static const char *const literals[] = {"true", "false", "null"};
    size_t w = js_skip_word(s, n, 0), i;
    if (n == 0) return 0;
    if (strchr("[{\"-", s[0]) || (s[0] >= '0' && s[0] <= '9')) return 1;
    for (i = 0; i < 3; i++)
        if (w == strlen(literals[i]) && memcmp(s, literals[i], w) == 0) return 1;
    return 0;
}

/* VALUE without the whitespace around it: JSON when it starts like JSON,
 * so that a typo in it is an error rather than a string, else the string
 * it spells. NULL with err filled when it is not JSON after all, or when
 * memory runs out. */
static cJSON *parse_override(const char *s, sl_error *err)
{
    size_t n;
    char *word;
    js_doc d;
    sl_error why;
    cJSON *v;
    while (*s && js_is_ws((unsigned char)*s)) s++;
    n = strlen(s);
    while (n > 0 && js_is_ws((unsigned char)s[n - 1])) n--;
    if (looks_like_json(s, n)) {
        if (js_parse(&d, "--set", s, n, &why) != 0) {
            err_set(err, "--set", 0, 0, "", "the value '%.*s' is not JSON: %s (at character %d)",
                    (int)n, s, why.message, why.column);
            return NULL;
        }
        v = d.root;
        d.root = NULL;
        js_free(&d);
        return v;
    }
    word = mem_malloc(n + 1);
    v = NULL;
    if (word) {
        memcpy(word, s, n);
        word[n] = '\0';
        v = cJSON_CreateString(word);
        mem_free(word);
    }
    if (!v) err_set(err, "--set", 0, 0, "", "out of memory");
    return v;
}

/* Validates the path text, walks it without changing anything, and only
 * then parses VALUE and attaches it: an error leaves root as it was. */
int js_set(cJSON *root, const char *assignment, sl_error *err)
{
    const char *eq = assignment ? strchr(assignment, '=') : NULL;
    set_target tg = {NULL, NULL, NULL, 0};
    size_t plen, ncomps = 1, i;
    char *comps;
    cJSON *value;
    int rc = -1;
    if (!eq)
        return err_set(err, "--set", 0, 0, "", "'%s': expected PATH=VALUE",
                       assignment ? assignment : "");
    plen = (size_t)(eq - assignment);
    if (plen == 0)
        return err_set(err, "--set", 0, 0, "", "'%s': empty path before '='", assignment);
    for (i = 0; i <= plen; i++)
        if ((i == plen || assignment[i] == '.') && (i == 0 || assignment[i - 1] == '.'))
            return err_set(err, "--set", 0, 0, "", "'%.*s': empty component in the path",
                           (int)plen, assignment);
    if (!(comps = mem_malloc(plen + 1)))
        return err_set(err, "--set", 0, 0, "", "out of memory");
    for (i = 0; i < plen; i++) {
        comps[i] = assignment[i] == '.' ? '\0' : assignment[i];
        ncomps += assignment[i] == '.';
    }
    comps[plen] = '\0';
    if (find_target(root, assignment, comps, ncomps, &tg, err) == 0 &&
        (value = parse_override(eq + 1, err)) != NULL)
        rc = apply(&tg, value) == 0
                 ? 0
                 : err_set(err, "--set", 0, 0, "", "%.*s: out of memory",
                           (int)plen, assignment);
    mem_free(comps);
    return rc;
}
