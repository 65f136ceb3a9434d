/* Filling a frame's bands (band_): each band of sample rows cleared,
 * filled with the spans of an edge table and resolved into the image's
 * rows, on threads that take the bands one at a time. render.c makes the
 * frame and parts.c its parts; this is what both fill with. */
#ifndef SL_BAND_H
#define SL_BAND_H

#include <pthread.h>
#include <stdbool.h>
#include "camera.h"
#include "geometry.h"
#include "image.h"
#include "light.h"
#include "probe.h"
#include "raster.h"
#include "render.h"
#include "shade.h"

/* Sample rows per band, about: bands hold whole output rows. */
enum { BAND_SAMPLES = 32 };

/* One band filler's buffers; a thread would own one. */
typedef struct band_buf {
    float *rgba, *depth;
    vec3 *normal;           /* NULL: the normal AOV is not made */
    float *row;             /* an output row, for levels */
    uint32_t *owner;        /* the band's shade_band.owner */
    int *lo, *hi;           /* per band row: shade_band.lo and hi */
    unsigned char *bg;      /* an output row of the background's levels */
    bool clean;             /* rgba, owner and depth hold the background, 0
                             * and infinity (levels of one sample a pixel,
                             * between bands) */
    unsigned char *lv;      /* the band's levels, when rows takes them */
    size_t cap_rgba, cap_depth, cap_normal, cap_row, cap_lv, cap_owner, cap_lo, cap_hi, cap_bg;
    ras_work work;
    int fresh;              /* the last band filled was its first fill */
    long long spans, pixels;
    double ms;              /* spent in its bands */
    double ms_rows;         /* in rows, the levels' consumer, apart */
} band_buf;

/* Per-frame data that bands only read, so bands can run on threads. */
typedef struct frame_ctx {
    const scn_frame *f;
    cam_view cam;
    light_env env;
    geo_setup setup;
    geo_frame *geo;
    ras_table *table;
    sl_view view;
    int n;          /* samples per pixel along each axis */
    int out_rows;   /* output rows per band */
    img *out;       /* bands write only their own rows */
    const render_levels *levels; /* out's colour as levels, or NULL */
    shade_probe *probe; /* NULL: no probe; written by its sample's band */
    double ms_table;    /* building the edge table took */
    long long polys;    /* polygons drawn */
    long long parts;    /* the parts its geometry was made in */
    /* made in parts: the frame's depth, and per band whether it has been
     * filled (cleared, filled with a part's spans and resolved) once;
     * both NULL when the frame is made whole */
    float *depth;
    unsigned char *filled;
} frame_ctx;

/* Bands handed out to the threads of one frame. */
typedef struct band_pool {
    const frame_ctx *fc;
    void (*band_done)(void *ctx, int done, int total);
    void *band_ctx;
    int bands_done;
    band_buf *kept;         /* buffers kept across frames, for one worker */
    int kept_taken;
    band_buf *spare;        /* nspare more kept across the parts of a frame */
    int nspare, spare_taken;
    const sl_cancel *cancel;
    pthread_mutex_t lock;   /* guards next, the totals and failed */
    int next;
    int failed;             /* 1 out of memory, 2 cancelled, 3 stopped by rows */
    long long spans, pixels;
    double ms;              /* summed over the workers */
    double ms_rows;         /* in rows, apart */
} band_pool;

/* The bands of fc's frame. */
int band_count(const frame_ctx *fc);

/* Releases bb's buffers, leaving it empty. */
void band_free(band_buf *bb);
/* Makes bb's buffers (empty, or kept from an earlier frame) hold one
 * band of fc's sample grid, and zeroes its totals. Returns 0, or -1 (out
 * of memory) with bb's memory kept. */
int band_reserve(band_buf *bb, const frame_ctx *fc);

/* Renders band b of table t, whose polygons' surfaces are surfs: clears
 * bb (in a frame made in parts, the first time; afterwards marks it
 * unwritten), fills it with every span of the band and resolves it into
 * the band's output rows. Reads only fc, and of a frame in parts writes
 * the band's depth and filled mark. Returns 0, 1 (out of memory) or 3
 * (the consumer of levels stopped the frame). */
int band_render(const frame_ctx *fc, const ras_table *t, const shade_surf *surfs, int b,
                band_buf *bb);

/* A band filler's buffers: the kept ones when it is the first to ask,
 * else a spare or own. Takes p's lock. */
band_buf *band_take_buffers(band_pool *p, band_buf *own);
/* Adds a worker's totals to p's; p's lock held. */
void band_add_totals(band_pool *p, const band_buf *bb);
/* Counts a band filled for the first time and tells the caller, one call
 * at a time; takes p's lock. */
void band_finished(band_pool *p, const band_buf *bb);

/* Fills every band of fc's edge table on up to threads threads, the
 * calling one among them. Returns 0, 1 (out of memory), 2 (cancelled) or
 * 3 (stopped by rows). */
int band_fill(const frame_ctx *fc, int threads, band_pool *p);
/* Builds t, the edge table of geometry g in fc's bands; the time it
 * takes is added to fc->ms_table. Returns 0, or -1 (out of memory). */
int band_table(frame_ctx *fc, const geo_frame *g, ras_table *t);
/* Builds the edge table of fc's geometry as it is, and fills its bands:
 * as band_fill. */
int band_fill_table(frame_ctx *fc, int threads, band_pool *p);
/* Hands a frame made in parts to the consumer of rows, a band's rows at a
 * time, from the image's levels, which it then frees. Returns 0, or 3
 * (the consumer stopped the frame). */
int band_hand_image(frame_ctx *fc, band_pool *p);

#endif
