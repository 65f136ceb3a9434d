/* Tests of the image buffers and writers (src/image.c, png_io.c, exr_io.c).
 * Every file written is read back with libpng or OpenEXRCore and checked
 * against values worked by hand. Files go under $BUILD/tests/tmp/. */
#include <check.h>
#include <math.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "image.h"
#include "mem.h"
#include "scene.h"
#include "testexr.h"
#include "testpng.h"
#include "testsuite.h"

/* ---- scratch directories ---- */

/* Removes path and everything under it; a missing path is fine. */
static void rm_rf(const char *path)
{
    struct stat st;
    DIR *d;
    struct dirent *e;
    if (lstat(path, &st) != 0) return;
    if (!S_ISDIR(st.st_mode)) {
        unlink(path);
        return;
    }
    d = opendir(path);
    if (d) {
        while ((e = readdir(d)) != NULL) {
            char sub[1024];
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
            rm_rf(sub);
        }
        closedir(d);
    }
    rmdir(path);
}

/* A fresh empty directory $BUILD/tests/tmp/image-name in dir. */
static void scratch(const char *name, char *dir, size_t size)
{
    char tmp[512];
    snprintf(dir, size, "%s/image-%s", ts_dir("tmp", tmp, sizeof tmp), name);
    rm_rf(dir);
    ck_assert_int_eq(mkdir(dir, 0777), 0);
}

/* The number of entries in dir, and the name of the last one seen. */
static int entries(const char *dir, char *last, size_t size)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        n++;
        if (last) snprintf(last, size, "%s", e->d_name);
    }
    closedir(d);
    return n;
}

/* dir holds exactly the one file name: the target, no temporary. */
static void assert_only(const char *dir, const char *name)
{
    char last[256];
    ck_assert_int_eq(entries(dir, last, sizeof last), 1);
    ck_assert_str_eq(last, name);
}

/* ---- test images ---- */

/* The PNG probe image, 3 x 2, linear RGBA. Row 1 is the same as row 0
 * with NaN in the first red sample. */
static const float probe[3][4] = {
    {0.5f, 0.002f, 1.7f, 0.5f},
    {-0.25f, 1.0f, 0.0f, 1.0f},
    {0.18f, 0.75f, 0.25f, -0.25f},
};

static void make_probe(img *im)
{
    int x, y, c;
    ck_assert_int_eq(img_alloc(im, 3, 2, 0), 0);
    for (y = 0; y < 2; y++)
        for (x = 0; x < 3; x++)
            for (c = 0; c < 4; c++)
                im->rgba[(y * 3 + x) * 4 + c] = probe[x][c];
    im->rgba[3 * 4] = NAN;
}

static img_format format(bool srgb, int bits, bool alpha, bool exr_float)
{
    img_format f;
    f.srgb = srgb;
    f.png_bits = bits;
    f.alpha = alpha;
    f.exr_float = exr_float;
    return f;
}

/* ---- reading PNG back ---- */

/* Copies the data of the first chunk of the given type in the PNG file at
 * path into buf (up to size bytes). Returns its length, or -1 when the
 * file has no such chunk. Reads the bytes themselves, not libpng's view. */
static long png_chunk(const char *path, const char *type, unsigned char *buf,
                      size_t size)
{
    FILE *f = fopen(path, "rb");
    unsigned char head[8];
    long found = -1;
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fread(head, 1, 8, f), 8); /* the signature */
    while (found < 0 && fread(head, 1, 8, f) == 8) {
        unsigned long n = (unsigned long)head[0] << 24 | head[1] << 16 |
                          head[2] << 8 | head[3];
        if (memcmp(head + 4, type, 4) == 0) {
            ck_assert_uint_le(n, size);
            ck_assert_uint_eq(fread(buf, 1, n, f), n);
            found = (long)n;
        } else if (fseek(f, (long)n + 4, SEEK_CUR) != 0) { /* data, CRC */
            break;
        }
    }
    fclose(f);
    return found;
}

/* Sample c of pixel (x, y) of the probe read back. */
static unsigned png_at(const tp_image *b, int x, int y, int c)
{
    return b->data[((size_t)y * (size_t)b->width + (size_t)x) *
                       (size_t)b->channels + (size_t)c];
}

/* Writes the probe with fmt to name in a scratch directory and reads it
 * back, checking the header for the format asked for. */
static void png_roundtrip(const char *name, const img_format *fmt,
                          tp_image *b)
{
    char dir[512], path[600];
    unsigned char chunk[16];
    img im;
    sl_error err;
    scratch(name, dir, sizeof dir);
    snprintf(path, sizeof path, "%s/out.png", dir);
    make_probe(&im);
    ck_assert_int_eq(img_write(&im, path, fmt, 1, &err), 0);
    img_free(&im);
    assert_only(dir, "out.png");
    ck_assert_int_eq(tp_read(path, b), 0);
    ck_assert_int_eq(b->width, 3);
    ck_assert_int_eq(b->height, 2);
    ck_assert_int_eq(b->bits, fmt->png_bits);
    ck_assert_int_eq(b->channels, fmt->alpha ? 4 : 3);
    ck_assert_int_eq(b->has_srgb_chunk, fmt->srgb);
    if (fmt->srgb) {
        /* one byte, rendering intent 0: perceptual */
        ck_assert_int_eq(png_chunk(path, "sRGB", chunk, sizeof chunk), 1);
        ck_assert_int_eq(chunk[0], 0);
    } else {
        /* gAMA 1.0 is stored as the big-endian integer 100000 = 0x186a0 */
        ck_assert_int_eq(png_chunk(path, "gAMA", chunk, sizeof chunk), 4);
        ck_assert_int_eq(chunk[0], 0x00);
        ck_assert_int_eq(chunk[1], 0x01);
        ck_assert_int_eq(chunk[2], 0x86);
        ck_assert_int_eq(chunk[3], 0xa0);
        ck_assert_int_eq(png_chunk(path, "sRGB", chunk, sizeof chunk), -1);
    }
    rm_rf(dir);
}

