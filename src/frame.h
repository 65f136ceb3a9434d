/* One frame of a scene as plain data (scn_frame): what the renderer reads.
 * The scene model (model.h) evaluates a job at a frame into this; nothing
 * here knows where the values came from, so the renderer's headers include
 * this one and never the loader's. */
#ifndef SL_FRAME_H
#define SL_FRAME_H

#include <stdbool.h>
#include "light.h"
#include "mesh.h"
#include "vec.h"

/* Named in this order by scn_shadings (model.h). */
typedef enum { SHADE_FLAT, SHADE_GOURAUD, SHADE_PHONG, SHADE_COUNT } shade_mode;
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

/* One mesh instance at this frame. mesh points into the scene model, mat
 * into the frame; model maps object to world space, normal is its inverse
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

void scn_frame_free(scn_frame *f);

#endif
