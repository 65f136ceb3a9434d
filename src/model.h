/* The scene model (scn_doc): what loading compiles every file into —
 * render settings, camera, materials, lights, objects and jobs as plain
 * typed data, animated values as curves, meshes by handle — and the one
 * function that evaluates it at (job, frame) into a scn_frame. Nothing
 * here refers to JSON: the trees are gone once loading returns, and a
 * model is never modified after it, so frames can be evaluated on many
 * threads at once. */
#ifndef SL_MODEL_H
#define SL_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include "asset.h"
#include "frame.h"
#include "light.h"
#include "mesh.h"
#include "scanlit.h"
#include "texture.h"
#include "vec.h"

/* An animation: nkeys keys of n numbers each, held before the first and
 * after the last key, eased within each interval. */
typedef struct scn_curve {
    int n;             /* numbers per key, 1..4 */
    int ease;          /* 0 linear, 1 smoothstep */
    size_t nkeys;
    double *frames;    /* increasing */
    float *values;     /* nkeys * n */
} scn_curve;

/* A value that may be animated: v when curve is NULL. Curves belong to
 * the model, so values are copied freely. */
typedef struct scn_value {
    float v[4];
    const scn_curve *curve;
} scn_value;

/* A material as written: every coefficient a value; its texture by
 * handle (NULL with tex_failure set when the file could not be loaded). */
typedef struct scn_material_def {
    scn_value ka, kd, ks, emission, shininess;
    bool two_sided;
    const tex *texture;
    tex_sampler sampler;
    const sl_error *tex_failure;
} scn_material_def;

/* A light as written, before intensities are multiplied in and angles
 * become cosines. */
typedef struct scn_light_def {
    light_type type;
    scn_value intensity, ambient, diffuse, specular;
    scn_value position, direction, attenuation;
    scn_value cutoff, exponent, inner;  /* spot */
    bool has_inner;
} scn_light_def;

/* fit: frame every object at each frame (camera.fit), keeping the view
 * direction and up and replacing the rest (scn_frame_build). */
typedef struct scn_camera_def {
    bool ortho, fit;
    scn_value position, target, up, fov, height, near, far;
} scn_camera_def;

/* An object: its mesh by handle (NULL with failure set when the mesh file
 * could not be loaded), its material as an index into its view's
 * materials, its transform M = T * Rz * Ry * Rx * S. */
typedef struct scn_object_def {
    const mesh *mesh;
    const sl_error *failure;
    int material;
    int shading;       /* a shade_mode, or -1: the render setting */
    scn_value translate, rotate, scale;
    const char *name;  /* may be NULL */
} scn_object_def;

/* What one job renders. The arrays belong to the model and are shared by
 * every job that does not change them: a job's overrides are the parts
 * of its view that differ from its scene's. materials holds the named
 * materials, then one per inline material, then the default. */
typedef struct scn_view {
    render_settings render;
    scn_camera_def camera;
    scn_value ambient;
    const scn_material_def *materials;
    int nmaterials;
    const scn_light_def *lights;
    int nlights;
    const scn_object_def *objects;
    int nobjects;
} scn_view;

typedef struct scn_jobdef {
    char *output;
    int first, last;
    scn_view view;
} scn_jobdef;

/* The model. Owns everything it points to: the blocks in kept (curves,
 * arrays, strings), the meshes made from primitives and inline data, and
 * the asset registry with the mesh files. */
struct scn_doc {
    scn_jobdef *jobs;
    size_t njobs;
    int shading;       /* a shade_mode forced on every object, or -1 */
    char **files;      /* the scene files read, in order: deps */
    size_t nfiles, capfiles;
    mesh **meshes;     /* primitives and inline meshes */
    size_t nmeshes, capmeshes;
    ast_registry assets;
    void **kept;
    size_t nkept, capkept;
};

typedef struct scn_doc scn_doc;

void scn_free(scn_doc *doc);

size_t scn_job_count(const scn_doc *doc);
/* Fills info for job i; returns 0, or -1 when i is out of range. The
 * strings stay owned by doc. */
int scn_job(const scn_doc *doc, size_t i, sl_job_info *info);

/* The i-th file the model was made from: the scene or job list, its
 * includes, the scenes of a job list, then every asset file. NULL past
 * the end; the strings stay owned by doc. */
const char *scn_dep(const scn_doc *doc, size_t i);

/* Evaluates job at frame into out. Returns 0, or -1 with err filled (out
 * of memory, or a mesh file the job needs could not be loaded: its load
 * error) and out empty. */
int scn_frame_build(const scn_doc *doc, size_t job, int frame, scn_frame *out,
                    sl_error *err);

/* The n numbers of v at frame into out. */
void scn_value_at(const scn_value *v, int n, float frame, float *out);
/* The evaluated camera and light of a view at frame: for building frames,
 * and for the loader's checks of values that constrain each other. */
void scn_camera_at(const scn_camera_def *d, float frame, camera *out);
void scn_light_at(const scn_light_def *d, float frame, light *out);

/* The names of the shade_mode values, in order: the scene format's and
 * the command line's (sl_shading_name). */
extern const char *const scn_shadings[SHADE_COUNT];
/* The names of the light_type values, in order: the scene format's. */
extern const char *const scn_light_types[LIGHT_TYPE_COUNT];

/* Takes p over: it is freed with doc. Returns p, or NULL (p freed) when
 * out of memory. */
void *scn_keep(scn_doc *doc, void *p);

#endif
