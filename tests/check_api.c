/* The public API end to end: output paths, dependencies, and the depth and
 * normal AOVs of an EXR read back through OpenEXRCore. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <errno.h>
#include <sys/stat.h>
#include "image.h"
#include "scanlit.h"
#include "testexr.h"
#include "testpng.h"
#include "testsuite.h"

#define W 64

START_TEST(output_path_pads_the_frame_number)
{
    char buf[64];
    ck_assert_int_eq(sl_output_path("out/f-####.png", 7, buf, sizeof buf), 0);
    ck_assert_str_eq(buf, "out/f-0007.png");
    ck_assert_int_eq(sl_output_path("f-#.exr", 123, buf, sizeof buf), 0);
    ck_assert_str_eq(buf, "f-123.exr");
    ck_assert_int_eq(sl_output_path("still.png", 3, buf, sizeof buf), 0);
    ck_assert_str_eq(buf, "still.png");
    ck_assert_int_eq(sl_output_path("f-####.png", 1, buf, 8), -1);
}
END_TEST

START_TEST(dependencies_are_the_scene_and_its_mesh_files)
{
    sl_diag d;
    sl_scene *s;
    sl_diag_init(&d);
    s = sl_scene_load("tests/scenes/tetra.json", NULL, &d);
    ck_assert_ptr_nonnull(s);
    ck_assert_str_eq(sl_scene_dep(s, 0), "tests/scenes/tetra.json");
    ck_assert_str_eq(sl_scene_dep(s, 1), "tests/scenes/tetra.obj");
    ck_assert_ptr_null(sl_scene_dep(s, 2));
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

START_TEST(depth_and_normal_aovs_hold_known_values)
{
    /* Pixel (c, r) of the 4-unit orthographic view looks at
     * x = (c + 0.5) / 16 - 2. Column 16 (x = -0.97) sees the front square
     * at z = 0: depth 5, normal (0, 0, 1). Column 48 (x = 1.03125) sees
     * the square turned 30 degrees about Y through (1, 0, 0): its normal
     * is (sin 30, 0, cos 30) and its plane 0.5 (x - 1) + cos30 z = 0, so
     * z = -0.5 * 0.03125 / cos30 = -0.018042 and depth 5.018042. Row 2
     * (y = 1.84) is above both squares: depth +inf. */
    sl_diag d;
    sl_error e;
    sl_scene *s;
    sl_image *im;
    exr_context_t x;
    static float z[W * W], nx[W * W], ny[W * W], nz[W * W];
    int mid = 32 * W;
    char tmp[512], path[600];
    sl_diag_init(&d);
    s = sl_scene_load("tests/scenes/aov.json", NULL, &d);
    ck_assert_ptr_nonnull(s);
    im = sl_render(s, 0, 1, NULL, NULL, &e);
    ck_assert_ptr_nonnull(im);
    snprintf(path, sizeof path, "%s/aov.exr", ts_dir("tmp", tmp, sizeof tmp));
    ck_assert_int_eq(sl_image_write(im, path, &e), 0);
    x = tx_open(path);
    tx_channel(x, "Z", EXR_PIXEL_FLOAT, z, 4);
    tx_channel(x, "N.X", EXR_PIXEL_FLOAT, nx, 4);
    tx_channel(x, "N.Y", EXR_PIXEL_FLOAT, ny, 4);
    tx_channel(x, "N.Z", EXR_PIXEL_FLOAT, nz, 4);
    exr_finish(&x);
    ck_assert_float_eq_tol(z[mid + 16], 5.0f, 1e-4f);
    ck_assert_float_eq_tol(nx[mid + 16], 0.0f, 1e-5f);
    ck_assert_float_eq_tol(ny[mid + 16], 0.0f, 1e-5f);
    ck_assert_float_eq_tol(nz[mid + 16], 1.0f, 1e-5f);
    ck_assert_float_eq_tol(z[mid + 48], 5.018042f, 1e-4f);
    ck_assert_float_eq_tol(nx[mid + 48], 0.5f, 1e-5f);
    ck_assert_float_eq_tol(ny[mid + 48], 0.0f, 1e-5f);
    ck_assert_float_eq_tol(nz[mid + 48], 0.8660254f, 1e-5f);
    ck_assert(isinf(z[2 * W + 16]) && z[2 * W + 16] > 0);
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* A scene in memory: its mesh file found from the base directory given
 * (with or without a trailing '/'), its default output named after it,
 * and only the mesh file among its dependencies. */
