/* <openexr.h> for -std=c99 -Wpedantic code. The OpenEXRCore headers use
 * anonymous unions (C11), which -Wpedantic rejects; they are found through
 * -I, so they do not get the system-header exemption. The warning is
 * silenced for that one include and nothing else. */
#ifndef EXR_C99_H
#define EXR_C99_H

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#endif
#include <openexr.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#endif
