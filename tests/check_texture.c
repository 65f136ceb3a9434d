/* Tests of the texture module (src/texture.c, texture_png.c,
 * texture_exr.c): every texture is a small PNG or OpenEXR written here
 * with libpng or OpenEXRCore into $BUILD/tests/tmp/texture, loaded with
 * tex_load and sampled against values worked by hand. */
#include <check.h>
#include <math.h>
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "testexr.h"
#include "testpng.h"
#include "testsuite.h"
#include "texture.h"

/* ---- files ---- */

/* The path of name in the scratch folder, into buf. */
static const char *scratch(const char *name, char *buf, size_t size)
{
    char dir[512];
    snprintf(buf, size, "%s/%s", ts_dir("tmp/texture", dir, sizeof dir), name);
    return buf;
}

/* Loads path, failing the test with the loader's message if it fails. */
static tex *load(const char *path, int srgb)
{
    sl_error err;
    tex *t = NULL;
    int rc = tex_load(path, srgb, 1, &t, &err);
    ck_assert_msg(rc == 0, "%s: %s", path, rc ? err.message : "");
    ck_assert_ptr_nonnull(t);
    return t;
}

/* Loads path expecting failure: err names the file, the message holds
 * want, and nothing is handed back. */
static void expect_error(const char *path, const char *want)
{
    static tex dummy;
    sl_error err;
    tex *t = &dummy; /* anything but NULL, to see it cleared */
    memset(&err, 0, sizeof err);
    ck_assert_int_eq(tex_load(path, 1, 1, &t, &err), -1);
    ck_assert_ptr_null(t);
    ck_assert_str_eq(err.file, path);
    ck_assert_msg(strstr(err.message, want), "message \"%s\" lacks \"%s\"",
                  err.message, want);
}

/* An OpenEXR of width x height whose R, G and B are the triples of rgb
 * (rows top-down), stored as type; tile 0 for scanlines. */
static void write_exr_rgb(const char *path, int width, int height,
                          const float *rgb, exr_pixel_type_t type, int tile)
{
    size_t n = (size_t)width * height, i;
    float *plane = malloc(3 * n * sizeof *plane);
    tx_plane planes[3] = {{"R", type, NULL}, {"G", type, NULL}, {"B", type, NULL}};
    int c;
    ck_assert_ptr_nonnull(plane);
    for (c = 0; c < 3; c++) {
        for (i = 0; i < n; i++) plane[c * n + i] = rgb[3 * i + c];
        planes[c].data = plane + c * n;
    }
    tx_write(path, width, height, planes, 3, tile);
    free(plane);
}

/* A grey float OpenEXR (R = G = B = value) of width x height, rows
 * top-down. */
static tex *grey_exr(const char *name, int width, int height, const float *value)
{
    char path[600];
    size_t n = (size_t)width * height, i;
    float *rgb = malloc(3 * n * sizeof *rgb);
    tex *t;
    ck_assert_ptr_nonnull(rgb);
    for (i = 0; i < 3 * n; i++) rgb[i] = value[i / 3];
    write_exr_rgb(scratch(name, path, sizeof path), width, height, rgb,
                  EXR_PIXEL_FLOAT, 0);
    free(rgb);
    t = load(path, 1);
    return t;
}

/* The 2 x 2 texture of the sampling tests, as the image shows it: 1 at
 * the bottom left, 2 bottom right, 4 top left, 8 top right (the file's
 * first row is the top). G is 10 times R and B is -R, so a channel mixed
 * up shows. */
static tex *quad(void)
{
    static const float top_down[4] = {4, 8, 1, 2};
    char path[600];
    float rgb[12];
    int i;
    for (i = 0; i < 4; i++) {
        rgb[3 * i] = top_down[i];
        rgb[3 * i + 1] = 10 * top_down[i];
        rgb[3 * i + 2] = -top_down[i];
    }
    write_exr_rgb(scratch("quad.exr", path, sizeof path), 2, 2, rgb, EXR_PIXEL_FLOAT, 0);
    return load(path, 1);
}

/* rgb is (r, 10 r, -r), as quad's texels and their blends are. */
static void expect_quad(const float rgb[3], double r)
{
    ck_assert_double_eq_tol(rgb[0], r, 1e-6);
    ck_assert_double_eq_tol(rgb[1], 10 * r, 1e-5);
    ck_assert_double_eq_tol(rgb[2], -r, 1e-6);
}

/* rgb is (r, g, b) give or take tol, which may be 0. */
static void expect_rgb(const float rgb[3], double r, double g, double b, double tol)
{
    const double want[3] = {r, g, b};
    int c;
    for (c = 0; c < 3; c++)
        ck_assert_msg(fabs(rgb[c] - want[c]) <= tol, "channel %d is %.9g, not %.9g", c,
                      rgb[c], want[c]);
}

static void write_png(const char *path, int width, int height, int color_type,
                      int bits, const uint8_t *data)
{
    tp_png p;
    memset(&p, 0, sizeof p);
    p.width = width;
    p.height = height;
    p.color_type = color_type;
    p.bits = bits;
    p.interlace = PNG_INTERLACE_NONE;
    p.data = data;
    ck_assert_int_eq(tp_write_png(path, &p), 0);
}

/* The first texel of level 0 of a one-texel PNG's texture. */
static void one_texel_png(const char *name, int color_type, int bits,
                          const uint8_t *data, int srgb, float rgb[3])
{
    char path[600];
    tex *t;
    write_png(scratch(name, path, sizeof path), 1, 1, color_type, bits, data);
    t = load(path, srgb);
    tex_texel(t, 0, 0, 0, rgb);
    tex_free(t);
}

/* ---- sampling ---- */

START_TEST(nearest_picks_the_texel_whose_area_holds_uv)
{
    tex *t = quad();
    float rgb[3];
    tex_nearest(t, 0, 0.25f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1);
    tex_nearest(t, 0, 0.75f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 2);
    tex_nearest(t, 0, 0.25f, 0.75f, TEX_CLAMP, rgb);
    expect_quad(rgb, 4);
    tex_nearest(t, 0, 0.99f, 0.51f, TEX_REPEAT, rgb);
    expect_quad(rgb, 8);
    tex_nearest(t, 0, 0.49f, 0.49f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1);
    tex_free(t);
}
END_TEST

START_TEST(nearest_repeat_tiles_and_clamp_holds_the_edge)
{
    tex *t = quad();
    float rgb[3];
    tex_nearest(t, 0, 1.0f, 0.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1);
    tex_nearest(t, 0, 1.0f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 2);
    tex_nearest(t, 0, -0.25f, 0.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 2);
    tex_nearest(t, 0, -0.25f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1);
    tex_nearest(t, 0, 0.25f, 1.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1);
    tex_nearest(t, 0, 0.25f, 1.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 4);
    tex_free(t);
}
END_TEST

START_TEST(bilinear_weights_the_four_nearest_centres)
{
    tex *t = quad();
    float rgb[3];
    tex_bilinear(t, 0, 0.25f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1);
    tex_bilinear(t, 0, 0.75f, 0.75f, TEX_REPEAT, rgb);
    expect_quad(rgb, 8);
    tex_bilinear(t, 0, 0.5f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1.5);
    tex_bilinear(t, 0, 0.25f, 0.5f, TEX_CLAMP, rgb);
    expect_quad(rgb, 2.5);
    tex_bilinear(t, 0, 0.5f, 0.5f, TEX_CLAMP, rgb);
    expect_quad(rgb, 3.75);
    /* a quarter of the way from the bottom-left centre to the right one */
    tex_bilinear(t, 0, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1.25);
    tex_free(t);
}
END_TEST

