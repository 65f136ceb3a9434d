/* Allocation failures: each allocation of loading, rendering and writing
 * a scene fails in turn, as SQLite and Lua test theirs. Built only into
 * the SL_MEM_FAULTS build (make allocfail), with the sanitizers.
 *
 *   allocfail [-k K] [-n N] [-v] [-e MATERIAL] SCENE...
 *
 * For each scene, shrunk to a few pixels by overrides, one run loads it,
 * renders the first frame of every job, encodes it as PNG and OpenEXR
 * into memory and writes both to files, and renders the same through
 * sl_run. The runs with N = 1, 2, ... fail the Nth allocation, until a
 * run makes fewer than N. Each run must end in a clean error that says
 * memory ran out (or, when a step absorbed the failure, in the same bytes
 * as the run without failures) and release every block it allocated;
 * a crash, a use after free or a leak of the C library's blocks stops the
 * sanitizers. -k K runs every Kth N only (the first 50 always), -n N that
 * one run alone, -v names each run
 * before it starts and the step that failed, -e MATERIAL renders
 * scenes/textured.json small into an OpenEXR file and makes it that
 * material's texture in every scene, -p renders at one sample a pixel on
 * two threads and runs the PNG outputs alone, each frame then on both, so
 * that a frame of more faces than a part holds is made in parts
 * (render.c). Exits 1 when any run went wrong. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mem.h"
#include "scanlit.h"
#include "testsuite.h"

/* The overrides that make one run cheap, and room for -e's. */
static const char *sets[4] = {"render.width=24", "render.height=16", "render.samples=2"};
static size_t nsets = 3;
static char exr_set[1200];

/* What a run made: a hash of every byte it encoded or wrote, and how it
 * ended. */
typedef struct outcome {
    uint64_t hash;
    int failed;           /* a step returned an error */
    char step[64];        /* the step that failed */
    char message[768];    /* its message */
} outcome;

static int verbose;
static char dir[512];
static int threads = 1;  /* -p: 2 */
static int outputs = 2;  /* per job: PNG and OpenEXR; -p: PNG */

static void hash_bytes(uint64_t *h, const void *data, size_t n)
{
    const unsigned char *p = data;
    size_t i;
    for (i = 0; i < n; i++) *h = (*h ^ p[i]) * 1099511628211ull;
}

static int hash_write(void *ctx, const void *data, size_t n)
{
    hash_bytes(ctx, data, n);
    return 0;
}

/* Hashes the file at path into *h; a file that cannot be read counts as
 * a failure of step. */
static int hash_file(uint64_t *h, const char *path, outcome *o, const char *step)
{
    char buf[4096];
    size_t n;
    FILE *f = fopen(path, "rb");
    if (!f) {
        o->failed = 1;
        snprintf(o->step, sizeof o->step, "%s", step);
        snprintf(o->message, sizeof o->message, "%s is not there", path);
        return -1;
    }
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) hash_bytes(h, buf, n);
    fclose(f);
    remove(path);
    return 0;
}

/* Records that step failed with err. Returns -1. */
static int record(outcome *o, const char *step, const sl_error *err)
{
    o->failed = 1;
    snprintf(o->step, sizeof o->step, "%s", step);
    snprintf(o->message, sizeof o->message, "%s", err ? err->message : "(no error)");
    return -1;
}

typedef struct run_state {
    outcome *o;
    int failures;
} run_state;

static void on_done(void *ctx, const sl_task_result *r)
{
    run_state *st = ctx;
    if (r->failed && !st->failures++) record(st->o, "sl_run", &r->error);
}

