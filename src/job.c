/* The batch runner (job_): a job's frame evaluated and rendered, and a
 * pool of threads that take tasks from a shared
 * counter, render them and write them, and a thread that puts the frames
 * they stream to their files in place. Frames run in parallel; when there
 * are fewer frames than threads, the spare threads go to the bands of each
 * frame. Nothing here decides pixels, so the bytes written do not depend on
 * the number of threads. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "clock.h"
#include "error.h"
#include "job.h"
#include "mem.h"
#include "pool.h"
#include "probe.h"
#include "render.h"

/* A frame whose PNG is whole in its temporary file, waiting to be put in
 * place, and its task's result, reported once it is. */
typedef struct job_commit {
    img_stream *s;
    sl_task_result res;
} job_commit;

/* At most this many frames wait for their commit: a worker that would
 * add one more waits for room. */
enum { JOB_COMMITS_MAX = 8 };

typedef struct job_run {
    const sl_task *tasks;
    size_t n;
    const sl_run_options *opt;
    sl_render_options render;
    pthread_mutex_t lock;   /* guards next, failed, the done callback and
                             * the commits */
    size_t next;
    long failed;
    mem_scope memory;       /* the run's budget */
    /* Frames streamed to their files are committed (flushed to disk and
     * renamed, which mostly waits on the disk) by a thread of their own,
     * in order, while the workers render on: when committer is set. */
    int committer, closing;
    mem_budget *commit_budget; /* the run's, which the thread charges */
    pthread_t commit_thread;
    pthread_cond_t commit_ready, commit_room;
    job_commit commits[JOB_COMMITS_MAX]; /* a ring from first_commit */
    int first_commit, ncommits;
} job_run;

static int cancelled(const job_run *r)
{
    return r->opt->cancel && sl_cancel_reason(r->opt->cancel);
}

/* The number of threads to use when the caller leaves it to us. */
static int job_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > POOL_MAX_THREADS ? POOL_MAX_THREADS : (int)n;
}

static int output_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The encoding an image is written with is the job's render settings. */
static img_format format_of(const render_settings *r)
{
    img_format f;
    f.srgb = r->srgb;
    f.png_bits = r->png_bits;
    f.alpha = r->alpha;
    f.exr_float = r->exr_float;
    return f;
}

int job_render(const scn_doc *doc, size_t job, int frame,
               const sl_render_options *opt, render_scratch *rs, const job_levels *levels,
               struct sl_image *out, sl_stats *stats, sl_error *err)
{
    scn_frame f;
    render_levels lv, *use = NULL;
    double t0 = clk_ms(), ms;
    int r;
    if (scn_frame_build(doc, job, frame, &f, err) != 0) return -1;
    ms = clk_ms() - t0;
    out->fmt = format_of(&f.render);
    /* a view is data, not light */
    if (opt && opt->view != SL_VIEW_LIT) out->fmt.srgb = false;
    if (levels && (levels->any_depth || out->fmt.png_bits == 8) && render_levels_ok(&f, opt)) {
        lv = levels->to;
        lv.fmt = out->fmt;
        lv.fmt.png_bits = 8;
        use = &lv;
    }
    r = render_frame_in(&f, opt, rs, use, &out->im, stats, err);
    if (r == 0 && stats) stats->ms_evaluate = ms;
    if (r == 0 && opt && opt->probe) probe_encode(opt->probe, &out->fmt);
    scn_frame_free(&f);
    return r;
}

/* A task's place in the run, for its frame's progress. */
typedef struct task_ctx {
    job_run *r;
    size_t index;
} task_ctx;

/* band_done of a task's frame: the run's frame_progress, under the run's
 * lock, so that the caller sees one call at a time. */
static void task_band_done(void *ctx, int done, int total)
{
    task_ctx *tc = ctx;
    pthread_mutex_lock(&tc->r->lock);
    tc->r->opt->frame_progress(tc->r->opt->ctx, tc->index, done, total);
    pthread_mutex_unlock(&tc->r->lock);
}

/* The run's render options for task tc: its frame's progress reported
 * when the run asks, and the run's probe aimed into p when it asks for
 * one. */
static sl_render_options task_options(task_ctx *tc, sl_probe *p)
{
    const job_run *r = tc->r;
    sl_render_options o = r->render;
    if (r->opt->frame_progress) {
        o.band_done = task_band_done;
        o.band_ctx = tc;
    }
    if (!r->opt->probe) return o;
    p->x = r->opt->probe_x;
    p->y = r->opt->probe_y;
    o.probe = p;
    return o;
}

/* Hands the probe of task t, written, to its result, with the format the
 * writer chose for it (the extension, valid since it was written). */
static void task_probed(const sl_task *t, sl_probe *p, sl_task_result *res)
{
    img_kind kind;
    p->output_exr = img_kind_of(t->output, &kind, &res->error) == 0 && kind == IMG_EXR;
    res->probe = p;
}

/* A frame's PNG written as its bands are made: the stream, opened with
 * the first rows, and what stopped it. */
