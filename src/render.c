/* One frame: set up the camera, lights and geometry, then fill the image
 * band by band (rasterise into the band's sample buffers, box-filter them
 * into the output rows). */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "camera.h"
#include "clock.h"
#include "error.h"
#include "array.h"
#include "geometry.h"
#include "lim.h"
#include "mem.h"
#include "pages.h"
#include "pool.h"
#include "probe.h"
#include "raster.h"
#include "render.h"
#include "shade.h"

/* Sample rows per band, about: bands hold whole output rows. */
enum { BAND_SAMPLES = 32 };

/* A frame of one sample a pixel made as 8-bit levels whose polygons
 * would take more than PART_GAIN times the memory of a frame-wide depth
 * buffer is made in parts of PART_FACES faces (geo_part): each part's
 * polygons are filled into the frame's depth and levels before the next
 * part is made, so that the geometry alive at once is one part's. A
 * sample's depth test sees the same fragments in the same order as in a
 * frame made whole, but for polygons of different parts at exactly the
 * same depth, which are taken in the order of their parts. */
enum { PART_FACES = 16384, PART_GAIN = 4 };

/* The alpha of a band's sample that no polygon of the part being filled
 * has written: a shaded sample's is 1. */
#define UNWRITTEN (-1.0f)

/* One band filler's buffers; a thread would own one. */
typedef struct band_buf {
    float *rgba, *depth;
    vec3 *normal;           /* NULL: the normal AOV is not made */
    float *row;             /* an output row, for levels */
    unsigned char *lv;      /* the band's levels, when rows takes them */
    size_t cap_rgba, cap_depth, cap_normal, cap_row, cap_lv;
    ras_work work;
    int fresh;              /* the last band filled was its first fill */
    long long spans, pixels;
    double ms;              /* spent in its bands */
    double ms_rows;         /* in rows, the levels' consumer, apart */
} band_buf;

struct render_scratch {
    geo_frame geo;
    ras_table table;
    band_buf band;  /* the calling thread's, when it fills bands */
    geo_frame geo2; /* a frame in parts: the part made while geo's fills */
    ras_table table2;
};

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
    /* made in parts: the frame's depth, and per band whether it has been
     * filled (cleared, filled with a part's spans and resolved) once;
     * both NULL when the frame is made whole */
    float *depth;
    unsigned char *filled;
} frame_ctx;

/* Releases bb's buffers, leaving it empty. */
static void band_free(band_buf *bb)
{
    mem_free(bb->rgba);
    mem_free(bb->depth);
    mem_free(bb->normal);
    mem_free(bb->row);
    mem_free(bb->lv);
    ras_work_free(&bb->work);
    memset(bb, 0, sizeof *bb);
}

/* Makes bb's buffers (empty, or kept from an earlier frame) hold one
 * band of fc's sample grid, and zeroes its totals. Returns 0, or -1 (out
 * of memory) with bb's memory kept. */
static int band_reserve(band_buf *bb, const frame_ctx *fc)
{
    size_t count = (size_t)fc->setup.width * (size_t)(fc->out_rows * fc->n);
    void *tmp;
    bb->spans = bb->pixels = 0;
    bb->ms = bb->ms_rows = 0;
    if (ARR_RESERVE(bb->rgba, bb->cap_rgba, 4 * count, tmp) ||
        ARR_RESERVE(bb->depth, bb->cap_depth, count, tmp) ||
        (fc->levels && ARR_RESERVE(bb->row, bb->cap_row, 4 * (size_t)fc->out->width, tmp)) ||
        (fc->levels && fc->levels->rows &&
         ARR_RESERVE(bb->lv, bb->cap_lv, 4 * (size_t)fc->out->width * (size_t)fc->out_rows, tmp)))
        return -1;
    return fc->out->normal ? ARR_RESERVE(bb->normal, bb->cap_normal, count, tmp) : 0;
}

/* Clears the first count samples to the background (nothing, for a
 * view) and their depth to infinity. */
static void band_clear(const frame_ctx *fc, band_buf *bb, float *depth, size_t count)
{
    static const float none[4] = {0, 0, 0, 0};
    const float *bg = fc->view == SL_VIEW_LIT ? fc->f->render.background : none;
    float r = bg[0], g = bg[1], b = bg[2], a = bg[3], *p = bb->rgba;
    size_t i;
    for (i = 0; i < count; i++, p += 4) {
        p[0] = r;
        p[1] = g;
        p[2] = b;
        p[3] = a;
        depth[i] = INFINITY;
    }
    if (fc->out->normal)
        for (i = 0; i < count; i++) bb->normal[i] = v3(0, 0, 0);
}