START_TEST(string_scene_resolves_paths_from_its_base_dir)
{
    static const char text[] =
        "{\"meshes\": {\"t\": {\"file\": \"tetra.obj\"}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [2, 3, 4]}],"
        " \"objects\": [{\"mesh\": \"t\"}]}";
    static const char *const dirs[] = {"tests/scenes", "tests/scenes/"};
    sl_job_info info;
    sl_diag d;
    sl_scene *s;
    int i;
    for (i = 0; i < 2; i++) {
        sl_diag_init(&d);
        s = sl_scene_load_string("memory/held.json", text, sizeof text - 1, dirs[i], NULL, &d);
        ck_assert_ptr_nonnull(s);
        ck_assert_uint_eq(d.count, 0);
        ck_assert_str_eq(sl_scene_dep(s, 0), "tests/scenes/tetra.obj");
        ck_assert_ptr_null(sl_scene_dep(s, 1));
        ck_assert_int_eq(sl_scene_job(s, 0, &info), 0);
        ck_assert_str_eq(info.output, "held.png");
        sl_scene_free(s);
        sl_diag_free(&d);
    }
}
END_TEST

/* Errors in a scene in memory are placed in its text, under its name. */
START_TEST(string_scene_errors_carry_its_name)
{
    static const char text[] = "{\"render\": {\"width\": 0}}";
    sl_diag d;
    sl_diag_init(&d);
    ck_assert_ptr_null(sl_scene_load_string("held", text, sizeof text - 1, NULL, NULL, &d));
    ck_assert_uint_eq(sl_diag_errors(&d), 1);
    ck_assert_str_eq(d.items[0].file, "held");
    ck_assert_int_eq(d.items[0].line, 1);
    ck_assert_int_eq(d.items[0].column, 22);
    sl_diag_free(&d);
}
END_TEST

/* Frame 1 of the scene file at path (the image outlives the scene). */
static sl_image *render_file(const char *path)
{
    sl_diag d;
    sl_error e;
    sl_scene *s;
    sl_image *im;
    sl_diag_init(&d);
    s = sl_scene_load(path, NULL, &d);
    ck_assert_ptr_nonnull(s);
    im = sl_render(s, 0, 1, NULL, NULL, &e);
    ck_assert_ptr_nonnull(im);
    sl_scene_free(s);
    sl_diag_free(&d);
    return im;
}

/* A buffer that sl_image_encode writes into; a write fails (EPIPE) once
 * it would hold more than limit bytes. */
typedef struct sink {
    unsigned char data[1 << 16];
    size_t len, limit;
} sink;

static int put(void *ctx, const void *data, size_t n)
{
    sink *s = ctx;
    if (s->len + n > s->limit) {
        errno = EPIPE;
        return -1;
    }
    memcpy(s->data + s->len, data, n);
    s->len += n;
    return 0;
}

/* Whether the file at path holds exactly the n bytes at data. */
static int file_holds(const char *path, const unsigned char *data, size_t n)
{
    static unsigned char buf[1 << 16];
    FILE *f = fopen(path, "rb");
    size_t got;
    ck_assert_ptr_nonnull(f);
    got = fread(buf, 1, sizeof buf, f);
    fclose(f);
    return got == n && memcmp(buf, data, n) == 0;
}