typedef struct task_stream {
    const char *path;
    img_stream *s;
    sl_error err;
    int failed;
} task_stream;

/* render_levels' rows for a task_stream. */
static int task_rows(void *ctx, const img_format *fmt, int width, int height, int y0, int n,
                     const unsigned char *levels, size_t stride)
{
    task_stream *ts = ctx;
    (void)y0; /* the bands come in order */
    if (!ts->s && !(ts->s = img_stream_open(ts->path, width, height, fmt, &ts->err)))
        return ts->failed = 1;
    return ts->failed = img_stream_rows(ts->s, levels, stride, n, &ts->err) != 0;
}

/* Writes task t's frame: what the stream took, put in place, or the image
 * the frame made. Returns 0, or -1 with err filled. */
static int task_write(const sl_task *t, task_stream *ts, const struct sl_image *im, int threads,
                      sl_error *err)
{
    img_stream *s = ts->s;
    if (!s) return img_write(&im->im, t->output, &im->fmt, threads, err);
    ts->s = NULL;
    return img_stream_commit(s, err);
}

/* Renders and writes task i into res, probing its frame into probe when
 * the run asks. An 8-bit PNG needs no floats, its levels being made in
 * the bands; when the frame has one band thread (frames run side by
 * side) they go to the file as they are made, so that no frame buffer is
 * held at all. With a committing thread, such a frame is handed back in
 * *later, its file whole but not yet in place. A run cancelled during the
 * frame writes nothing and is not reported as a failure. */
static void job_task(job_run *r, size_t i, render_scratch *rs, sl_probe *probe,
                     sl_task_result *res, img_stream **later)
{
    const sl_task *t = &r->tasks[i];
    task_stream ts = {t->output, NULL, {0}, 0};
    job_levels png;
    img_kind kind = IMG_EXR;
    task_ctx tc;
    sl_render_options o;
    struct sl_image im;
    tc.r = r;
    tc.index = i;
    o = task_options(&tc, probe);
    memset(res, 0, sizeof *res);
    res->index = i;
    if (r->opt->resume && output_exists(t->output)) {
        res->skipped = 1;
        return;
    }
    memset(&im, 0, sizeof im);
    memset(&png, 0, sizeof png);
    img_kind_of(t->output, &kind, NULL);
    if (o.threads <= 1) {
        png.to.rows = task_rows;
        png.to.rows_ctx = &ts;
    }
    res->failed = job_render(t->scene->doc, t->job, t->frame, &o, rs,
                             kind == IMG_PNG ? &png : NULL, &im, &res->stats, &res->error) != 0;
    if (res->failed && ts.failed) res->error = ts.err;
    if (!res->failed && !cancelled(r)) {
        double t0 = clk_ms();
        if (ts.s && r->committer && !o.probe) {
            /* the committing thread puts it in place */
            res->failed = img_stream_finish(ts.s, &res->error) != 0;
            if (!res->failed) *later = ts.s, ts.s = NULL;
        } else {
            res->failed = task_write(t, &ts, &im, o.threads, &res->error) != 0;
        }
        res->stats.ms_write += clk_ms() - t0;
    }
    img_stream_abort(ts.s);
    img_free(&im.im);
    if (cancelled(r)) res->failed = 0;
    else if (!res->failed && o.probe) task_probed(t, o.probe, res);
}

/* Takes the next task index; returns 0, or -1 when none is left or the run
 * was cancelled. */
static int job_take(job_run *r, size_t *i)
{
    int ok;
    pthread_mutex_lock(&r->lock);
    ok = !cancelled(r) && r->next < r->n;
    if (ok) *i = r->next++;
    pthread_mutex_unlock(&r->lock);
    return ok ? 0 : -1;
}

/* Counts and reports a finished task. */
static void job_report(job_run *r, sl_task_result *res)
{
    if (res->failed) mem_scope_explain(&r->memory, res->error.message, sizeof res->error.message);
    pthread_mutex_lock(&r->lock);
    r->failed += res->failed;
    if (r->opt->done) r->opt->done(r->opt->ctx, res);
    pthread_mutex_unlock(&r->lock);
}

/* Queues stream s of the task of res for the committing thread, waiting
 * for room. */
static void job_defer(job_run *r, img_stream *s, const sl_task_result *res)
{
    job_commit *c;
    pthread_mutex_lock(&r->lock);
    while (r->ncommits == JOB_COMMITS_MAX) pthread_cond_wait(&r->commit_room, &r->lock);
    c = &r->commits[(r->first_commit + r->ncommits++) % JOB_COMMITS_MAX];
    c->s = s;
    c->res = *res;
    pthread_cond_signal(&r->commit_ready);
    pthread_mutex_unlock(&r->lock);
}

/* The committing thread: puts each queued frame in place and reports its
 * task, in the order they came, until the run closes and none is left,
 * charging the run's memory budget as the workers do (the streams it
 * frees were allocated on them). A frame rendered whole is committed
 * even when the run was cancelled meanwhile. */
