/* Memory budgets: max_memory of the load, render and run options, and
 * --max-memory, refuse what needs more with an error that names it. */
#include <check.h>
#include <stdio.h>
#include <string.h>
#include "mem.h"
#include "pool.h"
#include "scanlit.h"
#include "testpng.h"
#include "testsuite.h"

#define MiB (1024 * 1024)

static char err[16384];

static sl_scene *load(const char *path, size_t max_memory, size_t held, sl_diag *d)
{
    sl_load_options opt;
    memset(&opt, 0, sizeof opt);
    opt.max_memory = max_memory;
    opt.memory_held = held;
    sl_diag_init(d);
    return sl_scene_load(path, &opt, d);
}

/* The first error of d, or "". */
static const char *first_error(const sl_diag *d)
{
    size_t i;
    for (i = 0; i < d->count; i++)
        if (d->items[i].severity == SL_ERROR) return d->items[i].message;
    return "";
}

START_TEST(a_scene_counts_what_its_load_kept)
{
    sl_diag d;
    sl_scene *s = load("scenes/textured.json", 0, 0, &d);
    ck_assert_ptr_nonnull(s);
    /* the 512 x 256 PNG texture's chain alone is most of 1 MiB: level 0's
     * 8-bit codes and the float levels above it */
    ck_assert_uint_gt(sl_scene_memory(s), 3 * MiB / 4);
    ck_assert_uint_lt(sl_scene_memory(s), 8 * MiB);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* A texture that cannot be loaded fails the frames that need it: the
 * scene is there, with the error. */
START_TEST(a_texture_past_the_load_limit_is_named)
{
    sl_diag d;
    sl_scene *s = load("scenes/textured.json", 1 * MiB, 0, &d);
    sl_scene_free(s);
    ck_assert_msg(strstr(first_error(&d), "the texture of 512 x 256 texels with its mip levels "
                                          "needs 3 MiB, more than the memory limit of 1 MiB "
                                          "allows"),
                  "%s", first_error(&d));
    sl_diag_free(&d);
}
END_TEST

START_TEST(memory_held_counts_against_the_load_limit)
{
    sl_diag d;
    sl_scene *s = load("scenes/textured.json", 64 * MiB, 63 * MiB, &d);
    sl_scene_free(s);
    ck_assert_msg(strstr(first_error(&d), "with 63 MiB of it in use"), "%s", first_error(&d));
    sl_diag_free(&d);
}
END_TEST

START_TEST(a_small_load_limit_is_out_of_memory_saying_so)
{
    sl_diag d;
    sl_scene *s = load("scenes/shading.json", 200, 0, &d);
    ck_assert_ptr_null(s);
    ck_assert_msg(strstr(first_error(&d), "out of memory (the memory limit of 200 bytes was "
                                          "reached)"),
                  "%s", first_error(&d));
    sl_diag_free(&d);
}
END_TEST

START_TEST(a_frame_past_the_render_limit_is_named_with_its_size)
{
    sl_render_options ro;
    sl_diag d;
    sl_error e;
    sl_scene *s = load("scenes/shading.json", 0, 0, &d);
    ck_assert_ptr_nonnull(s);
    memset(&ro, 0, sizeof ro);
    ro.max_memory = 2 * MiB;
    ck_assert_ptr_null(sl_render(s, 0, 1, &ro, NULL, &e));
    ck_assert_msg(strstr(e.message, "the frame buffer of 960x360 at 1x1 samples needs "),
                  "%s", e.message);
    ck_assert_msg(strstr(e.message, "more than the memory limit of 2 MiB allows"), "%s",
                  e.message);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

START_TEST(a_frame_within_the_render_limit_renders)
{
    sl_render_options ro;
    sl_diag d;
    sl_error e;
    sl_image *im;
    sl_scene *s = load("scenes/shading.json", 0, 0, &d);
    ck_assert_ptr_nonnull(s);
    memset(&ro, 0, sizeof ro);
    ro.threads = 2;
    ro.max_memory = 64 * MiB;
    im = sl_render(s, 0, 1, &ro, NULL, &e);
    ck_assert_msg(im != NULL, "%s", e.message);
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

static void keep_error(void *ctx, const sl_task_result *r)
{
    if (r->failed) snprintf(ctx, sizeof r->error.message, "%s", r->error.message);
}

/* The scene's own memory counts too: nearly 1 MiB of texture and a
 * frame of nearly 3 MiB do not fit in 3.5 MiB, though each would. */
START_TEST(a_run_counts_its_scenes_against_its_limit)
{
    sl_run_options opt;
    sl_task t;
    sl_diag d;
    char msg[768] = "", out[600], tmp[512];
    sl_scene *s = load("scenes/textured.json", 0, 0, &d);
    ck_assert_ptr_nonnull(s);
    snprintf(out, sizeof out, "%s/textured.exr", ts_dir("memory", tmp, sizeof tmp));
    t.scene = s;
    t.job = 0;
    t.frame = 1;
    t.output = out;
    memset(&opt, 0, sizeof opt);
    opt.threads = 1;
    opt.max_memory = 7 * MiB / 2;
    opt.done = keep_error;
    opt.ctx = msg;
    ck_assert_int_eq(sl_run(&t, 1, &opt), 1);
    ck_assert_msg(strstr(msg, "the frame buffer of 480x360 at 1x1 samples needs") &&
                      strstr(msg, "of it in use"),
                  "%s", msg);
    opt.max_memory = 64 * MiB;
    ck_assert_int_eq(sl_run(&t, 1, &opt), 0);
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

/* The budget of one thread is not another's: the pool's workers charge
 * their caller's, and a thread outside it none. */
START_TEST(budgets_are_per_call)
{
    mem_scope a;
    void *p;
    mem_scope_begin(&a, 100, 0, 0);
    ck_assert_ptr_null(mem_malloc(101));
    p = mem_malloc(60);
    ck_assert_ptr_nonnull(p);
    ck_assert_ptr_null(mem_malloc(60));
    ck_assert_uint_eq(mem_scope_bytes(&a), 60);
    mem_free(p);
    ck_assert_uint_eq(mem_scope_bytes(&a), 0);
    mem_scope_end(&a);
    p = mem_malloc(1000);
    ck_assert_ptr_nonnull(p);
    mem_free(p);
}
END_TEST

/* Each of the pool's workers writes what it sees, one at a time. */
static void *budget_seen(void *arg)
{
    static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
    mem_budget **seen = arg, *mine = mem_current();
    pthread_mutex_lock(&lock);
    *seen = mine;
    pthread_mutex_unlock(&lock);
    return NULL;
}

static void *budget_of_thread(void *arg)
{
    pthread_t t;
    ck_assert_int_eq(pthread_create(&t, NULL, budget_seen, arg), 0);
    pthread_join(t, NULL);
    return NULL;
}

/* The pool's workers charge the caller's budget; a thread of some other
 * user of the library, started while the call runs, has none. */
START_TEST(pool_workers_take_the_callers_budget)
{
    mem_scope a;
    mem_budget *seen = &a.budget;
    mem_scope_begin(&a, 1000, 0, 0);
    pool_run(1, budget_seen, &seen);
    ck_assert_ptr_eq(seen, &a.budget);
    seen = NULL;
    pool_run(2, budget_seen, &seen);
    ck_assert_ptr_eq(seen, &a.budget);
    budget_of_thread(&seen);
    ck_assert_ptr_null(seen);
    mem_scope_end(&a);
    ck_assert_ptr_null(mem_current());
}
END_TEST

/* A mesh file's header gives its counts: a mesh bigger than the limit
 * allows is refused before its arrays are made. */
START_TEST(a_mesh_file_past_the_limit_is_named_with_its_counts)
{
    static const char text[] =
        "{\"meshes\": {\"m\": {\"file\": \"huge.ply\"}},"
        " \"lights\": [{\"type\": \"point\", \"position\": [2, 3, 4]}],"
        " \"objects\": [{\"mesh\": \"m\"}]}";
    static char ply[256 + 20000 * 6 + 16];
    char tmp[512], path[600];
    sl_load_options opt;
    sl_diag d;
    sl_scene *s;
    int i, n;
    ts_dir("memory", tmp, sizeof tmp);
    snprintf(path, sizeof path, "%s/huge.ply", tmp);
    n = snprintf(ply, sizeof ply, "ply\nformat ascii 1.0\nelement vertex 20000\n"
                 "property float x\nproperty float y\nproperty float z\nelement face 2\n"
                 "property list uchar int vertex_indices\nend_header\n");
    for (i = 0; i < 20000; i++) n += snprintf(ply + n, sizeof ply - (size_t)n, "0 0 0\n");
    snprintf(ply + n, sizeof ply - (size_t)n, "3 0 1 2\n3 1 2 3\n");
    tp_write(path, ply);
    memset(&opt, 0, sizeof opt);
    opt.max_memory = 256 * 1024;
    sl_diag_init(&d);
    s = sl_scene_load_string("huge.json", text, sizeof text - 1, tmp, &opt, &d);
    ck_assert_msg(strstr(first_error(&d), "the mesh of 20000 vertices and 2 faces needs "
                                          "1.2 MiB") &&
                      strstr(first_error(&d), "more than the memory limit of 256 KiB allows"),
                  "%s", first_error(&d));
    sl_scene_free(s);
    sl_diag_free(&d);
}
END_TEST

static int scanlit(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s/scanlit %s >/dev/null", ts_build(), args);
    return tp_run(cmd, err, sizeof err);
}

START_TEST(max_memory_option_fails_the_frame_naming_the_buffer)
{
    char cmd[1024], tmp[512];
    snprintf(cmd, sizeof cmd, "--max-memory 10M -s 1920x1080 --samples 4 -o %s/big.png "
             "scenes/shading.json", ts_dir("memory", tmp, sizeof tmp));
    ck_assert_int_eq(scanlit(cmd), 1);
    ck_assert_msg(strstr(err, "the frame buffer of 1920x1080 at 4x4 samples needs 21 MiB, "
                              "more than the memory limit of 10 MiB allows"),
                  "%s", err);
}
END_TEST

START_TEST(max_memory_streamed_frame_is_charged_no_frame_buffer)
{
    /* On one thread the PNG's rows go to the file as the bands make them:
     * the frame needs its band (6.3 MiB here) and no image, which the 4
     * bytes a pixel of 1920x1080 (7.9 MiB) would not fit beside. */
    char cmd[1024], tmp[512];
    snprintf(cmd, sizeof cmd, "-j 1 --max-memory 7M -s 1920x1080 --samples 4 -o %s/streamed.png "
             "scenes/shading.json", ts_dir("memory", tmp, sizeof tmp));
    ck_assert_msg(scanlit(cmd) == 0, "%s", err);
    snprintf(cmd, sizeof cmd, "-j 1 --max-memory 6M -s 1920x1080 --samples 4 -o %s/streamed.png "
             "scenes/shading.json", ts_dir("memory", tmp, sizeof tmp));
    ck_assert_int_eq(scanlit(cmd), 1);
    ck_assert_msg(strstr(err, "the frame buffer of 1920x1080 at 4x4 samples needs 6.3 MiB"), "%s",
                  err);
}
END_TEST

START_TEST(max_memory_option_takes_sizes_with_units)
{
    char cmd[1024], tmp[512];
    snprintf(cmd, sizeof cmd, "--max-memory 1.5GiB -s 64x48 -o %s/small.png scenes/shading.json",
             ts_dir("memory", tmp, sizeof tmp));
    ck_assert_msg(scanlit(cmd) == 0, "%s", err);
    ck_assert_int_eq(scanlit("--max-memory 12Q scenes/shading.json"), 2);
    ck_assert_msg(strstr(err, "--max-memory takes a size, e.g. 512M or 4G, not '12Q'"), "%s",
                  err);
    ck_assert_int_eq(scanlit("--max-memory -1 scenes/shading.json"), 2);
    ck_assert_int_eq(scanlit("--max-memory \"12 \" scenes/shading.json"), 2);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("memory");
    ts_add(s, "scene_memory", a_scene_counts_what_its_load_kept, 0);
    ts_add(s, "texture_named", a_texture_past_the_load_limit_is_named, 0);
    ts_add(s, "memory_held", memory_held_counts_against_the_load_limit, 0);
    ts_add(s, "small_load_limit", a_small_load_limit_is_out_of_memory_saying_so, 0);
    ts_add(s, "frame_named", a_frame_past_the_render_limit_is_named_with_its_size, 0);
    ts_add(s, "frame_fits", a_frame_within_the_render_limit_renders, 0);
    ts_add(s, "run_counts_scenes", a_run_counts_its_scenes_against_its_limit, 0);
    ts_add(s, "per_call", budgets_are_per_call, 0);
    ts_add(s, "pool_workers", pool_workers_take_the_callers_budget, 0);
    ts_add(s, "mesh_named", a_mesh_file_past_the_limit_is_named_with_its_counts, 0);
    ts_add(s, "cli_frame_named", max_memory_option_fails_the_frame_naming_the_buffer, 0);
    ts_add(s, "cli_streamed", max_memory_streamed_frame_is_charged_no_frame_buffer, 0);
    ts_add(s, "cli_units", max_memory_option_takes_sizes_with_units, 0);
    return ts_run(s);
}
