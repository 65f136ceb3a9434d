/* The asset registry (ast_): every external file a scene names — mesh
 * files now, textures next — loaded once per model, keyed by its resolved
 * path and its load options, whatever the number of objects, jobs and
 * frames that use it. A file that fails keeps its error, so that it is
 * reported once and fails only the jobs that need it. */
#ifndef SL_ASSET_H
#define SL_ASSET_H

#include <stddef.h>
#include "scanlit.h"

typedef enum { AST_MESH, AST_TEXTURE } ast_kind;

/* Options that change what loading a file makes: part of the key. */
typedef struct ast_options {
    float smooth_angle;   /* meshes without normals */
    int srgb;             /* textures: PNG values decoded from sRGB */
} ast_options;

/* One file. data is NULL when loading failed: failure says why. */
typedef struct ast_entry {
    ast_kind kind;
    char *path;           /* as named, joined to its naming file's folder */
    char *real;           /* the file's realpath, or path when it has none */
    ast_options opt;
    int threads;          /* the registry's, for its loader */
    int ahead;            /* loaded by ast_prefetch, not yet asked for */
    void *data;
    sl_error failure;
} ast_entry;

/* Makes the object of entry e from e->path: returns it, or NULL with
 * e->failure filled. */
typedef void *(*ast_load_fn)(ast_entry *e);
/* Frees what an ast_load_fn made. */
typedef void (*ast_free_fn)(ast_kind kind, void *data);

typedef struct ast_registry {
    ast_entry **items;    /* stable: entries never move */
    size_t n, cap;
    ast_free_fn free_data;
    int threads;          /* threads a loader may use (0 or 1: its caller's alone) */
} ast_registry;

void ast_init(ast_registry *r, ast_free_fn free_data);
/* Frees every entry and its data. */
void ast_free(ast_registry *r);

/* The entry for path (resolved by the caller against the folder of the
 * file that names it) with opt: found, or added and loaded with load.
 * *added tells which; a new entry's failure may still be placed by the
 * caller. Returns NULL only when out of memory. */
ast_entry *ast_get(ast_registry *r, ast_kind kind, const char *path,
                         const ast_options *opt, ast_load_fn load, int *added);

/* A file to load ahead: what ast_get would be given for it. */
typedef struct ast_request {
    ast_kind kind;
    char *path;
    ast_options opt;
    ast_load_fn load;
} ast_request;

/* Loads the n requested files that have no entry yet side by side, each
 * on one of the registry's threads, so that a scene's textures and mesh
 * files decode at once rather than one after another. Each that loads
 * becomes an entry that ast_get then finds as if it had just added it
 * (*added 1); one that fails is dropped, for ast_get to load again and
 * report as it would have (a failure found with other loads running,
 * out of memory say, is not kept). Nothing is done unless the registry
 * has two threads or more and two files or more are new: a file alone
 * loads on all the threads inside its loader. Out of memory, the files
 * are left to ast_get. */
void ast_prefetch(ast_registry *r, const ast_request *req, size_t n);

/* Frees the entries ast_prefetch loaded that no ast_get asked for. */
void ast_drop_unclaimed(ast_registry *r);

/* The i-th distinct file (several entries of one file with different
 * options count once), NULL past the end. */
const char *ast_file(const ast_registry *r, size_t i);

#endif
