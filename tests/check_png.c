/* Tests of the PNG writer (src/png_io.c) and of 8-bit levels
 * (src/levels.c): images large enough to be deflated in several pieces,
 * written from floats and from levels, on one thread and on several, read
 * back with libpng. Files go under $BUILD/tests/png/. */
#include <check.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>
#include "image.h"
#include "image_io.h"
#include "testpng.h"
#include "testsuite.h"

/* An encoded image in memory; the sink can be made to fail once limit
 * bytes have been taken. */
typedef struct buf {
    unsigned char *data;
    size_t len, cap, limit;
} buf;

static int buf_put(void *ctx, const void *data, size_t n)
{
    buf *b = ctx;
    if (b->limit && b->len + n > b->limit) {
        errno = ENOSPC;
        return -1;
    }
    if (b->len + n > b->cap) {
        b->cap = 2 * (b->len + n);
        ck_assert_ptr_nonnull(b->data = realloc(b->data, b->cap));
    }
    memcpy(b->data + b->len, data, n);
    b->len += n;
    return 0;
}

/* Encodes im as PNG with fmt on threads threads into b (emptied first);
 * returns img_encode's result, with its error in err. */
static int encode(const img *im, const img_format *fmt, int threads, buf *b, sl_error *err)
{
    img_sink out;
    out.write = buf_put;
    out.ctx = b;
    b->len = 0;
    return img_encode(im, IMG_PNG, fmt, threads, &out, "test.png", err);
}

static img_format format(bool srgb, int bits, bool alpha)
{
    img_format f;
    memset(&f, 0, sizeof f);
    f.srgb = srgb;
    f.png_bits = bits;
    f.alpha = alpha;
    return f;
}

/* A w x h float image of values in [-0.1, 1.1) from a fixed sequence,
 * with runs of equal pixels (every fourth pixel repeats the one before)
 * and a NaN. */
static void make_floats(img *im, int w, int h)
{
    size_t i, n = (size_t)w * (size_t)h * 4;
    unsigned s = 12345;
    ck_assert_int_eq(img_alloc(im, w, h, 0), 0);
    for (i = 0; i < n; i++) {
        s = s * 1103515245u + 12345u;
        im->rgba[i] = (float)(s >> 8 & 0xffff) / 65536.0f * 1.2f - 0.1f;
        if (i % 16 >= 12 && i >= 4) im->rgba[i] = im->rgba[i - 4];
    }
    im->rgba[n / 2] = NAN;
}

/* The levels of fl in fmt's encoding, row by row. */
static void make_levels(img *lv, const img *fl, const img_format *fmt)
{
    int y;
    ck_assert_int_eq(img_alloc_levels(lv, fl->width, fl->height, NULL, 0), 0);
    for (y = 0; y < fl->height; y++)
        img_levels_row(fl->rgba + (size_t)y * (size_t)fl->width * 4, fl->width, fmt,
                       lv->levels + (size_t)y * lv->stride);
}

/* Writes b to a scratch file and reads it back with libpng. */
static void decode(const buf *b, const char *name, tp_image *out)
{
    char dir[512], path[600];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", ts_dir("png", dir, sizeof dir), name);
    ck_assert_ptr_nonnull(f = fopen(path, "wb"));
    ck_assert_uint_eq(fwrite(b->data, 1, b->len, f), b->len);
    ck_assert_int_eq(fclose(f), 0);
    ck_assert_int_eq(tp_read(path, out), 0);
    remove(path);
}

/* The PNG sample the writer must store for channel c of a float. */
static unsigned want_sample(float v, int c, const img_format *fmt)
{
    const img_srgb8 *t = img_srgb8_for(fmt);
    float max = fmt->png_bits == 16 ? 65535.0f : 255.0f;
    return c < 3 ? img_png_level(v, fmt, t) : img_quantise(v, max);
}

/* Encodes a float image of w x h with fmt, decodes it and compares every
 * sample with the levels worked out one by one. */
static void roundtrip(int w, int h, img_format fmt)
{
    img im;
    buf b = {0};
    tp_image d;
    sl_error err;
    int x, y, c, nch = fmt.alpha ? 4 : 3;
    make_floats(&im, w, h);
    ck_assert_msg(encode(&im, &fmt, 2, &b, &err) == 0, "%s", err.message);
    decode(&b, "roundtrip.png", &d);
    ck_assert_int_eq(d.width, w);
    ck_assert_int_eq(d.height, h);
    ck_assert_int_eq(d.channels, nch);
    ck_assert_int_eq(d.bits, fmt.png_bits);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < nch; c++) {
                size_t i = ((size_t)y * (size_t)w + (size_t)x) * 4 + (size_t)c;
                unsigned got = d.data[((size_t)y * (size_t)w + (size_t)x) * (size_t)nch + (size_t)c];
                unsigned want = want_sample(im.rgba[i], c, &fmt);
                if (got != want)
                    ck_abort_msg("(%d, %d) channel %d: %u, want %u", x, y, c, got, want);
            }
    tp_free(&d);
    free(b.data);
    img_free(&im);
}

