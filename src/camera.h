/* The camera of a frame: view and projection matrices, the facing test's
 * notion of "towards the viewer" and the depth-test key (cam_). */
#ifndef SL_CAMERA_H
#define SL_CAMERA_H

#include <stdbool.h>
#include "frame.h"
#include "vec.h"

/* Everything later stages need from the camera, derived once per frame. */
typedef struct cam_view {
    mat4 view;       /* world -> eye (looking along -Z) */
    mat4 proj;       /* eye -> clip, OpenGL style */
    mat4 view_proj;  /* world -> clip */
    vec3 eye;        /* world-space eye point */
    vec3 back;       /* unit vector from the target towards the eye */
    bool ortho;
    float near, far;
} cam_view;

/* Derives the matrices of c for an image of the given aspect (width /
 * height). The scene format guarantees fov, height, near < far and a up
 * vector not parallel to the view direction; a degenerate camera yields
 * non-finite matrices, which clipping then rejects. */
void cam_setup(cam_view *v, const camera *c, float aspect);

/* A vector from world point p towards the viewer, not normalised:
 * eye - p for a perspective camera, the constant back vector for an
 * orthographic one. Its sign against a face normal says front or back.
 * Inline: every face drawn goes through it. */
static inline vec3 cam_toward_viewer(const cam_view *v, vec3 p)
{
    return v->ortho ? v->back : v3_sub(v->eye, p);
}

/* The depth-test key of clip-space point p: smaller is nearer, and it is
 * affine in screen space so it can be interpolated linearly across a
 * polygon. Perspective: -1/w (far more float precision than z/w);
 * orthographic: z/w. Inline: every vertex drawn goes through it. */
static inline float cam_depth_key(const cam_view *v, vec4 p)
{
    return v->ortho ? p.z / p.w : -1.0f / p.w;
}

/* The view-axis distance (eye-space -z) that depth key k stands for. */
float cam_depth_from_key(const cam_view *v, float k);

/* The world point at normalised device coordinates (x, y) (-1 .. 1, y up)
 * whose depth key is k: the inverse of the projection for one point on
 * the screen, with the depth the raster interpolated there. */
vec3 cam_unproject(const cam_view *v, float x, float y, float k);

#endif
