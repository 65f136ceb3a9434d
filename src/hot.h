/* HOT_INLINE marks a function that runs per pixel, or per light or
 * texel of a pixel, inside a loop of its own file: inlined into every
 * caller even past GCC's size limits, where the call and the copying of
 * its vector arguments cost as much as its body. Elsewhere plain inline. */
#ifndef SL_HOT_H
#define SL_HOT_H

#if defined(__GNUC__)
#define HOT_INLINE __attribute__((always_inline)) inline
#else
#define HOT_INLINE inline
#endif

#endif