/* 300 rows of 200 RGBA pixels are 801 filtered bytes a row, several
 * pieces of rows and a short last one. */
START_TEST(an_image_of_several_pieces_reads_back_exactly)
{
    roundtrip(200, 300, format(true, 8, true));
    roundtrip(201, 300, format(false, 8, false)); /* 603 bytes: a tail */
    roundtrip(100, 300, format(true, 16, true));
    roundtrip(100, 300, format(false, 16, false));
}
END_TEST

/* A row longer than a piece: one row a piece. */
START_TEST(rows_longer_than_a_piece_are_a_piece_each)
{
    roundtrip(50000, 3, format(true, 8, false));
}
END_TEST

START_TEST(one_pixel_reads_back_exactly)
{
    roundtrip(1, 1, format(true, 8, true));
}
END_TEST

START_TEST(the_bytes_do_not_depend_on_the_threads)
{
    img_format fmt = format(true, 8, false);
    img im;
    buf one = {0}, many = {0};
    sl_error err;
    int threads;
    make_floats(&im, 640, 480);
    ck_assert_int_eq(encode(&im, &fmt, 1, &one, &err), 0);
    for (threads = 2; threads <= 9; threads++) {
        ck_assert_int_eq(encode(&im, &fmt, threads, &many, &err), 0);
        ck_assert_uint_eq(many.len, one.len);
        ck_assert_msg(memcmp(many.data, one.data, one.len) == 0, "%d threads", threads);
    }
    free(one.data);
    free(many.data);
    img_free(&im);
}
END_TEST

/* The levels of an image, written, are the file its floats make: RGBA
 * and RGB, sRGB and linear. */
START_TEST(levels_write_the_file_their_floats_write)
{
    int k;
    for (k = 0; k < 4; k++) {
        img_format fmt = format(k & 1, 8, k & 2);
        img fl, lv;
        buf a = {0}, b = {0};
        sl_error err;
        make_floats(&fl, 300, 200);
        make_levels(&lv, &fl, &fmt);
        ck_assert_int_eq(encode(&fl, &fmt, 2, &a, &err), 0);
        ck_assert_msg(encode(&lv, &fmt, 2, &b, &err) == 0, "%s", err.message);
        ck_assert_uint_eq(a.len, b.len);
        ck_assert_msg(memcmp(a.data, b.data, a.len) == 0, "format %d", k);
        free(a.data);
        free(b.data);
        img_free(&fl);
        img_free(&lv);
    }
}
END_TEST

/* Levels hold 8 bits of colour and no AOVs: they make no other file. */
START_TEST(levels_are_written_as_8bit_png_only)
{
    img_format fmt = format(true, 8, true), deep = format(true, 16, true);
    img fl, lv;
    buf b = {0};
    img_sink out = {buf_put, &b};
    sl_error err;
    make_floats(&fl, 4, 4);
    make_levels(&lv, &fl, &fmt);
    ck_assert_int_eq(encode(&lv, &deep, 1, &b, &err), -1);
    ck_assert_msg(strstr(err.message, "8-bit PNG only"), "%s", err.message);
    ck_assert_int_eq(img_encode(&lv, IMG_EXR, &fmt, 1, &out, "x.exr", &err), -1);
    ck_assert_msg(strstr(err.message, "8-bit PNG only"), "%s", err.message);
    free(b.data);
    img_free(&fl);
    img_free(&lv);
}
END_TEST

/* A sink that fails part-way: the system's reason, whatever piece it
 * failed in. */
START_TEST(a_failing_sink_is_reported_with_its_reason)
{
    img_format fmt = format(true, 8, true);
    img im;
    buf full = {0}, b = {0};
    sl_error err;
    size_t limits[3] = {10, 0, 0};
    int k;
    make_floats(&im, 640, 480);
    ck_assert_int_eq(encode(&im, &fmt, 2, &full, &err), 0);
    limits[1] = full.len / 2;
    limits[2] = full.len - 1;
    for (k = 0; k < 3; k++) {
        b.limit = limits[k];
        ck_assert_int_eq(encode(&im, &fmt, 2, &b, &err), -1);
        ck_assert_msg(strstr(err.message, "cannot write PNG") &&
                          strstr(err.message, strerror(ENOSPC)),
                      "%s", err.message);
    }
    free(full.data);
    free(b.data);
    img_free(&im);
}
END_TEST

/* Each level is img_png_level's at 8 bits (alpha linear), whatever the
 * format's depth says, a repeated pixel as much as a new one; -0 and +0,
 * NaN and the ends. */
