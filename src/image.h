/* Image buffers and the PNG and OpenEXR writers (img_). */
#ifndef SL_IMAGE_H
#define SL_IMAGE_H

#include <stdbool.h>
#include "scanlit.h"
#include "vec.h"

/* An image, row 0 at the top. Its colour is either linear RGBA floats
 * (rgba) or, for an 8-bit output that needs nothing else, 8-bit RGBA
 * levels (levels, rows stride bytes apart: img_levels_row, in the
 * encoding of the img_format it is written with; a quarter of the
 * memory). depth and normal are the optional AOV planes (NULL when not
 * asked for) of a float image: view-axis distance (+inf on the
 * background) and world-space unit normal. An img owns its planes, but
 * for levels that are lent (the caller's buffer). */
typedef struct img {
    int width, height;
    float *rgba;
    unsigned char *levels;
    size_t stride;
    bool lent;
    float *depth;
    vec3 *normal;
} img;

/* How an image is encoded on output. */
typedef struct img_format {
    bool srgb;       /* PNG transfer function: sRGB, else linear */
    int png_bits;    /* 8 or 16 */
    bool alpha;      /* PNG: RGBA rather than RGB */
    bool exr_float;  /* EXR colour channels: float, else half */
} img_format;

/* Where an encoded image goes: write sends the n bytes at data, all of
 * them, after those sent before; it returns 0, or -1 with errno set. */
typedef struct img_sink {
    int (*write)(void *ctx, const void *data, size_t n);
    void *ctx;
} img_sink;

typedef enum { IMG_PNG, IMG_EXR } img_kind;

/* Allocates a width x height image, cleared to zero, with the AOV planes
 * that aovs (AOV_* bits of scene.h) asks for. Returns 0, or -1 leaving im
 * empty. */
int img_alloc(img *im, int width, int height, unsigned aovs);
/* A width x height image of 8-bit levels: in buffer (stride bytes a row,
 * lent: the caller's), or when buffer is NULL in a zeroed buffer of its
 * own. Returns 0, or -1 leaving im empty. */
int img_alloc_levels(img *im, int width, int height, unsigned char *buffer, size_t stride);
void img_free(img *im);

/* The sRGB transfer function (IEC 61966-2-1) for a linear value, and
 * its inverse: the linear value of an sRGB one. */
float img_srgb_encode(float linear);
float img_srgb_decode(float encoded);

/* The 8-bit sRGB level of a linear value without a pow per sample: step[k]
 * is the smallest linear value whose level is k + 1, found by bisection on
 * img_srgb_encode itself, so the level (the number of steps <= the value)
 * is exactly what encoding, clamping and rounding would give. start[i] is
 * the level at i / IMG_SRGB8_BUCKETS, where counting the steps begins. */
#define IMG_SRGB8_BUCKETS 4096
typedef struct img_srgb8 {
    float step[255];
    unsigned char start[IMG_SRGB8_BUCKETS];
} img_srgb8;

void img_srgb8_init(img_srgb8 *t);
/* 0..255; NaN and values below 0 give 0, values above 1 give 255. */
unsigned img_srgb8_level(const img_srgb8 *t, float linear);

/* The table that fmt's PNG colour levels need when fmt is 8-bit sRGB (one
 * for the process, made on first use, read-only), else NULL
 * (img_png_level). */
const img_srgb8 *img_srgb8_for(const img_format *fmt);

/* Clamps v to [0,1] (NaN to 0) and rounds it to the nearest of max+1
 * levels. */
static inline unsigned img_quantise(float v, float max)
{
    v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
    return (unsigned)(v * max + 0.5f);
}

/* The PNG level of the linear colour value v (R, G or B; alpha is stored
 * linear, img_quantise alone) in format fmt: through the transfer function
 * first, then clamped and quantised. srgb8 is the table when fmt is 8-bit
 * sRGB, which it then decides alone, else NULL. Inline: the PNG writer
 * calls it for every sample. */
static inline unsigned img_png_level(float v, const img_format *fmt, const img_srgb8 *srgb8)
{
    if (srgb8) return img_srgb8_level(srgb8, v);
    if (fmt->srgb) v = img_srgb_encode(v);
    return img_quantise(v, fmt->png_bits == 16 ? 65535.0f : 255.0f);
}