static void *job_committer(void *arg)
{
    job_run *r = arg;
    mem_enter(r->commit_budget);
    pthread_mutex_lock(&r->lock);
    for (;;) {
        job_commit c;
        double t0;
        while (r->ncommits == 0 && !r->closing) pthread_cond_wait(&r->commit_ready, &r->lock);
        if (r->ncommits == 0) break;
        c = r->commits[r->first_commit];
        r->first_commit = (r->first_commit + 1) % JOB_COMMITS_MAX;
        r->ncommits--;
        pthread_cond_signal(&r->commit_room);
        pthread_mutex_unlock(&r->lock);
        t0 = clk_ms();
        c.res.failed = img_stream_commit(c.s, &c.res.error) != 0;
        c.res.stats.ms_write += clk_ms() - t0;
        job_report(r, &c.res);
        pthread_mutex_lock(&r->lock);
    }
    pthread_mutex_unlock(&r->lock);
    return NULL;
}

/* Takes tasks until none is left, keeping its render memory from one
 * frame to the next (without it, every frame renders in its own). */
static void *job_worker(void *arg)
{
    job_run *r = arg;
    render_scratch *rs = render_scratch_new();
    sl_probe probe;
    size_t i;
    while (job_take(r, &i) == 0) {
        sl_task_result res;
        img_stream *later = NULL;
        job_task(r, i, rs, &probe, &res, &later);
        if (later) job_defer(r, later, &res);
        if (cancelled(r)) break;
        if (!later) job_report(r, &res);
    }
    render_scratch_free(rs);
    return NULL;
}

/* Starts r's committing thread when frames are streamed one after another
 * (more than one task); without it (or when it cannot start) the workers
 * commit their own frames. */
static void job_commits_begin(job_run *r)
{
    if (r->n < 2) return;
    if (pthread_cond_init(&r->commit_ready, NULL) != 0) return;
    if (pthread_cond_init(&r->commit_room, NULL) != 0) goto ready;
    r->commit_budget = mem_current();
    if (pthread_create(&r->commit_thread, NULL, job_committer, r) == 0) {
        r->committer = 1;
        return;
    }
    pthread_cond_destroy(&r->commit_room);
ready:
    pthread_cond_destroy(&r->commit_ready);
}

/* Lets r's committing thread finish what is queued, and ends it. */
static void job_commits_end(job_run *r)
{
    if (!r->committer) return;
    pthread_mutex_lock(&r->lock);
    r->closing = 1;
    pthread_cond_signal(&r->commit_ready);
    pthread_mutex_unlock(&r->lock);
    pthread_join(r->commit_thread, NULL);
    pthread_cond_destroy(&r->commit_room);
    pthread_cond_destroy(&r->commit_ready);
}

/* The length of path's directory, with its '/' (0 for none). */
static size_t dir_len(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? (size_t)(slash - path) + 1 : 0;
}

/* Removes what killed runs left in the tasks' output directories, once
 * for each stretch of tasks writing to one directory (a job's frames). */
static void job_remove_leftovers(const sl_task *tasks, size_t n)
{
    size_t i, prev = 0;
    for (i = 0; i < n; i++) {
        size_t len = dir_len(tasks[i].output);
        if (i > 0 && len == dir_len(tasks[prev].output) &&
            memcmp(tasks[i].output, tasks[prev].output, len) == 0)
            continue;
        img_remove_leftovers(tasks[i].output);
        prev = i;
    }
}

/* The memory of the distinct scenes of tasks. */
static size_t scenes_bytes(const sl_task *tasks, size_t n)
{
    size_t i, k, sum = 0;
    for (i = 0; i < n; i++) {
        for (k = 0; k < i && tasks[k].scene != tasks[i].scene; k++) continue;
        if (k == i) sum += tasks[i].scene->bytes;
    }
    return sum;
}

long sl_run(const sl_task *tasks, size_t n, const sl_run_options *opt)
{
    static const sl_run_options defaults;
    int threads, frames;
    job_run r;
    if (!opt) opt = &defaults;
    threads = opt->threads > 0 ? opt->threads : job_default_threads();
    if (threads > POOL_MAX_THREADS) threads = POOL_MAX_THREADS;
    frames = n < (size_t)threads ? (int)(n ? n : 1) : threads;
    memset(&r, 0, sizeof r);
    r.tasks = tasks;
    r.n = n;
    r.opt = opt;
    r.render.threads = threads / frames;
    r.render.cancel = opt->cancel;
    r.render.view = opt->view;
    if (pthread_mutex_init(&r.lock, NULL) != 0) return (long)n;
    job_remove_leftovers(tasks, n);
    mem_scope_begin(&r.memory, opt->max_memory, scenes_bytes(tasks, n), 0);
    job_commits_begin(&r);
    pool_run(frames, job_worker, &r);
    job_commits_end(&r);
    mem_scope_end(&r.memory);
    pthread_mutex_destroy(&r.lock);
    return cancelled(&r) ? -1 : r.failed;
}
