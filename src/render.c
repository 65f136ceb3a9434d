/* One frame: set up the camera, lights and geometry, then fill the image
 * band by band (band.h): the frame's polygons at once, or, for a large
 * frame (in_parts), a part at a time (parts.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "band.h"
#include "camera.h"
#include "clock.h"
#include "error.h"
#include "geometry.h"
#include "lim.h"
#include "mem.h"
#include "pages.h"
#include "parts.h"
#include "probe.h"
#include "raster.h"
#include "render.h"

/* A frame of one sample a pixel made as 8-bit levels, of more than a
 * part's faces, is made in parts when its polygons at once would take
 * more memory than the frame-wide depth buffer that parts need and it
 * has threads: the parts after the first are made while the bands fill,
 * not before (and less memory is alive). On one thread that gains
 * nothing and costs a pass over the bands a part reaches, so there parts
 * are only for memory: polygons at once of more than PART_GAIN times the
 * depth buffer and more than PART_MIN bytes. */
enum { PART_GAIN = 4 };
#define PART_MIN (32.0 * 1024 * 1024)

struct render_scratch {
    geo_frame geo[PARTS_SLOTS];  /* the frame's; the slots of its parts */
    ras_table table[PARTS_SLOTS];
    band_buf band;  /* the calling thread's, when it fills bands */
    double parts_min; /* render_scratch_parts_min */
};

/* Samples per pixel along each axis. */
static int samples_of(const render_settings *r)
{
    return r->samples < 1 ? 1 : r->samples > LIM_SAMPLES_MAX ? LIM_SAMPLES_MAX : r->samples;
}

/* Whether fc's frame is made in parts (PART_GAIN); on one thread only
 * with more than min bytes of polygons at once. */
static bool in_parts(const frame_ctx *fc, double min)
{
    size_t faces;
    double whole = geo_whole_bytes(fc->f, &fc->setup, &faces);
    double depth = sizeof(float) * (double)fc->setup.width * fc->setup.height;
    if (!fc->levels || fc->n != 1 || fc->view != SL_VIEW_LIT || faces <= PARTS_FACES) return false;
    if (fc->setup.threads > 1 && whole > depth) return true;
    return whole > min && whole > PART_GAIN * depth;
}

/* Camera, lights and geometry setup of frame f for the image out, and
 * whether it is made in parts (*parts: in_parts, at least min bytes of
 * polygons at once). The probe, when there is one, needs every
 * polygon's origin and Gouraud's normal, which only adds attributes: no
 * pixel changes. */
static void frame_plan(frame_ctx *fc, const scn_frame *f, img *out, double min, bool *parts)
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
    *parts = in_parts(fc, min);
}

/* The geometry and edge table of fc's frame for an image already
 * allocated: whole, or, in parts, the frame's depth and filled marks
 * with the first part still to be made. Returns 0, or -1 (out of
 * memory). */
static int frame_setup(frame_ctx *fc, bool parts)
{
    size_t samples = (size_t)fc->setup.width * (size_t)fc->setup.height;
    if (parts) {
        fc->depth = mem_malloc(samples * sizeof *fc->depth);
        fc->filled = mem_calloc((size_t)band_count(fc), 1);
        if (!fc->depth || !fc->filled) return -1;
        pages_advise_large(fc->depth, samples * sizeof *fc->depth);
        return 0;
    }
    if (geo_rebuild(fc->geo, fc->f, &fc->setup)) return -1;
    fc->polys = (long long)fc->geo->npolys;
    fc->parts = 1;
    return band_table(fc, fc->geo, fc->table);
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
 * each of threads, a band of sample rows (the planes, the depth and the
 * polygon each sample holds). Returns 0, or -1 with err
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
    double band = (double)r->width * n * (BAND_SAMPLES + n) * (planes + 2);
    return mem_afford((image + threads * band) * sizeof(float), err, NULL,
                      "the frame buffer of %dx%d at %gx%g samples", r->width, r->height, n, n);
}

render_scratch *render_scratch_new(void)
{
    render_scratch *rs = mem_calloc(1, sizeof(render_scratch));
    if (rs) rs->parts_min = PART_MIN;
    return rs;
}

void render_scratch_parts_min(render_scratch *rs, double bytes)
{
    rs->parts_min = bytes;
}

void render_scratch_free(render_scratch *rs)
{
    int k;
    if (!rs) return;
    for (k = 0; k < PARTS_SLOTS; k++) {
        geo_free(&rs->geo[k]);
        ras_table_free(&rs->table[k]);
    }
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

/* Fills fc's frame, set up (frame_setup), with the geometry in rs: whole
 * or in parts. Returns as band_fill. */
static int fill_frame(frame_ctx *fc, render_scratch *rs, bool parts, band_pool *pool)
{
    const render_levels *levels = fc->levels;
    int failed;
    if (!parts)
        /* a consumer of rows takes them in order: one band at a time */
        return band_fill(fc, levels && levels->rows ? 1 : fc->setup.threads, pool);
    failed = parts_fill(fc, rs->geo, rs->table, fc->setup.threads, pool);
    return !failed && levels->rows ? band_hand_image(fc, pool) : failed;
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
    fc.geo = &rs->geo[0];
    fc.table = &rs->table[0];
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
    frame_plan(&fc, f, out, rs->parts_min, &parts);
    if (frame_image(f, levels, parts, out)) goto fail;
    if (frame_setup(&fc, parts)) goto fail;
    if ((failed = fill_frame(&fc, rs, parts, &pool))) goto fail;
    mem_free(fc.depth);
    mem_free(fc.filled);
    finish_view(fc.view, out);
    if (fc.probe) probe_report(opt->probe, fc.probe, f, &fc.setup, fc.geo, out);
    if (stats) {
        stats->faces_in = fc.geo->faces_in;
        stats->polygons_drawn = fc.polys;
        stats->parts = fc.parts;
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