/* Round-trips the probe as name with fmt (png_roundtrip) and checks the
 * samples of row 0 and the NaN of row 1 against want[x][c]. */
static void png_expect(const char *name, img_format fmt,
                       const unsigned want[3][4])
{
    tp_image b;
    int x, c;
    png_roundtrip(name, &fmt, &b);
    for (x = 0; x < 3; x++)
        for (c = 0; c < b.channels; c++)
            ck_assert_msg(png_at(&b, x, 0, c) == want[x][c],
                          "pixel %d channel %d: %u, want %u", x, c,
                          png_at(&b, x, 0, c), want[x][c]);
    ck_assert_uint_eq(png_at(&b, 0, 1, 0), 0);
    tp_free(&b);
}

/* The EXR probe: W x H with H above one ZIP chunk (16 lines), so the
 * second, short chunk is exercised too. Sample k of the RGBA plane is
 * exr_values[k % EXR_NV], which gives every channel different values. */
#define EXR_W 3
#define EXR_H 20
#define EXR_N (EXR_W * EXR_H)
#define EXR_NV 13

/* Values and their halves, worked by hand (sign, 5-bit exponent biased by
 * 15, 10-bit mantissa, round to nearest even):
 * 1.7 = 2^0 * (1 + 716.8/1024) -> mantissa 717 = 0x2cd: 0x3ecd;
 * -0.25 = -2^-2: exponent 13 -> 0xb400; 1000 = 2^9 * 1.953125: exponent
 * 24, mantissa 976 -> 0x63d0; 0.5 -> 0x3800; 65504 is the largest half:
 * 0x7bff; 1e5 overflows to +inf 0x7c00; 1 + 2^-11 is a tie between 1 and
 * 1 + 2^-10: even -> 0x3c00; 1 + 3 * 2^-11 ties to 1 + 2^-9 -> 0x3c02;
 * 2^-24 is the smallest denormal 0x0001; 3 * 2^-25 ties between 1 and 2
 * denormal steps: even -> 0x0002; -inf -> 0xfc00; 0 -> 0; NaN keeps an
 * all-ones exponent with a non-zero mantissa (checked as a class, so
 * its 0x7e00 below is not compared). */
static const float exr_values[EXR_NV] = {
    1.7f, -0.25f, 1000.0f, 0.5f, 65504.0f, 1e5f, 1.00048828125f,
    1.00146484375f, 5.9604644775390625e-8f, 8.940696716308594e-8f,
    -INFINITY, 0.0f, NAN,
};
static const uint16_t exr_halves[EXR_NV] = {
    0x3ecd, 0xb400, 0x63d0, 0x3800, 0x7bff, 0x7c00, 0x3c00,
    0x3c02, 0x0001, 0x0002, 0xfc00, 0x0000, 0x7e00,
};

static void make_exr_probe(img *im, unsigned aovs)
{
    int i;
    ck_assert_int_eq(img_alloc(im, EXR_W, EXR_H, aovs), 0);
    for (i = 0; i < EXR_N * 4; i++) im->rgba[i] = exr_values[i % EXR_NV];
    for (i = 0; i < EXR_N && im->depth; i++)
        im->depth[i] = i == 0 ? INFINITY : (float)i * 0.5f;
    for (i = 0; i < EXR_N && im->normal; i++)
        im->normal[i] = v3((float)i, -(float)i, (float)i * 0.25f);
}

/* Writes make_exr_probe(aovs) with fmt as dir/out.exr and opens it. */
static exr_context_t exr_roundtrip(const char *name, unsigned aovs,
                                   bool exr_float, char *dir, size_t size)
{
    char path[600];
    img im;
    img_format fmt = format(true, 8, false, exr_float);
    sl_error err;
    scratch(name, dir, size);
    snprintf(path, sizeof path, "%s/out.exr", dir);
    make_exr_probe(&im, aovs);
    ck_assert_msg(img_write(&im, path, &fmt, 1, &err) == 0, "%s", err.message);
    img_free(&im);
    assert_only(dir, "out.exr");
    return tx_open(path);
}

static const char *const rgba_names[4] = {"R", "G", "B", "A"};

/* ---- tests ---- */

START_TEST(alloc_planes_follow_aovs)
{
    img im;
    int i;
    ck_assert_int_eq(img_alloc(&im, 4, 3, 0), 0);
    ck_assert_int_eq(im.width, 4);
    ck_assert_int_eq(im.height, 3);
    ck_assert_ptr_null(im.depth);
    ck_assert_ptr_null(im.normal);
    for (i = 0; i < 4 * 3 * 4; i++) ck_assert_float_eq(im.rgba[i], 0.0f);
    img_free(&im);
    ck_assert_ptr_null(im.rgba);
    ck_assert_int_eq(img_alloc(&im, 2, 2, AOV_DEPTH | AOV_NORMAL), 0);
    ck_assert_ptr_nonnull(im.depth);
    ck_assert_ptr_nonnull(im.normal);
    for (i = 0; i < 4; i++) {
        ck_assert_float_eq(im.depth[i], 0.0f);
        ck_assert_float_eq(im.normal[i].z, 0.0f);
    }
    img_free(&im);
    ck_assert_int_eq(img_alloc(&im, 2, 2, AOV_NORMAL), 0);
    ck_assert_ptr_null(im.depth);
    ck_assert_ptr_nonnull(im.normal);
    img_free(&im);
    img_free(&im); /* an empty image frees again harmlessly */
    ck_assert_int_eq(img_alloc(&im, 0, 5, 0), -1);
    ck_assert_ptr_null(im.rgba);
    ck_assert_int_eq(img_alloc(&im, 5, -1, 0), -1);
    ck_assert_int_eq(im.width, 0);
}
END_TEST