/* Converts a row of width linear RGBA floats into 8-bit RGBA levels:
 * colour as img_png_level makes it for 8 bits in fmt's transfer function
 * (fmt->png_bits is not read), alpha linear. These are the bytes an 8-bit
 * PNG of the row stores. */
void img_levels_row(const float *src, int width, const img_format *fmt, unsigned char *dst);

/* The value an OpenEXR half channel holds for v: the nearest half,
 * ties to even, beyond 65504 infinite, NaN and infinities kept, as
 * OpenEXRCore converts when it writes a float into a half channel
 * (exr_io.c). */
float img_half_value(float v);

/* The format named by the extension of path's last component (.png or
 * .exr, case-insensitive): 0, or -1 with err saying which extensions are
 * supported. */
int img_kind_of(const char *path, img_kind *kind, sl_error *err);

/* Writes im to path as PNG or EXR, chosen by the extension (.png, .exr,
 * case-insensitive), encoding on up to threads threads (the bytes do not
 * depend on how many). Writes a temporary file (img_temp_name) in path's
 * directory, creating missing directories, flushes it to disk, renames it
 * into place and flushes the directory; on failure nothing partial is
 * left behind. Returns 0, or -1 with err filled. */
int img_write(const img *im, const char *path, const img_format *fmt, int threads,
              sl_error *err);

/* An 8-bit PNG written to path as its rows are made (the bytes img_write
 * would write of the whole image): open makes the temporary file and
 * sends the header, rows the next n rows of 8-bit levels (img_levels_row,
 * stride bytes apart), finish the rest once every row was given and frees
 * the encoder, commit finishes when that was not done and puts the file
 * in place as img_write does (flushed to disk, renamed); abort removes it.
 * open returns NULL, rows, finish and commit -1, with err filled (after a
 * failed finish, abort); commit and abort free the stream, on every
 * path. */
typedef struct img_stream img_stream;
img_stream *img_stream_open(const char *path, int width, int height, const img_format *fmt,
                            sl_error *err);
int img_stream_rows(img_stream *s, const unsigned char *levels, size_t stride, int n,
                    sl_error *err);
int img_stream_finish(img_stream *s, sl_error *err);
int img_stream_commit(img_stream *s, sl_error *err);
void img_stream_abort(img_stream *s);

/* Encodes im as kind into out, with fmt's encoding, on up to threads
 * threads (the bytes do not depend on how many). An image of levels is
 * written as 8-bit PNG only. name labels the messages (err's file).
 * Returns 0, or -1 with err filled ("cannot write PNG: REASON"). */
int img_encode(const img *im, img_kind kind, const img_format *fmt, int threads,
               const img_sink *out, const char *name, sl_error *err);

/* Checks that img_write could write path, creating nothing that stays:
 * its extension names a format, it is not a directory, and the
 * directories on the way are directories or missing ones that can be
 * made (the deepest that exists takes a new file: one is made and
 * removed, through img_create_hook). Returns 0, or -1 with err filled,
 * naming the directory at fault. */
int img_check_path(const char *path, sl_error *err);

/* A seam for the tests, NULL otherwise. When set, img_write and
 * img_check_path call it with each directory and file they are about to
 * create, and a non-zero return (errno set) makes that creation fail: the
 * tests' directory that refuses new files, whoever runs them (permissions
 * do not stop root). */
extern int (*img_create_hook)(const char *path);

/* A seam for the tests, NULL otherwise: img_write calls it with the
 * temporary file and then the directory it is about to fsync, and a
 * non-zero return (errno set) makes that fsync fail, as a full disk or a
 * failing one does. */
extern int (*img_sync_hook)(const char *path);

/* The name of the temporary file that process pid writes path's image to:
 * dir[0..dirlen) (path's directory, with its '/'), then
 * ".BASE.tmp-HOST-PID-XXXXXX" (HOST this machine's name, XXXXXX for
 * mkstemp): hidden and without an image's extension, so that --resume,
 * --list, make and globs never take it for an output. Returns a string
 * to be freed, or NULL when out of memory. */
char *img_temp_name(const char *dir, size_t dirlen, const char *base, long pid);

/* Removes from path's directory the temporary files that processes of
 * this machine left there and that are gone (killed, or the machine
 * stopped): those whose pid no longer exists (kill(pid, 0) fails with
 * ESRCH). A live run's files, this process's and other machines' are
 * left alone; so is anything that cannot be read. Returns how many were
 * removed. */
int img_remove_leftovers(const char *path);

#endif