/* The bytes sent to a writer are those of the file, PNG and OpenEXR. */
START_TEST(encode_sends_what_the_file_holds)
{
    static const char *const names[] = {"enc.png", "enc.exr"};
    static sink s;
    char dir[512], path[600];
    sl_error e;
    sl_image *im = render_file("tests/scenes/small.json");
    int f;
    for (f = SL_FORMAT_PNG; f <= SL_FORMAT_EXR; f++) {
        snprintf(path, sizeof path, "%s/%s", ts_dir("tmp/api", dir, sizeof dir), names[f]);
        ck_assert_int_eq(sl_image_write(im, path, &e), 0);
        s.len = 0;
        s.limit = sizeof s.data;
        ck_assert_int_eq(sl_image_encode(im, f, put, &s, &e), 0);
        ck_assert_msg(file_holds(path, s.data, s.len), "%s differs", names[f]);
    }
    sl_image_free(im);
}
END_TEST

/* A writer that fails stops the encoding, with its reason. */
START_TEST(encode_reports_a_failed_write)
{
    static sink s;
    sl_error e;
    sl_image *im = render_file("tests/scenes/small.json");
    int f;
    for (f = SL_FORMAT_PNG; f <= SL_FORMAT_EXR; f++) {
        s.len = 0;
        s.limit = 100;
        ck_assert_int_eq(sl_image_encode(im, f, put, &s, &e), -1);
        ck_assert_ptr_nonnull(strstr(e.message, strerror(EPIPE)));
    }
    ck_assert_int_eq(sl_image_encode(im, 7, put, &s, &e), -1);
    sl_image_free(im);
}
END_TEST

/* sl_run's done callback: keeps each result by its task's index. */
static void record_result(void *ctx, const sl_task_result *r)
{
    ((sl_task_result *)ctx)[r->index] = *r;
}

/* tasks[0 .. n-1]: frame 1 of s's first job, into out[i], which is
 * removed first. */
static void frame_tasks(sl_scene *s, char (*out)[700], int n, sl_task *tasks)
{
    int i;
    for (i = 0; i < n; i++) {
        remove(out[i]);
        tasks[i].scene = s;
        tasks[i].job = 0;
        tasks[i].frame = 1;
        tasks[i].output = out[i];
    }
}

/* The directory img_create_hook keeps from being made. */
static char refused[600];

static int refuse_dir(const char *path)
{
    if (strcmp(path, refused) != 0) return 0;
    errno = EACCES;
    return -1;
}

/* The second of three frames cannot be written: it alone fails, with
 * the reason, and the others are written. */
START_TEST(run_goes_on_after_a_failed_frame)
{
    char dir[512], out[3][700];
    sl_task tasks[3];
    sl_task_result seen[3];
    sl_run_options opt;
    sl_diag d;
    sl_scene *s;
    struct stat st;
    int i;
    ts_dir("tmp/api/run", dir, sizeof dir);
    snprintf(refused, sizeof refused, "%s/refused", dir);
    sl_diag_init(&d);
    s = sl_scene_load("tests/scenes/small.json", NULL, &d);
    ck_assert_ptr_nonnull(s);
    for (i = 0; i < 3; i++)
        snprintf(out[i], sizeof out[i], "%s/%s%d.png", dir, i == 1 ? "refused/" : "", i);
    frame_tasks(s, out, 3, tasks);
    memset(&opt, 0, sizeof opt);
    opt.threads = 1;
    opt.done = record_result;
    opt.ctx = seen;
    img_create_hook = refuse_dir;
    ck_assert_int_eq(sl_run(tasks, 3, &opt), 1);
    img_create_hook = NULL;
    ck_assert(!seen[0].failed && seen[1].failed && !seen[2].failed);
    ck_assert_ptr_nonnull(strstr(seen[1].error.message, strerror(EACCES)));
    ck_assert_int_eq(stat(out[0], &st), 0);
    ck_assert_int_eq(stat(out[2], &st), 0);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* The number of temporary image files (".NAME.tmp-...") in dir. */
static int temporaries_in(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d))) n += e->d_name[0] == '.' && strstr(e->d_name, ".tmp-") != NULL;
    closedir(d);
    return n;
}