START_TEST(srgb_transfer_function)
{
    /* Linear segment: 12.92 * 0.002 = 0.02584, and 12.92 * 0.0031308 =
     * 0.040450 where the power segment takes over (1.055 * 0.0031308^
     * (1/2.4) - 0.055 = 0.040450 too: the curve is continuous). 0.5:
     * 0.5^(1/2.4) = e^(-0.288811) = 0.749154, * 1.055 - 0.055 = 0.735357.
     * 0.18: 0.18^(1/2.4) = e^(-0.714499) = 0.489437 -> 0.461356. 1 -> 1. */
    ck_assert_float_eq_tol(img_srgb_encode(0.0f), 0.0f, 1e-6f);
    ck_assert_float_eq_tol(img_srgb_encode(0.002f), 0.02584f, 1e-6f);
    ck_assert_float_eq_tol(img_srgb_encode(0.0031308f), 0.040450f, 1e-5f);
    ck_assert_float_eq_tol(img_srgb_encode(0.0031309f), 0.040450f, 1e-5f);
    ck_assert_float_eq_tol(img_srgb_encode(0.5f), 0.735357f, 1e-5f);
    ck_assert_float_eq_tol(img_srgb_encode(0.18f), 0.461356f, 1e-5f);
    ck_assert_float_eq_tol(img_srgb_encode(1.0f), 1.0f, 1e-6f);
}
END_TEST

/* Encoding, clamping and rounding one value to 8 bits, as the spec says. */
static unsigned srgb8_by_pow(float v)
{
    v = img_srgb_encode(v);
    v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
    return (unsigned)(v * 255.0f + 0.5f);
}

/* The inverse, on the same values: 0.02584 / 12.92 = 0.002 on the linear
 * segment, ((0.735357 + 0.055) / 1.055)^2.4 = 0.5 on the power one; and
 * every 8-bit level comes back to itself through the encoder. */
START_TEST(srgb_decode_inverts_the_transfer_function)
{
    int level;
    ck_assert_float_eq_tol(img_srgb_decode(0.0f), 0.0f, 1e-7f);
    ck_assert_float_eq_tol(img_srgb_decode(0.02584f), 0.002f, 1e-7f);
    ck_assert_float_eq_tol(img_srgb_decode(0.735357f), 0.5f, 1e-6f);
    ck_assert_float_eq_tol(img_srgb_decode(0.461356f), 0.18f, 1e-6f);
    ck_assert_float_eq(img_srgb_decode(1.0f), 1.0f);
    for (level = 0; level < 256; level++)
        ck_assert_int_eq(srgb8_by_pow(img_srgb_decode((float)level / 255.0f)), level);
}
END_TEST

START_TEST(srgb8_table_gives_the_levels_of_the_transfer_function)
{
    /* Every 4096th float from 0 to 1.5, and both sides of every step: the
     * table must give what pow gives, not nearly. Then the fixed points:
     * 0.5 -> 0.735357 * 255 = 187.5 + 0.5 -> 188; 0.0031308 -> 10.31 -> 10;
     * and what lies outside [0, 1]. */
    img_srgb8 t;
    uint32_t bits;
    unsigned k;
    float v, nan = NAN;
    img_srgb8_init(&t);
    for (bits = 0; bits <= 0x3fc00000u; bits += 4096) {
        memcpy(&v, &bits, sizeof v);
        ck_assert_uint_eq(img_srgb8_level(&t, v), srgb8_by_pow(v));
    }
    for (k = 0; k < 255; k++) {
        ck_assert_uint_eq(img_srgb8_level(&t, t.step[k]), k + 1);
        ck_assert_uint_eq(srgb8_by_pow(t.step[k]), k + 1);
        ck_assert_uint_eq(srgb8_by_pow(nextafterf(t.step[k], 0.0f)), k);
    }
    ck_assert_uint_eq(img_srgb8_level(&t, 0.5f), 188);
    ck_assert_uint_eq(img_srgb8_level(&t, 0.0031308f), 10);
    ck_assert_uint_eq(img_srgb8_level(&t, -3.0f), 0);
    ck_assert_uint_eq(img_srgb8_level(&t, nan), 0);
    ck_assert_uint_eq(img_srgb8_level(&t, 7.0f), 255);
    ck_assert_uint_eq(img_srgb8_level(&t, INFINITY), 255);
}
END_TEST

START_TEST(png_8bit_srgb_rgb)
{
    /* sRGB then clamp then v*255+0.5: 0.5 -> 0.735357*255 = 187.5 -> 188;
     * 0.002 -> 0.02584*255 = 6.59 -> 7; 1.7 -> over 1 -> 255; -0.25 ->
     * negative -> 0; 1 -> 255; 0 -> 0; 0.18 -> 0.461356*255 = 117.65 ->
     * 118; 0.75 -> 0.880825*255 = 224.61 -> 225; 0.25 -> 0.537099*255 =
     * 136.96 -> 137. No alpha channel. */
    static const unsigned want[3][4] = {
        {188, 7, 255, 0}, {0, 255, 0, 0}, {118, 225, 137, 0}};
    png_expect("png8srgb", format(true, 8, false, false), want);
}
END_TEST

START_TEST(png_8bit_linear_rgba)
{
    /* v*255+0.5 with no transfer function: 0.5 -> 128; 0.002 -> 1.01 -> 1;
     * 1.7 -> 255; -0.25 -> 0; 0.18 -> 46.4 -> 46; 0.75 -> 191.75 -> 191;
     * 0.25 -> 64.25 -> 64. Alpha the same way: 0.5 -> 128, 1 -> 255,
     * -0.25 -> 0. */
    static const unsigned want[3][4] = {
        {128, 1, 255, 128}, {0, 255, 0, 255}, {46, 191, 64, 0}};
    png_expect("png8lin", format(false, 8, true, false), want);
}
END_TEST

