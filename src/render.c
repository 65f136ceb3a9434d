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

/* One band filler's buffers; a thread would own one. */
typedef struct band_buf {
    float *rgba, *depth;
    vec3 *normal;           /* NULL: the normal AOV is not made */
    float *row;             /* an output row, for levels */
    unsigned char *lv;      /* the band's levels, when rows takes them */
    size_t cap_rgba, cap_depth, cap_normal, cap_row, cap_lv;
    ras_work work;
    long long spans, pixels;
    double ms;              /* spent in its bands */
    double ms_rows;         /* in rows, the levels' consumer, apart */
} band_buf;

struct render_scratch {
    geo_frame geo;
    ras_table table;
    band_buf band;  /* the calling thread's, when it fills bands */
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
    size_t count = (size_t)fc->setup.width * (size_t)fc->table->in.band_rows;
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
 * view) at infinite depth. */
static void band_clear(const frame_ctx *fc, band_buf *bb, size_t count)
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
        bb->depth[i] = INFINITY;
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
 * the image's, or the band's own when they go to a consumer. */
static unsigned char *levels_row(const frame_ctx *fc, const band_buf *bb, int y, int y0)
{
    if (fc->levels->rows) return bb->lv + (size_t)(y - y0) * 4 * (size_t)fc->out->width;
    return fc->out->levels + (size_t)y * fc->out->stride;
}

/* Hands the band's levels, rows y0 .. y1, to the consumer; the time it
 * takes is counted apart. Returns 0, or 3 (it stopped the frame). */
static int hand_rows(const frame_ctx *fc, band_buf *bb, int y0, int y1)
{
    const render_levels *lv = fc->levels;
    double t0 = clk_ms();
    int stop = lv->rows(lv->rows_ctx, &lv->fmt, fc->out->width, fc->out->height, y0, y1 - y0,
                        bb->lv, 4 * (size_t)fc->out->width);
    bb->ms_rows += clk_ms() - t0;
    return stop ? 3 : 0;
}

/* Renders band b: clears bb, fills it with every span of the band and
 * resolves it into the band's output rows. Reads only fc. Returns 0, 1
 * (out of memory) or 3 (the consumer of levels stopped the frame). */
static int render_band(const frame_ctx *fc, int b, band_buf *bb)
{
    int y0 = b * fc->out_rows, y1 = y0 + fc->out_rows, x, y;
    double t0 = clk_ms();
    shade_band sb;
    if (y1 > fc->out->height) y1 = fc->out->height;
    band_clear(fc, bb, (size_t)(y1 - y0) * (size_t)fc->n * (size_t)fc->setup.width);
    sb.surfs = fc->geo->surfs;
    sb.env = &fc->env;
    sb.cam = &fc->cam;
    sb.view = fc->view;
    sb.width = fc->setup.width;
    sb.y0 = y0 * fc->n;
    sb.rgba = bb->rgba;
    sb.depth = bb->depth;
    sb.normal = fc->out->normal ? bb->normal : NULL;
    sb.probe = fc->probe && fc->probe->y >= sb.y0 && fc->probe->y < y1 * fc->n ? fc->probe : NULL;
    sb.spans = sb.pixels = 0;
    if (ras_band(fc->table, b, &bb->work, shade_span, &sb)) return 1;
    for (y = y0; y < y1; y++) {
        float *dst = fc->levels ? bb->row : fc->out->rgba + 4 * (size_t)y * (size_t)fc->out->width;
        if (fc->n == 1 && !fc->out->depth && !fc->out->normal)
            resolve_row_1(fc, bb, y - y0, dst);
        else
            for (x = 0; x < fc->out->width; x++) resolve_pixel(fc, bb, x, y, y - y0, dst);
        if (fc->levels)
            img_levels_row(dst, fc->out->width, &fc->levels->fmt, levels_row(fc, bb, y, y0));
    }
    bb->spans += sb.spans;
    bb->pixels += sb.pixels;
    bb->ms += clk_ms() - t0;
    return fc->levels && fc->levels->rows ? hand_rows(fc, bb, y0, y1) : 0;
}

