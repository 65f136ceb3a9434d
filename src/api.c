/* The public API (sl_): thin wrappers over the loader (scene.h), the
 * model (model.h), the frame runner (job.h) and the image writers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "image.h"
#include "job.h"
#include "mem.h"
#include "json.h"
#include "scene.h"

/* A load's own budget, counting what it keeps. */
static void load_begin(mem_scope *sc, const sl_load_options *opt)
{
    mem_scope_begin(sc, opt ? opt->max_memory : 0, opt ? opt->memory_held : 0, 1);
}

/* The handle over a loaded model, or NULL (doc freed, or its failure
 * already in diag when doc is NULL); ends the load's budget sc, saying
 * in the messages added since diag held from entries that the limit
 * was reached, if it was. */
static sl_scene *scene_of(scn_doc *doc, const char *name, mem_scope *sc, sl_diag *diag,
                          size_t from)
{
    sl_scene *s = doc ? mem_malloc(sizeof *s) : NULL;
    sl_error e;
    size_t i;
    if (doc && !s) {
        scn_free(doc);
        err_set(&e, name, 0, 0, NULL, "out of memory");
        err_push(diag, &e);
    }
    if (s) {
        s->doc = doc;
        s->bytes = mem_scope_bytes(sc);
    }
    for (i = from; i < diag->count; i++)
        mem_scope_explain(sc, diag->items[i].message, sizeof diag->items[i].message);
    mem_scope_end(sc);
    return s;
}

sl_scene *sl_scene_load(const char *path, const sl_load_options *opt,
                        sl_diag *diag)
{
    mem_scope sc;
    size_t from = diag->count;
    load_begin(&sc, opt);
    return scene_of(scn_load(path, opt, diag), path, &sc, diag, from);
}

sl_scene *sl_scene_load_string(const char *name, const char *text, size_t len,
                               const char *base_dir, const sl_load_options *opt,
                               sl_diag *diag)
{
    mem_scope sc;
    size_t from = diag->count;
    load_begin(&sc, opt);
    return scene_of(scn_load_text(name, text, len, base_dir, opt, diag), name, &sc, diag,
                    from);
}

size_t sl_scene_memory(const sl_scene *s)
{
    return s->bytes;
}

void sl_scene_free(sl_scene *s)
{
    if (!s) return;
    scn_free(s->doc);
    mem_free(s);
}

size_t sl_scene_job_count(const sl_scene *s)
{
    return scn_job_count(s->doc);
}

int sl_scene_job(const sl_scene *s, size_t i, sl_job_info *info)
{
    return scn_job(s->doc, i, info);
}

const char *sl_scene_dep(const sl_scene *s, size_t i)
{
    return scn_dep(s->doc, i);
}

int sl_scene_paths(const char *path, sl_path_fn fn, void *ctx, sl_error *err)
{
    js_doc d;
    if (js_load(&d, path, err) != 0) return -1;
    js_paths(d.root, fn, ctx);
    js_free(&d);
    return 0;
}

const char *sl_view_name(int i)
{
    static const char *const names[SL_VIEW_COUNT] = {
        "lit", "normal", "depth", "uv", "lod", "overdraw", "edges"};
    return i >= 0 && i < SL_VIEW_COUNT ? names[i] : NULL;
}

const char *sl_shading_name(int i)
{
    return i >= 0 && i < SHADE_COUNT ? scn_shadings[i] : NULL;
}

const char *sl_light_name(int i)
{
    return i >= 0 && i < LIGHT_TYPE_COUNT ? scn_light_types[i] : NULL;
}

int sl_output_path(const char *pattern, int frame, char *buf, size_t size)
{
    const char *run = strchr(pattern, '#');
    size_t n, len = strlen(pattern);
    int w;
    if (!run) {
        if (len + 1 > size) return -1;
        memcpy(buf, pattern, len + 1);
        return 0;
    }
    n = strspn(run, "#");
    w = snprintf(buf, size, "%.*s%0*d%s", (int)(run - pattern), pattern,
                 (int)n, frame, run + n);
    return w < 0 || (size_t)w >= size ? -1 : 0;
}

/* job_render under a memory budget of its own (opt's max_memory, the
 * scene's memory counted in it); a failure's message says what the
 * budget held. */
static int render_budgeted(const sl_scene *s, size_t job, int frame, const sl_render_options *opt,
                           const job_levels *levels, sl_image *out, sl_stats *stats, sl_error *err)
{
    mem_scope sc;
    int rc;
    mem_scope_begin(&sc, opt ? opt->max_memory : 0, s->bytes, 0);
    rc = job_render(s->doc, job, frame, opt, NULL, levels, out, stats, err);
    if (rc != 0 && err) mem_scope_explain(&sc, err->message, sizeof err->message);
    mem_scope_end(&sc);
    return rc;
}