START_TEST(png_16bit_srgb_rgba)
{
    /* sRGB then v*65535+0.5: 0.5 -> 0.735357*65535 = 48191.6 -> 48192;
     * 0.002 -> 0.02584*65535 = 1693.4 -> 1693; 0.18 -> 0.461356*65535 =
     * 30234.97 -> 30235; 0.75 -> 0.880825*65535 = 57724.9 -> 57725; 0.25
     * -> 0.537099*65535 = 35198.7 -> 35199.
     * Alpha is linear, never encoded: 0.5 -> 32767.5+0.5 = 32768, 1 ->
     * 65535, -0.25 -> 0. */
    static const unsigned want[3][4] = {
        {48192, 1693, 65535, 32768},
        {0, 65535, 0, 65535},
        {30235, 57725, 35199, 0}};
    png_expect("png16srgb", format(true, 16, true, false), want);
}
END_TEST

START_TEST(png_16bit_linear_rgb)
{
    /* v*65535+0.5: 0.5 -> 32768; 0.002 -> 131.07+0.5 -> 131; 1.7 -> 65535;
     * 0.18 -> 11796.3+0.5 -> 11796; 0.75 -> 49151.25+0.5 -> 49151; 0.25
     * -> 16383.75+0.5 -> 16384. */
    static const unsigned want[3][4] = {
        {32768, 131, 65535, 0}, {0, 65535, 0, 0}, {11796, 49151, 16384, 0}};
    png_expect("png16lin", format(false, 16, false, false), want);
}
END_TEST

START_TEST(exr_half_values)
{
    /* Every sample of every colour channel, as raw half bits: exact. */
    char dir[512];
    exr_context_t ctxt = exr_roundtrip("exrhalf", 0, false, dir, sizeof dir);
    uint16_t h[EXR_N];
    float f[EXR_N];
    int c, i;
    for (c = 0; c < 4; c++) {
        tx_channel(ctxt, rgba_names[c], EXR_PIXEL_HALF, h, 2);
        for (i = 0; i < EXR_N; i++) {
            int k = (i * 4 + c) % EXR_NV;
            if (isnan(exr_values[k]))
                ck_assert_msg((h[i] & 0x7c00) == 0x7c00 && (h[i] & 0x3ff),
                              "%s[%d] = %04x is not NaN", rgba_names[c], i,
                              h[i]);
            else
                ck_assert_msg(h[i] == exr_halves[k], "%s[%d] = %04x, want %04x",
                              rgba_names[c], i, h[i], exr_halves[k]);
        }
    }
    /* And decoded to float: 1.7 comes back as 1 + 717/1024 =
     * 1.7001953125, -0.25 and 1000 exactly. R of pixel i is value
     * 4i mod 13: 1.7 at i = 0, -0.25 at i = 10 (40 = 39 + 1), 1000 at
     * i = 7 (28 = 26 + 2). */
    tx_channel(ctxt, "R", EXR_PIXEL_FLOAT, f, 4);
    ck_assert_float_eq(f[0], 1.7001953125f);
    ck_assert_float_eq(f[10], -0.25f);
    ck_assert_float_eq(f[7], 1000.0f);
    exr_finish(&ctxt);
    rm_rf(dir);
}
END_TEST

START_TEST(exr_float_values)
{
    /* FLOAT colour channels keep every value bit for bit: 1.7, -0.25,
     * 1000, 1e5 beyond half range, -inf, NaN. */
    char dir[512];
    exr_context_t ctxt = exr_roundtrip("exrfloat", 0, true, dir, sizeof dir);
    float f[EXR_N];
    int c, i;
    for (c = 0; c < 4; c++) {
        tx_channel(ctxt, rgba_names[c], EXR_PIXEL_FLOAT, f, 4);
        for (i = 0; i < EXR_N; i++) {
            float want = exr_values[(i * 4 + c) % EXR_NV];
            if (isnan(want))
                ck_assert_msg(isnan(f[i]), "%s[%d] not NaN", rgba_names[c], i);
            else
                ck_assert_msg(f[i] == want, "%s[%d] = %g, want %g",
                              rgba_names[c], i, f[i], want);
        }
    }
    exr_finish(&ctxt);
    rm_rf(dir);
}
END_TEST

/* The channel list of part 0 equals names (sorted) with the types given. */
static void assert_channels(exr_context_t ctxt, const char *const *names,
                            const exr_pixel_type_t *types, int n)
{
    const exr_attr_chlist_t *cl = NULL;
    int i;
    ck_assert_int_eq(exr_get_channels(ctxt, 0, &cl), EXR_ERR_SUCCESS);
    ck_assert_int_eq(cl->num_channels, n);
    for (i = 0; i < n; i++) {
        ck_assert_str_eq(cl->entries[i].name.str, names[i]);
        ck_assert_int_eq(cl->entries[i].pixel_type, types[i]);
    }
}

START_TEST(exr_header_zip_and_channels)
{
    /* ZIP compression; R G B A only without AOVs, listed in name order. */
    static const char *const names[4] = {"A", "B", "G", "R"};
    static const exr_pixel_type_t half[4] = {EXR_PIXEL_HALF, EXR_PIXEL_HALF,
                                             EXR_PIXEL_HALF, EXR_PIXEL_HALF};
    static const exr_pixel_type_t flt[4] = {EXR_PIXEL_FLOAT, EXR_PIXEL_FLOAT,
                                            EXR_PIXEL_FLOAT, EXR_PIXEL_FLOAT};
    char dir[512];
    exr_context_t ctxt = exr_roundtrip("exrhdr", 0, false, dir, sizeof dir);
    exr_compression_t comp;
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    ck_assert_int_eq(exr_get_compression(ctxt, 0, &comp), EXR_ERR_SUCCESS);
    ck_assert_int_eq(comp, EXR_COMPRESSION_ZIP);
    ck_assert_int_eq(exr_get_storage(ctxt, 0, &storage), EXR_ERR_SUCCESS);
    ck_assert_int_eq(storage, EXR_STORAGE_SCANLINE);
    ck_assert_int_eq(exr_get_data_window(ctxt, 0, &dw), EXR_ERR_SUCCESS);
    ck_assert_int_eq(dw.min.x, 0);
    ck_assert_int_eq(dw.min.y, 0);
    ck_assert_int_eq(dw.max.x, EXR_W - 1);
    ck_assert_int_eq(dw.max.y, EXR_H - 1);
    assert_channels(ctxt, names, half, 4);
    exr_finish(&ctxt);
    rm_rf(dir);
    ctxt = exr_roundtrip("exrhdrf", 0, true, dir, sizeof dir);
    assert_channels(ctxt, names, flt, 4);
    exr_finish(&ctxt);
    rm_rf(dir);
}
END_TEST

