/* Tests of the vertex transform (src/xform.c): the key it packs, worked by
 * hand, and its SSE2 path against the portable one, bit for bit. */
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "raster.h"
#include "testsuite.h"
#include "xform.h"

/* A perspective projection (fov 60 degrees, aspect 16:9, near 0.1, far
 * 100) of a camera 4 units from the origin, turned about two axes, and a
 * model matrix that turns, scales and moves: no entry of either is 0, so
 * that every product and sum of the transform is there to get wrong. */
static void matrices(mat4 *model, mat4 *view_proj)
{
    const float f = 1.7320508f, aspect = 16.0f / 9.0f, n = 0.1f, fa = 100.0f;
    mat4 proj = m4_identity();
    proj.m[0][0] = f / aspect;
    proj.m[1][1] = f;
    proj.m[2][2] = -(fa + n) / (fa - n);
    proj.m[2][3] = -2.0f * fa * n / (fa - n);
    proj.m[3][2] = -1.0f;
    proj.m[3][3] = 0.0f;
    *view_proj = m4_mul(proj, m4_mul(m4_translate(v3(0.3f, -0.2f, -4.0f)),
                                     m4_mul(m4_rotate(0, 17.0f), m4_rotate(1, -23.0f))));
    *model = m4_mul(m4_translate(v3(0.25f, -1.1f, 0.4f)),
                    m4_mul(m4_rotate(2, 31.0f),
                           m4_mul(m4_rotate(0, 47.0f),
                                  m4_mul(m4_rotate(1, 12.0f), m4_scale(v3(1.3f, 0.7f, 1.1f))))));
}

/* The next of a fixed sequence (a 64-bit LCG), as a float in [-r, r]. */
static float next(uint64_t *state, float r)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return r * ((float)(*state >> 40) / (float)(1u << 23) - 1.0f);
}

/* n vertices: most in and around the view at scales from a hundredth to
 * a thousand units, some behind the camera, and special values. */
static void vertices(vec3 *pos, uint32_t n)
{
    static const float special[] = {0.0f, -0.0f, 1e30f, -1e30f, FLT_MIN / 4, FLT_MAX};
    uint64_t state = 12345;
    uint32_t i;
    for (i = 0; i < n; i++) {
        float r = i % 5 == 0 ? 0.01f : i % 5 == 1 ? 1.0f : i % 5 == 2 ? 3.0f : i % 5 == 3 ? 40.0f
                                                                                          : 1000.0f;
        pos[i].x = next(&state, r);
        pos[i].y = next(&state, r);
        pos[i].z = next(&state, r);
        if (i % 97 == 0) pos[i].x = special[(i / 97) % 6];
        if (i % 89 == 0) pos[i].z = special[(i / 89) % 6];
    }
    pos[1].y = NAN;
    pos[2].z = INFINITY;
    pos[3].x = -INFINITY;
}

START_TEST(key_holds_outcode_and_sample_centres)
{
    /* Identity matrices on a 4 x 4 grid. (0,0,0): pixel (2, 2), the grid
     * coordinate (2 - 0.5) * 256 + 0.5 = 384.5, whose first centre at or
     * after is 2 (2.5) in both axes. (2,0,0): right of x = w (outcode bit
     * 1, not one to clip), x = 6 past the grid: column 4, row 2. (0.5,
     * -0.75, 0): pixel (3, 3.5), centres 3 and 3 (3.5 is a centre). */
    mat4 id;
    xf_setup s;
    vec3 pos[3] = {{0, 0, 0}, {2, 0, 0}, {0.5f, -0.75f, 0}}, P[3];
    vec4 clip[3];
    uint64_t key[3];
    memset(&id, 0, sizeof id);
    id.m[0][0] = id.m[1][1] = id.m[2][2] = id.m[3][3] = 1.0f;
    s.model = s.view_proj = &id;
    s.width = s.height = 4;
    xf_vertices(&s, XF_PORTABLE, pos, 3, P, clip, key);
    ck_assert_uint_eq(key[0], (uint64_t)2 << XF_KEY_X | (uint64_t)2 << XF_KEY_Y);
    ck_assert_uint_eq(xf_key_out(key[1]), 2u);
    ck_assert_uint_eq(key[1] & XF_KEY_XMASK, (uint64_t)4 << XF_KEY_X);
    ck_assert_int_eq(xf_key_cy(key[1]), 2);
    ck_assert_uint_eq(key[2], (uint64_t)3 << XF_KEY_X | (uint64_t)3 << XF_KEY_Y);
    ck_assert(clip[2].x == 0.5f && clip[2].y == -0.75f && clip[2].w == 1.0f);
    ck_assert(P[1].x == 2.0f && P[1].y == 0.0f && P[1].z == 0.0f);
}
END_TEST