/* Renders, encodes and writes the first frame of job j of s. */
static int run_job(const sl_scene *s, size_t j, outcome *o)
{
    static const char *const exts[] = {"png", "exr"};
    sl_render_options ropt;
    sl_job_info info;
    sl_image *im;
    sl_error err;
    char path[600];
    int f, rc = 0;
    memset(&ropt, 0, sizeof ropt);
    ropt.threads = threads;
    sl_scene_job(s, j, &info);
    if (!(im = sl_render(s, j, info.first, &ropt, NULL, &err))) return record(o, "sl_render", &err);
    for (f = 0; f < 2 && rc == 0; f++) {
        snprintf(path, sizeof path, "%s/job-%zu.%s", dir, j, exts[f]);
        if (sl_image_encode(im, f, hash_write, &o->hash, &err) != 0)
            rc = record(o, f ? "sl_image_encode exr" : "sl_image_encode png", &err);
        else if (sl_image_write(im, path, &err) != 0)
            rc = record(o, f ? "sl_image_write exr" : "sl_image_write png", &err);
        else
            rc = hash_file(&o->hash, path, o, "sl_image_write");
    }
    sl_image_free(im);
    return rc;
}

/* The batch runner over the first frame of every job, as PNG and as
 * OpenEXR. */
static int run_batch(const sl_scene *s, outcome *o)
{
    size_t n = sl_scene_job_count(s), i;
    size_t k = (size_t)outputs;
    sl_task *tasks = calloc(k * n, sizeof *tasks);
    char (*paths)[600] = calloc(k * n, sizeof *paths);
    sl_run_options opt;
    run_state st;
    sl_job_info info;
    int rc = 0;
    if (!tasks || !paths) {
        fprintf(stderr, "allocfail: out of memory\n");
        exit(2);
    }
    for (i = 0; i < k * n; i++) {
        sl_scene_job(s, i / k, &info);
        snprintf(paths[i], sizeof paths[i], "%s/run-%zu.%s", dir, i, i % k ? "exr" : "png");
        tasks[i].scene = s;
        tasks[i].job = i / k;
        tasks[i].frame = info.first;
        tasks[i].output = paths[i];
    }
    memset(&opt, 0, sizeof opt);
    opt.threads = threads;
    opt.done = on_done;
    opt.ctx = &st;
    st.o = o;
    st.failures = 0;
    if (sl_run(tasks, k * n, &opt) != 0) rc = -1;
    for (i = 0; i < k * n && rc == 0; i++) rc = hash_file(&o->hash, paths[i], o, "sl_run");
    for (i = 0; i < k * n; i++) remove(paths[i]);
    free(tasks);
    free(paths);
    return rc;
}

/* One run of the whole path over scene with the nth allocation failing
 * (0: none). */
static void run(const char *scene, long nth, outcome *o)
{
    sl_load_options lopt;
    sl_diag diag;
    sl_scene *s;
    size_t j;
    memset(o, 0, sizeof *o);
    o->hash = 14695981039346656037ull;
    memset(&lopt, 0, sizeof lopt);
    lopt.sets = sets;
    lopt.nsets = nsets;
    sl_diag_init(&diag);
    mem_fault_at(nth);
    s = sl_scene_load(scene, &lopt, &diag);
    if (!s || sl_diag_errors(&diag)) {
        size_t i;
        for (i = 0; i < diag.count && diag.items[i].severity != SL_ERROR; i++) continue;
        record(o, "sl_scene_load", i < diag.count ? &diag.items[i] : NULL);
    }
    for (j = 0; s && !o->failed && j < sl_scene_job_count(s); j++) run_job(s, j, o);
    if (s && !o->failed) run_batch(s, o);
    sl_scene_free(s);
    sl_diag_free(&diag);
}

/* Says what was wrong with run nth of scene, if anything; returns 1 when
 * something was. */
static int judge(const char *scene, long nth, const outcome *o, const outcome *ref,
                 long live_before)
{
    long leaked = mem_live() - live_before;
    int bad = 0;
    if (leaked) {
        fprintf(stderr, "%s: N=%ld: %ld blocks leaked (failed in %s: %s)\n", scene, nth,
                leaked, o->failed ? o->step : "nothing", o->failed ? o->message : "");
        bad = 1;
    }
    if (o->failed && !strstr(o->message, "memory")) {
        fprintf(stderr, "%s: N=%ld: %s: the error does not say memory ran out: %s\n",
                scene, nth, o->step, o->message);
        bad = 1;
    }
    if (!o->failed && o->hash != ref->hash) {
        fprintf(stderr, "%s: N=%ld: the failure was absorbed but the output differs\n",
                scene, nth);
        bad = 1;
    }
    if (verbose && o->failed)
        fprintf(stderr, "%s: N=%ld: %s: %s\n", scene, nth, o->step, o->message);
    return bad;
}