START_TEST(exr_aov_planes)
{
    /* With depth and normal: A B G N.X N.Y N.Z R Z, the AOVs in FLOAT.
     * Z[0] = +inf (background), Z[i] = i/2; N[i] = (i, -i, i/4). */
    static const char *const names[8] = {"A", "B", "G", "N.X",
                                         "N.Y", "N.Z", "R", "Z"};
    static const exr_pixel_type_t types[8] = {
        EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_FLOAT,
        EXR_PIXEL_FLOAT, EXR_PIXEL_FLOAT, EXR_PIXEL_HALF, EXR_PIXEL_FLOAT};
    char dir[512];
    exr_context_t ctxt = exr_roundtrip("exraov", AOV_DEPTH | AOV_NORMAL, false,
                                       dir, sizeof dir);
    float z[EXR_N], nx[EXR_N], ny[EXR_N], nz[EXR_N];
    uint16_t r[EXR_N];
    int i;
    assert_channels(ctxt, names, types, 8);
    tx_channel(ctxt, "Z", EXR_PIXEL_FLOAT, z, 4);
    tx_channel(ctxt, "N.X", EXR_PIXEL_FLOAT, nx, 4);
    tx_channel(ctxt, "N.Y", EXR_PIXEL_FLOAT, ny, 4);
    tx_channel(ctxt, "N.Z", EXR_PIXEL_FLOAT, nz, 4);
    tx_channel(ctxt, "R", EXR_PIXEL_HALF, r, 2);
    ck_assert(isinf(z[0]) && z[0] > 0);
    for (i = 1; i < EXR_N; i++) ck_assert_float_eq(z[i], (float)i * 0.5f);
    for (i = 0; i < EXR_N; i++) {
        ck_assert_float_eq(nx[i], (float)i);
        ck_assert_float_eq(ny[i], -(float)i);
        ck_assert_float_eq(nz[i], (float)i * 0.25f);
    }
    /* the colour is unaffected by the extra planes: R[1] is sample 4 */
    ck_assert_uint_eq(r[1], exr_halves[4]);
    exr_finish(&ctxt);
    rm_rf(dir);
}
END_TEST

START_TEST(extension_is_case_insensitive)
{
    char dir[512], path[600];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    tp_image b;
    exr_context_t ctxt;
    scratch("case", dir, sizeof dir);
    make_probe(&im);
    snprintf(path, sizeof path, "%s/a.PNG", dir);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), 0);
    ck_assert_int_eq(tp_read(path, &b), 0);
    ck_assert_int_eq(b.width, 3);
    tp_free(&b);
    snprintf(path, sizeof path, "%s/b.Exr", dir);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), 0);
    ctxt = tx_open(path);
    exr_finish(&ctxt);
    ck_assert_int_eq(entries(dir, NULL, 0), 2);
    img_free(&im);
    rm_rf(dir);
}
END_TEST

START_TEST(unsupported_extension_is_an_error)
{
    char dir[512], path[600];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    scratch("ext", dir, sizeof dir);
    make_probe(&im);
    snprintf(path, sizeof path, "%s/a.jpg", dir);
    memset(&err, 0, sizeof err);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_ptr_nonnull(strstr(err.message, ".jpg"));
    ck_assert_ptr_nonnull(strstr(err.message, ".png"));
    ck_assert_ptr_nonnull(strstr(err.message, ".exr"));
    snprintf(path, sizeof path, "%s/noext", dir);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_ptr_nonnull(strstr(err.message, ".png"));
    ck_assert_int_eq(entries(dir, NULL, 0), 0);
    img_free(&im);
    rm_rf(dir);
}
END_TEST

START_TEST(bad_png_bits_is_an_error)
{
    char dir[512], path[600];
    img im;
    img_format fmt = format(true, 12, false, false);
    sl_error err;
    scratch("bits", dir, sizeof dir);
    make_probe(&im);
    snprintf(path, sizeof path, "%s/a.png", dir);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_ptr_nonnull(strstr(err.message, "12"));
    ck_assert_int_eq(entries(dir, NULL, 0), 0);
    img_free(&im);
    rm_rf(dir);
}
END_TEST

START_TEST(missing_directories_are_created)
{
    char dir[512], path[600], sub[600];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    tp_image b;
    scratch("nest", dir, sizeof dir);
    make_probe(&im);
    snprintf(path, sizeof path, "%s/a/b//c/out.png", dir);
    ck_assert_msg(img_write(&im, path, &fmt, 1, &err) == 0, "%s", err.message);
    snprintf(sub, sizeof sub, "%s/a/b/c", dir);
    assert_only(sub, "out.png");
    ck_assert_int_eq(tp_read(path, &b), 0);
    ck_assert_int_eq(b.height, 2);
    tp_free(&b);
    img_free(&im);
    rm_rf(dir);
}
END_TEST

