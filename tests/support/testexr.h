/* Reading OpenEXR files back through OpenEXRCore, for the tests (tx_). */
#ifndef TESTEXR_H
#define TESTEXR_H

/* The OpenEXRCore headers use anonymous unions, which -std=c99 -Wpedantic
 * rejects outside system headers. */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#endif
#include <openexr.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

/* Opens path for reading; fails the test when it cannot. */
exr_context_t tx_open(const char *path);

/* Decodes channel name of part 0 into out (width * height elements of
 * elem bytes, as type): HALF gives the raw half bits. Fails the test when
 * there is no such channel. */
void tx_channel(exr_context_t ctxt, const char *name, exr_pixel_type_t type,
                void *out, int elem);

#endif