START_TEST(bilinear_clamp_stops_at_edge_centres_repeat_wraps)
{
    tex *t = quad();
    float rgb[3];
    tex_bilinear(t, 0, 0.0f, 0.0f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1);
    tex_bilinear(t, 0, 1.0f, 1.0f, TEX_CLAMP, rgb);
    expect_quad(rgb, 8);
    tex_bilinear(t, 0, 0.0f, 0.5f, TEX_CLAMP, rgb);
    expect_quad(rgb, 2.5);
    tex_bilinear(t, 0, 0.0f, 0.0f, TEX_REPEAT, rgb);
    expect_quad(rgb, 3.75);
    tex_bilinear(t, 0, 0.0f, 0.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1.5);
    tex_bilinear(t, 0, 1.0f, 0.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1.5);
    tex_free(t);
}
END_TEST

START_TEST(non_finite_uv_reads_as_zero)
{
    tex *t = quad();
    float rgb[3];
    tex_nearest(t, 0, NAN, (float)INFINITY, TEX_REPEAT, rgb);
    expect_quad(rgb, 1);
    tex_bilinear(t, 0, (float)-INFINITY, 0.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1.5);
    tex_bilinear(t, 0, NAN, NAN, TEX_CLAMP, rgb);
    expect_quad(rgb, 1);
    /* huge but finite: whole periods in repeat, the far edge in clamp */
    tex_bilinear(t, 0, 1e30f, 0.25f, TEX_REPEAT, rgb);
    expect_quad(rgb, 1.5);
    tex_nearest(t, 0, 1e30f, -1e30f, TEX_CLAMP, rgb);
    expect_quad(rgb, 2);
    tex_anisotropic(t, NAN, 1.0f, (float)INFINITY, 0.0f, 8, NAN, 0.25f, TEX_CLAMP, rgb);
    ck_assert(isfinite(rgb[0]) && isfinite(rgb[1]) && isfinite(rgb[2]));
    tex_anisotropic(t, 3e38f, 0.0f, 0.0f, 1e-3f, 16, 0.25f, 0.25f, TEX_REPEAT, rgb);
    ck_assert(isfinite(rgb[0]) && isfinite(rgb[1]) && isfinite(rgb[2]));
    tex_free(t);
}
END_TEST

START_TEST(v_zero_is_the_last_row_of_the_png)
{
    /* two rows: the file's first is white, its last black */
    static const uint8_t rows[2 * 3] = {255, 255, 255, 0, 0, 0};
    char path[600];
    tex *t;
    float rgb[3];
    write_png(scratch("rows.png", path, sizeof path), 1, 2, PNG_COLOR_TYPE_RGB, 8, rows);
    t = load(path, 1);
    tex_nearest(t, 0, 0.5f, 0.25f, TEX_CLAMP, rgb);
    expect_rgb(rgb, 0, 0, 0, 0);
    tex_nearest(t, 0, 0.5f, 0.75f, TEX_CLAMP, rgb);
    expect_rgb(rgb, 1, 1, 1, 1e-7);
    tex_free(t);
}
END_TEST

START_TEST(sample_dispatches_each_filter)
{
    tex *t = quad();
    tex_sampler s;
    float rgb[3];
    s.wrap = TEX_CLAMP;
    s.max_probes = 8;
    s.filter = TEX_NEAREST;
    tex_sample(t, &s, 0.375f, 0.25f, 1, 0, 0, 1, rgb);
    expect_quad(rgb, 1);
    s.filter = TEX_BILINEAR;
    tex_sample(t, &s, 0.375f, 0.25f, 1, 0, 0, 1, rgb);
    expect_quad(rgb, 1.25);
    /* a footprint of 2 x 2 texels is level 1, the 1 x 1 mean */
    s.filter = TEX_TRILINEAR;
    tex_sample(t, &s, 0.375f, 0.25f, 1, 0, 0, 1, rgb);
    expect_quad(rgb, 3.75);
    tex_sample(t, &s, 0.375f, 0.25f, 0, 0, 0, 0, rgb);
    expect_quad(rgb, 1.25);
    s.filter = TEX_ANISOTROPIC;
    tex_sample(t, &s, 0.375f, 0.25f, 1, 0, 0, 1, rgb);
    expect_quad(rgb, 3.75);
    tex_free(t);
}
END_TEST

/* ---- the chain ---- */

START_TEST(mip_sizes_halve_down_to_one)
{
    static const float zero[16 * 4];
    static const int want[5][2] = {{16, 4}, {8, 2}, {4, 1}, {2, 1}, {1, 1}};
    tex *t = grey_exr("five.exr", 5, 3, zero);
    int k;
    ck_assert_int_eq(t->levels, 3);
    ck_assert_int_eq(t->level[0].width, 5);
    ck_assert_int_eq(t->level[0].height, 3);
    ck_assert_int_eq(t->level[1].width, 2);
    ck_assert_int_eq(t->level[1].height, 1);
    ck_assert_int_eq(t->level[2].width, 1);
    ck_assert_int_eq(t->level[2].height, 1);
    tex_free(t);
    t = grey_exr("wide.exr", 16, 4, zero);
    ck_assert_int_eq(t->levels, 5);
    for (k = 0; k < 5; k++) {
        ck_assert_int_eq(t->level[k].width, want[k][0]);
        ck_assert_int_eq(t->level[k].height, want[k][1]);
    }
    tex_free(t);
}
END_TEST

START_TEST(box_filter_weighs_odd_sizes_by_overlap)
{
    /* 5 x 3: R is the column, G the row from the bottom, B 9 at the
     * centre texel only. Level 1 is 2 x 1, each texel covering 2.5
     * columns (weights 0.4, 0.4, 0.2) and all 3 rows (1/3 each). */
    char path[600];
    float rgb[5 * 3 * 3], out[3];
    tex *t;
    int x, y;
    for (y = 0; y < 3; y++)
        for (x = 0; x < 5; x++) {
            float *p = rgb + 3 * (y * 5 + x);
            p[0] = (float)x;
            p[1] = (float)(2 - y);
            p[2] = x == 2 && y == 1 ? 9.0f : 0.0f;
        }
    write_exr_rgb(scratch("odd.exr", path, sizeof path), 5, 3, rgb, EXR_PIXEL_FLOAT, 0);
    t = load(path, 1);
    tex_nearest(t, 1, 0.25f, 0.5f, TEX_CLAMP, out);
    expect_rgb(out, 0.4 * 1 + 0.2 * 2, 1, 9 * 0.2 / 3, 1e-6);
    tex_nearest(t, 1, 0.75f, 0.5f, TEX_CLAMP, out);
    expect_rgb(out, 0.2 * 2 + 0.4 * 3 + 0.4 * 4, 1, 9 * 0.2 / 3, 1e-6);
    tex_nearest(t, 2, 0.5f, 0.5f, TEX_CLAMP, out);
    expect_rgb(out, 2, 1, 0.6, 1e-6);
    tex_free(t);
}
END_TEST