START_TEST(a_row_of_levels_is_the_8bit_png_samples)
{
    static const float row[7][4] = {
        {0.5f, 0.25f, 0.0031308f, 1.0f}, {0.5f, 0.25f, 0.0031308f, 1.0f},
        {-0.0f, 0.0f, NAN, 0.5f},        {0.0f, 0.0f, NAN, 0.5f},
        {2.0f, -1.0f, 1.0f, -0.5f},      {2.0f, -1.0f, 1.0f, -0.5f},
        {1e-6f, 0.999f, 0.2f, 0.2f}};
    int k, x, c;
    for (k = 0; k < 2; k++) {
        img_format fmt = format(k, 16, true), f8 = format(k, 8, true);
        unsigned char out[7][4];
        img_levels_row(&row[0][0], 7, &fmt, &out[0][0]);
        for (x = 0; x < 7; x++)
            for (c = 0; c < 4; c++)
                ck_assert_msg(out[x][c] == want_sample(row[x][c], c, &f8),
                              "srgb %d pixel %d channel %d: %u", k, x, c, out[x][c]);
    }
}
END_TEST

/* The caller's buffer is lent: freeing the image leaves it. */
START_TEST(lent_levels_stay_the_callers)
{
    unsigned char mine[3 * 40];
    img lv;
    memset(mine, 7, sizeof mine);
    ck_assert_int_eq(img_alloc_levels(&lv, 8, 3, mine, 40), 0);
    ck_assert_ptr_eq(lv.levels, mine);
    ck_assert_uint_eq(lv.stride, 40);
    img_free(&lv);
    ck_assert_ptr_null(lv.levels);
    ck_assert_int_eq(mine[0], 7);
    ck_assert_int_eq(img_alloc_levels(&lv, 8, 3, NULL, 0), 0);
    ck_assert_uint_eq(lv.stride, 32);
    ck_assert_int_eq(lv.levels[95], 0);
    img_free(&lv);
}
END_TEST

/* Streams the levels of fl to path, n rows at a time. Returns commit's
 * result. */
static int stream_file(const img *lv, const char *path, const img_format *fmt, int n,
                       sl_error *err)
{
    img_stream *st = img_stream_open(path, lv->width, lv->height, fmt, err);
    int y;
    ck_assert_ptr_nonnull(st);
    for (y = 0; y < lv->height; y += n) {
        int k = lv->height - y < n ? lv->height - y : n;
        ck_assert_int_eq(img_stream_rows(st, lv->levels + (size_t)y * lv->stride, lv->stride, k, err), 0);
    }
    return img_stream_commit(st, err);
}

/* Reads a whole small file. */
static size_t slurp(const char *path, unsigned char *into, size_t size)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    ck_assert_ptr_nonnull(f);
    n = fread(into, 1, size, f);
    fclose(f);
    return n;
}

/* Rows given a few at a time, as bands give them, make the file that
 * img_write makes of the whole image, whatever the count per call. */
START_TEST(streamed_rows_write_the_file_of_the_whole_image)
{
    static unsigned char want[1 << 20], got[1 << 20];
    static const int per_call[3] = {1, 7, 64};
    img_format fmt = format(true, 8, false);
    char dir[512], path[600];
    img fl, lv;
    sl_error err;
    size_t nw;
    int k;
    snprintf(path, sizeof path, "%s/stream.png", ts_dir("png", dir, sizeof dir));
    make_floats(&fl, 500, 300);
    make_levels(&lv, &fl, &fmt);
    ck_assert_int_eq(img_write(&lv, path, &fmt, 2, &err), 0);
    nw = slurp(path, want, sizeof want);
    ck_assert_uint_lt(nw, sizeof want);
    for (k = 0; k < 3; k++) {
        remove(path);
        ck_assert_msg(stream_file(&lv, path, &fmt, per_call[k], &err) == 0, "%s", err.message);
        ck_assert_uint_eq(slurp(path, got, sizeof got), nw);
        ck_assert_msg(memcmp(got, want, nw) == 0, "%d rows a call", per_call[k]);
    }
    remove(path);
    img_free(&fl);
    img_free(&lv);
}
END_TEST

/* The temporary files in dir. */
static int temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d))) n += strstr(e->d_name, ".tmp-") != NULL;
    closedir(d);
    return n;
}

static int fail_sync(const char *path)
{
    (void)path;
    errno = EIO;
    return -1;
}

/* An aborted stream, a stream given too few rows and one whose flush
 * fails leave nothing behind; the rows that were missing are named. */
