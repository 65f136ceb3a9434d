/* The clock the renderer's figures are measured with (clk_). */
#ifndef SL_CLOCK_H
#define SL_CLOCK_H

#include <time.h>

/* Wall-clock milliseconds on the monotonic clock, from an arbitrary
 * origin: differences only. */
static inline double clk_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

#endif
