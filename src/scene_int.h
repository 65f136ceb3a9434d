/* The scene loader's insides, shared by the src/scene*.c files (scn_):
 * where values came from (for messages), the typed readers that validate
 * the JSON and compile it into the model (model.h), and the section
 * readers. Only the loader includes this header: nothing after loading
 * sees JSON. */
#ifndef SL_SCENE_INT_H
#define SL_SCENE_INT_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <cJSON.h>
#include "error.h"
#include "json.h"
#include "model.h"
#include "scene.h"

/* Where a subtree of a tree came from. A value at tree path P is reported
 * through the entry whose `tree` is the longest prefix of P:
 *   ORG_FILE   at src + the rest of P, in files[file];
 *   ORG_MEMBER at member `member` of the object at src in files[file] (a
 *              job's "set" key, which a dotted path cannot address);
 *   ORG_SET    nowhere in a file: src is the override text, used as the
 *              file name of the message. */
typedef enum { ORG_FILE, ORG_MEMBER, ORG_SET } scn_org_kind;

typedef struct scn_origin {
    char *tree;
    scn_org_kind kind;
    size_t file;
    char *src;
    int member;
} scn_origin;

/* A tree the readers read, with the origins of its moved or overridden
 * parts; anything not covered sits at the same path in files[base_file]. */
typedef struct scn_tree {
    cJSON *root;
    bool owns_root;
    size_t base_file;
    scn_origin *org;
    size_t norg, caporg;
} scn_tree;

/* A mesh spec seen while loading and the mesh it made: specs are known
 * by their content node (a job's view of a spec refers to the same one),
 * so every job that does not change a mesh shares it. */
typedef struct scn_spec {
    const cJSON *content;
    const mesh *m;             /* NULL when it failed */
    const sl_error *failure;   /* a mesh file that could not be loaded */
} scn_spec;

/* A scene read once however many jobs name it: the scene file itself, or
 * one scene of a job list, and its compiled view. */
typedef struct scn_scene {
    char *real;       /* its realpath, to know it again (NULL: the file loaded) */
    scn_tree tree;
    scn_view view;
    bool compiled, usable;
} scn_scene;

/* Where a job comes from while loading: its scene, and a view tree of
 * its own when it overrides anything. */
typedef struct scn_jobsrc {
    scn_scene *scene;
    scn_tree *tree;   /* the scene's, or its own */
    bool owns_tree;
} scn_jobsrc;

/* Everything loading needs and the model does not keep: the parsed
 * files, the trees, the specs seen. Freed when loading returns. */
typedef struct scn_loader {
    scn_doc *model;
    js_doc *files;    /* [0] the file loaded, then every file it brings in */
    size_t nfiles, capfiles;
    scn_scene base;   /* files[0] with includes merged and --set applied */
    scn_scene **scenes; /* a job list's scenes */
    size_t nscenes, capscenes;
    scn_jobsrc *jobs; /* parallel to model->jobs */
    scn_spec *specs;
    size_t nspecs, capspecs;
    size_t *spec_slots; /* specs by content: an open-addressed hash of
                           nslots (0 or a power of two), index + 1 or 0 */
    size_t nslots;
    size_t deferred;  /* errors in diag that fail only the jobs needing them */
    char *text_dir;   /* files[0] is text, not a file: where its relative
                         paths resolve ("" or ending in '/'); NULL for a file */
} scn_loader;

/* One reading of a tree. diag NULL reports nothing; loading non-NULL
 * lets the readers keep curves and meshes in the model. */
typedef struct scn_ctx {
    const scn_loader *doc;
    const scn_tree *tree;
    sl_diag *diag;
    scn_loader *loading;
    const char *no_anim; /* why values here cannot be animated, or NULL */
    int errors;          /* errors reported by this reading */
    int animated;        /* animated values seen */
} scn_ctx;

/* ---- scene_org.c: origins, positions, messages, overrides ---- */

int scn_tree_add_origin(scn_tree *t, const char *tree_path, scn_org_kind kind,
                        size_t file, const char *src, int member);
int scn_tree_copy_origins(scn_tree *dst, const scn_tree *src);
void scn_tree_free(scn_tree *t);
/* Reports an error (or a warning) at the value at path, or at its key. */
int scn_err(scn_ctx *c, const char *path, int want_key, const char *fmt, ...)
    SL_PRINTF(4, 5);