START_TEST(a_stream_that_does_not_finish_leaves_nothing)
{
    img_format fmt = format(true, 8, true);
    char dir[512], path[600];
    img fl, lv;
    img_stream *st;
    sl_error err;
    FILE *f;
    snprintf(path, sizeof path, "%s/unfinished.png", ts_dir("png", dir, sizeof dir));
    remove(path);
    make_floats(&fl, 40, 30);
    make_levels(&lv, &fl, &fmt);
    ck_assert_ptr_nonnull(st = img_stream_open(path, 40, 30, &fmt, &err));
    ck_assert_int_eq(img_stream_rows(st, lv.levels, lv.stride, 10, &err), 0);
    img_stream_abort(st);
    ck_assert_ptr_null(f = fopen(path, "rb"));
    ck_assert_ptr_nonnull(st = img_stream_open(path, 40, 30, &fmt, &err));
    ck_assert_int_eq(img_stream_rows(st, lv.levels, lv.stride, 29, &err), 0);
    ck_assert_int_eq(img_stream_commit(st, &err), -1);
    ck_assert_msg(strstr(err.message, "29 of 30 rows"), "%s", err.message);
    ck_assert_ptr_null(f = fopen(path, "rb"));
    img_sync_hook = fail_sync;
    ck_assert_int_eq(stream_file(&lv, path, &fmt, 30, &err), -1);
    img_sync_hook = NULL;
    ck_assert_msg(strstr(err.message, "cannot flush"), "%s", err.message);
    ck_assert_ptr_null(f = fopen(path, "rb"));
    ck_assert_int_eq(temporaries(dir), 0);
    img_free(&fl);
    img_free(&lv);
}
END_TEST

START_TEST(adler32_is_zlibs_on_every_path)
{
    /* Lengths around the 16-byte blocks and the 5552 bytes after which
     * the sums are reduced, from an odd address, of bytes of 255 (the
     * largest sums) and of a generator, after several starting sums:
     * each built path gives what zlib's adler32 gives. */
    static unsigned char bytes[100003];
    static const size_t lengths[] = {0, 1, 15, 16, 17, 31, 5551, 5552, 5553, 11104, 11121, 100000};
    static const unsigned long starts[] = {1, 0, 0xfff0fff0ul, 65520ul << 16 | 65520ul};
    unsigned seed = 7;
    size_t i, l, k;
    int fill, path;
    for (fill = 0; fill < 2; fill++) {
        for (i = 0; i < sizeof bytes; i++) {
            seed = seed * 1103515245u + 12345u;
            bytes[i] = fill ? (unsigned char)(seed >> 16) : 255;
        }
        for (l = 0; l < sizeof lengths / sizeof *lengths; l++)
            for (k = 0; k < sizeof starts / sizeof *starts; k++) {
                unsigned long want = adler32(starts[k], bytes + 3, (uInt)lengths[l]);
                for (path = IMG_ADLER_BEST; path <= IMG_ADLER_SSE2; path++)
                    if (img_adler_has((img_adler_path)path))
                        ck_assert_uint_eq(img_adler32((img_adler_path)path, starts[k], bytes + 3,
                                                      lengths[l]),
                                          want);
            }
    }
#if defined(__SSE2__)
    ck_assert(img_adler_has(IMG_ADLER_SSE2));
#endif
}
END_TEST

int main(void)
{
    Suite *s = suite_create("png");
    ts_add(s, "an_image_of_several_pieces_reads_back_exactly",
           an_image_of_several_pieces_reads_back_exactly, 0);
    ts_add(s, "rows_longer_than_a_piece_are_a_piece_each",
           rows_longer_than_a_piece_are_a_piece_each, 0);
    ts_add(s, "one_pixel_reads_back_exactly", one_pixel_reads_back_exactly, 0);
    ts_add(s, "adler32_is_zlibs_on_every_path", adler32_is_zlibs_on_every_path, 0);
    ts_add(s, "the_bytes_do_not_depend_on_the_threads", the_bytes_do_not_depend_on_the_threads, 0);
    ts_add(s, "levels_write_the_file_their_floats_write",
           levels_write_the_file_their_floats_write, 0);
    ts_add(s, "levels_are_written_as_8bit_png_only", levels_are_written_as_8bit_png_only, 0);
    ts_add(s, "a_failing_sink_is_reported_with_its_reason",
           a_failing_sink_is_reported_with_its_reason, 0);
    ts_add(s, "a_row_of_levels_is_the_8bit_png_samples", a_row_of_levels_is_the_8bit_png_samples, 0);
    ts_add(s, "lent_levels_stay_the_callers", lent_levels_stay_the_callers, 0);
    ts_add(s, "streamed_rows_write_the_file_of_the_whole_image",
           streamed_rows_write_the_file_of_the_whole_image, 0);
    ts_add(s, "a_stream_that_does_not_finish_leaves_nothing",
           a_stream_that_does_not_finish_leaves_nothing, 0);
    return ts_run(s);
}