/* Output pixel (x, y) from the n x n samples of band row oy: the box
 * filter of colour and alpha into dst (the row's floats), the AOVs of the
 * nearest sample. */
static void resolve_pixel(const frame_ctx *fc, const band_buf *bb, int x, int y, int oy,
                          float *dst)
{
    int n = fc->n, sx, sy, best = -1;
    size_t ws = (size_t)fc->setup.width, o = (size_t)y * (size_t)fc->out->width + (size_t)x;
    float sum[4] = {0, 0, 0, 0}, zmin = INFINITY, inv = 1.0f / (float)(n * n);
    int c;
    for (sy = 0; sy < n; sy++)
        for (sx = 0; sx < n; sx++) {
            size_t i = (size_t)(oy * n + sy) * ws + (size_t)(x * n + sx);
            for (c = 0; c < 4; c++) sum[c] += bb->rgba[4 * i + c];
            if (bb->depth[i] < zmin) { zmin = bb->depth[i]; best = (int)i; }
        }
    for (c = 0; c < 4; c++) dst[4 * x + c] = sum[c] * inv;
    if (fc->out->depth)
        fc->out->depth[o] = best < 0 ? INFINITY : cam_depth_from_key(&fc->cam, zmin);
    if (fc->out->normal)
        fc->out->normal[o] = best < 0 ? v3(0, 0, 0) : bb->normal[best];
}

/* Output row dst from band row oy when a pixel is one sample and the
 * image has no AOVs: the box filter of one sample, 0 + v (which is v, but
 * for -0 made +0, as the sum of resolve_pixel makes it), without the
 * loops. */
static void resolve_row_1(const frame_ctx *fc, const band_buf *bb, int oy, float *dst)
{
    size_t x, w = (size_t)fc->out->width;
    const float *src = bb->rgba + 4 * (size_t)oy * w;
    for (x = 0; x < w; x++, src += 4, dst += 4) {
        dst[0] = 0.0f + src[0];
        dst[1] = 0.0f + src[1];
        dst[2] = 0.0f + src[2];
        dst[3] = 0.0f + src[3];
    }
}

/* Where output row y of the band that starts at row y0 gets its levels:
 * the image's, or the band's own when they go to a consumer one band at
 * a time (a frame made in parts hands them over once it is whole). */
static unsigned char *levels_row(const frame_ctx *fc, const band_buf *bb, int y, int y0)
{
    if (fc->levels->rows && !fc->depth)
        return bb->lv + (size_t)(y - y0) * 4 * (size_t)fc->out->width;
    return fc->out->levels + (size_t)y * fc->out->stride;
}

/* Marks the first count samples of bb unwritten, for a part's fill of a
 * band filled before. */
static void band_unwritten(band_buf *bb, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++) bb->rgba[4 * i + 3] = UNWRITTEN;
}

/* The levels of the samples of band row oy (one a pixel) that the part
 * wrote, into output row y; the others keep theirs. */
static void levels_written(const frame_ctx *fc, const band_buf *bb, int oy, int y)
{
    size_t w = (size_t)fc->out->width, x = 0, x0;
    const float *src = bb->rgba + 4 * (size_t)oy * w;
    unsigned char *dst = fc->out->levels + (size_t)y * fc->out->stride;
    while (x < w) {
        for (; x < w && src[4 * x + 3] == UNWRITTEN; x++) {}
        for (x0 = x; x < w && src[4 * x + 3] != UNWRITTEN; x++) {}
        if (x > x0)
            img_levels_row(src + 4 * x0, (int)(x - x0), &fc->levels->fmt, dst + 4 * x0);
    }
}

/* Hands the levels of rows y0 .. y1 (stride bytes a row) to the
 * consumer; the time it takes is added to *ms. Returns 0, or 3 (it
 * stopped the frame). */
