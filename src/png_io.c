/* The PNG writer: libpng with its output sent to a sink. libpng
 * reports errors by longjmp; the jump is confined to png_encode, whose
 * caller owns every resource, so nothing can leak across it. */
#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "image_io.h"
#include "mem_png.h"

/* Where libpng writes and where its errors go. errnum is set by a failed
 * write so the message can be the system's rather than libpng's. */
typedef struct png_sink {
    const img_sink *out;
    int errnum;
    char *msg;
    size_t size;
} png_sink;

/* libpng's error callback: records the reason, then jumps back to
 * png_encode (it must not return, or libpng would print and abort). */
static void png_fail(png_structp png, png_const_charp what)
{
    png_sink *s = png_get_error_ptr(png);
    if (s->errnum == 0 || strerror_r(s->errnum, s->msg, s->size) != 0)
        snprintf(s->msg, s->size, "%s", what);
    png_longjmp(png, 1);
}

/* Warnings are not errors, and the library never prints. */
static void png_warn(png_structp png, png_const_charp what)
{
    (void)png;
    (void)what;
}

/* Sends data to the sink; a failure becomes a libpng error carrying
 * errno. */
static void png_put(png_structp png, png_bytep data, size_t n)
{
    png_sink *s = png_get_io_ptr(png);
    errno = 0;
    if (s->out->write(s->out->ctx, data, n) != 0) {
        s->errnum = errno ? errno : EIO;
        png_error(png, "write failed");
    }
}

/* The sink keeps nothing back; without this libpng would fflush the io
 * pointer as if it were a FILE. */
static void png_flush_fd(png_structp png)
{
    (void)png;
}

/* Converts one row of linear RGBA floats to PNG samples (img_png_level;
 * alpha is always linear). 16-bit samples are big-endian, as PNG stores
 * them. */
static void png_fill_row(const float *src, int width, const img_format *fmt,
                         const img_srgb8 *srgb8, png_bytep row)
{
    int nch = fmt->alpha ? 4 : 3, x, c;
    float max = fmt->png_bits == 16 ? 65535.0f : 255.0f;
    for (x = 0; x < width; x++)
        for (c = 0; c < nch; c++) {
            float v = src[x * 4 + c];
            unsigned q = c < 3 ? img_png_level(v, fmt, srgb8) : img_quantise(v, max);
            if (fmt->png_bits == 16) *row++ = (png_byte)(q >> 8);
            *row++ = (png_byte)(q & 0xff);
        }
}

/* Header, colour space chunk (sRGB, or gAMA 1.0 so that viewers know the
 * samples are linear), rows and end. Runs under png_encode's setjmp.
 * zlib level 3 with the Up filter writes a rendered frame in about half
 * the time of libpng's defaults, for files some 15% larger: in batch work
 * the time counts more. */
static void png_emit(png_structp png, png_infop info, const img *im,
                     const img_format *fmt, png_bytep row)
{
    const img_srgb8 *srgb8 = img_srgb8_for(fmt);
    int y;
    png_set_IHDR(png, info, (png_uint_32)im->width, (png_uint_32)im->height,
                 fmt->png_bits,
                 fmt->alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (fmt->srgb)
        png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    else
        png_set_gAMA_fixed(png, info, PNG_GAMMA_LINEAR);
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(png, info);
    for (y = 0; y < im->height; y++) {
        png_fill_row(im->rgba + (size_t)y * (size_t)im->width * 4,
                     im->width, fmt, srgb8, row);
        png_write_row(png, row);
    }
    png_write_end(png, info);
}

/* The setjmp boundary. It has no locals that change after setjmp, so
 * nothing here can be clobbered by the jump. */
static int png_encode(png_structp png, png_infop info, const img *im,
                      const img_format *fmt, png_bytep row)
{
    if (setjmp(png_jmpbuf(png))) return -1;
    png_emit(png, info, im, fmt, row);
    return 0;
}

/* Owns the libpng structures and the row buffer for one write; both are
 * released on every path. */
int img_png_write(const img *im, const img_format *fmt, const img_sink *out,
                  char *msg, size_t size)
{
    png_sink sink;
    png_structp png;
    png_infop info = NULL;
    png_bytep row = NULL;
    int rc = -1;
    sink.out = out;
    sink.errnum = 0;
    sink.msg = msg;
    sink.size = size;
    if (fmt->png_bits != 8 && fmt->png_bits != 16) {
        snprintf(msg, size, "PNG bit depth must be 8 or 16, not %d",
                 fmt->png_bits);
        return -1;
    }
    png = png_create_write_struct_2(PNG_LIBPNG_VER_STRING, &sink, png_fail,
                                    png_warn, NULL, mem_png_malloc, mem_png_free);
    if (png) info = png_create_info_struct(png);
    row = mem_malloc((size_t)im->width * 4 * (size_t)(fmt->png_bits / 8));
    if (!png || !info || !row) {
        snprintf(msg, size, "out of memory");
    } else {
        png_set_write_fn(png, &sink, png_put, png_flush_fd);
        rc = png_encode(png, info, im, fmt, row);
    }
    png_destroy_write_struct(&png, &info);
    mem_free(row);
    return rc;
}