/* Fills out with an error at the value at path, reporting nothing. */
void scn_place(scn_ctx *c, const char *path, sl_error *out, const char *fmt, ...)
    SL_PRINTF(4, 5);
void scn_warn(scn_ctx *c, const char *path, int want_key, const char *fmt, ...)
    SL_PRINTF(4, 5);
/* A note on the entry reported last, at the value at path. */
void scn_note(scn_ctx *c, const char *path, const char *fmt, ...)
    SL_PRINTF(3, 4);
/* Appends "FILE: out of memory" to d; returns -1. */
int scn_push_oom(sl_diag *d, const char *file);
/* Appends e to d unless the same message at the same place is there. */
int scn_push_unique(sl_diag *d, const sl_error *e);
/* Applies the override "PATH=VALUE" to t; what it sets came from org
 * (its tree field unused). Returns 0, or -1 with err filled. */
int scn_apply_set(scn_tree *t, const char *assignment, const scn_origin *org,
                  sl_error *err);
/* Where the value at path of t came from, into out (its src in buf, its
 * tree unset). Returns 1 when path is the covered subtree itself. */
int scn_origin_of(const scn_tree *t, const char *path, scn_origin *out,
                  char *buf, size_t size);
/* Records that tree_path of t came from where from_path of from did. */
int scn_tree_add_origin_from(scn_tree *t, const char *tree_path,
                             const scn_tree *from, const char *from_path);
/* Fills e's file, line and column from an origin. */
void scn_locate_origin(const scn_loader *doc, const scn_origin *o, int want_key,
                       sl_error *e);

/* Applies opt's --set overrides to t in order; the first bad one stops
 * (later ones may depend on it). Returns 0, or -1 (reported). */
int scn_apply_sets(scn_tree *t, const sl_load_options *opt, sl_diag *diag);

/* ---- scene_src.c: files, includes ---- */

/* Adds the file at path (or when text is non-NULL its len bytes, named
 * path in messages) and every file it includes to doc->files and builds
 * their merged tree into t. Returns 0 (with any errors reported), or -1
 * when reading must stop (a file that is not JSON, out of memory). */
int scn_src_load(scn_loader *doc, const char *path, const char *text,
                 size_t len, scn_tree *t, sl_diag *diag);
/* The directory that relative paths in files[k] resolve against, with its
 * trailing '/', or "" (malloc'd; NULL when out of memory). */
char *scn_file_dir(const scn_loader *doc, size_t k);
/* For a file at path that could not be opened with errno err: when err
 * is ENOENT and path's directory holds a name close to path's last
 * component (a misspelling, by js_suggest), " (did you mean 'DIR/NAME'?)"
 * with path's directory as written; else "". Written into buf. */
const char *scn_missing_hint(const char *path, int err, char *buf, size_t size);
/* rel resolved against dir (as scn_file_dir gives it), malloc'd. */
char *scn_path_join(const char *dir, const char *rel);

/* ---- scene_read.c: typed values ---- */

/* Bounds of a number; open bit 1 excludes lo, bit 2 excludes hi. */
typedef struct scn_range {
    double lo, hi;
    unsigned open;
} scn_range;

/* The shape of a value: n numbers (1..4), and whether one number may
 * stand for all of them; what names the shape in messages. A colour
 * (hex) may also be the string "#rrggbb" or "#rgb", sRGB as colour
 * pickers write it, which is decoded to linear. */
typedef struct scn_kind {
    int n;
    bool splat;
    const char *what;
    bool hex;
} scn_kind;

extern const scn_kind SCN_NUMBER, SCN_COLOUR, SCN_VEC3, SCN_SCALE;

/* path joined with a key or an index into buf; "" when nothing will be
 * reported, so frame building does not pay for it. */
const char *scn_join(const scn_ctx *c, char *buf, size_t size,
                     const char *path, const char *key);
const char *scn_joini(const scn_ctx *c, char *buf, size_t size,
                      const char *path, int index);

/* The readers below look key up in obj; when it is absent they return 0
 * and leave *out alone. A bad value is reported and gives -1, *out left
 * alone. Values that may be animated come as a scn_value whose curve the
 * model keeps (c->loading); scn_get_const is for the places that forbid
 * animation (c->no_anim set). */
int scn_get_value(scn_ctx *c, const cJSON *obj, const char *path,
                  const char *key, const scn_kind *k, const scn_range *r,
                  scn_value *out);