START_TEST(box_filter_of_seven_covers_seven_thirds)
{
    /* 7 wide to 3: spans [0, 7/3), [7/3, 14/3), [14/3, 7) */
    static const float ramp[7] = {0, 1, 2, 3, 4, 5, 6};
    tex *t = grey_exr("seven.exr", 7, 1, ramp);
    const float *l1 = t->level[1].rgb;
    ck_assert_int_eq(t->level[1].width, 3);
    ck_assert_double_eq_tol(l1[0], (1 + 2.0 / 3) * 3 / 7, 1e-6);
    ck_assert_double_eq_tol(l1[3], (2 * 2.0 / 3 + 3 + 4 * 2.0 / 3) * 3 / 7, 1e-6);
    ck_assert_double_eq_tol(l1[6], (4.0 / 3 + 5 + 6) * 3 / 7, 1e-6);
    ck_assert_double_eq_tol(t->level[2].rgb[0], 3, 1e-6);
    tex_free(t);
}
END_TEST

START_TEST(box_filter_of_even_sides_is_the_mean_of_each_two_by_two)
{
    /* 4 x 2: level 1 is 2 x 1, each texel the sum of a quarter of each
     * of its four, in double, then a float: the left one's sum rounds,
     * the right one's four -0 make +0 */
    static const float v[8] = {0.1f, 1e-30f, -0.0f, -0.0f, 7e7f, 1.7f, -0.0f, -0.0f};
    tex *t = grey_exr("even.exr", 4, 2, v);
    int i;
    ck_assert_int_eq(t->level[1].width, 2);
    ck_assert_int_eq(t->level[1].height, 1);
    for (i = 0; i < 2; i++) {
        double sum = 0.0;
        float want, got = t->level[1].rgb[3 * i];
        sum += 0.25 * v[2 * i];
        sum += 0.25 * v[2 * i + 1];
        sum += 0.25 * v[4 + 2 * i];
        sum += 0.25 * v[4 + 2 * i + 1];
        want = (float)sum;
        ck_assert_msg(memcmp(&got, &want, sizeof got) == 0, "texel %d: %a, not %a", i, got,
                      want);
    }
    tex_free(t);
}
END_TEST

/* A texture of width x height texels of bits (8 or 16) whose sample
 * codes are pseudo-random, loaded on threads threads. */
static tex *noise_png(const char *name, int width, int height, int bits, int threads)
{
    size_t n = (size_t)width * height * 3 * (size_t)(bits / 8), i;
    uint8_t *data = malloc(n);
    uint32_t state = 12345;
    char path[600];
    sl_error err;
    tex *t = NULL;
    ck_assert_ptr_nonnull(data);
    for (i = 0; i < n; i++) {
        state = state * 1664525u + 1013904223u;
        data[i] = (uint8_t)(state >> 24);
    }
    write_png(scratch(name, path, sizeof path), width, height, PNG_COLOR_TYPE_RGB, bits, data);
    free(data);
    ck_assert_int_eq(tex_load(path, 1, threads, &t, &err), 0);
    return t;
}

START_TEST(png_level_one_is_the_mean_of_its_codes_values)
{
    /* level 0 held as codes: level 1's texel is the box sum of the four
     * values they stand for, rounded once to a float */
    static const int bits[2] = {8, 16};
    int b, i, j, c;
    for (b = 0; b < 2; b++) {
        tex *t = noise_png(bits[b] == 8 ? "noise8.png" : "noise16.png", 6, 4, bits[b], 1);
        for (j = 0; j < 2; j++)
            for (i = 0; i < 3; i++) {
                float p[4][3], got[3];
                tex_texel(t, 0, 2 * i, 2 * j, p[0]);
                tex_texel(t, 0, 2 * i + 1, 2 * j, p[1]);
                tex_texel(t, 0, 2 * i, 2 * j + 1, p[2]);
                tex_texel(t, 0, 2 * i + 1, 2 * j + 1, p[3]);
                tex_texel(t, 1, i, j, got);
                for (c = 0; c < 3; c++) {
                    /* level 0's rows are top-down: texel row 2j + 1 of
                     * the two is the upper one, summed first */
                    double sum = 0.0 + p[2][c];
                    float want;
                    sum += p[3][c];
                    sum += p[0][c];
                    sum += p[1][c];
                    want = (float)(0.25 * sum);
                    ck_assert_msg(memcmp(&got[c], &want, sizeof want) == 0,
                                  "%d bits, texel (%d, %d) channel %d: %a, not %a", bits[b], i,
                                  j, c, got[c], want);
                }
            }
        tex_free(t);
    }
}
END_TEST

START_TEST(mip_levels_are_the_same_on_any_number_of_threads)
{
    /* 1000 x 600 halves exactly three times (to 125 x 75), then by
     * overlap: both kinds of level, from 8-bit and 16-bit codes */
    static const int bits[2] = {8, 16};
    int b, k;
    for (b = 0; b < 2; b++) {
        tex *one = noise_png("noise_one.png", 1000, 600, bits[b], 1);
        tex *four = noise_png("noise_four.png", 1000, 600, bits[b], 4);
        ck_assert_int_eq(one->levels, four->levels);
        for (k = 1; k < one->levels; k++) {
            size_t n = 3 * (size_t)one->level[k].width * (size_t)one->level[k].height;
            ck_assert_msg(memcmp(one->level[k].rgb, four->level[k].rgb, n * sizeof(float)) == 0,
                          "%d bits: level %d differs", bits[b], k);
        }
        tex_free(one);
        tex_free(four);
    }
}
END_TEST

START_TEST(trilinear_blends_two_levels)
{
    /* at the bottom-left centre level 0 gives 1, level 1 the mean 3.75 */
    tex *t = quad();
    float rgb[3];
    tex_trilinear(t, 0.5f, 0.25f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, (1 + 3.75) / 2);
    tex_trilinear(t, 0.25f, 0.25f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1 + 0.25 * 2.75);
    tex_free(t);
}
END_TEST

START_TEST(trilinear_below_zero_is_bilinear_past_the_end_is_the_last)
{
    tex *t = quad();
    float rgb[3];
    tex_trilinear(t, 0.0f, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1.25);
    tex_trilinear(t, -3.0f, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1.25);
    tex_trilinear(t, NAN, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1.25);
    tex_trilinear(t, (float)-INFINITY, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 1.25);
    tex_trilinear(t, 1.0f, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 3.75);
    tex_trilinear(t, 7.5f, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 3.75);
    tex_trilinear(t, (float)INFINITY, 0.375f, 0.25f, TEX_CLAMP, rgb);
    expect_quad(rgb, 3.75);
    tex_free(t);
}
END_TEST

START_TEST(lod_is_log2_of_the_longer_footprint_side)
{
    static const float zero[64 * 32];
    tex *t = grey_exr("lod.exr", 64, 32, zero);
    /* x: 16 texels across, y: 8 texels up */
    ck_assert_double_eq_tol(tex_lod(t, 0.25f, 0, 0, 0.25f), 4, 1e-6);
    /* x: (3, 4) texels, 5 long; y: 1 */
    ck_assert_double_eq_tol(tex_lod(t, 3.0f / 64, 4.0f / 32, 0, 1.0f / 32), log2(5), 1e-6);
    /* y: (1.2, -1.6) texels, 2 long; x: none */
    ck_assert_double_eq_tol(tex_lod(t, 0, 0, 1.2f / 64, -1.6f / 32), 1, 1e-6);
    ck_assert(isinf(tex_lod(t, 0, 0, 0, 0)) && tex_lod(t, 0, 0, 0, 0) < 0);
    tex_free(t);
}
END_TEST

/* The next of a fixed sequence of pseudo-random numbers in [0, 1). */
static double next_unit(uint32_t *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (*state >> 8) / 16777216.0;
}

