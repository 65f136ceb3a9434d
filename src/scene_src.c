/* The files of a scene: the scene file, the files it includes (nested
 * at most LIM_INCLUDE_DEPTH deep, each once, cycles refused), duplicate
 * keys in any of them, and the one tree they merge into. Included
 * materials, meshes, lights and objects come first; a name defined later
 * (in the including file, or in a later include) replaces an earlier one. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "mem.h"
#include "file.h"
#include "lim.h"
#include "scene_int.h"

static const char *const sections[] = {"materials", "meshes", "lights",
                                       "objects"};

typedef struct src_state {
    scn_loader *doc;
    sl_diag *diag;
    char **real;     /* realpath of each file, parallel to doc->files */
    size_t *order;   /* files in merge order: includes before includer */
    size_t norder;
    size_t *stack;   /* the chain of includes being read */
    size_t depth;
    size_t capreal, caporder, capstack;
    size_t first;    /* this load's files are files[first..] */
    size_t root;     /* the file loaded */
} src_state;

/* The directory part of path, with its trailing '/', or "" (malloc'd). */
static char *dirname_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) + 1 : 0;
    char *d = mem_malloc(n + 1);
    if (!d) return NULL;
    memcpy(d, path, n);
    d[n] = '\0';
    return d;
}

char *scn_file_dir(const scn_loader *doc, size_t k)
{
    if (k == 0 && doc->text_dir) return scn_path_join(doc->text_dir, "");
    return dirname_of(doc->files[k].file);
}

/* The names in dir (malloc'd, as is the array), *n of them; NULL when
 * it cannot be listed or memory runs out. */
static char **list_dir(const char *dir, size_t *n)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char **names = NULL, **a;
    size_t cap = 0;
    *n = 0;
    while (d && (e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (!(a = arr_grow(names, &cap, *n + 1, sizeof *a)) || !(a[*n] = mem_strdup(e->d_name))) {
            if (a) names = a;
            break;
        }
        names = a;
        ++*n;
    }
    if (d) closedir(d);
    return names;
}

const char *scn_missing_hint(const char *path, int err, char *buf, size_t size)
{
    const char *slash = strrchr(path, '/'), *guess;
    size_t n = 0, i, dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char *dir = err == ENOENT ? mem_strdup(dirlen ? path : ".") : NULL, **names;
    buf[0] = '\0';
    if (!dir) return buf;
    if (dirlen) dir[dirlen] = '\0';
    names = list_dir(dir, &n);
    guess = names ? js_suggest(path + dirlen, (const char *const *)names, n) : NULL;
    if (guess) snprintf(buf, size, " (did you mean '%.*s%s'?)", (int)dirlen, path, guess);
    for (i = 0; i < n; i++) mem_free(names[i]);
    mem_free(names);
    mem_free(dir);
    return buf;
}

char *scn_path_join(const char *dir, const char *rel)
{
    size_t a = rel[0] == '/' ? 0 : strlen(dir), b = strlen(rel);
    char *p = mem_malloc(a + b + 1);
    if (!p) return NULL;
    memcpy(p, dir, a);
    memcpy(p + a, rel, b + 1);
    return p;
}

/* A reading of files[k] alone, for messages about that file. */
static void file_ctx(scn_loader *doc, size_t k, sl_diag *diag, scn_tree *t,
                     scn_ctx *c)
{
    memset(t, 0, sizeof *t);
    memset(c, 0, sizeof *c);
    t->root = doc->files[k].root;
    t->base_file = k;
    c->doc = doc;
    c->tree = t;
    c->diag = diag;
}

/* Pushes msg at line:column of d; the JSON path is key below path. */
static void push_at(sl_diag *diag, const js_doc *d, const char *key,
                    const char *path, int line, int column, const char *msg)
{
    sl_error e;
    err_set(&e, d->file, line, column, NULL, "%s", msg);
    snprintf(e.path, sizeof e.path, "%s%s%s", path, path[0] ? "." : "", key);
    scn_push_unique(diag, &e);
}

/* Reports each repeated key of every object below node (path names it). */
static void check_dups(const js_doc *d, sl_diag *diag, const cJSON *node,
                       char *path, size_t len, size_t size)
{
    const cJSON *m, *o;
    int i = 0, j, line, col, fline, fcol;
    char msg[512];
    for (m = node->child; m; m = m->next, i++) {
        size_t n = len;
        if (cJSON_IsObject(node))
            for (o = node->child, j = 0; o != m; o = o->next, j++) {
                if (strcmp(o->string, m->string) != 0) continue;
                if (js_locate_member(d, path, i, 1, &line, &col) ||
                    js_locate_member(d, path, j, 1, &fline, &fcol)) {
                    js_locate(d, path, 0, &line, &col);
                    fline = line;
                }
                snprintf(msg, sizeof msg, "duplicate key '%s' (first at line %d)",
                         m->string, fline);
                push_at(diag, d, m->string, path, line, col, msg);
                break;
            }
        if (!cJSON_IsObject(m) && !cJSON_IsArray(m)) continue;
        if (cJSON_IsObject(node))
            n += (size_t)snprintf(path + len, size - len, "%s%s", len ? "." : "", m->string);
        else
            n += (size_t)snprintf(path + len, size - len, "%s%d", len ? "." : "", i);
        if (n < size) check_dups(d, diag, m, path, n, size);
        path[len] = '\0';
    }
}

