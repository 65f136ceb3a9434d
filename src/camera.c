/* View and projection matrices, facing direction and depth key. */
#include "camera.h"

/* The look-at matrix: rows are the camera's right, up and back axes, so
 * the camera looks along its own -Z. */
static mat4 look_at(vec3 eye, vec3 target, vec3 up)
{
    vec3 f = v3_norm(v3_sub(target, eye));
    vec3 s = v3_norm(v3_cross(f, up));
    vec3 u = v3_cross(s, f);
    mat4 m = m4_identity();
    m.m[0][0] = s.x;  m.m[0][1] = s.y;  m.m[0][2] = s.z;  m.m[0][3] = -v3_dot(s, eye);
    m.m[1][0] = u.x;  m.m[1][1] = u.y;  m.m[1][2] = u.z;  m.m[1][3] = -v3_dot(u, eye);
    m.m[2][0] = -f.x; m.m[2][1] = -f.y; m.m[2][2] = -f.z; m.m[2][3] = v3_dot(f, eye);
    return m;
}

/* glFrustum-style perspective from a vertical field of view. */
static mat4 perspective(float fov_deg, float aspect, float n, float f)
{
    float t = 1.0f / tanf(deg2rad(fov_deg) * 0.5f);
    mat4 m = {{{0}}};
    m.m[0][0] = t / aspect;
    m.m[1][1] = t;
    m.m[2][2] = -(f + n) / (f - n);
    m.m[2][3] = -2.0f * f * n / (f - n);
    m.m[3][2] = -1.0f;
    return m;
}

/* glOrtho-style projection of a view volume height units tall. */
static mat4 orthographic(float height, float aspect, float n, float f)
{
    float h = height * 0.5f, w = h * aspect;
    mat4 m = m4_identity();
    m.m[0][0] = 1.0f / w;
    m.m[1][1] = 1.0f / h;
    m.m[2][2] = -2.0f / (f - n);
    m.m[2][3] = -(f + n) / (f - n);
    return m;
}

void cam_setup(cam_view *v, const camera *c, float aspect)
{
    v->ortho = c->ortho;
    v->near = c->near;
    v->far = c->far;
    v->eye = c->position;
    v->back = v3_norm(v3_sub(c->position, c->target));
    v->view = look_at(c->position, c->target, c->up);
    v->proj = c->ortho ? orthographic(c->height, aspect, c->near, c->far)
                       : perspective(c->fov, aspect, c->near, c->far);
    v->view_proj = m4_mul(v->proj, v->view);
}

/* Inverts cam_depth_key: perspective w = -1/k; orthographic z_ndc is
 * affine in eye z (the inverse of the projection's third row). */
float cam_depth_from_key(const cam_view *v, float k)
{
    if (v->ortho)
        return (k * (v->far - v->near) + (v->far + v->near)) * 0.5f;
    return -1.0f / k;
}

/* Eye space from the projection's diagonal (both projections are centred,
 * so nothing else of x and y is in it: x_ndc = P00 x / w, w = d for a
 * perspective camera and 1 for an orthographic one), then back to world
 * space through the look-at rows, which are orthonormal: the inverse of
 * the rotation is its transpose. */
vec3 cam_unproject(const cam_view *v, float x, float y, float k)
{
    float d = cam_depth_from_key(v, k), w = v->ortho ? 1.0f : d;
    float e[3];
    vec3 p = v->eye;
    int r;
    e[0] = x * w / v->proj.m[0][0];
    e[1] = y * w / v->proj.m[1][1];
    e[2] = -d;
    for (r = 0; r < 3; r++)
        p = v3_add(p, v3_scale(v3(v->view.m[r][0], v->view.m[r][1], v->view.m[r][2]), e[r]));
    return p;
}
