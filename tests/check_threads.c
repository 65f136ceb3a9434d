/* The library on many threads at once: independent scenes loaded and
 * rendered side by side (failures among them), one scene rendered by many
 * threads, and cancelling from another thread and from a signal handler.
 * Meant to run under ThreadSanitizer too: what it checks is that nothing
 * is shared that should not be, which a data race would show. */
#include <check.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "scanlit.h"
#include "testsuite.h"

#define NTHREADS 4

/* Scene i of the independent ones: its own size, colour and shading. */
static void scene_text(int i, char *buf, size_t size)
{
    static const char *const shadings[] = {"flat", "gouraud", "phong"};
    snprintf(buf, size,
             "{\"render\": {\"width\": %d, \"height\": %d, \"shading\": \"%s\"},"
             " \"camera\": {\"position\": [0, 1, 4], \"target\": [0, 0, 0]},"
             " \"materials\": {\"m\": {\"diffuse\": [0.%d, 0.5, 0.2], \"specular\": 0.4}},"
             " \"lights\": [{\"type\": \"point\", \"position\": [2, 3, 4]}],"
             " \"objects\": [{\"mesh\": {\"primitive\": \"torus\"}, \"material\": \"m\","
             "   \"rotate\": {\"keys\": [[1, [0, 0, 0]], [9, [0, 90, 30]]]}}],"
             " \"jobs\": [{\"output\": \"t%d-#.png\", \"frames\": 8}]}",
             40 + 8 * i, 30 + 4 * i, shadings[i % 3], i + 1, i);
}

/* What one thread does with scene i: load it, render frame 1 + i % 8
 * into floats and check them against ref (when given), then fail to
 * load a scene that is not JSON, which sets cJSON's error. */
typedef struct work {
    int i;
    const float *ref;  /* the pixels rendered alone; NULL: fill out */
    float *out;
    int ok;
} work;

/* The size of scene i's frame. */
static size_t frame_floats(int i)
{
    return (size_t)(40 + 8 * i) * (size_t)(30 + 4 * i) * 4;
}

static void *load_and_render(void *arg)
{
    work *w = arg;
    char text[2048];
    static const char bad[] = "{\"render\": {\"width\": 8,, }";
    sl_diag d;
    sl_error e;
    sl_scene *s, *broken;
    sl_render_options opt = {0};
    int width = 40 + 8 * w->i, height = 30 + 4 * w->i;
    scene_text(w->i, text, sizeof text);
    sl_diag_init(&d);
    s = sl_scene_load_string("threads.json", text, strlen(text), NULL, NULL, &d);
    broken = sl_scene_load_string("bad.json", bad, sizeof bad - 1, NULL, NULL, &d);
    w->ok = s && !broken && sl_diag_errors(&d) == 1 && d.items[0].line == 1;
    opt.threads = 2;
    if (s && sl_render_into(s, 0, 1 + w->i % 8, &opt, SL_PIXELS_RGBA_FLOAT, w->out, width,
                            height, (size_t)width * 4 * sizeof(float), NULL, &e) != 0)
        w->ok = 0;
    if (w->ref && memcmp(w->ref, w->out, frame_floats(w->i) * sizeof(float)) != 0) w->ok = 0;
    sl_scene_free(s);
    sl_diag_free(&d);
    return NULL;
}

START_TEST(independent_scenes_load_and_render_on_threads_at_once)
{
    pthread_t t[NTHREADS];
    work w[NTHREADS];
    float *ref[NTHREADS];
    int i;
    for (i = 0; i < NTHREADS; i++) {
        ref[i] = malloc(frame_floats(i) * sizeof(float));
        w[i].i = i;
        w[i].ref = NULL;
        w[i].out = ref[i];
        load_and_render(&w[i]);
        ck_assert(w[i].ok);
    }
    for (i = 0; i < NTHREADS; i++) {
        w[i].ref = ref[i];
        w[i].out = malloc(frame_floats(i) * sizeof(float));
        ck_assert_int_eq(pthread_create(&t[i], NULL, load_and_render, &w[i]), 0);
    }
    for (i = 0; i < NTHREADS; i++) {
        pthread_join(t[i], NULL);
        ck_assert_msg(w[i].ok, "thread %d", i);
        free(w[i].out);
        free(ref[i]);
    }
}
END_TEST

/* One loaded scene, a frame per thread. */
typedef struct shared_work {
    const sl_scene *s;
    int frame;
    sl_image *im;
} shared_work;

static void *render_frame_of(void *arg)
{
    shared_work *w = arg;
    sl_error e;
    w->im = sl_render(w->s, 0, w->frame, NULL, NULL, &e);
    return NULL;
}

START_TEST(one_scene_renders_on_threads_at_once)
{
    char text[2048];
    pthread_t t[NTHREADS];
    shared_work w[NTHREADS];
    sl_error e;
    sl_scene *s;
    int i;
    scene_text(1, text, sizeof text);
    s = ts_scene("shared.json", text);
    for (i = 0; i < NTHREADS; i++) {
        w[i].s = s;
        w[i].frame = 2 * i + 1;
        ck_assert_int_eq(pthread_create(&t[i], NULL, render_frame_of, &w[i]), 0);
    }
    for (i = 0; i < NTHREADS; i++) {
        sl_image *alone;
        pthread_join(t[i], NULL);
        ck_assert_ptr_nonnull(w[i].im);
        alone = sl_render(s, 0, w[i].frame, NULL, NULL, &e);
        ck_assert_ptr_nonnull(alone);
        ck_assert(memcmp(sl_image_pixels(alone), sl_image_pixels(w[i].im),
                         frame_floats(1) * sizeof(float)) == 0);
        sl_image_free(alone);
        sl_image_free(w[i].im);
    }
    sl_scene_free(s);
}
END_TEST