/* What a root that is not an object is, for the message. */
static const char *type_name(const cJSON *v)
{
    if (cJSON_IsArray(v)) return "a JSON array";
    if (cJSON_IsString(v)) return "a JSON string";
    if (cJSON_IsNumber(v)) return "a JSON number";
    if (cJSON_IsBool(v)) return "a JSON boolean";
    return "JSON null";
}

/* Room for one more file in doc->files and in st's arrays (which are
 * indexed like doc->files). Returns 0 or -1 (out of memory). */
static int grow(src_state *st)
{
    scn_loader *doc = st->doc;
    size_t need = doc->nfiles + 1;
    js_doc *f = arr_grow(doc->files, &doc->capfiles, need, sizeof *f);
    char **r = f ? arr_grow(st->real, &st->capreal, need, sizeof *r) : NULL;
    size_t *o = r ? arr_grow(st->order, &st->caporder, need, sizeof *o) : NULL;
    size_t *k = o ? arr_grow(st->stack, &st->capstack, need, sizeof *k) : NULL;
    if (f) doc->files = f;
    if (r) st->real = r;
    if (o) st->order = o;
    if (k) st->stack = k;
    return k ? 0 : -1;
}

/* Reads the file at path, or when text is non-NULL parses its len bytes
 * named path, as files[*k] (real is its realpath, taken over). Returns 0,
 * or -1 when loading must stop. */
static int add_file(src_state *st, const char *path, const char *text,
                    size_t len, char *real, size_t *k)
{
    scn_loader *doc = st->doc;
    sl_error e;
    char buf[256] = "";
    js_doc *d;
    int line, col;
    if (grow(st)) {
        mem_free(real);
        return scn_push_oom(st->diag, path);
    }
    d = &doc->files[doc->nfiles];
    if (text ? js_parse(d, path, text, len, &e) : js_load(d, path, &e)) {
        mem_free(real);
        err_push(st->diag, &e);
        return -1;
    }
    st->real[doc->nfiles] = real;
    *k = doc->nfiles++;
    if (!cJSON_IsObject(d->root)) {
        js_locate(d, "", 0, &line, &col);
        snprintf(buf, sizeof buf, "%s is not a scene (expected an object)",
                 type_name(d->root));
        push_at(st->diag, d, "", "", line, col, buf);
        return -1;
    }
    check_dups(d, st->diag, d->root, buf, 0, sizeof buf);
    return 0;
}

/* Reports at path (an include entry) that it leads back to stack[from]. */
static void cycle_error(src_state *st, scn_ctx *c, const char *path, size_t from)
{
    char msg[768];
    size_t i, len = 0;
    len += (size_t)snprintf(msg, sizeof msg, "include cycle: ");
    for (i = from; i < st->depth && len < sizeof msg; i++)
        len += (size_t)snprintf(msg + len, sizeof msg - len, "%s -> ",
                                st->doc->files[st->stack[i]].file);
    if (len < sizeof msg)
        snprintf(msg + len, sizeof msg - len, "%s",
                 st->doc->files[st->stack[from]].file);
    scn_err(c, path, 0, "%s", msg);
}

static int visit(src_state *st, size_t k);

/* Follows entry `path` (file name rel) of files[k]'s include list. Returns
 * 0, or -1 when loading must stop. */
static int follow(src_state *st, scn_ctx *c, size_t k, const char *rel,
                  const char *path)
{
    char *dir = scn_file_dir(st->doc, k), *full = NULL, *real = NULL;
    size_t i, j;
    int r = 0;
    if (!dir || !(full = scn_path_join(dir, rel))) goto oom;
    if (!(real = mem_realpath(full))) {
        int e = errno;
        char hint[512], msg[256];
        if (e == ENOMEM) goto oom;
        scn_err(c, path, 0, "cannot read included file '%s': %s%s", full,
                file_reason(e, msg, sizeof msg),
                scn_missing_hint(full, e, hint, sizeof hint));
        goto done;
    }
    for (i = 0; i < st->depth; i++)
        if (strcmp(st->real[st->stack[i]], real) == 0) break;
    if (i < st->depth) {
        cycle_error(st, c, path, i);
        mem_free(real);
        goto done;
    }
    for (i = st->first; i < st->doc->nfiles; i++)
        if (strcmp(st->real[i], real) == 0) break;
    if (i < st->doc->nfiles) {
        mem_free(real);  /* already merged: once is enough */
    } else if (st->depth >= LIM_INCLUDE_DEPTH) {
        scn_err(c, path, 0, "includes nest more than %d files deep", LIM_INCLUDE_DEPTH);
        mem_free(real);
    } else {
        r = add_file(st, full, NULL, 0, real, &j) ? -1 : visit(st, j);
    }
done:
    mem_free(dir);
    mem_free(full);
    return r;
oom:
    mem_free(dir);
    mem_free(full);
    return scn_push_oom(st->diag, st->doc->files[k].file);
}