static int hand_rows(const frame_ctx *fc, const unsigned char *levels, size_t stride, int y0,
                     int y1, double *ms)
{
    const render_levels *lv = fc->levels;
    double t0 = clk_ms();
    int stop = lv->rows(lv->rows_ctx, &lv->fmt, fc->out->width, fc->out->height, y0, y1 - y0,
                        levels, stride);
    *ms += clk_ms() - t0;
    return stop ? 3 : 0;
}

/* Resolves band rows y0 .. y1 of bb into the output rows: all of them
 * the first time the band is filled, afterwards (a frame made in parts)
 * the levels of the samples the part wrote. */
static void resolve_band(const frame_ctx *fc, const band_buf *bb, int y0, int y1)
{
    int x, y;
    for (y = y0; y < y1; y++) {
        float *dst = fc->levels ? bb->row : fc->out->rgba + 4 * (size_t)y * (size_t)fc->out->width;
        if (!bb->fresh) {
            levels_written(fc, bb, y - y0, y);
            continue;
        }
        if (fc->n == 1 && !fc->out->depth && !fc->out->normal)
            resolve_row_1(fc, bb, y - y0, dst);
        else
            for (x = 0; x < fc->out->width; x++) resolve_pixel(fc, bb, x, y, y - y0, dst);
        if (fc->levels)
            img_levels_row(dst, fc->out->width, &fc->levels->fmt, levels_row(fc, bb, y, y0));
    }
}

/* Renders band b of table t, whose polygons' surfaces are surfs: clears
 * bb (the first time, in a frame made in parts; afterwards marks it
 * unwritten), fills it with every span of the band and resolves it into
 * the band's output rows. Reads only fc, and of a
 * frame in parts writes the band's depth and filled mark. Returns 0, 1
 * (out of memory) or 3 (the consumer of levels stopped the frame). */
static int render_band(const frame_ctx *fc, const ras_table *t, const shade_surf *surfs, int b,
                       band_buf *bb)
{
    int y0 = b * fc->out_rows, y1 = y0 + fc->out_rows;
    size_t count;
    double t0 = clk_ms();
    float *depth = fc->depth ? fc->depth + (size_t)y0 * (size_t)fc->setup.width : bb->depth;
    shade_band sb;
    if (y1 > fc->out->height) y1 = fc->out->height;
    count = (size_t)(y1 - y0) * (size_t)fc->n * (size_t)fc->setup.width;
    bb->fresh = !fc->filled || !fc->filled[b];
    if (!bb->fresh && ras_band_empty(t, b)) return 0;
    if (bb->fresh) band_clear(fc, bb, depth, count);
    else band_unwritten(bb, count);
    if (fc->filled) fc->filled[b] = 1;
    sb.surfs = surfs;
    sb.env = &fc->env;
    sb.cam = &fc->cam;
    sb.view = fc->view;
    sb.width = fc->setup.width;
    sb.y0 = y0 * fc->n;
    sb.rgba = bb->rgba;
    sb.depth = depth;
    sb.normal = fc->out->normal ? bb->normal : NULL;
    sb.probe = fc->probe && fc->probe->y >= sb.y0 && fc->probe->y < y1 * fc->n ? fc->probe : NULL;
    sb.spans = sb.pixels = 0;
    if (ras_band(t, b, &bb->work, shade_span, &sb)) return 1;
    resolve_band(fc, bb, y0, y1);
    bb->spans += sb.spans;
    bb->pixels += sb.pixels;
    bb->ms += clk_ms() - t0;
    return fc->levels && fc->levels->rows && !fc->depth
               ? hand_rows(fc, bb->lv, 4 * (size_t)fc->out->width, y0, y1, &bb->ms_rows)
               : 0;
}

/* Samples per pixel along each axis. */
static int samples_of(const render_settings *r)
{
    return r->samples < 1 ? 1 : r->samples > LIM_SAMPLES_MAX ? LIM_SAMPLES_MAX : r->samples;
}

/* Whether fc's frame is made in parts (PART_FACES). */
static bool in_parts(const frame_ctx *fc)
{
    size_t faces;
    double whole = geo_whole_bytes(fc->f, &fc->setup, &faces);
    return fc->levels && fc->n == 1 && fc->view == SL_VIEW_LIT && faces > PART_FACES &&
           whole > PART_GAIN * sizeof(float) * (double)fc->setup.width * fc->setup.height;
}

/* Camera, lights and geometry setup of frame f for the image out, and
 * whether it is made in parts (*parts). The probe, when there is one,
 * needs every polygon's origin and Gouraud's normal, which only adds
 * attributes: no pixel changes. */
