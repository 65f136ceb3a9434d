/* The scene: a validated scene file (scn_), and one frame of it as plain
 * data for the renderer. A scene document is immutable once loaded, so
 * frames can be built from it on several threads at once. */
#ifndef SL_SCENE_H
#define SL_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include "scanlit.h"
#include "light.h"
#include "mesh.h"
#include "vec.h"

typedef enum { SHADE_FLAT, SHADE_GOURAUD, SHADE_PHONG } shade_mode;
typedef enum { CULL_BACK, CULL_FRONT, CULL_NONE } cull_mode;
enum { AOV_DEPTH = 1u, AOV_NORMAL = 2u };

/* The `render` object. */
typedef struct render_settings {
    int width, height;
    shade_mode shading;
    spec_model specular;
    int samples;
    bool perspective_correct;
    float background[4];
    cull_mode cull;
    bool srgb;         /* encoding "srgb" (else "linear") */
    int png_bits;      /* 8 or 16 */
    bool alpha;
    bool exr_float;    /* exr_pixel "float" (else "half") */
    unsigned aovs;     /* AOV_* bits */
} render_settings;

typedef struct camera {
    bool ortho;
    vec3 position, target, up;
    float fov;         /* degrees, perspective */
    float height;      /* world units, orthographic */
    float near, far;
} camera;

/* One mesh instance at this frame. mesh and mat point into the document and
 * the frame; model maps object to world space, normal is its inverse
 * transpose. */
typedef struct scn_object {
    const mesh *mesh;
    const material *mat;
    shade_mode shading;
    mat4 model;
    mat3 normal;
    const char *name;  /* may be NULL */
} scn_object;

/* Everything needed to render one frame. Owns its arrays (not the meshes). */
typedef struct scn_frame {
    render_settings render;
    camera camera;
    vec3 ambient;
    material *materials;
    int nmaterials;
    light *lights;
    int nlights;
    scn_object *objects;
    int nobjects;
} scn_frame;

typedef struct scn_doc scn_doc;

/* Loads the scene file at path: JSON with comments, overrides from opt,
 * validation against the scene format, meshes loaded once. Returns NULL
 * when anything is wrong, with every error found added to diag, except
 * that a mesh file that cannot be loaded fails only the jobs that use it:
 * its error is in diag, the document is returned, and scn_frame_build
 * fails for those jobs with that error. */
scn_doc *scn_load(const char *path, const sl_load_options *opt, sl_diag *diag);
void scn_free(scn_doc *doc);

size_t scn_job_count(const scn_doc *doc);
/* Fills info for job i; returns 0, or -1 when i is out of range. The
 * strings stay owned by doc. */
int scn_job(const scn_doc *doc, size_t i, sl_job_info *info);

/* The i-th file the document was read from: the scene or job list, its
 * includes, the scenes of a job list, then the mesh files. NULL past the
 * end; the strings stay owned by doc. */
const char *scn_dep(const scn_doc *doc, size_t i);

/* Builds job's frame as plain data. Returns 0, or -1 with err filled (out
 * of memory) and out empty. */
int scn_frame_build(const scn_doc *doc, size_t job, int frame, scn_frame *out,
                    sl_error *err);
void scn_frame_free(scn_frame *f);

#endif
