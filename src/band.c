/* Filling a frame's bands: see band.h. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "band.h"
#include "clock.h"
#include "mem.h"
#include "pool.h"

int band_count(const frame_ctx *fc)
{
    int rows = fc->out_rows * fc->n;
    return (fc->setup.height + rows - 1) / rows;
}

void band_free(band_buf *bb)
{
    mem_free(bb->rgba);
    mem_free(bb->depth);
    mem_free(bb->normal);
    mem_free(bb->row);
    mem_free(bb->lv);
    mem_free(bb->owner);
    mem_free(bb->lo);
    mem_free(bb->hi);
    mem_free(bb->bg);
    ras_work_free(&bb->work);
    memset(bb, 0, sizeof *bb);
}

/* The background of fc's samples: the scene's, or nothing for a view. */
static const float *background(const frame_ctx *fc)
{
    static const float none[4] = {0, 0, 0, 0};
    return fc->view == SL_VIEW_LIT ? fc->f->render.background : none;
}

/* Whether fc's bands are resolved only where spans reached (levels of
 * one sample a pixel): band_buf.clean, lo and hi. */
static bool by_reach(const frame_ctx *fc)
{
    return fc->levels && fc->n == 1;
}

int band_reserve(band_buf *bb, const frame_ctx *fc)
{
    size_t rows = (size_t)fc->out_rows * (size_t)fc->n, count = (size_t)fc->setup.width * rows;
    size_t w = (size_t)fc->out->width, x;
    void *tmp;
    bb->spans = bb->pixels = 0;
    bb->ms = bb->ms_rows = 0;
    bb->clean = false;
    if (ARR_RESERVE(bb->rgba, bb->cap_rgba, 4 * count, tmp) ||
        ARR_RESERVE(bb->owner, bb->cap_owner, count, tmp) ||
        ARR_RESERVE(bb->depth, bb->cap_depth, count, tmp) ||
        ARR_RESERVE(bb->lo, bb->cap_lo, rows, tmp) || ARR_RESERVE(bb->hi, bb->cap_hi, rows, tmp) ||
        (fc->levels && (ARR_RESERVE(bb->row, bb->cap_row, 4 * w, tmp) ||
                        ARR_RESERVE(bb->bg, bb->cap_bg, 4 * w, tmp))) ||
        (fc->levels && fc->levels->rows &&
         ARR_RESERVE(bb->lv, bb->cap_lv, 4 * w * (size_t)fc->out_rows, tmp)))
        return -1;
    if (fc->levels) {
        img_levels_row(background(fc), 1, &fc->levels->fmt, bb->bg);
        for (x = 1; x < w; x++) memcpy(bb->bg + 4 * x, bb->bg, 4);
    }
    return fc->out->normal ? ARR_RESERVE(bb->normal, bb->cap_normal, count, tmp) : 0;
}

/* Clears the first count samples to the background (nothing, for a
 * view), their depth to infinity, held from no polygon. */