START_TEST(lod_is_bit_for_bit_its_definition)
{
    /* footprints of every size, many within a rounding of one texel
     * (lod near 0, where the float steps are finest) */
    static const float zero[64 * 32];
    tex *t = grey_exr("lod_bits.exr", 64, 32, zero);
    uint32_t state = 1;
    int k, c;
    for (k = 0; k < 300000; k++) {
        float d[4];
        float got, want;
        for (c = 0; c < 4; c++) {
            double side = c % 2 ? 32 : 64, r = next_unit(&state) * 2 - 1;
            if (k % 3 == 0)
                d[c] = (float)(r * ldexp(1.0, -(int)(next_unit(&state) * 20)));
            else if (k % 3 == 1 || c > 0)
                d[c] = (float)(r / side);
            else
                d[c] = (float)((1 + r * 1e-5) / side);
        }
        if (k % 3 == 2) d[1] = d[2] = d[3] = d[1] * 1e-3f;
        got = tex_lod(t, d[0], d[1], d[2], d[3]);
        want = (float)log2(fmax(hypot(d[0] * 64.0, d[1] * 32.0), hypot(d[2] * 64.0, d[3] * 32.0)));
        ck_assert_msg(memcmp(&got, &want, sizeof got) == 0, "%a %a %a %a: lod %a, not %a", d[0],
                      d[1], d[2], d[3], got, want);
    }
    tex_free(t);
}
END_TEST

/* 64 x 64, columns alternately black and white (white at odd x). */
static tex *stripes(void)
{
    static float value[64 * 64];
    int i;
    for (i = 0; i < 64 * 64; i++) value[i] = (float)(i % 2);
    return grey_exr("stripes.exr", 64, 64, value);
}

START_TEST(anisotropic_with_one_probe_is_trilinear)
{
    static const float d[][4] = {{0.01f, 0.002f, -0.003f, 0.05f},
                                 {0.2f, 0.0f, 0.0f, 0.001f},
                                 {0.0f, 0.0f, 0.0f, 0.0f},
                                 {1e-4f, 3e-2f, 2e-2f, 0.0f}};
    tex *t = stripes();
    float a[3], b[3];
    size_t i;
    for (i = 0; i < sizeof d / sizeof d[0]; i++) {
        tex_anisotropic(t, d[i][0], d[i][1], d[i][2], d[i][3], 1, 0.3f, 0.6f, TEX_REPEAT, a);
        tex_trilinear(t, tex_lod(t, d[i][0], d[i][1], d[i][2], d[i][3]), 0.3f, 0.6f,
                      TEX_REPEAT, b);
        ck_assert(memcmp(a, b, sizeof a) == 0);
    }
    tex_free(t);
}
END_TEST

START_TEST(anisotropic_keeps_stripes_trilinear_blurs)
{
    /* A footprint 1 texel across the stripes and 8 along them. Trilinear
     * takes level 3, where every texel averages 8 columns: grey. Eight
     * probes down the column take level log2(8 / 8) = 0: the column. */
    const float white = 1.5f / 64, black = 0.5f / 64, dx = 1.0f / 64, dy = 8.0f / 64;
    tex *t = stripes();
    float rgb[3];
    tex_trilinear(t, tex_lod(t, dx, 0, 0, dy), white, 0.5f, TEX_REPEAT, rgb);
    expect_rgb(rgb, 0.5, 0.5, 0.5, 1e-6);
    tex_trilinear(t, tex_lod(t, dx, 0, 0, dy), black, 0.5f, TEX_REPEAT, rgb);
    expect_rgb(rgb, 0.5, 0.5, 0.5, 1e-6);
    tex_anisotropic(t, dx, 0, 0, dy, 8, white, 0.5f, TEX_REPEAT, rgb);
    expect_rgb(rgb, 1, 1, 1, 1e-6);
    tex_anisotropic(t, dx, 0, 0, dy, 8, black, 0.5f, TEX_REPEAT, rgb);
    expect_rgb(rgb, 0, 0, 0, 1e-6);
    tex_free(t);
}
END_TEST

START_TEST(anisotropic_clamped_probes_raise_the_level)
{
    /* 4 probes for a ratio of 8: level log2(8 / 4) = 1, pairs averaged */
    const float dx = 1.0f / 64, dy = 8.0f / 64;
    tex *t = stripes();
    float rgb[3];
    tex_anisotropic(t, dx, 0, 0, dy, 4, 1.5f / 64, 0.5f, TEX_REPEAT, rgb);
    expect_rgb(rgb, 0.5, 0.5, 0.5, 1e-6);
    /* the longer vector being the x derivative changes nothing */
    tex_anisotropic(t, 0, dy, dx, 0, 8, 1.5f / 64, 0.5f, TEX_REPEAT, rgb);
    expect_rgb(rgb, 1, 1, 1, 1e-6);
    tex_free(t);
}
END_TEST

/* ---- the SSE2 path against the portable one ---- */

/* The next of a fixed sequence (a 64-bit LCG), in [0, 1). */
static double next_real(uint64_t *state)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*state >> 11) / 9007199254740992.0;
}

/* A coordinate for t: mostly anywhere in a few tiles either side; often a
 * texel's centre or edge on some level, where the fractions are 0 or 1/2
 * and the neighbours wrap; now and then a value at an edge of what the
 * coordinates take (a rounding below 0, past 2^52, not finite). */
static float coordinate(const tex *t, uint64_t *state, int axis)
{
    static const float special[] = {0.0f, -0.0f, 1.0f, -1e-30f, 1.0f - 0x1p-24f, 0x1p-24f,
                                    -0.5f, 1e10f, 0x1p52f, -0x1p53f, 3e38f, -3e38f,
                                    NAN, INFINITY, -INFINITY};
    double pick = next_real(state);
    if (pick < 0.05) return special[(int)(next_real(state) * 15)];
    if (pick < 0.4) {
        const tex_level *l = &t->level[(int)(next_real(state) * t->levels)];
        int side = axis ? l->height : l->width;
        int k = (int)(next_real(state) * (side + 3)) - 1;
        return (float)((k + 0.5 * (next_real(state) < 0.5)) / side);
    }
    return (float)(next_real(state) * 6 - 2.5);
}

/* A derivative for t along axis (0 u, 1 v): a level of detail from below
 * 0 to past the last level, whole ones (powers of 2) among them, and now
 * and then 0 or a value not finite. */
static float derivative(const tex *t, uint64_t *state, int axis)
{
    static const float special[] = {0.0f, -0.0f, NAN, INFINITY, -1e38f};
    double pick = next_real(state), side = axis ? t->level[0].height : t->level[0].width;
    double lod = next_real(state) * (t->levels + 6) - 4, sign = next_real(state) < 0.5 ? -1 : 1;
    if (pick < 0.03) return special[(int)(next_real(state) * 5)];
    if (pick < 0.2) return (float)(sign * ldexp(1.0, (int)floor(lod)) / side);
    return (float)(sign * ldexp(0.5 + next_real(state), (int)floor(lod)) / side);
}

/* n samples of t by each path with sampler s, compared as bytes (the
 * colour and the level of detail); returns how many blended two levels
 * (a level of detail strictly between 0 and the last). */
