/* The asset registry: a list of entries looked up by key. Scenes name few
 * distinct files, so a linear search is enough. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "asset.h"
#include "mem.h"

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

ast_entry *ast_get(ast_registry *r, ast_kind kind, const char *path,
                         const ast_options *opt, ast_load_fn load, int *added)
{
    ast_entry *e = entry_new(kind, path, opt), **items;
    size_t i;
    *added = 0;
    if (!e) return NULL;
    for (i = 0; i < r->n; i++) {
        ast_entry *o = r->items[i];
        if (o->kind == kind && strcmp(o->real, e->real) == 0 &&
            same_options(&o->opt, opt)) {
            entry_free(r, e);
            return o;
        }
    }
    items = arr_grow(r->items, &r->cap, r->n + 1, sizeof *items);
    if (!items) {
        entry_free(r, e);
        return NULL;
    }
    r->items = items;
    e->threads = r->threads;
    e->data = load(e);
    r->items[r->n++] = e;
    *added = 1;
    return e;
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