static void band_clear(const frame_ctx *fc, band_buf *bb, float *depth, size_t count)
{
    const float *bg = background(fc);
    float r = bg[0], g = bg[1], b = bg[2], a = bg[3], *p = bb->rgba;
    size_t i;
    for (i = 0; i < count; i++, p += 4) {
        p[0] = r;
        p[1] = g;
        p[2] = b;
        p[3] = a;
        depth[i] = INFINITY;
        bb->owner[i] = 0;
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

/* n output pixels dst from n samples src when a pixel is one sample and
 * the image has no AOVs: the box filter of one sample, 0 + v (which is v,
 * but for -0 made +0, as the sum of resolve_pixel makes it), without the
 * loops. */
static void resolve_run(const float *src, size_t n, float *dst)
{
    size_t x;
    for (x = 0; x < n; x++, src += 4, dst += 4) {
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

/* The levels of samples [x0, x1) of band row oy (one a pixel) into
 * those columns of dst, their output row's. */
static void levels_run(const frame_ctx *fc, const band_buf *bb, int oy, size_t x0, size_t x1,
                       unsigned char *dst)
{
    const float *src = bb->rgba + 4 * ((size_t)oy * (size_t)fc->out->width + x0);
    resolve_run(src, x1 - x0, bb->row + 4 * x0);
    img_levels_row(bb->row + 4 * x0, (int)(x1 - x0), &fc->levels->fmt, dst + 4 * x0);
}

/* Makes samples [x0, x1) of band row oy clean again (band_buf.clean): the
 * band's own depth too unless the frame's is written. */
static void clean_run(const frame_ctx *fc, band_buf *bb, int oy, size_t x0, size_t x1)
{
    const float *bg = background(fc);
    size_t i = (size_t)oy * (size_t)fc->out->width + x0, end = i + (x1 - x0);
    for (; i < end; i++) {
        memcpy(bb->rgba + 4 * i, bg, 4 * sizeof *bg);
        bb->owner[i] = 0;
        if (!fc->depth) bb->depth[i] = INFINITY;
    }
}

/* Band row oy (levels of one sample a pixel) into output row y of the
 * band that starts at y0, leaving the row clean: the first fill of its
 * band, the levels of the columns the spans reached and the background's
 * around them; a later one (a frame made in parts), the levels of the
 * samples the part wrote, which hold a polygon. */
static void levels_by_reach(const frame_ctx *fc, band_buf *bb, int oy, int y, int y0)
{
    size_t w = (size_t)fc->out->width, x, x0;
    size_t lo = (size_t)bb->lo[oy], hi = (size_t)bb->hi[oy];
    const uint32_t *own = bb->owner + (size_t)oy * w;
    unsigned char *dst = levels_row(fc, bb, y, y0);
    if (bb->lo[oy] >= bb->hi[oy]) lo = hi = 0;
    if (bb->fresh) {
        memcpy(dst, bb->bg, 4 * lo);
        memcpy(dst + 4 * hi, bb->bg, 4 * (w - hi));
        if (hi > lo) levels_run(fc, bb, oy, lo, hi, dst);
    } else {
        for (x = lo; x < hi;) {
            for (; x < hi && !own[x]; x++) {}
            for (x0 = x; x < hi && own[x]; x++) {}
            if (x > x0) levels_run(fc, bb, oy, x0, x, dst);
        }
    }
    clean_run(fc, bb, oy, lo, hi);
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

/* Resolves band rows y0 .. y1 of bb into the output rows. */
static void resolve_band(const frame_ctx *fc, band_buf *bb, int y0, int y1)
{
    int x, y;
    for (y = y0; y < y1; y++) {
        float *dst = fc->levels ? bb->row : fc->out->rgba + 4 * (size_t)y * (size_t)fc->out->width;
        if (by_reach(fc)) {
            levels_by_reach(fc, bb, y - y0, y, y0);
            continue;
        }
        if (fc->n == 1 && !fc->out->depth && !fc->out->normal)
            resolve_run(bb->rgba + 4 * (size_t)(y - y0) * (size_t)fc->out->width,
                        (size_t)fc->out->width, dst);
        else
            for (x = 0; x < fc->out->width; x++) resolve_pixel(fc, bb, x, y, y - y0, dst);
        if (fc->levels)
            img_levels_row(dst, fc->out->width, &fc->levels->fmt, levels_row(fc, bb, y, y0));
    }
}

/* Readies bb for a band of count samples (depth: where their depth is)
 * resolved by reach: clean (cleared once, then kept so by the resolve),
 * no column reached, and a frame's depth, at the band's first fill,
 * infinite. */
static void start_by_reach(const frame_ctx *fc, band_buf *bb, float *depth, size_t count)
{
    size_t i, rows = (size_t)fc->out_rows * (size_t)fc->n;
    if (!bb->clean) band_clear(fc, bb, bb->depth, rows * (size_t)fc->setup.width);
    bb->clean = true;
    if (fc->depth && bb->fresh)
        for (i = 0; i < count; i++) depth[i] = INFINITY;
    for (i = 0; i < rows; i++) {
        bb->lo[i] = fc->setup.width;
        bb->hi[i] = 0;
    }
}

int band_render(const frame_ctx *fc, const ras_table *t, const shade_surf *surfs, int b,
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
    if (by_reach(fc)) start_by_reach(fc, bb, depth, count);
    else band_clear(fc, bb, depth, count);
    if (fc->filled) fc->filled[b] = 1;
    sb.surfs = surfs;
    sb.env = &fc->env;
    sb.cam = &fc->cam;
    sb.view = fc->view;
    sb.width = fc->setup.width;
    sb.y0 = y0 * fc->n;
    sb.rgba = bb->rgba;
    sb.depth = depth;
    sb.owner = bb->owner;
    sb.lo = by_reach(fc) ? bb->lo : NULL;
    sb.hi = bb->hi;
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

void band_finished(band_pool *p, const band_buf *bb)
{
    if (!p->band_done || !bb->fresh) return;
    pthread_mutex_lock(&p->lock);
    p->bands_done++;
    p->band_done(p->band_ctx, p->bands_done, band_count(p->fc));
    pthread_mutex_unlock(&p->lock);
}

band_buf *band_take_buffers(band_pool *p, band_buf *own)
{
    band_buf *bb;
    pthread_mutex_lock(&p->lock);
    if (p->kept && !p->kept_taken) bb = p->kept;
    else bb = p->spare_taken < p->nspare ? &p->spare[p->spare_taken++] : own;
    p->kept_taken = 1;
    pthread_mutex_unlock(&p->lock);
    return bb;
}

void band_add_totals(band_pool *p, const band_buf *bb)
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
    bb = band_take_buffers(p, &own);
    failed = band_reserve(bb, p->fc) ? 1 : 0;
    while (!failed && (b = pool_take(p)) >= 0)
        if (!(failed = band_render(p->fc, p->fc->table, p->fc->geo->surfs, b, bb)))
            band_finished(p, bb);
    pthread_mutex_lock(&p->lock);
    if (failed) p->failed = failed;
    band_add_totals(p, bb);
    pthread_mutex_unlock(&p->lock);
    band_free(&own);
    return NULL;
}

int band_fill(const frame_ctx *fc, int threads, band_pool *p)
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

int band_table(frame_ctx *fc, const geo_frame *g, ras_table *t)
{
    ras_input in = geo_raster_input(g, &fc->setup, fc->out_rows * fc->n);
    double t0 = clk_ms();
    int failed = ras_table_rebuild(t, &in);
    fc->ms_table += clk_ms() - t0;
    return failed;
}

int band_fill_table(frame_ctx *fc, int threads, band_pool *p)
{
    return band_table(fc, fc->geo, fc->table) ? 1 : band_fill(fc, threads, p);
}

int band_hand_image(frame_ctx *fc, band_pool *p)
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