/* Every Nth of one scene (every kth past the 50th). Returns the number of
 * bad runs. */
static int sweep(const char *scene, long k, long only)
{
    outcome ref, o;
    long nth, total, ran = 0, absorbed = 0, live;
    int bad = 0;
    live = mem_live();
    run(scene, 0, &ref);
    total = mem_fault_count();
    if (ref.failed || mem_live() != live) {
        fprintf(stderr, "%s: fails without any failed allocation: %s: %s\n", scene,
                ref.step, ref.message);
        return 1;
    }
    for (nth = only ? only : 1; ; nth += nth < 50 ? 1 : k) {
        live = mem_live();
        if (verbose) fprintf(stderr, "%s: N=%ld\n", scene, nth);
        run(scene, nth, &o);
        if (!mem_fault_fired()) break;
        ran++;
        absorbed += !o.failed;
        bad += judge(scene, nth, &o, &ref, live);
        if (only) break;
    }
    printf("%s: %ld allocations, %ld runs, %ld absorbed, %d bad\n", scene, total, ran,
           absorbed, bad);
    return bad;
}

/* Writes an OpenEXR texture into the sweep's folder, the first frame of
 * scene rendered small, and makes it material's texture. */
static void exr_texture(const char *scene, const char *material)
{
    sl_load_options lopt;
    sl_diag diag;
    sl_scene *s;
    sl_image *im = NULL;
    sl_error err;
    char path[600], *real;
    memset(&lopt, 0, sizeof lopt);
    lopt.sets = sets;
    lopt.nsets = nsets;
    sl_diag_init(&diag);
    snprintf(path, sizeof path, "%s/texture.exr", dir);
    if (!(s = sl_scene_load(scene, &lopt, &diag)) || !(im = sl_render(s, 0, 1, NULL, NULL, &err)) ||
        sl_image_write(im, path, &err) != 0) {
        fprintf(stderr, "allocfail: cannot make %s from %s\n", path, scene);
        exit(2);
    }
    sl_image_free(im);
    sl_scene_free(s);
    sl_diag_free(&diag);
    if (!(real = realpath(path, NULL))) exit(2);
    snprintf(exr_set, sizeof exr_set, "materials.%s.texture=\"%s\"", material, real);
    free(real);
    sets[nsets++] = exr_set;
}

int main(int argc, char **argv)
{
    long k = 1, only = 0;
    int i, bad = 0;
    const char *exr = NULL;
    ts_dir("allocfail", dir, sizeof dir);
    for (i = 1; i < argc && argv[i][0] == '-'; i++) {
        if (!strcmp(argv[i], "-k") && i + 1 < argc) k = atol(argv[++i]);
        else if (!strcmp(argv[i], "-n") && i + 1 < argc) only = atol(argv[++i]);
        else if (!strcmp(argv[i], "-v")) verbose = 1;
        else if (!strcmp(argv[i], "-e") && i + 1 < argc) exr = argv[++i];
        else if (!strcmp(argv[i], "-p")) {
            threads = 2;
            outputs = 1;
            sets[2] = "render.samples=1";
        } else break;
    }
    if (i == argc || k < 1 || only < 0) {
        fprintf(stderr, "usage: allocfail [-k K] [-n N] [-v] [-e MATERIAL] [-p] SCENE...\n");
        return 2;
    }
    if (exr) exr_texture("scenes/textured.json", exr);
    for (; i < argc; i++) bad += sweep(argv[i], k, only);
    return bad ? 1 : 0;
}