START_TEST(existing_file_is_replaced)
{
    /* A second write over the first leaves one file with the new
     * contents (1 x 1 then 3 x 2). */
    char dir[512], path[600];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    tp_image b;
    scratch("replace", dir, sizeof dir);
    snprintf(path, sizeof path, "%s/out.png", dir);
    ck_assert_int_eq(img_alloc(&im, 1, 1, 0), 0);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), 0);
    img_free(&im);
    make_probe(&im);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), 0);
    img_free(&im);
    assert_only(dir, "out.png");
    ck_assert_int_eq(tp_read(path, &b), 0);
    ck_assert_int_eq(b.width, 3);
    tp_free(&b);
    rm_rf(dir);
}
END_TEST

START_TEST(directory_that_is_a_file_fails_cleanly)
{
    char dir[512], file[600], path[700];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    FILE *f;
    scratch("isfile", dir, sizeof dir);
    snprintf(file, sizeof file, "%s/plain", dir);
    f = fopen(file, "w");
    ck_assert_ptr_nonnull(f);
    fclose(f);
    make_probe(&im);
    /* the file is the directory itself, then a directory above it */
    snprintf(path, sizeof path, "%s/out.png", file);
    memset(&err, 0, sizeof err);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_msg(err.message[0] != '\0', "no reason given");
    snprintf(path, sizeof path, "%s/sub/out.exr", file);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_ptr_nonnull(strstr(err.message, "plain"));
    assert_only(dir, "plain");
    img_free(&im);
    rm_rf(dir);
}
END_TEST

/* The directory that refuse_in_denied keeps unwritable. */
static char denied[600];

/* img_create_hook: nothing can be created in denied, as in a directory
 * without write permission. */
static int refuse_in_denied(const char *path)
{
    size_t n = strlen(denied);
    if (strncmp(path, denied, n) != 0 || path[n] != '/') return 0;
    errno = EACCES;
    return -1;
}

START_TEST(unwritable_directory_fails_cleanly)
{
    char dir[512], path[700];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    scratch("ro", dir, sizeof dir);
    snprintf(denied, sizeof denied, "%s/ro", dir);
    ck_assert_int_eq(mkdir(denied, 0777), 0);
    img_create_hook = refuse_in_denied;
    make_probe(&im);
    snprintf(path, sizeof path, "%s/out.png", denied);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_ptr_nonnull(strstr(err.message, strerror(EACCES)));
    ck_assert_int_eq(entries(denied, NULL, 0), 0);
    /* a directory that cannot be created under it */
    snprintf(path, sizeof path, "%s/sub/out.png", denied);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_ptr_nonnull(strstr(err.message, "sub"));
    ck_assert_ptr_nonnull(strstr(err.message, strerror(EACCES)));
    ck_assert_int_eq(entries(denied, NULL, 0), 0);
    img_create_hook = NULL;
    img_free(&im);
    rm_rf(dir);
}
END_TEST

/* img_check_path tries what img_write would do: a directory that takes
 * no new file is refused, named, and so is one that could not be made
 * under it; a file in the way of a directory names that file. */
START_TEST(check_path_tries_the_directory)
{
    char dir[512], path[900], file[700];
    sl_error err;
    scratch("check", dir, sizeof dir);
    snprintf(denied, sizeof denied, "%s/ro", dir);
    ck_assert_int_eq(mkdir(denied, 0777), 0);
    img_create_hook = refuse_in_denied;
    snprintf(path, sizeof path, "%s/out.png", denied);
    ck_assert_int_eq(img_check_path(path, &err), -1);
    ck_assert_str_eq(err.file, path);
    snprintf(file, sizeof file, "cannot create files in directory '%s': %s", denied,
             strerror(EACCES));
    ck_assert_str_eq(err.message, file);
    snprintf(path, sizeof path, "%s/sub/deeper/out.exr", denied);
    ck_assert_int_eq(img_check_path(path, &err), -1);
    snprintf(file, sizeof file, "cannot create directory '%s/sub': %s", denied,
             strerror(EACCES));
    ck_assert_str_eq(err.message, file);
    img_create_hook = NULL;
    snprintf(file, sizeof file, "%s/plain", dir);
    ck_assert_int_eq(tp_write(file, "x"), 0);
    snprintf(path, sizeof path, "%s/sub/out.png", file);
    ck_assert_int_eq(img_check_path(path, &err), -1);
    ck_assert_ptr_nonnull(strstr(err.message, "cannot create directory"));
    ck_assert_ptr_nonnull(strstr(err.message, "plain"));
    ck_assert_ptr_nonnull(strstr(err.message, strerror(ENOTDIR)));
    rm_rf(dir);
}
END_TEST

/* A path that can be written passes and leaves nothing behind: no
 * directory made, no file; a directory or a wrong extension does not. */
START_TEST(check_path_creates_nothing)
{
    char dir[512], path[700];
    sl_error err;
    scratch("check-ok", dir, sizeof dir);
    snprintf(path, sizeof path, "%s/a/b/out.png", dir);
    ck_assert_int_eq(img_check_path(path, &err), 0);
    snprintf(path, sizeof path, "%s/out.exr", dir);
    ck_assert_int_eq(img_check_path(path, &err), 0);
    ck_assert_int_eq(entries(dir, NULL, 0), 0);
    ck_assert_int_eq(img_check_path(dir, &err), -1);
    ck_assert_ptr_nonnull(strstr(err.message, "unsupported image format"));
    snprintf(path, sizeof path, "%s/d.png", dir);
    ck_assert_int_eq(mkdir(path, 0777), 0);
    ck_assert_int_eq(img_check_path(path, &err), -1);
    ck_assert_ptr_nonnull(strstr(err.message, "is a directory"));
    rm_rf(dir);
}
END_TEST

/* Writes a noisy 128 x 128 image to path with the file size limit at 4 KiB
 * (SIGXFSZ ignored, so write fails with EFBIG) and restores both. */