/* img_sync_hook: the flush of frame 1's temporary file fails. */
static int fail_frame_1_flush(const char *path)
{
    if (!strstr(path, "/.1.png.tmp")) return 0;
    errno = EIO;
    return -1;
}

/* Frames rendered side by side stream their files, and a thread of the
 * run's own flushes and renames them while the next are rendered: four
 * frames on two threads, the second of which cannot be flushed. It alone
 * fails, with the reason, nothing of it is left, and every task is
 * reported once. */
START_TEST(run_commits_streamed_frames_and_reports_a_failed_flush)
{
    char dir[512], out[4][700];
    sl_task tasks[4];
    sl_task_result seen[4];
    sl_run_options opt;
    sl_diag d;
    sl_scene *s;
    struct stat st;
    int i;
    ts_dir("tmp/api/commit", dir, sizeof dir);
    sl_diag_init(&d);
    s = sl_scene_load("tests/scenes/small.json", NULL, &d);
    ck_assert_ptr_nonnull(s);
    for (i = 0; i < 4; i++) snprintf(out[i], sizeof out[i], "%s/%d.png", dir, i);
    frame_tasks(s, out, 4, tasks);
    memset(seen, 0, sizeof seen);
    for (i = 0; i < 4; i++) seen[i].index = 99;
    memset(&opt, 0, sizeof opt);
    opt.threads = 2;
    opt.done = record_result;
    opt.ctx = seen;
    img_sync_hook = fail_frame_1_flush;
    ck_assert_int_eq(sl_run(tasks, 4, &opt), 1);
    img_sync_hook = NULL;
    for (i = 0; i < 4; i++) ck_assert_uint_eq(seen[i].index, (size_t)i);
    ck_assert(!seen[0].failed && seen[1].failed && !seen[2].failed && !seen[3].failed);
    ck_assert_msg(strstr(seen[1].error.message, "cannot flush") &&
                      strstr(seen[1].error.message, strerror(EIO)),
                  "%s", seen[1].error.message);
    ck_assert_int_ne(stat(out[1], &st), 0);
    for (i = 0; i < 4; i++)
        if (i != 1) ck_assert_int_eq(stat(out[i], &st), 0);
    ck_assert_int_eq(temporaries_in(dir), 0);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* A sphere of radius 2 at (10, 0, 0), emissive white on black, far to
 * the side of the default camera, as a 64 x 48 image through camera.fit
 * with the camera of the given type. */
static sl_image *render_fitted(const char *type)
{
    char dir[512], path[600], text[1024];
    FILE *f;
    snprintf(path, sizeof path, "%s/fit-%s.json", ts_dir("tmp/api", dir, sizeof dir), type);
    snprintf(text, sizeof text,
             "{\"render\": {\"width\": 64, \"height\": 48},"
             " \"camera\": {\"type\": \"%s\", \"fit\": true},"
             " \"objects\": [{\"mesh\": {\"primitive\": \"sphere\", \"radius\": 2},"
             " \"material\": {\"diffuse\": 0, \"emission\": 1},"
             " \"translate\": [10, 0, 0]}]}", type);
    f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return render_file(path);
}

/* Every pixel of the image's border is the background, the centre is
 * the sphere, and the rows and columns it covers are centred to a pixel
 * and span most of the height: framed, not merely visible. */
static void assert_framed(sl_image *im)
{
    const float *px = sl_image_pixels(im);
    int w = sl_image_width(im), h = sl_image_height(im), x, y;
    int x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            float v = px[4 * (y * w + x)];
            if (x == 0 || y == 0 || x == w - 1 || y == h - 1)
                ck_assert_msg(v == 0.0f, "pixel (%d, %d) on the border is drawn", x, y);
            if (v > 0.5f) {
                if (x < x0) x0 = x;
                if (x > x1) x1 = x;
                if (y < y0) y0 = y;
                if (y > y1) y1 = y;
            }
        }
    ck_assert_float_eq(px[4 * (h / 2 * w + w / 2)], 1.0f);
    ck_assert_int_le(abs(x0 + x1 - (w - 1)), 1);
    ck_assert_int_le(abs(y0 + y1 - (h - 1)), 1);
    ck_assert_int_ge(y1 - y0 + 1, h * 8 / 10);
    sl_image_free(im);
}

