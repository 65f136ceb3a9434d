/* The per-format image writers behind img_write (img_). Each encodes a
 * whole image to an open file descriptor that the caller owns (it is
 * neither closed nor unlinked here). On failure they return -1 with the
 * reason (a libpng or OpenEXR message, or strerror) in msg. */
#ifndef SL_IMAGE_IO_H
#define SL_IMAGE_IO_H

#include <stddef.h>
#include "image.h"

/* PNG: 8 or 16 bits, RGB or RGBA, sRGB or linear, as fmt says. */
int img_png_write(const img *im, const img_format *fmt, int fd, char *msg,
                  size_t size);
/* OpenEXR: scanlines, ZIP, R G B A as half or float, plus Z and N.X N.Y
 * N.Z (float) for the AOV planes im has. name only labels messages. */
int img_exr_write(const img *im, const img_format *fmt, int fd,
                  const char *name, char *msg, size_t size);

#endif