static void frame_plan(frame_ctx *fc, const scn_frame *f, img *out, bool *parts)
{
    const render_settings *r = &f->render;
    fc->f = f;
    fc->out = out;
    fc->n = samples_of(r);
    fc->out_rows = BAND_SAMPLES / fc->n;
    cam_setup(&fc->cam, &f->camera, (float)r->width / (float)r->height);
    fc->env.lights = f->lights;
    fc->env.nlights = f->nlights;
    fc->env.ambient = f->ambient;
    fc->env.specular = r->specular;
    fc->env.eye = f->camera.position;
    fc->setup.cam = &fc->cam;
    fc->setup.env = &fc->env;
    fc->setup.width = r->width * fc->n;
    fc->setup.height = r->height * fc->n;
    fc->setup.cull = r->cull;
    fc->setup.perspective_correct = r->perspective_correct;
    fc->setup.want_normal = (r->aovs & AOV_NORMAL) != 0 || fc->view == SL_VIEW_NORMAL || fc->probe;
    fc->setup.want_origin = fc->probe != NULL;
    *parts = in_parts(fc);
}

/* The bands of fc's frame. */
static int frame_bands(const frame_ctx *fc)
{
    int rows = fc->out_rows * fc->n;
    return (fc->setup.height + rows - 1) / rows;
}

/* The geometry and edge table of fc's frame for an image already
 * allocated: whole, or, in parts, the frame's depth and filled marks
 * with the first part still to be made. Returns 0, or -1 (out of
 * memory). */
static int frame_setup(frame_ctx *fc, bool parts)
{
    size_t samples = (size_t)fc->setup.width * (size_t)fc->setup.height;
    ras_input in;
    double t0;
    int failed;
    if (parts) {
        fc->depth = mem_malloc(samples * sizeof *fc->depth);
        fc->filled = mem_calloc((size_t)frame_bands(fc), 1);
        if (!fc->depth || !fc->filled) return -1;
        pages_advise_large(fc->depth, samples * sizeof *fc->depth);
        return 0;
    }
    if (geo_rebuild(fc->geo, fc->f, &fc->setup)) return -1;
    fc->polys = (long long)fc->geo->npolys;
    in = geo_raster_input(fc->geo, &fc->setup, fc->out_rows * fc->n);
    t0 = clk_ms();
    failed = ras_table_rebuild(fc->table, &in);
    fc->ms_table = clk_ms() - t0;
    return failed;
}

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

/* Takes the next band; returns -1 when none is left or the frame is off. */
static int pool_take(band_pool *p)
{
    int b = -1;
    pthread_mutex_lock(&p->lock);
    if (!p->failed && p->cancel && sl_cancel_reason(p->cancel)) p->failed = 2;
    if (!p->failed && p->next < p->fc->table->nbands) b = p->next++;
    pthread_mutex_unlock(&p->lock);
    return b;
}

/* Counts a band filled for the first time and tells the caller, one call
 * at a time. */
static void band_finished(band_pool *p, const band_buf *bb)
{
    if (!p->band_done || !bb->fresh) return;
    pthread_mutex_lock(&p->lock);
    p->bands_done++;
    p->band_done(p->band_ctx, p->bands_done, frame_bands(p->fc));
    pthread_mutex_unlock(&p->lock);
}

/* A band filler's buffers: the kept ones when it is the first to ask,
 * else a spare or own. Takes p's lock. */
static band_buf *take_buffers(band_pool *p, band_buf *own)
{
    band_buf *bb;
    pthread_mutex_lock(&p->lock);
    if (p->kept && !p->kept_taken) bb = p->kept;
    else bb = p->spare_taken < p->nspare ? &p->spare[p->spare_taken++] : own;
    p->kept_taken = 1;
    pthread_mutex_unlock(&p->lock);
    return bb;
}

/* Adds a worker's totals to p's; p's lock held. */
static void add_totals(band_pool *p, const band_buf *bb)
{
    p->spans += bb->spans;
    p->pixels += bb->pixels;
    p->ms += bb->ms;
    p->ms_rows += bb->ms_rows;
}

