/* The per-format image writers behind img_encode (img_). Each encodes a
 * whole image into a sink, which the caller owns (a file descriptor's is
 * neither closed nor unlinked here). On failure they return -1 with the
 * reason (a libpng or OpenEXR message, or strerror) in msg. */
#ifndef SL_IMAGE_IO_H
#define SL_IMAGE_IO_H

#include <stddef.h>
#include <stdint.h>
#include "image.h"

/* PNG: 8 or 16 bits, RGB or RGBA, sRGB or linear, as fmt says, from
 * floats or (8 bits) from levels, deflated in pieces on up to threads
 * threads and sent to the sink piece by piece, in order. */
int img_png_write(const img *im, const img_format *fmt, int threads, const img_sink *out,
                  char *msg, size_t size);
/* PNG of 8-bit levels written as the rows are made, the same bytes as
 * img_png_write makes of the whole image: begin sends the header (NULL
 * with msg filled when fmt is not 8-bit or memory runs out), rows takes
 * the next n rows (stride bytes apart) and sends what they complete, end
 * sends the rest once every row was given. Each returns 0, or -1 with msg
 * filled, after which only free may be called. */
typedef struct img_png_stream img_png_stream;
img_png_stream *img_png_begin(int width, int height, const img_format *fmt, const img_sink *out,
                              char *msg, size_t size);
int img_png_rows(img_png_stream *s, const unsigned char *levels, size_t stride, int n,
                 char *msg, size_t size);
int img_png_end(img_png_stream *s, char *msg, size_t size);
void img_png_free(img_png_stream *s);

/* The Adler-32 of n bytes at buf after adler, as zlib's adler32 makes
 * it, by path p: IMG_ADLER_BEST (SSE2 where built), PORTABLE (zlib's) or
 * SSE2, the same sums on each; img_adler_has says whether p is built. */
typedef enum { IMG_ADLER_BEST, IMG_ADLER_PORTABLE, IMG_ADLER_SSE2 } img_adler_path;
int img_adler_has(img_adler_path p);
unsigned long img_adler32(img_adler_path p, unsigned long adler, const unsigned char *buf,
                          size_t n);

/* OpenEXR: scanlines, ZIP, R G B A as half or float, plus Z and N.X N.Y
 * N.Z (float) for the AOV planes im has. The whole file is made in
 * memory and then sent to the sink: OpenEXR writes its chunk offset
 * table last, before the chunks, which a pipe cannot take. name only
 * labels messages. */
int img_exr_write(const img *im, const img_format *fmt, const img_sink *out,
                  const char *name, char *msg, size_t size);

#endif