/* A large frame in many bands, so that a cancel lands between two. */
static sl_scene *load_large(void)
{
    static const char text[] =
        "{\"render\": {\"width\": 256, \"height\": 512},"
        " \"lights\": [{\"type\": \"point\", \"position\": [2, 3, 4]}],"
        " \"objects\": [{\"mesh\": {\"primitive\": \"sphere\"}}]}";
    return ts_scene("large.json", text);
}

/* The rendering thread and the one that cancels it, in step: the first
 * band done waits until the other thread has asked to stop. */
typedef struct handshake {
    pthread_mutex_t lock;
    pthread_cond_t cond;
    int band_seen, cancelled;
    sl_cancel cancel;
    const sl_scene *s;
    sl_image *im;
    sl_error err;
} handshake;

static void wait_for_cancel(void *ctx, int done, int total)
{
    handshake *h = ctx;
    (void)done;
    (void)total;
    pthread_mutex_lock(&h->lock);
    h->band_seen = 1;
    pthread_cond_broadcast(&h->cond);
    while (!h->cancelled) pthread_cond_wait(&h->cond, &h->lock);
    pthread_mutex_unlock(&h->lock);
}

static void *render_until_cancelled(void *arg)
{
    handshake *h = arg;
    sl_render_options opt = {0};
    opt.threads = 1;
    opt.cancel = &h->cancel;
    opt.band_done = wait_for_cancel;
    opt.band_ctx = h;
    h->im = sl_render(h->s, 0, 1, &opt, NULL, &h->err);
    return NULL;
}

START_TEST(cancel_from_another_thread_stops_the_render)
{
    handshake h;
    pthread_t t;
    memset(&h, 0, sizeof h);
    pthread_mutex_init(&h.lock, NULL);
    pthread_cond_init(&h.cond, NULL);
    h.s = load_large();
    ck_assert_int_eq(pthread_create(&t, NULL, render_until_cancelled, &h), 0);
    pthread_mutex_lock(&h.lock);
    while (!h.band_seen) pthread_cond_wait(&h.cond, &h.lock);
    sl_cancel_request(&h.cancel, 7);
    h.cancelled = 1;
    pthread_cond_broadcast(&h.cond);
    pthread_mutex_unlock(&h.lock);
    pthread_join(t, NULL);
    ck_assert_ptr_null(h.im);
    ck_assert_str_eq(h.err.message, "cancelled");
    ck_assert_int_eq(sl_cancel_reason(&h.cancel), 7);
    sl_scene_free((sl_scene *)h.s);
    pthread_cond_destroy(&h.cond);
    pthread_mutex_destroy(&h.lock);
}
END_TEST

static sl_cancel on_signal_cancel;

static void on_usr1(int sig)
{
    sl_cancel_request(&on_signal_cancel, sig);
}

/* frame_progress of the run: the signal arrives while a frame renders. */
static void raise_usr1(void *ctx, size_t index, int done, int total)
{
    (void)ctx;
    (void)index;
    (void)done;
    (void)total;
    raise(SIGUSR1);
}

/* A run of three frames, its first one signalled half-way: sl_run says
 * it was cancelled and no frame is written. */
START_TEST(cancel_from_a_signal_handler_stops_the_run)
{
    struct sigaction sa;
    sl_run_options opt = {0};
    sl_task tasks[3];
    sl_scene *s = load_large();
    char tmp[512], paths[3][600];
    struct stat st;
    int i;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_usr1;
    sigemptyset(&sa.sa_mask);
    ck_assert_int_eq(sigaction(SIGUSR1, &sa, NULL), 0);
    ts_dir("tmp/threads", tmp, sizeof tmp);
    for (i = 0; i < 3; i++) {
        snprintf(paths[i], sizeof paths[i], "%s/signalled-%d.png", tmp, i);
        remove(paths[i]);
        tasks[i].scene = s;
        tasks[i].job = 0;
        tasks[i].frame = 1;
        tasks[i].output = paths[i];
    }
    opt.threads = 1;
    opt.cancel = &on_signal_cancel;
    opt.frame_progress = raise_usr1;
    ck_assert_int_eq(sl_run(tasks, 3, &opt), -1);
    ck_assert_int_eq(sl_cancel_reason(&on_signal_cancel), SIGUSR1);
    for (i = 0; i < 3; i++) ck_assert_int_ne(stat(paths[i], &st), 0);
    sl_scene_free(s);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("threads");
    ts_add(s, "independent_scenes", independent_scenes_load_and_render_on_threads_at_once, 60);
    ts_add(s, "one_scene", one_scene_renders_on_threads_at_once, 60);
    ts_add(s, "cancel_thread", cancel_from_another_thread_stops_the_render, 60);
    ts_add(s, "cancel_signal", cancel_from_a_signal_handler_stops_the_run, 60);
    return ts_run(s);
}
