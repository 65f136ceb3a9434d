/* The per-format image writers behind img_encode (img_). Each encodes a
 * whole image into a sink, which the caller owns (a file descriptor's is
 * neither closed nor unlinked here). On failure they return -1 with the
 * reason (a libpng or OpenEXR message, or strerror) in msg. */
#ifndef SL_IMAGE_IO_H
#define SL_IMAGE_IO_H

#include <stddef.h>
#include "image.h"

/* PNG: 8 or 16 bits, RGB or RGBA, sRGB or linear, as fmt says, from
 * floats or (8 bits) from levels, deflated in pieces on up to threads
 * threads and sent to the sink piece by piece, in order. */
int img_png_write(const img *im, const img_format *fmt, int threads, const img_sink *out,
                  char *msg, size_t size);
/* OpenEXR: scanlines, ZIP, R G B A as half or float, plus Z and N.X N.Y
 * N.Z (float) for the AOV planes im has. The whole file is made in
 * memory and then sent to the sink: OpenEXR writes its chunk offset
 * table last, before the chunks, which a pipe cannot take. name only
 * labels messages. */
int img_exr_write(const img *im, const img_format *fmt, const img_sink *out,
                  const char *name, char *msg, size_t size);

#endif