static int compare_paths(const tex *t, const tex_sampler *s, int n, uint64_t *state)
{
    int k, c, blended = 0;
    for (k = 0; k < n; k++) {
        float u = coordinate(t, state, 0), v = coordinate(t, state, 1), d[4], rgb[2][3], lod[2];
        for (c = 0; c < 4; c++) d[c] = derivative(t, state, c % 2);
        lod[0] = tex_sample_by(t, TEX_PATH_PORTABLE, s, u, v, d[0], d[1], d[2], d[3], rgb[0]);
        lod[1] = tex_sample_by(t, TEX_PATH_SSE2, s, u, v, d[0], d[1], d[2], d[3], rgb[1]);
        ck_assert_msg(!memcmp(rgb[0], rgb[1], sizeof rgb[0]) &&
                          !memcmp(&lod[0], &lod[1], sizeof lod[0]),
                      "filter %d wrap %d at (%a, %a) d (%a, %a, %a, %a): portable %a %a %a lod %a, "
                      "sse2 %a %a %a lod %a",
                      (int)s->filter, (int)s->wrap, u, v, d[0], d[1], d[2], d[3], rgb[0][0],
                      rgb[0][1], rgb[0][2], lod[0], rgb[1][0], rgb[1][1], rgb[1][2], lod[1]);
        blended += lod[0] > 0.0f && lod[0] < t->levels - 1;
    }
    return blended;
}

/* An OpenEXR of width x height whose channels are random in [-2, 2],
 * some -0. */
static tex *noise_exr(const char *name, int width, int height)
{
    size_t n = 3 * (size_t)width * (size_t)height, i;
    float *rgb = malloc(n * sizeof *rgb);
    uint64_t state = 99;
    char path[600];
    tex *t;
    ck_assert_ptr_nonnull(rgb);
    for (i = 0; i < n; i++) rgb[i] = i % 11 == 0 ? -0.0f : (float)(next_real(&state) * 4 - 2);
    write_exr_rgb(scratch(name, path, sizeof path), width, height, rgb, EXR_PIXEL_FLOAT, 0);
    free(rgb);
    t = load(path, 1);
    return t;
}

START_TEST(sse2_path_gives_the_portable_bits)
{
    /* level 0 as 8-bit and 16-bit codes and as floats, sides odd, even,
     * thin and of one texel; both wraps; trilinear, and anisotropic with
     * one probe to many (probes off the float grid) */
    tex *t[5];
    static const int probes[] = {1, 4, 16};
    uint64_t state = 2024;
    int i, w, p, blended = 0, samples = 0;
    t[0] = noise_png("paths8.png", 37, 23, 8, 1);
    t[1] = noise_png("paths16.png", 64, 16, 16, 1);
    t[2] = noise_exr("paths.exr", 16, 48);
    t[3] = noise_exr("paths_thin.exr", 1, 7);
    t[4] = noise_exr("paths_one.exr", 1, 1);
    for (i = 0; i < 5; i++)
        for (w = 0; w < 2; w++) {
            tex_sampler s;
            s.wrap = w ? TEX_CLAMP : TEX_REPEAT;
            s.filter = TEX_TRILINEAR;
            s.max_probes = 1;
            blended += compare_paths(t[i], &s, 40000, &state);
            samples += 40000;
            s.filter = TEX_ANISOTROPIC;
            for (p = 0; p < 3; p++) {
                s.max_probes = probes[p];
                blended += compare_paths(t[i], &s, 5000, &state);
                samples += 5000;
            }
        }
    /* the samples reach what they are meant to: two levels blended, and
     * one level alone below 0 and past the last */
    ck_assert_int_gt(blended, samples / 4);
    ck_assert_int_lt(blended, samples * 3 / 4);
    for (i = 0; i < 5; i++) tex_free(t[i]);
}
END_TEST

/* ---- PNG ---- */

START_TEST(srgb_png_decodes_exactly)
{
    static const uint8_t px[3] = {128, 10, 255};
    float rgb[3];
    one_texel_png("srgb.png", PNG_COLOR_TYPE_RGB, 8, px, 1, rgb);
    ck_assert_double_eq_tol(rgb[0], 0.215861, 1e-6);
    ck_assert_double_eq_tol(rgb[1], 10.0 / 255 / 12.92, 1e-9);
    ck_assert_double_eq_tol(rgb[2], 1, 1e-7);
}
END_TEST

START_TEST(linear_png_divides_by_the_largest_value)
{
    static const uint8_t px[3] = {128, 0, 51};
    float rgb[3];
    one_texel_png("linear.png", PNG_COLOR_TYPE_RGB, 8, px, 0, rgb);
    expect_rgb(rgb, 128.0 / 255, 0, 0.2, 1e-7);
}
END_TEST

START_TEST(png_16bit_keeps_its_precision)
{
    /* 32768 is 0.500008; cut to 8 bits it would be 128 / 255 = 0.501961 */
    static const uint8_t px[6] = {0x80, 0x00, 0x00, 0x01, 0xff, 0xff};
    float rgb[3];
    one_texel_png("deep.png", PNG_COLOR_TYPE_RGB, 16, px, 0, rgb);
    expect_rgb(rgb, 32768.0 / 65535, 1.0 / 65535, 1, 1e-8);
    one_texel_png("deep-srgb.png", PNG_COLOR_TYPE_RGB, 16, px, 1, rgb);
    ck_assert_double_eq_tol(rgb[0], pow((32768.0 / 65535 + 0.055) / 1.055, 2.4), 1e-7);
    ck_assert_double_eq_tol(rgb[1], 1.0 / 65535 / 12.92, 1e-12);
}
END_TEST

START_TEST(palette_png_gives_its_colours)
{
    static const uint8_t palette[3 * 3] = {255, 0, 0, 0, 51, 0, 0, 0, 102};
    static const uint8_t index[3] = {2, 0, 1};
    char path[600];
    tp_png p;
    tex *t;
    float rgb[3];
    memset(&p, 0, sizeof p);
    p.width = 3;
    p.height = 1;
    p.color_type = PNG_COLOR_TYPE_PALETTE;
    p.bits = 8;
    p.data = index;
    p.palette = palette;
    p.npalette = 3;
    ck_assert_int_eq(tp_write_png(scratch("palette.png", path, sizeof path), &p), 0);
    t = load(path, 0);
    tex_nearest(t, 0, 0.1f, 0.5f, TEX_CLAMP, rgb);
    expect_rgb(rgb, 0, 0, 0.4, 1e-7);
    tex_nearest(t, 0, 0.5f, 0.5f, TEX_CLAMP, rgb);
    expect_rgb(rgb, 1, 0, 0, 1e-7);
    tex_nearest(t, 0, 0.9f, 0.5f, TEX_CLAMP, rgb);
    expect_rgb(rgb, 0, 0.2, 0, 1e-7);
    tex_free(t);
}
END_TEST

START_TEST(grey_alpha_png_gives_grey_rgb)
{
    static const uint8_t px[2] = {128, 7};
    float rgb[3];
    one_texel_png("ga.png", PNG_COLOR_TYPE_GA, 8, px, 1, rgb);
    expect_rgb(rgb, 0.215861, 0.215861, 0.215861, 1e-6);
}
END_TEST

START_TEST(rgba_png_ignores_alpha)
{
    static const uint8_t px[4] = {0, 51, 255, 0};
    float rgb[3];
    one_texel_png("rgba.png", PNG_COLOR_TYPE_RGB_ALPHA, 8, px, 0, rgb);
    expect_rgb(rgb, 0, 0.2, 1, 1e-7);
}
END_TEST