int scn_get_num(scn_ctx *c, const cJSON *obj, const char *path,
                const char *key, const scn_range *r, scn_value *out);
int scn_get_const(scn_ctx *c, const cJSON *obj, const char *path,
                  const char *key, const scn_kind *k, const scn_range *r,
                  float *out);
int scn_get_int(scn_ctx *c, const cJSON *obj, const char *path,
                const char *key, int lo, int hi, int *out);
int scn_get_bool(scn_ctx *c, const cJSON *obj, const char *path,
                 const char *key, bool *out);
int scn_get_string(scn_ctx *c, const cJSON *obj, const char *path,
                   const char *key, const char **out);
/* noun names the value in "unknown NOUN 'x'; expected a, b or c". */
int scn_get_enum(scn_ctx *c, const cJSON *obj, const char *path,
                 const char *key, const char *noun, const char *const *names,
                 size_t n, int *out);
/* The same readers for a value already in hand. */
int scn_rd_value(scn_ctx *c, const cJSON *v, const char *path,
                 const char *name, const scn_kind *k, const scn_range *r,
                 scn_value *out);
int scn_rd_int(scn_ctx *c, const cJSON *v, const char *path, const char *name,
               int lo, int hi, int *out);
int scn_rd_enum(scn_ctx *c, const cJSON *v, const char *path,
                const char *name, const char *noun, const char *const *names,
                size_t n, int *out);
/* Reports every key of obj not in keys (noun names obj). Returns the
 * number of unknown keys. */
int scn_check_keys(scn_ctx *c, const cJSON *obj, const char *path,
                   const char *noun, const char *const *keys, size_t n);
/* Reports v unless it is an object ("'name' must be an object"). */
int scn_need_object(scn_ctx *c, const cJSON *v, const char *path,
                    const char *name);
/* v in a few words, for "must be X, not Y", into buf (SCN_DESCRIBE
 * bytes): the string in quotes (cut after about 20 bytes), the number,
 * an array of N values, an empty array, an object, true, false or null. */
#define SCN_DESCRIBE 64
const char *scn_describe(char *buf, const cJSON *v);
/* s for a message into buf (size bytes): cut at a character boundary
 * after about keep bytes, with "..." then, and any control character
 * (which would break the message's line) a space. */
const char *scn_shorten(char *buf, size_t size, const char *s, size_t keep);
/* A number for messages: integers without a fraction. */
const char *scn_fmt_num(char buf[32], double v);
/* Whether v is a number that a float holds: finite, at most FLT_MAX in
 * size (1e300 is a finite double, but no float). */
bool scn_is_float(const cJSON *v);
/* "a, b or c" into buf. */
const char *scn_fmt_list(char *buf, size_t size, const char *const *names,
                         size_t n);
/* obj's member key (case-sensitive), or NULL (also when obj is not an
 * object). */
cJSON *scn_item(const cJSON *obj, const char *key);
/* Sets obj's member key to item (taken over), replacing any. Returns 0,
 * or -1 when out of memory (item freed, obj as it was). cJSON's own
 * replace does not check its copy of the key. */
int scn_put(cJSON *obj, const char *key, cJSON *item);

/* ---- scene_sect.c: render, camera, materials, lights ---- */

/* The defaults of each section, and its reader: v is the section (NULL
 * when absent: out keeps what it holds); render and camera read over out,
 * material and light start from the defaults. Each returns 0 or -1
 * (reported). */
void scn_default_render(render_settings *r);
void scn_default_camera(scn_camera_def *cam);
void scn_default_material(scn_material_def *m);
int scn_read_render(scn_ctx *c, const cJSON *v, const char *path,
                    render_settings *out);
int scn_read_camera(scn_ctx *c, const cJSON *v, const char *path,
                    scn_camera_def *out);
int scn_read_material(scn_ctx *c, const cJSON *v, const char *path,
                      scn_material_def *out);
int scn_read_light(scn_ctx *c, const cJSON *v, const char *path,
                   scn_light_def *out);
/* The checks between values that animation can break, on the camera v
 * (NULL: the default one) and the light v read into d, at frame. Each
 * returns 0 or -1 (reported). */
int scn_check_camera(scn_ctx *c, const cJSON *v, const char *path,
                     const scn_camera_def *d, float frame);
