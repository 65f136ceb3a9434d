/* Every limit of the scene format and the pipeline, written once: the
 * loader validates against these, the CLI reads the public ones through
 * scanlit.h, and the raster's fixed-point budget is derived from them. */
#ifndef SL_LIM_H
#define SL_LIM_H

#include "scanlit.h"

/* The largest image side, in pixels (render.width, render.height). */
#define LIM_IMAGE_MAX SL_MAX_IMAGE_SIZE
/* The most samples per pixel along each axis (render.samples). */
#define LIM_SAMPLES_MAX SL_MAX_SAMPLES
/* The most threads a run or a frame uses. */
#define LIM_THREADS_MAX SL_MAX_THREADS

#endif
