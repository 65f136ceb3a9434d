/* Reading OpenEXR files back through OpenEXRCore, and writing small ones,
 * for the tests (tx_). */
#ifndef TESTEXR_H
#define TESTEXR_H

#include "exr_c99.h"

/* Opens path for reading; fails the test when it cannot. */
exr_context_t tx_open(const char *path);

/* Decodes channel name of part 0 into out (width * height elements of
 * elem bytes, as type): HALF gives the raw half bits. Fails the test when
 * there is no such channel. */
void tx_channel(exr_context_t ctxt, const char *name, exr_pixel_type_t type,
                void *out, int elem);

/* One channel to write: its name, its type in the file (HALF or FLOAT),
 * and width * height values, rows top-down. */
typedef struct tx_plane {
    const char *name;
    exr_pixel_type_t type;
    const float *data;
} tx_plane;

/* Writes a ZIP-compressed OpenEXR of width x height with the n channels
 * of planes, in scanlines, or in tile x tile tiles (one level) when tile
 * is not 0. Fails the test when it cannot. */
void tx_write(const char *path, int width, int height, const tx_plane *planes,
              int n, int tile);

#endif
