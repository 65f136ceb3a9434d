/* Small inline vector and matrix maths. Matrices are row-major 4x4 and act
 * on column vectors: p' = M p, so M = T * R * S applies S first. */
#ifndef SL_VEC_H
#define SL_VEC_H

#include <math.h>

typedef struct { float x, y, z; } vec3;
typedef struct { float x, y, z, w; } vec4;
typedef struct { float u, v; } vec2;
typedef struct { float m[4][4]; } mat4;
typedef struct { float m[3][3]; } mat3;

#define SL_PI 3.14159265358979323846

static inline vec3 v3(float x, float y, float z) { vec3 r = {x, y, z}; return r; }
static inline vec3 v3_add(vec3 a, vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline vec3 v3_sub(vec3 a, vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline vec3 v3_mul(vec3 a, vec3 b) { return v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline vec3 v3_scale(vec3 a, float s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline vec3 v3_neg(vec3 a) { return v3(-a.x, -a.y, -a.z); }
static inline float v3_dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline float v3_len(vec3 a) { return sqrtf(v3_dot(a, a)); }
static inline vec3 v3_cross(vec3 a, vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* A zero vector stays zero rather than becoming NaN. */
static inline vec3 v3_norm(vec3 a)
{
    float l = v3_len(a);
    return l > 0.0f ? v3_scale(a, 1.0f / l) : a;
}
/* a + (b - a) * t */
static inline vec3 v3_lerp(vec3 a, vec3 b, float t)
{
    return v3(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t);
}

static inline float deg2rad(float d) { return d * (float)(SL_PI / 180.0); }

static inline mat4 m4_identity(void)
{
    mat4 r = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
    return r;
}

static inline mat4 m4_mul(mat4 a, mat4 b)
{
    mat4 r;
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            float s = 0.0f;
            for (k = 0; k < 4; k++) s += a.m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

static inline vec4 m4_apply(const mat4 *m, vec4 p)
{
    vec4 r;
    r.x = m->m[0][0] * p.x + m->m[0][1] * p.y + m->m[0][2] * p.z + m->m[0][3] * p.w;
    r.y = m->m[1][0] * p.x + m->m[1][1] * p.y + m->m[1][2] * p.z + m->m[1][3] * p.w;
    r.z = m->m[2][0] * p.x + m->m[2][1] * p.y + m->m[2][2] * p.z + m->m[2][3] * p.w;
    r.w = m->m[3][0] * p.x + m->m[3][1] * p.y + m->m[3][2] * p.z + m->m[3][3] * p.w;
    return r;
}

/* Transforms a point (w = 1), dropping w: for affine matrices. */
static inline vec3 m4_point(const mat4 *m, vec3 p)
{
    vec4 r = m4_apply(m, (vec4){p.x, p.y, p.z, 1.0f});
    return v3(r.x, r.y, r.z);
}

static inline vec3 m3_apply(const mat3 *m, vec3 v)
{
    return v3(m->m[0][0] * v.x + m->m[0][1] * v.y + m->m[0][2] * v.z,
              m->m[1][0] * v.x + m->m[1][1] * v.y + m->m[1][2] * v.z,
              m->m[2][0] * v.x + m->m[2][1] * v.y + m->m[2][2] * v.z);
}

static inline mat4 m4_translate(vec3 t)
{
    mat4 r = m4_identity();
    r.m[0][3] = t.x; r.m[1][3] = t.y; r.m[2][3] = t.z;
    return r;
}

static inline mat4 m4_scale(vec3 s)
{
    mat4 r = m4_identity();
    r.m[0][0] = s.x; r.m[1][1] = s.y; r.m[2][2] = s.z;
    return r;
}

/* Rotation by deg degrees about axis 0 (X), 1 (Y) or 2 (Z), right-handed. */
static inline mat4 m4_rotate(int axis, float deg)
{
    mat4 r = m4_identity();
    float c = cosf(deg2rad(deg)), s = sinf(deg2rad(deg));
    int a = (axis + 1) % 3, b = (axis + 2) % 3;
    r.m[a][a] = c; r.m[a][b] = -s;
    r.m[b][a] = s; r.m[b][b] = c;
    return r;
}

/* Inverse transpose of the upper 3x3 of m: the matrix for normals. A
 * singular matrix (a zero scale) gives the zero matrix. */
static inline mat3 m4_normal_matrix(const mat4 *m)
{
    const float (*a)[4] = m->m;
    mat3 r;
    float c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    float c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    float c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    float det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    float inv = det != 0.0f ? 1.0f / det : 0.0f;
    /* inverse transpose = cofactor matrix / det */
    r.m[0][0] = c00 * inv; r.m[0][1] = c01 * inv; r.m[0][2] = c02 * inv;
    r.m[1][0] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * inv;
    r.m[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * inv;
    r.m[1][2] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * inv;
    r.m[2][0] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * inv;
    r.m[2][1] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * inv;
    r.m[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * inv;
    return r;
}

#endif
