/* Reading OpenEXR files back through OpenEXRCore, for the tests (tx_). */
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

#endif