/* A band filler: bands from the pool until none is left. */
static void *band_worker(void *arg)
{
    band_pool *p = arg;
    band_buf own, *bb;
    int b, failed;
    memset(&own, 0, sizeof own);
    bb = take_buffers(p, &own);
    failed = band_reserve(bb, p->fc) ? 1 : 0;
    while (!failed && (b = pool_take(p)) >= 0)
        if (!(failed = render_band(p->fc, p->fc->table, p->fc->geo->surfs, b, bb)))
            band_finished(p, bb);
    pthread_mutex_lock(&p->lock);
    if (failed) p->failed = failed;
    add_totals(p, bb);
    pthread_mutex_unlock(&p->lock);
    band_free(&own);
    return NULL;
}

/* Fills every band of fc's edge table on up to threads threads, the
 * calling one among them. Returns 0, 1 (out of memory), 2 (cancelled) or
 * 3 (stopped by rows). */
static int fill_bands(const frame_ctx *fc, int threads, band_pool *p)
{
    if (threads > fc->table->nbands) threads = fc->table->nbands;
    if (pthread_mutex_init(&p->lock, NULL)) return 1;
    p->fc = fc;
    p->next = 0;
    p->kept_taken = p->spare_taken = 0;
    pool_run(threads, band_worker, p);
    pthread_mutex_destroy(&p->lock);
    return p->failed;
}

/* Fills the edge table of fc's geometry as it is, and its bands. */
static int fill_table(frame_ctx *fc, int threads, band_pool *p)
{
    ras_input in = geo_raster_input(fc->geo, &fc->setup, fc->out_rows * fc->n);
    double t0 = clk_ms();
    int failed = ras_table_rebuild(fc->table, &in);
    fc->ms_table += clk_ms() - t0;
    return failed ? 1 : fill_bands(fc, threads, p);
}

/* What the other slot of a frame in parts holds (parts_run.state). */
enum { SLOT_EMPTY, SLOT_MAKING, SLOT_MADE, SLOT_NO_PART };

/* A frame in parts filled on threads: one thread at a time makes the
 * next part into the slot the bands do not read, on its own (the
 * geometry's passes on one thread), while the others fill the current
 * part's bands; the slots swap when every band of the current part is
 * filled and the next part is made, so each band sees the parts in
 * order. Guarded by the pool's lock but for the slots' contents, which
 * the state hands from the maker to the fillers and back. */
typedef struct parts_run {
    band_pool *pool;
    frame_ctx *fc;
    geo_setup setup;        /* fc's, on one thread */
    geo_parts parts;        /* touched by the maker alone */
    geo_frame *geo[2];
    ras_table *table[2];
    pthread_cond_t wake;    /* a task ended */
    int cur;                /* the slot being filled, -1 before the first */
    int next_band, busy;    /* the current part's next band; bands being filled */
    int state;              /* of the other slot: SLOT_* */
} parts_run;

/* Makes the next part into slot k with its edge table: 1, 0 (no part
 * left) or -1 (out of memory). */
static int make_part(parts_run *r, int k)
{
    frame_ctx *fc = r->fc;
    ras_input in;
    double t0;
    int made = geo_part(r->geo[k], &r->parts);
    if (made <= 0) return made;
    in = geo_raster_input(r->geo[k], &fc->setup, fc->out_rows * fc->n);
    t0 = clk_ms();
    if (ras_table_rebuild(r->table[k], &in)) return -1;
    fc->ms_table += clk_ms() - t0;
    fc->polys += (long long)r->geo[k]->npolys;
    return 1;
}

/* One task of a parts worker, the pool's lock held (and let go while
 * the task runs): a band of the current part, the next part, the swap,
 * or a wait. Returns 0 when the worker is done. */