/* Checks files[k]'s top level, follows its includes depth first, then
 * adds k to the merge order. Returns 0, or -1 when loading must stop. */
static int visit(src_state *st, size_t k)
{
    scn_tree t;
    scn_ctx c;
    const cJSON *inc, *e;
    char p[256];
    int i = 0, r = 0;
    file_ctx(st->doc, k, st->diag, &t, &c);
    if (k != st->root) scn_check_top(&c, t.root, true);
    for (i = 0; i < 4; i++) scn_section(&c, t.root, sections[i], i < 2);
    inc = scn_item(t.root, "include");
    if (inc && !cJSON_IsArray(inc)) {
        scn_err(&c, "include", 0, "'include' must be an array of file names");
        inc = NULL;
    }
    st->stack[st->depth++] = k;
    i = 0;
    cJSON_ArrayForEach(e, inc) {
        scn_joini(&c, p, sizeof p, "include", i++);
        if (!cJSON_IsString(e)) scn_err(&c, p, 0, "an include must be a file name");
        else if ((r = follow(st, &c, k, e->valuestring, p))) break;
    }
    st->depth--;
    st->order[st->norder++] = k;
    return r;
}

/* Moves every entry of section s of files[k] into merged, recording in t
 * where each came from. Returns 0 or -1 (out of memory). */
static int merge_section(scn_loader *doc, const src_state *st, size_t k, int s,
                         cJSON *merged, scn_tree *t)
{
    cJSON *sec = scn_item(doc->files[k].root, sections[s]), *e;
    char tp[256], sp[256];
    int i = 0, at = cJSON_GetArraySize(merged); /* counted once: it walks the list */
    if (!sec || (s < 2 ? !cJSON_IsObject(sec) : !cJSON_IsArray(sec))) return 0;
    while ((e = sec->child)) {
        cJSON_DetachItemViaPointer(sec, e);
        if (s < 2) {
            snprintf(tp, sizeof tp, "%s.%s", sections[s], e->string);
            snprintf(sp, sizeof sp, "%s", tp);
            cJSON_DeleteItemFromObjectCaseSensitive(merged, e->string);
            if (!cJSON_AddItemToObject(merged, e->string, e)) goto fail;
        } else {
            snprintf(tp, sizeof tp, "%s.%d", sections[s], at++);
            snprintf(sp, sizeof sp, "%s.%d", sections[s], i++);
            if (!cJSON_AddItemToArray(merged, e)) goto fail;
        }
        /* Without includes everything stays where it was: no entries. */
        if (st->norder > 1 && scn_tree_add_origin(t, tp, ORG_FILE, k, sp, 0))
            return -1;
    }
    return 0;
fail:
    cJSON_Delete(e);
    return -1;
}

/* Puts merged (taken over) in place of section s of root, unless both
 * are empty. Returns 0 or -1 (out of memory). */
static int place_section(cJSON *root, int s, cJSON *merged)
{
    if (!scn_item(root, sections[s]) && !merged->child) {
        cJSON_Delete(merged);
        return 0;
    }
    return scn_put(root, sections[s], merged);
}

/* Merges the four sections of every file, in merge order, into the root
 * file's tree. */
static int merge(scn_loader *doc, const src_state *st, scn_tree *t)
{
    size_t i;
    int s;
    for (s = 0; s < 4; s++) {
        cJSON *merged = s < 2 ? cJSON_CreateObject() : cJSON_CreateArray();
        if (!merged) return -1;
        for (i = 0; i < st->norder; i++)
            if (merge_section(doc, st, st->order[i], s, merged, t)) {
                cJSON_Delete(merged);
                return -1;
            }
        if (place_section(t->root, s, merged)) return -1;
    }
    return 0;
}

int scn_src_load(scn_loader *doc, const char *path, const char *text,
                 size_t len, scn_tree *t, sl_diag *diag)
{
    src_state st;
    size_t i;
    int r = -1;
    /* Text is no file: "" is the realpath of none, so no include is it. */
    char *real = text ? NULL : mem_realpath(path);
    memset(&st, 0, sizeof st);
    st.doc = doc;
    st.diag = diag;
    st.first = doc->nfiles;
    /* Without a realpath js_load reports why the file cannot be read. */
    if (!real && !(real = scn_path_join("", text ? "" : path))) return scn_push_oom(diag, path);
    if (add_file(&st, path, text, len, real, &st.root) || visit(&st, st.root)) goto done;
    t->root = doc->files[st.root].root;
    t->base_file = st.root;
    if (merge(doc, &st, t)) {
        scn_push_oom(diag, path);
        goto done;
    }
    r = 0;
done:
    for (i = st.first; i < doc->nfiles; i++) mem_free(st.real[i]);
    mem_free(st.real);
    mem_free(st.order);
    mem_free(st.stack);
    return r;
}