sl_image *sl_render(const sl_scene *s, size_t job, int frame,
                    const sl_render_options *opt, sl_stats *stats,
                    sl_error *err)
{
    sl_image *out = mem_calloc(1, sizeof *out);
    if (!out) {
        err_set(err, NULL, 0, 0, NULL, "out of memory");
    } else if (render_budgeted(s, job, frame, opt, NULL, out, stats, err) != 0) {
        mem_free(out);
        out = NULL;
    }
    return out;
}

/* The size of a pixel of format, 0 for a format that is none. */
static size_t pixel_size(int format)
{
    return format == SL_PIXELS_RGBA8 ? 4 : format == SL_PIXELS_RGBA_FLOAT ? 4 * sizeof(float) : 0;
}

/* Copies the floats of im into the caller's rows as format: as they
 * are, or as the bytes an 8-bit RGBA PNG with im's encoding stores. */
static void copy_pixels(const sl_image *im, int format, unsigned char *pixels, size_t stride)
{
    size_t w = (size_t)im->im.width, y;
    for (y = 0; y < (size_t)im->im.height; y++) {
        const float *src = im->im.rgba + y * w * 4;
        unsigned char *row = pixels + y * stride;
        if (format == SL_PIXELS_RGBA_FLOAT) memcpy(row, src, w * 4 * sizeof *src);
        else img_levels_row(src, (int)w, &im->fmt, row);
    }
}

/* Renders job's frame into the caller's buffer: bytes straight from the
 * bands when the frame allows it, else floats rendered and copied. */
static int render_pixels(const sl_scene *s, size_t job, int frame, const sl_render_options *opt,
                         int format, void *pixels, size_t stride, sl_stats *stats, sl_error *err)
{
    job_levels direct;
    sl_image im;
    int rc;
    memset(&im, 0, sizeof im);
    memset(&direct, 0, sizeof direct);
    direct.any_depth = true;
    direct.to.buffer = pixels;
    direct.to.stride = stride;
    rc = render_budgeted(s, job, frame, opt, format == SL_PIXELS_RGBA8 ? &direct : NULL, &im,
                         stats, err);
    if (rc == 0 && !im.im.levels) copy_pixels(&im, format, pixels, stride);
    img_free(&im.im);
    return rc;
}

/* Checks the buffer against the frame before rendering: a mistake in it
 * costs no render. */
int sl_render_into(const sl_scene *s, size_t job, int frame,
                   const sl_render_options *opt, int format, void *pixels,
                   int width, int height, size_t stride, sl_stats *stats,
                   sl_error *err)
{
    size_t px = pixel_size(format);
    sl_job_info info;
    if (!px) return err_set(err, NULL, 0, 0, NULL, "unknown pixel format %d", format);
    if (scn_job(s->doc, job, &info) != 0)
        return err_set(err, NULL, 0, 0, NULL, "no job %zu", job + 1);
    if (width != info.width || height != info.height)
        return err_set(err, NULL, 0, 0, NULL, "the buffer is %dx%d, the frame %dx%d", width,
                       height, info.width, info.height);
    if (stride < (size_t)width * px)
        return err_set(err, NULL, 0, 0, NULL, "a row of %d pixels needs %zu bytes, not %zu",
                       width, (size_t)width * px, stride);
    if (!pixels) return err_set(err, NULL, 0, 0, NULL, "no buffer to render into");
    return render_pixels(s, job, frame, opt, format, pixels, stride, stats, err);
}

int sl_image_write(const sl_image *im, const char *path, sl_error *err)
{
    return img_write(&im->im, path, &im->fmt, 1, err);
}

int sl_image_encode(const sl_image *im, int format, sl_write_fn write,
                    void *ctx, sl_error *err)
{
    img_sink out;
    if (format != SL_FORMAT_PNG && format != SL_FORMAT_EXR)
        return err_set(err, NULL, 0, 0, NULL, "unknown image format %d", format);
    out.write = write;
    out.ctx = ctx;
    return img_encode(&im->im, format == SL_FORMAT_PNG ? IMG_PNG : IMG_EXR, &im->fmt, 1, &out,
                      "", err);
}

int sl_output_check(const char *path, sl_error *err)
{
    return img_check_path(path, err);
}

int sl_image_width(const sl_image *im) { return im->im.width; }
int sl_image_height(const sl_image *im) { return im->im.height; }
const float *sl_image_pixels(const sl_image *im) { return im->im.rgba; }

void sl_image_free(sl_image *im)
{
    if (!im) return;
    img_free(&im->im);
    mem_free(im);
}