static int parts_task(parts_run *r, band_buf *bb)
{
    band_pool *p = r->pool;
    int idle = r->cur < 0 || r->busy == 0, k = r->cur < 0 ? 0 : 1 - r->cur, b, failed;
    if (!p->failed && p->cancel && sl_cancel_reason(p->cancel)) p->failed = 2;
    if (p->failed) return 0;
    if (r->cur >= 0 && r->next_band < frame_bands(r->fc)) {
        b = r->next_band++;
        r->busy++;
        k = r->cur;
        pthread_mutex_unlock(&p->lock);
        failed = render_band(r->fc, r->table[k], r->geo[k]->surfs, b, bb);
        if (!failed) band_finished(p, bb);
        pthread_mutex_lock(&p->lock);
        r->busy--;
        if (failed) p->failed = failed;
    } else if (r->state == SLOT_EMPTY) {
        r->state = SLOT_MAKING;
        pthread_mutex_unlock(&p->lock);
        failed = make_part(r, k);
        pthread_mutex_lock(&p->lock);
        if (failed < 0) p->failed = 1;
        r->state = failed > 0 ? SLOT_MADE : SLOT_NO_PART;
    } else if (idle && r->state == SLOT_MADE) {
        r->cur = k;
        r->next_band = 0;
        r->state = SLOT_EMPTY;
    } else if (idle && r->state == SLOT_NO_PART) {
        return 0;
    } else {
        pthread_cond_wait(&r->wake, &p->lock);
        return 1;
    }
    pthread_cond_broadcast(&r->wake);
    return 1;
}

/* A parts worker: tasks until none is left. */
static void *parts_worker(void *arg)
{
    parts_run *r = arg;
    band_pool *p = r->pool;
    band_buf own, *bb;
    int failed;
    memset(&own, 0, sizeof own);
    bb = take_buffers(p, &own);
    failed = band_reserve(bb, r->fc);
    pthread_mutex_lock(&p->lock);
    if (failed) p->failed = 1;
    while (parts_task(r, bb)) {}
    add_totals(p, bb);
    pthread_cond_broadcast(&r->wake);
    pthread_mutex_unlock(&p->lock);
    band_free(&own);
    return NULL;
}

/* Adds the counters of the geometry from to g's. */
static void add_counts(geo_frame *g, const geo_frame *from)
{
    g->faces_in += from->faces_in;
    g->outside += from->outside;
    g->clipped += from->clipped;
    g->culled += from->culled;
    g->ms_vertices += from->ms_vertices;
    g->ms_faces += from->ms_faces;
}

/* Makes and fills fc's parts in rs's two slots on up to threads threads,
 * then fills the bands no part reached with the background; the workers
 * after the first keep their buffers throughout. Returns as fill_bands. */
static int fill_parts(frame_ctx *fc, render_scratch *rs, int threads, band_pool *p)
{
    parts_run r;
    int b, failed = 1, nbands = frame_bands(fc);
    memset(&r, 0, sizeof r);
    r.pool = p;
    r.fc = fc;
    r.setup = fc->setup;
    r.setup.threads = 1;
    r.geo[0] = &rs->geo;
    r.geo[1] = &rs->geo2;
    r.table[0] = &rs->table;
    r.table[1] = &rs->table2;
    r.cur = -1;
    geo_begin(&r.parts, fc->f, &r.setup, PART_FACES);
    geo_reset_counts(r.geo[0]);
    geo_reset_counts(r.geo[1]);
    p->nspare = threads > 1 ? threads - 1 : 0;
    if (p->nspare && !(p->spare = mem_calloc((size_t)p->nspare, sizeof *p->spare))) goto done;
    if (pthread_mutex_init(&p->lock, NULL)) goto done;
    if (pthread_cond_init(&r.wake, NULL)) {
        pthread_mutex_destroy(&p->lock);
        goto done;
    }
    p->fc = fc;
    pool_run(threads, parts_worker, &r);
    pthread_cond_destroy(&r.wake);
    pthread_mutex_destroy(&p->lock);
    add_counts(r.geo[0], r.geo[1]);
    for (b = 0; b < nbands && fc->filled[b]; b++) {}
    failed = p->failed;
    if (!failed && b < nbands) {
        r.geo[0]->npolys = 0;
        failed = fill_table(fc, threads, p);
    }
done:
    for (b = 0; b < p->nspare; b++) band_free(&p->spare[b]);
    mem_free(p->spare);
    p->spare = NULL;
    p->nspare = 0;
    return failed;
}

/* Hands a frame made in parts to the consumer of rows, a band's rows at a
 * time, from the image's levels, which it then frees. Returns 0, or 3
 * (the consumer stopped the frame). */
static int hand_parts(frame_ctx *fc, band_pool *p)
{
    img *out = fc->out;
    int w = out->width, h = out->height, y0, stop = 0;
    for (y0 = 0; y0 < h && !stop; y0 += fc->out_rows)
        stop = hand_rows(fc, out->levels + (size_t)y0 * out->stride, out->stride, y0,
                         y0 + fc->out_rows < h ? y0 + fc->out_rows : h, &p->ms_rows);
    img_free(out);
    out->width = w;
    out->height = h;
    return stop;
}