START_TEST(vertex_behind_camera_has_every_plane_and_no_centres)
{
    /* w = -1: every view plane fails, and the guard planes at 16 w too;
     * a vertex to clip gets no centres. */
    mat4 id;
    xf_setup s;
    vec3 pos = {0, 0, 0}, P;
    vec4 clip;
    uint64_t key;
    memset(&id, 0, sizeof id);
    id.m[0][0] = id.m[1][1] = id.m[2][2] = 1.0f;
    id.m[3][3] = -1.0f;
    s.model = &id;
    s.view_proj = &id;
    s.width = s.height = 8;
    xf_vertices(&s, XF_PORTABLE, &pos, 1, &P, &clip, &key);
    ck_assert_uint_eq(key, (uint64_t)((1u << CLIP_NPLANES) - 1u) << XF_KEY_OUT);
}
END_TEST

START_TEST(sse2_path_gives_the_portable_bits)
{
    /* Every output, compared as bytes, at grid sizes from one sample to
     * the largest, over vertices inside, beside, behind and far outside
     * the view and special values. */
    static const int sizes[][2] = {{1, 1}, {64, 64}, {640, 480}, {1920, 1080},
                                   {LIM_IMAGE_MAX, LIM_IMAGE_MAX}};
    enum { N = 20000 };
    vec3 *pos = malloc(N * sizeof *pos), *P[2];
    vec4 *clip[2];
    uint64_t *key[2];
    mat4 model, view_proj;
    xf_setup s;
    size_t k;
    int j;
    ck_assert_ptr_nonnull(pos);
    for (j = 0; j < 2; j++) {
        P[j] = calloc(N, sizeof *P[j]);
        clip[j] = calloc(N, sizeof *clip[j]);
        key[j] = calloc(N, sizeof *key[j]);
        ck_assert(P[j] && clip[j] && key[j]);
    }
    vertices(pos, N);
    matrices(&model, &view_proj);
    for (j = 0; j < 16; j++) ck_assert(model.m[j / 4][j % 4] != 0.0f || j >= 12);
    s.model = &model;
    s.view_proj = &view_proj;
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        s.width = sizes[k][0];
        s.height = sizes[k][1];
        xf_vertices(&s, XF_PORTABLE, pos, N, P[0], clip[0], key[0]);
        xf_vertices(&s, XF_SSE2, pos, N, P[1], clip[1], key[1]);
        ck_assert_mem_eq(P[0], P[1], N * sizeof *P[0]);
        ck_assert_mem_eq(clip[0], clip[1], N * sizeof *clip[0]);
        ck_assert_mem_eq(key[0], key[1], N * sizeof *key[0]);
    }
    /* the sequence reaches what it is meant to: inside, to clip, centres */
    {
        int inside = 0, cut = 0, centred = 0;
        for (j = 0; j < N; j++) {
            unsigned out = xf_key_out(key[0][j]);
            inside += out == 0;
            cut += (out & CLIP_CUT) != 0;
            centred += (key[0][j] & (XF_KEY_XMASK | XF_KEY_YMASK)) != 0;
        }
        ck_assert_int_gt(inside, N / 20);
        ck_assert_int_gt(cut, N / 20);
        ck_assert_int_gt(centred, N / 20);
    }
    for (j = 0; j < 2; j++) {
        free(P[j]);
        free(clip[j]);
        free(key[j]);
    }
    free(pos);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("xform");
    ts_add(s, "key", key_holds_outcode_and_sample_centres, 0);
    ts_add(s, "behind", vertex_behind_camera_has_every_plane_and_no_centres, 0);
    if (xf_has(XF_SSE2))
        ts_add(s, "sse2_bits", sse2_path_gives_the_portable_bits, 0);
    else
        ts_skip("sse2_bits", 1, "this build has no SSE2 path (not an x86 target)");
    return ts_run(s);
}
