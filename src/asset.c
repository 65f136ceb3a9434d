/* The asset registry: a list of entries looked up by key. Scenes name few
 * distinct files, so a linear search is enough. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "asset.h"
#include "mem.h"
#include "pool.h"

void ast_init(ast_registry *r, ast_free_fn free_data)
{
    memset(r, 0, sizeof *r);
    r->free_data = free_data;
}

static void entry_free(const ast_registry *r, ast_entry *e)
{
    if (!e) return;
    if (e->data && r->free_data) r->free_data(e->kind, e->data);
    mem_free(e->path);
    mem_free(e->real);
    mem_free(e);
}

void ast_free(ast_registry *r)
{
    size_t i;
    for (i = 0; i < r->n; i++) entry_free(r, r->items[i]);
    mem_free(r->items);
    r->items = NULL;
    r->n = r->cap = 0;
}

static int same_options(const ast_options *a, const ast_options *b)
{
    return a->smooth_angle == b->smooth_angle && a->srgb == b->srgb;
}

/* A new entry for path, not yet loaded; NULL when out of memory. */
static ast_entry *entry_new(ast_kind kind, const char *path,
                            const ast_options *opt)
{
    ast_entry *e = mem_calloc(1, sizeof *e);
    if (!e) return NULL;
    e->kind = kind;
    e->opt = *opt;
    e->path = mem_strdup(path);
    e->real = mem_realpath(path);
    if (!e->real && e->path) e->real = mem_strdup(path);
    if (e->path && e->real) return e;
    mem_free(e->path);
    mem_free(e->real);
    mem_free(e);
    return NULL;
}

/* The first of the n entries of list that is e's file with e's options,
 * or NULL. */
static ast_entry *find_in(ast_entry *const *list, size_t n, const ast_entry *e)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (list[i]->kind == e->kind && strcmp(list[i]->real, e->real) == 0 &&
            same_options(&list[i]->opt, &e->opt))
            return list[i];
    return NULL;
}

/* Appends e to r. Returns 0, or -1 (out of memory) with r unchanged. */
static int append(ast_registry *r, ast_entry *e)
{
    ast_entry **items = arr_grow(r->items, &r->cap, r->n + 1, sizeof *items);
    if (!items) return -1;
    r->items = items;
    r->items[r->n++] = e;
    return 0;
}

ast_entry *ast_get(ast_registry *r, ast_kind kind, const char *path,
                         const ast_options *opt, ast_load_fn load, int *added)
{
    ast_entry *e = entry_new(kind, path, opt), *o;
    *added = 0;
    if (!e) return NULL;
    if ((o = find_in(r->items, r->n, e))) {
        entry_free(r, e);
        *added = o->ahead;
        o->ahead = 0;
        return o;
    }
    if (append(r, e)) {
        entry_free(r, e);
        return NULL;
    }
    e->threads = r->threads;
    e->data = load(e);
    *added = 1;
    return e;
}

/* The files ast_prefetch loads: new entries and their loaders. */
typedef struct ahead_job {
    ast_entry **e;
    const ast_request **req;
} ahead_job;

/* pool_for's piece: loads entries [lo, hi). */
static void ahead_range(void *ctx, size_t lo, size_t hi)
{
    const ahead_job *j = ctx;
    for (; lo < hi; lo++) j->e[lo]->data = j->req[lo]->load(j->e[lo]);
}

void ast_prefetch(ast_registry *r, const ast_request *req, size_t n)
{
    ahead_job j;
    size_t k = 0, i;
    if (r->threads < 2 || n < 2) return;
    j.e = mem_calloc(n, sizeof *j.e);
    j.req = mem_calloc(n, sizeof *j.req);
    for (i = 0; j.e && j.req && i < n; i++) {
        ast_entry *e = entry_new(req[i].kind, req[i].path, &req[i].opt);
        if (e && !find_in(r->items, r->n, e) && !find_in(j.e, k, e)) {
            e->threads = 1;
            j.req[k] = &req[i];
            j.e[k++] = e;
        } else {
            entry_free(r, e);
        }
    }
    if (k >= 2) pool_for(r->threads, k, 1, ahead_range, &j);
    for (i = 0; i < k; i++) {
        ast_entry *e = j.e[i];
        e->threads = r->threads;
        e->ahead = 1;
        if (!e->data || append(r, e)) entry_free(r, e);
    }
    mem_free(j.e);
    mem_free(j.req);
}

void ast_drop_unclaimed(ast_registry *r)
{
    size_t i, kept = 0;
    for (i = 0; i < r->n; i++) {
        if (r->items[i]->ahead) entry_free(r, r->items[i]);
        else r->items[kept++] = r->items[i];
    }
    r->n = kept;
}

const char *ast_file(const ast_registry *r, size_t i)
{
    size_t k, j;
    for (k = 0; k < r->n; k++) {
        for (j = 0; j < k; j++)
            if (strcmp(r->items[j]->real, r->items[k]->real) == 0) break;
        if (j == k && i-- == 0) return r->items[k]->path;
    }
    return NULL;
}