/* The value of pixel i of a view whose samples hold one number each (the
 * depth, the writes), its coverage taken out: the box filter averaged it
 * with the empty samples' 0. */
static float view_value(const img *out, size_t i)
{
    float a = out->rgba[4 * i + 3];
    return a > 0.0f ? out->rgba[4 * i] / a : 0.0f;
}

/* Depth: white at the nearest distance drawn, a dim grey at the farthest
 * (the background stays black); overdraw: the writes per pixel in the
 * colours of the level-of-detail ramp, 1 blue .. 5 and more red. */
static void finish_view(sl_view view, img *out)
{
    size_t i, n = (size_t)out->width * (size_t)out->height;
    float lo = INFINITY, hi = -INFINITY;
    if (view != SL_VIEW_DEPTH && view != SL_VIEW_OVERDRAW) return;
    for (i = 0; i < n; i++) {
        float v = view_value(out, i);
        if (out->rgba[4 * i + 3] <= 0.0f) continue;
        if (v < lo) lo = v;
        if (v > hi) hi = v;
    }
    for (i = 0; i < n; i++) {
        float a = out->rgba[4 * i + 3], v = view_value(out, i), g;
        vec3 c;
        if (a <= 0.0f) continue;
        if (view == SL_VIEW_DEPTH) {
            g = hi > lo ? 1.0f - 0.8f * (v - lo) / (hi - lo) : 1.0f;
            c = v3(g, g, g);
        } else {
            c = shade_lod_colour(v - 1.0f);
        }
        out->rgba[4 * i] = c.x * a;
        out->rgba[4 * i + 1] = c.y * a;
        out->rgba[4 * i + 2] = c.z * a;
    }
}

/* What frame f's buffers take before its first polygon: the image's
 * planes (a float each; as 8-bit levels, four bytes a pixel, none when
 * they go to the caller's buffer or are handed over row by row) and, for
 * each of threads, a band of sample rows. Returns 0, or -1 with err
 * filled when the memory budget has no room for them. */
static int afford_frame(const scn_frame *f, const render_levels *levels, int threads,
                        sl_error *err)
{
    const render_settings *r = &f->render;
    double n = samples_of(r), planes = 4 + (r->aovs & AOV_DEPTH ? 1 : 0) +
                                       (r->aovs & AOV_NORMAL ? 3 : 0);
    double image = (double)r->width * r->height *
                   (levels ? (levels->buffer || levels->rows ? 0.0 : 4.0 / sizeof(float))
                           : planes);
    double band = (double)r->width * n * (BAND_SAMPLES + n) * (planes + 1);
    return mem_afford((image + threads * band) * sizeof(float), err, NULL,
                      "the frame buffer of %dx%d at %gx%g samples", r->width, r->height, n, n);
}

render_scratch *render_scratch_new(void)
{
    return mem_calloc(1, sizeof(render_scratch));
}

void render_scratch_free(render_scratch *rs)
{
    if (!rs) return;
    geo_free(&rs->geo);
    ras_table_free(&rs->table);
    geo_free(&rs->geo2);
    ras_table_free(&rs->table2);
    band_free(&rs->band);
    mem_free(rs);
}

bool render_levels_ok(const scn_frame *f, const sl_render_options *opt)
{
    sl_view view = opt ? opt->view : SL_VIEW_LIT;
    return f->render.aovs == 0 && !(opt && opt->probe) && view != SL_VIEW_DEPTH &&
           view != SL_VIEW_OVERDRAW;
}

/* The image's colour: the floats, or the levels, hinted to large pages
 * (the bands write it row by row: fewer faults); levels handed over by
 * rows have none, but for a frame made in parts. Returns 0, or -1 (out
 * of memory) with out empty. */
static int frame_image(const scn_frame *f, const render_levels *levels, bool parts, img *out)
{
    const render_settings *r = &f->render;
    if (levels && levels->rows && !parts) {
        /* the bands hold the levels, and hand them over */
        memset(out, 0, sizeof *out);
        out->width = r->width;
        out->height = r->height;
        return 0;
    }
    if (levels) {
        if (img_alloc_levels(out, r->width, r->height, levels->rows ? NULL : levels->buffer,
                             levels->stride))
            return -1;
        if (!out->lent) pages_advise_large(out->levels, out->stride * (size_t)out->height);
        return 0;
    }
    if (img_alloc(out, r->width, r->height, r->aovs)) return -1;
    pages_advise_large(out->rgba, 4 * sizeof *out->rgba * (size_t)out->width * (size_t)out->height);
    return 0;
}