/* Samples per pixel along each axis. */
static int samples_of(const render_settings *r)
{
    return r->samples < 1 ? 1 : r->samples > LIM_SAMPLES_MAX ? LIM_SAMPLES_MAX : r->samples;
}

/* Camera, lights, geometry and edge table of frame f for an image out
 * already allocated. The probe, when there is one, needs every polygon's
 * origin and Gouraud's normal, which only adds attributes: no pixel
 * changes. Returns 0, or -1 (out of memory). */
static int frame_setup(frame_ctx *fc, const scn_frame *f, img *out)
{
    const render_settings *r = &f->render;
    ras_input in;
    double t0;
    int failed;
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
    if (geo_rebuild(fc->geo, f, &fc->setup)) return -1;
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

/* Counts a band filled and tells the caller, one call at a time. */
static void band_finished(band_pool *p)
{
    if (!p->band_done) return;
    pthread_mutex_lock(&p->lock);
    p->bands_done++;
    p->band_done(p->band_ctx, p->bands_done, p->fc->table->nbands);
    pthread_mutex_unlock(&p->lock);
}

/* A band filler: the kept buffers when it is the first to ask, else its
 * own; bands from the pool until none is left. */
static void *band_worker(void *arg)
{
    band_pool *p = arg;
    band_buf own, *bb;
    int b, failed;
    memset(&own, 0, sizeof own);
    pthread_mutex_lock(&p->lock);
    bb = p->kept ? p->kept : &own;
    p->kept = NULL;
    pthread_mutex_unlock(&p->lock);
    failed = band_reserve(bb, p->fc) ? 1 : 0;
    while (!failed && (b = pool_take(p)) >= 0)
        if (!(failed = render_band(p->fc, b, bb))) band_finished(p);
    pthread_mutex_lock(&p->lock);
    if (failed) p->failed = failed;
    p->spans += bb->spans;
    p->pixels += bb->pixels;
    p->ms += bb->ms;
    p->ms_rows += bb->ms_rows;
    pthread_mutex_unlock(&p->lock);
    band_free(&own);
    return NULL;
}

/* Fills every band on up to threads threads, the calling one among them.
 * Returns 0, 1 (out of memory), 2 (cancelled) or 3 (stopped by rows). */
static int fill_bands(const frame_ctx *fc, int threads, band_pool *p)
{
    if (threads > fc->table->nbands) threads = fc->table->nbands;
    if (pthread_mutex_init(&p->lock, NULL)) return 1;
    p->fc = fc;
    pool_run(threads, band_worker, p);
    pthread_mutex_destroy(&p->lock);
    return p->failed;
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
 * (the bands write it row by row: fewer faults). Returns 0, or -1 (out of
 * memory) with out empty. */
static int frame_image(const scn_frame *f, const render_levels *levels, img *out)
{
    const render_settings *r = &f->render;
    if (levels && levels->rows) {
        /* the bands hold the levels, and hand them over */
        memset(out, 0, sizeof *out);
        out->width = r->width;
        out->height = r->height;
        return 0;
    }
    if (levels) {
        if (img_alloc_levels(out, r->width, r->height, levels->buffer, levels->stride)) return -1;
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
    if (frame_image(f, levels, out)) goto fail;
    if (opt && opt->probe) {
        if (probe_aim(opt->probe, &f->render, samples_of(&f->render), &probe, err)) {
            img_free(out);
            return -1;
        }
        fc.probe = &probe;
    }
    if (frame_setup(&fc, f, out)) goto fail;
    /* a consumer of rows takes them in order: one band at a time */
    if ((failed = fill_bands(&fc, levels && levels->rows ? 1 : fc.setup.threads, &pool)))
        goto fail;
    finish_view(fc.view, out);
    if (fc.probe) probe_report(opt->probe, fc.probe, f, &fc.setup, fc.geo, out);
    if (stats) {
        stats->faces_in = fc.geo->faces_in;
        stats->polygons_drawn = (long long)fc.geo->npolys;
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