START_TEST(fit_frames_an_object_off_to_the_side)
{
    assert_framed(render_fitted("perspective"));
}
END_TEST

START_TEST(fit_frames_it_with_an_orthographic_camera_too)
{
    assert_framed(render_fitted("orthographic"));
}
END_TEST

/* What band_done saw: its calls, the last done and total. */
typedef struct bands_seen {
    int calls, last, total, in_order;
} bands_seen;

static void count_band(void *ctx, int done, int total)
{
    bands_seen *b = ctx;
    b->in_order &= done == b->last + 1 && (b->total == 0 || total == b->total);
    b->calls++;
    b->last = done;
    b->total = total;
}

/* A long frame says how far it is: band_done counts every band once, in
 * order, up to their number, on one thread or three. */
START_TEST(band_done_reports_every_band_of_a_frame)
{
    const char *sets[] = {"render.width=64", "render.height=256"};
    sl_load_options lo;
    sl_render_options ro;
    sl_diag d;
    sl_error e;
    sl_scene *s;
    int threads;
    memset(&lo, 0, sizeof lo);
    lo.sets = sets;
    lo.nsets = 2;
    sl_diag_init(&d);
    s = sl_scene_load("tests/scenes/small.json", &lo, &d);
    ck_assert_ptr_nonnull(s);
    for (threads = 1; threads <= 3; threads += 2) {
        bands_seen b = {0, 0, 0, 1};
        sl_image *im;
        memset(&ro, 0, sizeof ro);
        ro.threads = threads;
        ro.band_done = count_band;
        ro.band_ctx = &b;
        im = sl_render(s, 0, 1, &ro, NULL, &e);
        ck_assert_ptr_nonnull(im);
        ck_assert(b.in_order);
        ck_assert_int_ge(b.calls, 2);
        ck_assert_int_eq(b.calls, b.total);
        ck_assert_int_eq(b.last, b.total);
        sl_image_free(im);
    }
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* A 5x3 frame, partly covered, with alpha written. */
static const char small_scene[] =
    "{\"render\": {\"width\": 5, \"height\": 3, \"alpha\": true, \"samples\": 2,"
    "            \"background\": [0, 0, 0, 0]},"
    " \"camera\": {\"position\": [0, 0, 4], \"target\": [0, 0, 0], \"fov\": 30},"
    " \"lights\": [{\"type\": \"point\", \"position\": [2, 3, 4]}],"
    " \"objects\": [{\"mesh\": {\"primitive\": \"sphere\", \"radius\": 1}}]}";

static sl_scene *load_small(void)
{
    return ts_scene("small.json", small_scene);
}

/* RGBA8 rows, 3 bytes of padding after each left as they were, hold the
 * samples of the PNG the same frame writes: lit, where the bands make the
 * bytes, and in the depth view, whose floats are finished first. */
START_TEST(render_into_rgba8_holds_the_png_s_samples)
{
    enum { STRIDE = 5 * 4 + 3 };
    static const sl_view views[2] = {SL_VIEW_LIT, SL_VIEW_DEPTH};
    unsigned char px[3 * STRIDE];
    sl_scene *s = load_small();
    sl_image *im;
    sl_error e;
    tp_image png;
    char tmp[512], path[600];
    int x, y, c, k, covered = 0;
    for (k = 0; k < 2; k++) {
        sl_render_options opt = {.view = views[k]};
        memset(px, 0xab, sizeof px);
        ck_assert_int_eq(sl_render_into(s, 0, 1, &opt, SL_PIXELS_RGBA8, px, 5, 3, STRIDE, NULL,
                                        &e), 0);
        im = sl_render(s, 0, 1, &opt, NULL, &e);
        ck_assert_ptr_nonnull(im);
        snprintf(path, sizeof path, "%s/into.png", ts_dir("tmp", tmp, sizeof tmp));
        ck_assert_int_eq(sl_image_write(im, path, &e), 0);
        ck_assert_int_eq(tp_read(path, &png), 0);
        ck_assert_int_eq(png.channels, 4);
        for (y = 0; y < 3; y++) {
            for (x = 0; x < 5; x++)
                for (c = 0; c < 4; c++)
                    ck_assert_uint_eq(px[y * STRIDE + x * 4 + c], png.data[(y * 5 + x) * 4 + c]);
            for (c = 0; c < 3; c++) ck_assert_uint_eq(px[y * STRIDE + 20 + c], 0xab);
        }
        for (x = 0; x < 15; x++) covered += png.data[x * 4 + 3] > 0;
        ck_assert_int_gt(covered, 0);
        tp_free(&png);
        sl_image_free(im);
    }
    sl_scene_free(s);
}
END_TEST

START_TEST(render_into_floats_are_the_image_s_pixels)
{
    float px[3 * 6 * 4];
    sl_scene *s = load_small();
    sl_image *im = NULL;
    sl_error e;
    int y, x;
    ck_assert_int_eq(sl_render_into(s, 0, 1, NULL, SL_PIXELS_RGBA_FLOAT, px, 5, 3,
                                    6 * 4 * sizeof(float), NULL, &e), 0);
    im = sl_render(s, 0, 1, NULL, NULL, &e);
    ck_assert_ptr_nonnull(im);
    for (y = 0; y < 3; y++)
        for (x = 0; x < 20; x++) ck_assert(px[y * 24 + x] == sl_image_pixels(im)[y * 20 + x]);
    sl_image_free(im);
    sl_scene_free(s);
}
END_TEST

/* A buffer of the wrong size, a short stride or an unknown format fails
 * before anything is rendered, and says what is wrong. */
START_TEST(render_into_refuses_a_buffer_that_does_not_fit)
{
    unsigned char px[64 * 4];
    sl_scene *s = load_small();
    sl_error e;
    ck_assert_int_eq(sl_render_into(s, 0, 1, NULL, SL_PIXELS_RGBA8, px, 4, 3, 64, NULL, &e), -1);
    ck_assert_str_eq(e.message, "the buffer is 4x3, the frame 5x3");
    ck_assert_int_eq(sl_render_into(s, 0, 1, NULL, SL_PIXELS_RGBA8, px, 5, 3, 19, NULL, &e), -1);
    ck_assert_str_eq(e.message, "a row of 5 pixels needs 20 bytes, not 19");
    ck_assert_int_eq(sl_render_into(s, 0, 1, NULL, 7, px, 5, 3, 64, NULL, &e), -1);
    ck_assert_str_eq(e.message, "unknown pixel format 7");
    ck_assert_int_eq(sl_render_into(s, 1, 1, NULL, SL_PIXELS_RGBA8, px, 5, 3, 64, NULL, &e), -1);
    ck_assert_str_eq(e.message, "no job 2");
    sl_scene_free(s);
}
END_TEST

START_TEST(job_info_gives_the_frame_size)
{
    sl_scene *s = load_small();
    sl_job_info info;
    ck_assert_int_eq(sl_scene_job(s, 0, &info), 0);
    ck_assert_int_eq(info.width, 5);
    ck_assert_int_eq(info.height, 3);
    sl_scene_free(s);
}
END_TEST

/* Collects sl_scene_paths' paths, one a line. */
static void add_path(void *ctx, const char *path)
{
    strcat(ctx, path);
    strcat(ctx, "\n");
}

/* Keys joined by '.', named objects of an array by name, others by
 * index, vectors as one value, in the file's order. */
START_TEST(scene_paths_name_every_value_as_overrides_do)
{
    static const char text[] =
        "// comment\n"
        "{\"camera\": {\"fov\": 30, \"position\": [0, 0, 4]},\n"
        " \"lights\": [{\"type\": \"point\"}],\n"
        " \"objects\": [{\"name\": \"ball\", \"mesh\": \"m\"}]}\n";
    char tmp[512], path[600], got[1024] = "";
    sl_error e;
    snprintf(path, sizeof path, "%s/paths.json", ts_dir("tmp", tmp, sizeof tmp));
    ck_assert_int_eq(tp_write(path, text), 0);
    ck_assert_int_eq(sl_scene_paths(path, add_path, got, &e), 0);
    ck_assert_str_eq(got, "camera\ncamera.fov\ncamera.position\nlights\nlights.0\n"
                          "lights.0.type\nobjects\nobjects.ball\nobjects.ball.name\n"
                          "objects.ball.mesh\n");
    ck_assert_int_eq(tp_write(path, "{\"camera\": "), 0);
    ck_assert_int_eq(sl_scene_paths(path, add_path, got, &e), -1);
    ck_assert_str_eq(e.file, path);
}
END_TEST

/* Zeroed, NULL or set: the request reads back as asked. */
START_TEST(cancel_reads_back_its_reason)
{
    sl_cancel c = {0};
    ck_assert_int_eq(sl_cancel_reason(&c), 0);
    sl_cancel_request(&c, 15);
    ck_assert_int_eq(sl_cancel_reason(&c), 15);
    sl_cancel_request(&c, 0);
    ck_assert_int_eq(sl_cancel_reason(&c), 1);
    sl_cancel_clear(&c);
    ck_assert_int_eq(sl_cancel_reason(&c), 0);
}
END_TEST

/* NULL options: every CPU, no resume, no callback. */
START_TEST(run_takes_null_options)
{
    sl_scene *s = load_small();
    char tmp[512], path[600];
    sl_task t;
    struct stat st;
    snprintf(path, sizeof path, "%s/null-options.png", ts_dir("tmp", tmp, sizeof tmp));
    remove(path);
    t.scene = s;
    t.job = 0;
    t.frame = 1;
    t.output = path;
    ck_assert_int_eq(sl_run(&t, 1, NULL), 0);
    ck_assert_int_eq(stat(path, &st), 0);
    sl_scene_free(s);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("api");
    ts_add(s, "output_path", output_path_pads_the_frame_number, 0);
    ts_add(s, "deps", dependencies_are_the_scene_and_its_mesh_files, 0);
    ts_add(s, "aovs", depth_and_normal_aovs_hold_known_values, 0);
    ts_add(s, "string_scene", string_scene_resolves_paths_from_its_base_dir, 0);
    ts_add(s, "string_scene_errors", string_scene_errors_carry_its_name, 0);
    ts_add(s, "run_goes_on", run_goes_on_after_a_failed_frame, 0);
    ts_add(s, "run_commits", run_commits_streamed_frames_and_reports_a_failed_flush, 0);
    ts_add(s, "encode", encode_sends_what_the_file_holds, 0);
    ts_add(s, "encode_fails", encode_reports_a_failed_write, 0);
    ts_add(s, "fit", fit_frames_an_object_off_to_the_side, 0);
    ts_add(s, "fit_orthographic", fit_frames_it_with_an_orthographic_camera_too, 0);
    ts_add(s, "band_done", band_done_reports_every_band_of_a_frame, 0);
    ts_add(s, "render_into_rgba8", render_into_rgba8_holds_the_png_s_samples, 0);
    ts_add(s, "render_into_float", render_into_floats_are_the_image_s_pixels, 0);
    ts_add(s, "render_into_bad_buffer", render_into_refuses_a_buffer_that_does_not_fit, 0);
    ts_add(s, "job_size", job_info_gives_the_frame_size, 0);
    ts_add(s, "scene_paths", scene_paths_name_every_value_as_overrides_do, 0);
    ts_add(s, "cancel_reason", cancel_reads_back_its_reason, 0);
    ts_add(s, "run_null_options", run_takes_null_options, 0);
    return ts_run(s);
}