START_TEST(grey_under_8_bits_expands)
{
    /* 2-bit grey 0 1 2 3 is 0, 85, 170, 255 once expanded */
    static const uint8_t px[1] = {0x1b};
    char path[600];
    tex *t;
    int i;
    write_png(scratch("grey2.png", path, sizeof path), 4, 1, PNG_COLOR_TYPE_GRAY, 2, px);
    t = load(path, 0);
    for (i = 0; i < 4; i++) {
        float p[3];
        tex_texel(t, 0, i, 0, p);
        expect_rgb(p, i / 3.0, i / 3.0, i / 3.0, 1e-7);
    }
    tex_free(t);
}
END_TEST

START_TEST(interlaced_png_reads_like_a_plain_one)
{
    uint8_t px[9 * 7 * 3];
    char plain[600], adam7[600];
    tp_png p;
    tex *a, *b;
    float ta[3], tb[3];
    size_t k;
    int i, j;
    for (k = 0; k < sizeof px; k++) px[k] = (uint8_t)(k * 37 % 251);
    memset(&p, 0, sizeof p);
    p.width = 9;
    p.height = 7;
    p.color_type = PNG_COLOR_TYPE_RGB;
    p.bits = 8;
    p.data = px;
    ck_assert_int_eq(tp_write_png(scratch("plain.png", plain, sizeof plain), &p), 0);
    p.interlace = PNG_INTERLACE_ADAM7;
    ck_assert_int_eq(tp_write_png(scratch("adam7.png", adam7, sizeof adam7), &p), 0);
    a = load(plain, 1);
    b = load(adam7, 1);
    for (j = 0; j < 7; j++)
        for (i = 0; i < 9; i++) {
            tex_texel(a, 0, i, j, ta);
            tex_texel(b, 0, i, j, tb);
            ck_assert(memcmp(ta, tb, sizeof ta) == 0);
        }
    /* the first row's second texel, j counted from the bottom */
    tex_texel(a, 0, 1, 6, ta);
    ck_assert_double_eq_tol(ta[0], pow((px[3] / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
    tex_free(a);
    tex_free(b);
}
END_TEST

/* ---- OpenEXR ---- */

START_TEST(exr_y_alone_is_grey)
{
    static const float y[2] = {0.25f, 3.0f};
    tx_plane plane = {"Y", EXR_PIXEL_HALF, y};
    char path[600];
    tex *t;
    tx_write(scratch("grey.exr", path, sizeof path), 2, 1, &plane, 1, 0);
    t = load(path, 1);
    expect_rgb(t->level[0].rgb, 0.25, 0.25, 0.25, 0);
    expect_rgb(t->level[0].rgb + 3, 3, 3, 3, 0);
    tex_free(t);
}
END_TEST

/* NaN and infinity, which OpenEXR holds, are no texels: the first is
 * named, counted from the top-left. */
START_TEST(exr_texel_not_finite_is_refused)
{
    static const float nan_last[4] = {0.5f, 0.5f, 0.5f, NAN};
    static const float inf_third[4] = {0.5f, 0.5f, INFINITY, 0.5f};
    tx_plane planes[2] = {{"R", EXR_PIXEL_FLOAT, nan_last}, {"G", EXR_PIXEL_HALF, nan_last}};
    char path[600];
    tx_write(scratch("nan.exr", path, sizeof path), 2, 2, planes, 2, 0);
    expect_error(path, "texel (1, 1) is NaN: a texture must be finite");
    planes[0].data = planes[1].data = inf_third;
    tx_write(path, 2, 2, planes, 2, 0);
    expect_error(path, "texel (0, 1) is infinite: a texture must be finite");
}
END_TEST

START_TEST(exr_half_and_float_channels_and_a_missing_one)
{
    /* R half (values a half holds exactly), G float (0.1f is not a half),
     * no B, which reads as 0 */
    static const float r[2] = {0.125f, -2.5f}, g[2] = {0.1f, 1e-7f};
    tx_plane planes[2] = {{"R", EXR_PIXEL_HALF, r}, {"G", EXR_PIXEL_FLOAT, g}};
    char path[600];
    tex *t;
    tx_write(scratch("mixed.exr", path, sizeof path), 2, 1, planes, 2, 0);
    t = load(path, 0);
    expect_rgb(t->level[0].rgb, 0.125, 0.1f, 0, 0);
    expect_rgb(t->level[0].rgb + 3, -2.5, 1e-7f, 0, 0);
    tex_free(t);
}
END_TEST

START_TEST(exr_other_channels_are_skipped)
{
    /* RGBA half and a float Z beside them; 20 rows: two ZIP chunks */
    float r[3 * 20], g[3 * 20], b[3 * 20], a[3 * 20], z[3 * 20];
    tx_plane planes[5] = {{"A", EXR_PIXEL_HALF, a}, {"B", EXR_PIXEL_HALF, b},
                          {"G", EXR_PIXEL_HALF, g}, {"R", EXR_PIXEL_HALF, r},
                          {"Z", EXR_PIXEL_FLOAT, z}};
    char path[600];
    tex *t;
    int i;
    for (i = 0; i < 60; i++) {
        r[i] = (float)i;
        g[i] = (float)(2 * i);
        b[i] = 0.5f;
        a[i] = 0.0f;
        z[i] = 1e9f;
    }
    tx_write(scratch("rgbaz.exr", path, sizeof path), 3, 20, planes, 5, 0);
    t = load(path, 0);
    for (i = 0; i < 60; i++) expect_rgb(t->level[0].rgb + 3 * i, i, 2 * i, 0.5, 0);
    tex_free(t);
}
END_TEST

START_TEST(exr_tiles_read_like_scanlines)
{
    float rgb[5 * 7 * 3];
    char path[600];
    tex *t;
    int i;
    for (i = 0; i < 5 * 7 * 3; i++) rgb[i] = (float)i / 4;
    write_exr_rgb(scratch("tiled.exr", path, sizeof path), 5, 7, rgb, EXR_PIXEL_HALF, 2);
    t = load(path, 1);
    ck_assert_int_eq(t->level[0].width, 5);
    ck_assert_int_eq(t->level[0].height, 7);
    for (i = 0; i < 5 * 7 * 3; i++) ck_assert_float_eq(t->level[0].rgb[i], rgb[i]);
    tex_free(t);
}
END_TEST

START_TEST(format_follows_the_content_not_the_name)
{
    static const uint8_t px[3] = {0, 51, 255};
    static const float one[1] = {2.0f};
    char png_named_exr[600], exr_named_png[600];
    tx_plane plane = {"Y", EXR_PIXEL_FLOAT, one};
    tex *t;
    float rgb[3];
    write_png(scratch("image.exr", png_named_exr, sizeof png_named_exr), 1, 1,
              PNG_COLOR_TYPE_RGB, 8, px);
    tx_write(scratch("image.png", exr_named_png, sizeof exr_named_png), 1, 1, &plane, 1, 0);
    t = load(png_named_exr, 0);
    tex_texel(t, 0, 0, 0, rgb);
    expect_rgb(rgb, 0, 0.2, 1, 1e-7);
    tex_free(t);
    t = load(exr_named_png, 1);
    expect_rgb(t->level[0].rgb, 2, 2, 2, 0);
    tex_free(t);
}
END_TEST

/* ---- errors ---- */

/* Cuts the file at path to len bytes. */
static void cut(const char *path, off_t len)
{
    ck_assert_int_eq(truncate(path, len), 0);
}

static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    ck_assert_ptr_nonnull(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fclose(f);
    return n;
}

START_TEST(truncated_png_is_an_error)
{
    uint8_t px[32 * 32 * 3];
    char path[600];
    size_t i;
    for (i = 0; i < sizeof px; i++) px[i] = (uint8_t)(i * 7919 % 256);
    write_png(scratch("cut.png", path, sizeof path), 32, 32, PNG_COLOR_TYPE_RGB, 8, px);
    cut(path, file_size(path) / 2);
    expect_error(path, "cannot decode PNG: ");
}
END_TEST

/* Flips the bits of byte at of the file at path. */
static void flip(const char *path, long at)
{
    FILE *f = fopen(path, "r+b");
    int c;
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fseek(f, at, SEEK_SET), 0);
    c = fgetc(f);
    ck_assert_int_ne(c, EOF);
    ck_assert_int_eq(fseek(f, at, SEEK_SET), 0);
    ck_assert_int_ne(fputc(c ^ 0xff, f), EOF);
    ck_assert_int_eq(fclose(f), 0);
}

START_TEST(corrupt_png_is_an_error)
{
    /* IHDR's CRC (bytes 29 to 32), then the start of the compressed data
     * (IDAT follows IHDR: its data begins at byte 41) */
    uint8_t px[8 * 8 * 3];
    char path[600];
    memset(px, 200, sizeof px);
    write_png(scratch("crc.png", path, sizeof path), 8, 8, PNG_COLOR_TYPE_RGB, 8, px);
    flip(path, 30);
    expect_error(path, "cannot decode PNG: IHDR: CRC error");
    write_png(path, 8, 8, PNG_COLOR_TYPE_RGB, 8, px);
    flip(path, 41);
    expect_error(path, "cannot decode PNG: ");
}
END_TEST

START_TEST(png_over_the_limit_is_refused)
{
    char path[600];
    sl_error err;
    tex *t;
    ck_assert_int_eq(tp_write_png_header(scratch("huge.png", path, sizeof path), 20000, 10), 0);
    expect_error(path, "texture is 20000 x 10 texels; the limit is 16384 per side");
    ck_assert_int_eq(tp_write_png_header(path, 10, 16385), 0);
    expect_error(path, "texture is 10 x 16385 texels; the limit is 16384 per side");
    /* the header alone, within the limit, is a PNG that ends early */
    ck_assert_int_eq(tp_write_png_header(path, 10, 10), 0);
    ck_assert_int_eq(tex_load(path, 1, 1, &t, &err), -1);
    ck_assert_msg(strstr(err.message, "cannot decode PNG: "), "%s", err.message);
}
END_TEST

/* A header whose size needs more data than deflate can make of the file
 * is refused before anything is allocated for it. */
START_TEST(png_header_promising_more_than_the_file_holds_is_refused)
{
    char path[600], want[256];
    sl_error err;
    tex *t;
    struct stat st;
    ck_assert_int_eq(tp_write_png_header(scratch("promise.png", path, sizeof path), 16384,
                                         16384), 0);
    ck_assert_int_eq(stat(path, &st), 0);
    snprintf(want, sizeof want, "texture is 16384 x 16384 texels, 805306368 bytes of image "
             "data, more than a PNG file of %lld bytes can hold", (long long)st.st_size);
    expect_error(path, want);
    /* the most a file of its size can hold is left to libpng */
    ck_assert_int_eq(tp_write_png_header(path, 100, 100), 0);
    ck_assert_int_eq(tex_load(path, 1, 1, &t, &err), -1);
    ck_assert_msg(strstr(err.message, "cannot decode PNG: "), "%s", err.message);
}
END_TEST

START_TEST(exr_over_the_limit_is_refused)
{
    static float row[16385];
    tx_plane plane = {"R", EXR_PIXEL_HALF, row};
    char path[600];
    tx_write(scratch("huge.exr", path, sizeof path), 16385, 1, &plane, 1, 0);
    expect_error(path, "texture is 16385 x 1 texels; the limit is 16384 per side");
}
END_TEST

START_TEST(text_file_is_not_an_image)
{
    char path[600];
    ck_assert_int_eq(tp_write(scratch("notes.png", path, sizeof path), "just some text\n"), 0);
    expect_error(path, "not a PNG or OpenEXR image");
    ck_assert_int_eq(tp_write(path, ""), 0);
    expect_error(path, "not a PNG or OpenEXR image");
}
END_TEST

START_TEST(missing_file_is_an_error)
{
    char path[600];
    scratch("no-such-texture.png", path, sizeof path);
    unlink(path);
    expect_error(path, "cannot read: ");
}
END_TEST

START_TEST(exr_without_colour_channels_is_an_error)
{
    static const float z[4] = {1, 2, 3, 4};
    tx_plane plane = {"Z", EXR_PIXEL_FLOAT, z};
    char path[600];
    tx_write(scratch("depth.exr", path, sizeof path), 2, 2, &plane, 1, 0);
    expect_error(path, "no R, G, B or Y channel");
}
END_TEST

/* An OpenEXR whose data window needs more data than its file, ZIP
 * compressed, can hold is refused before anything is allocated for it. */
START_TEST(exr_header_promising_more_than_the_file_holds_is_refused)
{
    float *zero = calloc(2048 * 2048, sizeof *zero);
    tx_plane plane = {"R", EXR_PIXEL_HALF, NULL};
    char path[600], want[256];
    ck_assert_ptr_nonnull(zero);
    plane.data = zero;
    tx_write(scratch("promise.exr", path, sizeof path), 2048, 2048, &plane, 1, 0);
    free(zero);
    cut(path, 2000);
    snprintf(want, sizeof want, "texture is 2048 x 2048 texels, 8388608 bytes of image data, "
             "more than an OpenEXR file of 2000 bytes can hold");
    expect_error(path, want);
}
END_TEST

/* A PIZ file cannot be bounded by a ratio, but its chunks can: 16384
 * rows of 32-row PIZ chunks need a 4096-byte offset table, more than a
 * 2000-byte file has. (Written as ZIP and relabelled: the header is all
 * that is read.) */
START_TEST(exr_header_promising_more_chunks_than_the_file_holds_is_refused)
{
    static const char attr[] = "compression\0compression\0\1\0\0\0";
    float *zero = calloc(64 * 16384, sizeof *zero);
    tx_plane plane = {"R", EXR_PIXEL_HALF, NULL};
    char path[600], head[2000];
    FILE *f;
    size_t n, i;
    ck_assert_ptr_nonnull(zero);
    plane.data = zero;
    tx_write(scratch("chunks.exr", path, sizeof path), 64, 16384, &plane, 1, 0);
    free(zero);
    cut(path, sizeof head);
    f = fopen(path, "r+b");
    ck_assert_ptr_nonnull(f);
    n = fread(head, 1, sizeof head, f);
    for (i = 0; i + sizeof attr < n && memcmp(head + i, attr, sizeof attr - 1) != 0; i++) continue;
    ck_assert_uint_lt(i + sizeof attr, n);
    head[i + sizeof attr - 1] = 4; /* PIZ_COMPRESSION */
    fseek(f, 0, SEEK_SET);
    ck_assert_uint_eq(fwrite(head, 1, n, f), n);
    fclose(f);
    expect_error(path, "texture is 64 x 16384 texels in 512 chunks, more than an OpenEXR "
                       "file of 2000 bytes can hold");
}
END_TEST

/* A chunk whose length field says it holds more than the file (a fuzzed
 * sPLT of 1.9 GB in a 43-byte file) is refused before anything is
 * allocated for it. */
START_TEST(png_chunk_longer_than_the_file_is_refused)
{
    static const unsigned char bytes[43] = {
        0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13, 'I', 'H', 'D', 'R',
        0, 0, 0, 6, 0, 0, 0, 5, 16, 6, 0, 0, 0, 0x36, 0xc8, 0x41, 0xa5,
        's', 'B', 'I', 'T', 's', 'P', 'L', 'T', 'E', '['};
    char path[600];
    FILE *f = fopen(scratch("chunk.png", path, sizeof path), "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(bytes, 1, sizeof bytes, f), sizeof bytes);
    fclose(f);
    expect_error(path, "a PNG chunk at byte 33 says it holds 1933723988 bytes, more than the "
                       "2 left in the file");
}
END_TEST

START_TEST(truncated_exr_is_an_error)
{
    float rgb[40 * 40 * 3];
    char path[600];
    size_t i;
    for (i = 0; i < sizeof rgb / sizeof rgb[0]; i++) rgb[i] = (float)(i * 7919 % 1000) / 7;
    write_exr_rgb(scratch("cut.exr", path, sizeof path), 40, 40, rgb, EXR_PIXEL_FLOAT, 0);
    cut(path, file_size(path) * 2 / 3);
    expect_error(path, "cannot decode OpenEXR: ");
    cut(path, 40);
    expect_error(path, "cannot decode OpenEXR: ");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("texture");
    ts_add(s, "nearest_picks_the_texel_whose_area_holds_uv",
           nearest_picks_the_texel_whose_area_holds_uv, 0);
    ts_add(s, "nearest_repeat_tiles_and_clamp_holds_the_edge",
           nearest_repeat_tiles_and_clamp_holds_the_edge, 0);
    ts_add(s, "bilinear_weights_the_four_nearest_centres",
           bilinear_weights_the_four_nearest_centres, 0);
    ts_add(s, "bilinear_clamp_stops_at_edge_centres_repeat_wraps",
           bilinear_clamp_stops_at_edge_centres_repeat_wraps, 0);
    ts_add(s, "non_finite_uv_reads_as_zero", non_finite_uv_reads_as_zero, 0);
    ts_add(s, "v_zero_is_the_last_row_of_the_png", v_zero_is_the_last_row_of_the_png, 0);
    ts_add(s, "sample_dispatches_each_filter", sample_dispatches_each_filter, 0);
    ts_add(s, "mip_sizes_halve_down_to_one", mip_sizes_halve_down_to_one, 0);
    ts_add(s, "box_filter_weighs_odd_sizes_by_overlap",
           box_filter_weighs_odd_sizes_by_overlap, 0);
    ts_add(s, "box_filter_of_seven_covers_seven_thirds",
           box_filter_of_seven_covers_seven_thirds, 0);
    ts_add(s, "box_filter_of_even_sides_is_the_mean_of_each_two_by_two",
           box_filter_of_even_sides_is_the_mean_of_each_two_by_two, 0);
    ts_add(s, "png_level_one_is_the_mean_of_its_codes_values",
           png_level_one_is_the_mean_of_its_codes_values, 0);
    ts_add(s, "mip_levels_are_the_same_on_any_number_of_threads",
           mip_levels_are_the_same_on_any_number_of_threads, 0);
    ts_add(s, "trilinear_blends_two_levels", trilinear_blends_two_levels, 0);
    ts_add(s, "trilinear_below_zero_is_bilinear_past_the_end_is_the_last",
           trilinear_below_zero_is_bilinear_past_the_end_is_the_last, 0);
    ts_add(s, "lod_is_bit_for_bit_its_definition", lod_is_bit_for_bit_its_definition, 0);
    ts_add(s, "lod_is_log2_of_the_longer_footprint_side",
           lod_is_log2_of_the_longer_footprint_side, 0);
    ts_add(s, "anisotropic_with_one_probe_is_trilinear",
           anisotropic_with_one_probe_is_trilinear, 0);
    ts_add(s, "anisotropic_keeps_stripes_trilinear_blurs",
           anisotropic_keeps_stripes_trilinear_blurs, 0);
    ts_add(s, "anisotropic_clamped_probes_raise_the_level",
           anisotropic_clamped_probes_raise_the_level, 0);
    if (tex_has(TEX_PATH_SSE2))
        ts_add(s, "sse2_path_gives_the_portable_bits", sse2_path_gives_the_portable_bits, 0);
    else
        ts_skip("sse2_path_gives_the_portable_bits", 1,
                "this build has no SSE2 path (not an x86 target)");
    ts_add(s, "srgb_png_decodes_exactly", srgb_png_decodes_exactly, 0);
    ts_add(s, "linear_png_divides_by_the_largest_value",
           linear_png_divides_by_the_largest_value, 0);
    ts_add(s, "png_16bit_keeps_its_precision", png_16bit_keeps_its_precision, 0);
    ts_add(s, "palette_png_gives_its_colours", palette_png_gives_its_colours, 0);
    ts_add(s, "grey_alpha_png_gives_grey_rgb", grey_alpha_png_gives_grey_rgb, 0);
    ts_add(s, "rgba_png_ignores_alpha", rgba_png_ignores_alpha, 0);
    ts_add(s, "grey_under_8_bits_expands", grey_under_8_bits_expands, 0);
    ts_add(s, "interlaced_png_reads_like_a_plain_one",
           interlaced_png_reads_like_a_plain_one, 0);
    ts_add(s, "exr_y_alone_is_grey", exr_y_alone_is_grey, 0);
    ts_add(s, "exr_texel_not_finite_is_refused", exr_texel_not_finite_is_refused, 0);
    ts_add(s, "exr_half_and_float_channels_and_a_missing_one",
           exr_half_and_float_channels_and_a_missing_one, 0);
    ts_add(s, "exr_other_channels_are_skipped", exr_other_channels_are_skipped, 0);
    ts_add(s, "exr_tiles_read_like_scanlines", exr_tiles_read_like_scanlines, 0);
    ts_add(s, "format_follows_the_content_not_the_name",
           format_follows_the_content_not_the_name, 0);
    ts_add(s, "truncated_png_is_an_error", truncated_png_is_an_error, 0);
    ts_add(s, "corrupt_png_is_an_error", corrupt_png_is_an_error, 0);
    ts_add(s, "png_over_the_limit_is_refused", png_over_the_limit_is_refused, 0);
    ts_add(s, "png_header_promising_more_than_the_file_holds_is_refused",
           png_header_promising_more_than_the_file_holds_is_refused, 0);
    ts_add(s, "exr_over_the_limit_is_refused", exr_over_the_limit_is_refused, 0);
    ts_add(s, "text_file_is_not_an_image", text_file_is_not_an_image, 0);
    ts_add(s, "missing_file_is_an_error", missing_file_is_an_error, 0);
    ts_add(s, "exr_without_colour_channels_is_an_error",
           exr_without_colour_channels_is_an_error, 0);
    ts_add(s, "truncated_exr_is_an_error", truncated_exr_is_an_error, 0);
    ts_add(s, "exr_header_promising_more_than_the_file_holds_is_refused",
           exr_header_promising_more_than_the_file_holds_is_refused, 0);
    ts_add(s, "png_chunk_longer_than_the_file_is_refused",
           png_chunk_longer_than_the_file_is_refused, 0);
    ts_add(s, "exr_header_promising_more_chunks_than_the_file_holds_is_refused",
           exr_header_promising_more_chunks_than_the_file_holds_is_refused, 0);
    return ts_run(s);
}