int scn_check_light(scn_ctx *c, const cJSON *v, const char *path,
                    const scn_light_def *d, float frame);

/* ---- scene_mesh.c: meshes ---- */

/* Checks a mesh spec (named or inline) and makes its mesh, once per spec
 * content however many jobs see it: primitives and inline meshes into
 * the model, mesh files through its asset registry. *m is the mesh, or
 * NULL with *failure set when its file could not be loaded (reported once,
 * failing only the jobs that need it). Returns 0 or -1 (reported). */
int scn_mesh_spec(scn_ctx *c, const cJSON *spec, const char *path,
                  const mesh **m, const sl_error **failure);
/* Frees what the model's registry holds: a mesh file's mesh, a texture. */
void scn_free_asset(ast_kind kind, void *data);

/* ---- scene_asset.c: external files ---- */

/* The file rel, named by the key at keypath, resolved against the folder
 * of the file holding that key and loaded once through the registry with
 * opt and load. The first time it fails to load it is reported (what
 * names it in the message), once, and counted as deferred: only the jobs
 * that need it fail. Returns the entry (data NULL and failure set when it
 * failed), or NULL when out of memory. */
const ast_entry *scn_asset(scn_ctx *c, ast_kind kind, const char *keypath,
                           const char *rel, const ast_options *opt,
                           ast_load_fn load, const char *what);
/* The texture rel named at keypath, PNG decoded from sRGB when srgb is
 * non-zero, through scn_asset. */
const ast_entry *scn_texture(scn_ctx *c, const char *keypath, const char *rel, int srgb);

/* Files to load ahead of compiling (ast_prefetch): each one as scn_asset
 * would resolve and key it. */
typedef struct scn_ahead {
    ast_request *req;
    size_t n, cap;
} scn_ahead;
/* Adds the file rel named at keypath, as scn_asset would ask for it;
 * nothing when out of memory (compiling loads it then). */
void scn_ahead_add(scn_ctx *c, scn_ahead *a, ast_kind kind, const char *keypath,
                   const char *rel, const ast_options *opt, ast_load_fn load);
/* The texture rel named at keypath, as scn_texture would ask for it. */
void scn_texture_ahead(scn_ctx *c, scn_ahead *a, const char *keypath, const char *rel,
                       int srgb);
/* Loads a's files side by side into the model's registry, and empties a. */
void scn_ahead_load(scn_ctx *c, scn_ahead *a);
/* The mesh file of the mesh spec at path, when it names one with options
 * read as scn_mesh_spec would read them (else nothing: compiling decides). */
void scn_mesh_ahead(scn_ctx *c, const cJSON *spec, const char *path, scn_ahead *a);
/* The texture of the material v at path, likewise. */
void scn_material_ahead(scn_ctx *c, const cJSON *v, const char *path, scn_ahead *a);

/* ---- scene_frame.c: a tree into a view ---- */

/* Checks the top-level keys and the version of root (an included file
 * when included). */
void scn_check_top(scn_ctx *c, const cJSON *root, bool included);
/* 'scanlit', when present, must be 1. */
void scn_check_version(scn_ctx *c, const cJSON *root);
/* Section key of root when it has the right type (an object of named
 * entries, or an array); NULL when absent or reported as wrong. */
const cJSON *scn_section(scn_ctx *c, const cJSON *root, const char *key,
                         bool named);

/* Compiles the tree of c into out. A job's view tree (shared non-NULL:
 * the view of the scene it overrides) takes the materials, objects and
 * lights of shared where its tree still shares their sections. Returns 0,
 * or -1 when out of memory (validation errors are counted in c->errors). */
int scn_compile_view(scn_ctx *c, const scn_scene *shared, scn_view *out);
/* Checks the camera and lights of the tree of c, compiled into v, at
 * frame. Returns the number of errors. */
int scn_check_view(scn_ctx *c, const scn_view *v, float frame);

/* ---- scene_job.c: jobs ---- */

/* Reads the jobs of doc->base (or makes the default one) into the model;
 * for a job list also loads its scenes, with opt's overrides. Returns 0
 * with any errors reported, or -1 when loading must stop. */
int scn_jobs_load(scn_loader *doc, const char *path, const sl_load_options *opt,
                  sl_diag *diag);
/* Whether root is a job list: it has jobs and no objects. */
bool scn_is_job_list(const cJSON *root);
void scn_jobs_free(scn_loader *doc);

#endif