/* render_frame_in in rs. */
static int render_in(const scn_frame *f, const sl_render_options *opt, render_scratch *rs,
                     const render_levels *levels, img *out, sl_stats *stats, sl_error *err)
{
    double t0 = clk_ms();
    frame_ctx fc;
    band_pool pool;
    shade_probe probe;
    int failed = 1;
    bool parts;
    memset(&fc, 0, sizeof fc);
    memset(&pool, 0, sizeof pool);
    fc.geo = &rs->geo;
    fc.table = &rs->table;
    fc.view = opt ? opt->view : SL_VIEW_LIT;
    fc.setup.threads = opt && opt->threads > 1 ? opt->threads : 1;
    pool.kept = &rs->band;
    pool.cancel = opt ? opt->cancel : NULL;
    pool.band_done = opt ? opt->band_done : NULL;
    pool.band_ctx = opt ? opt->band_ctx : NULL;
    fc.levels = levels;
    memset(out, 0, sizeof *out);
    if (levels && !render_levels_ok(f, opt))
        return err_set(err, NULL, 0, 0, NULL, "this frame cannot be made as 8-bit levels");
    if (afford_frame(f, levels, fc.setup.threads, err)) return -1;
    if (opt && opt->probe) {
        if (probe_aim(opt->probe, &f->render, samples_of(&f->render), &probe, err)) return -1;
        fc.probe = &probe;
    }
    frame_plan(&fc, f, out, &parts);
    if (frame_image(f, levels, parts, out)) goto fail;
    if (frame_setup(&fc, parts)) goto fail;
    if (parts) failed = fill_parts(&fc, rs, fc.setup.threads, &pool);
    /* a consumer of rows takes them in order: one band at a time */
    else failed = fill_bands(&fc, levels && levels->rows ? 1 : fc.setup.threads, &pool);
    if (!failed && parts && levels->rows) failed = hand_parts(&fc, &pool);
    if (failed) goto fail;
    mem_free(fc.depth);
    mem_free(fc.filled);
    finish_view(fc.view, out);
    if (fc.probe) probe_report(opt->probe, fc.probe, f, &fc.setup, fc.geo, out);
    if (stats) {
        stats->faces_in = fc.geo->faces_in;
        stats->polygons_drawn = fc.polys;
        stats->spans = pool.spans;
        stats->samples = pool.pixels;
        stats->outside = fc.geo->outside;
        stats->clipped = fc.geo->clipped;
        stats->culled = fc.geo->culled;
        stats->ms = clk_ms() - t0;
        stats->ms_vertices = fc.geo->ms_vertices;
        stats->ms_faces = fc.geo->ms_faces;
        stats->ms_table = fc.ms_table;
        stats->ms_fill = pool.ms;
        stats->ms_write = pool.ms_rows;
    }
    return 0;
fail:
    mem_free(fc.depth);
    mem_free(fc.filled);
    img_free(out);
    if (failed == 2) return err_set(err, NULL, 0, 0, NULL, "cancelled");
    if (failed == 3) return err_set(err, NULL, 0, 0, NULL, "stopped: its rows could not be taken");
    return err_set(err, NULL, 0, 0, NULL, "out of memory rendering a %dx%d frame",
                   f->render.width, f->render.height);
}


/* Renders in rs when there is one, else in a scratch of the frame's own. */
int render_frame_in(const scn_frame *f, const sl_render_options *opt, render_scratch *rs,
                    const render_levels *levels, img *out, sl_stats *stats, sl_error *err)
{
    render_scratch *own = NULL;
    int r;
    if (!rs && !(rs = own = render_scratch_new()))
        return err_set(err, NULL, 0, 0, NULL, "out of memory");
    r = render_in(f, opt, rs, levels, out, stats, err);
    render_scratch_free(own);
    return r;
}

int render_frame(const scn_frame *f, const sl_render_options *opt, img *out,
                 sl_stats *stats, sl_error *err)
{
    return render_frame_in(f, opt, NULL, NULL, out, stats, err);
}
