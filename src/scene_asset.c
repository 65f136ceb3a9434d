/* External files named by a scene (scn_asset): resolved against the
 * folder of the file whose key names them, loaded once through the
 * model's asset registry (asset.c), and a file that fails reported once,
 * where it was named; only the jobs that need it fail. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "mem.h"
#include "scene_int.h"
#include "texture.h"

void scn_free_asset(ast_kind kind, void *data)
{
    if (kind == AST_TEXTURE) {
        tex_free(data);
        return;
    }
    mesh_free(data);
    mem_free(data);
}

/* The registry's loader of textures. Its failure is placed at the key
 * that named it (an image has no lines to point at), saying which file. */
static void *load_texture(ast_entry *e)
{
    tex *t = NULL;
    sl_error why;
    if (tex_load(e->path, e->opt.srgb, e->threads, &t, &why) == 0) return t;
    err_set(&e->failure, NULL, 0, 0, NULL, "texture '%s': %s", e->path, why.message);
    return NULL;
}

/* The key of a texture decoded from sRGB when srgb is non-zero. */
static ast_options texture_options(int srgb)
{
    ast_options opt;
    memset(&opt, 0, sizeof opt);
    opt.srgb = srgb;
    return opt;
}

const ast_entry *scn_texture(scn_ctx *c, const char *keypath, const char *rel, int srgb)
{
    ast_options opt = texture_options(srgb);
    return scn_asset(c, AST_TEXTURE, keypath, rel, &opt, load_texture, "texture");
}

void scn_texture_ahead(scn_ctx *c, scn_ahead *a, const char *keypath, const char *rel,
                       int srgb)
{
    ast_options opt = texture_options(srgb);
    scn_ahead_add(c, a, AST_TEXTURE, keypath, rel, &opt, load_texture);
}

/* The folder of the file that holds the key at keypath: an include's own,
 * or the scene's for an override. */
static char *naming_dir(const scn_ctx *c, const char *keypath)
{
    char buf[512];
    scn_origin o;
    scn_origin_of(c->tree, keypath, &o, buf, sizeof buf);
    return scn_file_dir(c->doc, o.kind == ORG_SET ? 0 : o.file);
}

/* rel joined to the folder of the file that holds keypath (malloc'd;
 * NULL when out of memory). */
static char *resolve(const scn_ctx *c, const char *keypath, const char *rel)
{
    char *dir = naming_dir(c, keypath), *full = dir ? scn_path_join(dir, rel) : NULL;
    mem_free(dir);
    return full;
}

const ast_entry *scn_asset(scn_ctx *c, ast_kind kind, const char *keypath,
                           const char *rel, const ast_options *opt,
                           ast_load_fn load, const char *what)
{
    char *full = resolve(c, keypath, rel);
    ast_entry *e = NULL;
    int added = 0;
    size_t before = sl_diag_errors(c->diag);
    if (full) e = ast_get(&c->loading->model->assets, kind, full, opt, load, &added);
    mem_free(full);
    if (!e || !added || e->data) return e;
    if (e->failure.file[0]) {
        /* the error is placed in the file itself: a note says which key
         * named it */
        snprintf(e->failure.path, sizeof e->failure.path, "%s", keypath);
        scn_push_unique(c->diag, &e->failure);
        scn_note(c, keypath, "%s '%s' named here", what, rel);
    } else {
        scn_place(c, keypath, &e->failure, "%s", e->failure.message);
        scn_push_unique(c->diag, &e->failure);
    }
    c->loading->deferred += sl_diag_errors(c->diag) - before;
    return e;
}

void scn_ahead_add(scn_ctx *c, scn_ahead *a, ast_kind kind, const char *keypath,
                   const char *rel, const ast_options *opt, ast_load_fn load)
{
    char *full = resolve(c, keypath, rel);
    void *tmp;
    ast_request *q;
    if (!full || ARR_RESERVE(a->req, a->cap, a->n + 1, tmp)) {
        mem_free(full);
        return;
    }
    q = &a->req[a->n++];
    q->kind = kind;
    q->path = full;
    q->opt = *opt;
    q->load = load;
}

void scn_ahead_load(scn_ctx *c, scn_ahead *a)
{
    size_t i;
    ast_prefetch(&c->loading->model->assets, a->req, a->n);
    for (i = 0; i < a->n; i++) mem_free(a->req[i].path);
    mem_free(a->req);
    memset(a, 0, sizeof *a);
}