static int write_limited(const char *path, const img_format *fmt,
                         sl_error *err)
{
    struct rlimit old, lim;
    struct sigaction ign, prev;
    img im;
    uint32_t h = 12345;
    int i, rc;
    ck_assert_int_eq(img_alloc(&im, 128, 128, 0), 0);
    for (i = 0; i < 128 * 128 * 4; i++) {
        h = h * 1664525u + 1013904223u;
        im.rgba[i] = (float)(h >> 8) / 16777216.0f;
    }
    memset(&ign, 0, sizeof ign);
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    ck_assert_int_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 4096;
    ck_assert_int_eq(sigaction(SIGXFSZ, &ign, &prev), 0);
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
    rc = img_write(&im, path, fmt, 1, err);
    setrlimit(RLIMIT_FSIZE, &old);
    sigaction(SIGXFSZ, &prev, NULL);
    img_free(&im);
    return rc;
}

/* write_limited to dir/name must fail with EFBIG's reason, naming the
 * file and leaving dir empty. */
static void expect_efbig(const char *dir, const char *name,
                         const img_format *fmt)
{
    char path[600];
    sl_error err;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    ck_assert_int_eq(write_limited(path, fmt, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_msg(strstr(err.message, strerror(EFBIG)) != NULL, "%s",
                  err.message);
    ck_assert_int_eq(entries(dir, NULL, 0), 0);
}

START_TEST(failed_write_leaves_nothing)
{
    /* The encoders fail part way (the file grows past the limit): -1,
     * the system's reason, and no temporary file left. */
    char dir[512];
    img_format png16 = format(false, 16, true, false);
    img_format exrf = format(false, 8, false, true);
    scratch("efbig", dir, sizeof dir);
    expect_efbig(dir, "out.png", &png16);
    expect_efbig(dir, "out.exr", &exrf);
    rm_rf(dir);
}
END_TEST

/* What img_sync_hook saw: the paths flushed, in order, and which flush
 * fails (1 the first, 0 none) with fail_errno. */
static char synced[4][700];
static int nsynced, fail_sync, fail_errno;

/* img_sync_hook: records path; fails flush number fail_sync. */
static int record_sync(const char *path)
{
    if (nsynced < 4) snprintf(synced[nsynced], sizeof synced[0], "%s", path);
    if (++nsynced == fail_sync) {
        errno = fail_errno;
        return -1;
    }
    return 0;
}

/* Writes the probe image to dir/out.png through record_sync, failing
 * flush number fail (0: none) with errno e. */
static int write_synced(const char *dir, int fail, int e, sl_error *err)
{
    char path[700];
    img im;
    img_format fmt = format(true, 8, false, false);
    int rc;
    nsynced = 0;
    fail_sync = fail;
    fail_errno = e;
    img_sync_hook = record_sync;
    make_probe(&im);
    snprintf(path, sizeof path, "%s/out.png", dir);
    rc = img_write(&im, path, &fmt, 1, err);
    img_sync_hook = NULL;
    img_free(&im);
    return rc;
}

/* The temporary file is flushed, then, once renamed, its directory; the
 * file is hidden, named with the pid, and ends in no image extension. */
START_TEST(file_then_directory_are_flushed)
{
    char dir[512], want[700], *tmpl;
    const char *base;
    sl_error err;
    size_t n;
    scratch("sync", dir, sizeof dir);
    ck_assert_msg(write_synced(dir, 0, 0, &err) == 0, "%s", err.message);
    ck_assert_int_eq(nsynced, 2);
    tmpl = img_temp_name("", 0, "out.png", (long)getpid());
    ck_assert_ptr_nonnull(tmpl);
    n = strlen(tmpl) - 6; /* without XXXXXX */
    base = strrchr(synced[0], '/') + 1;
    ck_assert_msg(strncmp(base, tmpl, n) == 0 && strlen(base) == n + 6, "%s", base);
    ck_assert_ptr_nonnull(strstr(tmpl, "-XXXXXX"));
    ck_assert_int_eq(base[0], '.');
    snprintf(want, sizeof want, "%s/.", dir);
    ck_assert_str_eq(synced[1], want);
    assert_only(dir, "out.png");
    mem_free(tmpl);
    rm_rf(dir);
}
END_TEST

/* A flush that fails (a full disk reports it there) is an error naming
 * the reason, and nothing is left. */
START_TEST(failed_flush_leaves_nothing)
{
    char dir[512];
    sl_error err;
    scratch("sync-fail", dir, sizeof dir);
    ck_assert_int_eq(write_synced(dir, 1, ENOSPC, &err), -1);
    ck_assert_int_eq(nsynced, 1);
    ck_assert_ptr_nonnull(strstr(err.message, "cannot flush"));
    ck_assert_ptr_nonnull(strstr(err.message, strerror(ENOSPC)));
    ck_assert_int_eq(entries(dir, NULL, 0), 0);
    rm_rf(dir);
}
END_TEST

/* When only the directory cannot be flushed, the write is an error, and
 * the file in place is the whole image. */
START_TEST(failed_directory_flush_is_an_error_over_a_whole_image)
{
    char dir[512], path[700];
    sl_error err;
    tp_image b;
    scratch("syncdir-fail", dir, sizeof dir);
    ck_assert_int_eq(write_synced(dir, 2, EIO, &err), -1);
    ck_assert_int_eq(nsynced, 2);
    ck_assert_ptr_nonnull(strstr(err.message, "written, but cannot flush directory"));
    ck_assert_ptr_nonnull(strstr(err.message, strerror(EIO)));
    assert_only(dir, "out.png");
    snprintf(path, sizeof path, "%s/out.png", dir);
    ck_assert_int_eq(tp_read(path, &b), 0);
    ck_assert_int_eq(b.width, 3);
    tp_free(&b);
    rm_rf(dir);
}
END_TEST

/* An output path that is a directory: an error, and the directory, the
 * only thing there, is left as it was. */
START_TEST(output_that_is_a_directory_fails_cleanly)
{
    char dir[512], path[600];
    img im;
    img_format fmt = format(true, 8, false, false);
    sl_error err;
    scratch("isdir", dir, sizeof dir);
    snprintf(path, sizeof path, "%s/out.png", dir);
    ck_assert_int_eq(mkdir(path, 0777), 0);
    make_probe(&im);
    ck_assert_int_eq(img_write(&im, path, &fmt, 1, &err), -1);
    ck_assert_str_eq(err.file, path);
    ck_assert_ptr_nonnull(strstr(err.message, strerror(EISDIR)));
    assert_only(dir, "out.png");
    ck_assert_int_eq(entries(path, NULL, 0), 0);
    img_free(&im);
    rm_rf(dir);
}
END_TEST

/* Makes dir/NAME's temporary file for process pid, as img_write would. */
static void make_leftover(const char *dir, const char *name, long pid, char *made, size_t size)
{
    char prefix[600];
    char *tmpl;
    int fd;
    snprintf(prefix, sizeof prefix, "%s/", dir);
    tmpl = img_temp_name(prefix, strlen(prefix), name, pid);
    ck_assert_ptr_nonnull(tmpl);
    fd = mkstemp(tmpl);
    ck_assert_int_ge(fd, 0);
    close(fd);
    snprintf(made, size, "%s", tmpl);
    mem_free(tmpl);
}

/* A child that has exited and been reaped: a pid no process has. */
static pid_t dead_pid(void)
{
    int st;
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) _exit(0);
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    return pid;
}

/* Only the temporary files of processes that are gone are removed: not a
 * running process's (a shard beside this one), not this process's, not
 * another machine's or a hidden file of another shape. */
START_TEST(leftovers_of_dead_processes_only_are_removed)
{
    char dir[512], dead[700], live[700], own[700], other[700];
    struct stat st;
    pid_t child;
    scratch("leftover", dir, sizeof dir);
    child = fork();
    ck_assert_int_ge(child, 0);
    if (child == 0) {
        pause();
        _exit(0);
    }
    make_leftover(dir, "f-0001.png", (long)dead_pid(), dead, sizeof dead);
    make_leftover(dir, "f-0002.png", (long)child, live, sizeof live);
    make_leftover(dir, "f-0003.png", (long)getpid(), own, sizeof own);
    snprintf(other, sizeof other, "%s/.f-0004.png.tmp-elsewhere-%ld-abcdef", dir,
             (long)dead_pid());
    ck_assert_int_eq(tp_write(other, "x"), 0);
    ck_assert_int_eq(img_remove_leftovers(own), 1);
    kill(child, SIGKILL);
    waitpid(child, NULL, 0);
    ck_assert_int_ne(stat(dead, &st), 0);
    ck_assert_int_eq(stat(live, &st), 0);
    ck_assert_int_eq(stat(own, &st), 0);
    ck_assert_int_eq(stat(other, &st), 0);
    ck_assert_int_eq(entries(dir, NULL, 0), 3);
    rm_rf(dir);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("image");
    ts_add(s, "alloc_planes_follow_aovs", alloc_planes_follow_aovs, 0);
    ts_add(s, "srgb_transfer_function", srgb_transfer_function, 0);
    ts_add(s, "srgb_decode", srgb_decode_inverts_the_transfer_function, 0);
    ts_add(s, "srgb8_table", srgb8_table_gives_the_levels_of_the_transfer_function, 60);
    ts_add(s, "png_8bit_srgb_rgb", png_8bit_srgb_rgb, 0);
    ts_add(s, "png_8bit_linear_rgba", png_8bit_linear_rgba, 0);
    ts_add(s, "png_16bit_srgb_rgba", png_16bit_srgb_rgba, 0);
    ts_add(s, "png_16bit_linear_rgb", png_16bit_linear_rgb, 0);
    ts_add(s, "exr_half_values", exr_half_values, 0);
    ts_add(s, "exr_float_values", exr_float_values, 0);
    ts_add(s, "exr_header_zip_and_channels", exr_header_zip_and_channels, 0);
    ts_add(s, "exr_aov_planes", exr_aov_planes, 0);
    ts_add(s, "extension_is_case_insensitive",
           extension_is_case_insensitive, 0);
    ts_add(s, "unsupported_extension_is_an_error",
           unsupported_extension_is_an_error, 0);
    ts_add(s, "bad_png_bits_is_an_error", bad_png_bits_is_an_error, 0);
    ts_add(s, "missing_directories_are_created",
           missing_directories_are_created, 0);
    ts_add(s, "existing_file_is_replaced", existing_file_is_replaced, 0);
    ts_add(s, "directory_that_is_a_file_fails_cleanly",
           directory_that_is_a_file_fails_cleanly, 0);
    ts_add(s, "unwritable_directory_fails_cleanly",
           unwritable_directory_fails_cleanly, 0);
    ts_add(s, "failed_write_leaves_nothing", failed_write_leaves_nothing, 0);
    ts_add(s, "check_path_tries_the_directory", check_path_tries_the_directory, 0);
    ts_add(s, "check_path_creates_nothing", check_path_creates_nothing, 0);
    ts_add(s, "file_then_directory_are_flushed", file_then_directory_are_flushed, 0);
    ts_add(s, "failed_flush_leaves_nothing", failed_flush_leaves_nothing, 0);
    ts_add(s, "failed_directory_flush_is_an_error_over_a_whole_image",
           failed_directory_flush_is_an_error_over_a_whole_image, 0);
    ts_add(s, "output_that_is_a_directory_fails_cleanly",
           output_that_is_a_directory_fails_cleanly, 0);
    ts_add(s, "leftovers_of_dead_processes_only_are_removed",
           leftovers_of_dead_processes_only_are_removed, 0);
    return ts_run(s);
}
