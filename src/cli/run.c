/* The run: every frame of every job of every file, listed, printed as make
 * rules or rendered with progress, stats and signals. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"

/* The frames to render, in order, with the file each came from. */
typedef struct plan {
    sl_task *tasks;
    const char **files;
    size_t n, cap;
} plan;

/* An error already printed (at load or for a frame), where it is, and
 * how many more frames failed with it. */
typedef struct seen_error {
    char *text;
    char where[1100];
    size_t repeats;
} seen_error;

/* A job one of whose frames drew nothing: warned about once. */
typedef struct blank_job {
    const sl_scene *scene;
    size_t job;
} blank_job;

typedef struct progress {
    const cli *c;
    const plan *p;
    prog bar;            /* the progress line and --stats */
    seen_error *seen;    /* printed once each, however many frames fail */
    size_t nseen;
    blank_job *blank;    /* jobs warned about for drawing nothing */
    size_t nblank;
} progress;

/* Requested by SIGINT and SIGTERM, with the signal as the reason. */
static sl_cancel stop;

/* Keeps errno as the interrupted code had it. */
static void on_signal(int sig)
{
    int saved = errno;
    sl_cancel_request(&stop, sig);
    errno = saved;
}

static void plan_free(plan *p)
{
    size_t i;
    for (i = 0; i < p->n; i++) free((char *)p->tasks[i].output);
    free(p->tasks);
    free(p->files);
}

/* Appends one frame; returns 0, or -1 (reported) on a bad output path or
 * when out of memory. */
static int plan_add(plan *p, const char *file, const sl_scene *s, size_t job,
                    const char *pattern, int frame)
{
    char out[4096];
    if (sl_output_path(pattern, frame, out, sizeof out) != 0) {
        cli_message(file, "error", "job %zu: output path too long", job + 1);
        return -1;
    }
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 64;
        sl_task *t = realloc(p->tasks, cap * sizeof *t);
        const char **f = t ? realloc(p->files, cap * sizeof *f) : NULL;
        if (t) p->tasks = t;
        if (!f) goto oom;
        p->files = f;
        p->cap = cap;
    }
    p->tasks[p->n].scene = s;
    p->tasks[p->n].job = job;
    p->tasks[p->n].frame = frame;
    if (!(p->tasks[p->n].output = strdup(out))) goto oom;
    p->files[p->n++] = file;
    return 0;
oom:
    cli_usage_error("%s", "out of memory");
    return -1;
}

/* Adds the frames of one job that --frames keeps. */
static int plan_job(plan *p, const cli *c, const char *file, const sl_scene *s,
                    size_t job)
{
    sl_job_info info;
    const char *pattern;
    int f, first, last;
    sl_scene_job(s, job, &info);
    first = c->has_frames && c->first > info.first ? c->first : info.first;
    last = c->has_frames && c->last < info.last ? c->last : info.last;
    pattern = c->output ? c->output : info.output;
    if (last > first && !strchr(pattern, '#')) {
        cli_message(file, "error", "job %zu renders frames %d to %d, but its output '%s' "
                    "has no '#' for the frame number", job + 1, first, last, pattern);
        return -1;
    }
    for (f = first; f <= last; f++)
        if (plan_add(p, file, s, job, pattern, f) != 0) return -1;
    return 0;
}

/* "A-B", or "A" when B is A, into buf. */
static const char *range_text(char buf[32], int a, int b)
{
    if (a == b) snprintf(buf, 32, "%d", a);
    else snprintf(buf, 32, "%d-%d", a, b);
    return buf;
}

/* -f FIRST-LAST meets none of the jobs' frames: an error that lists the
 * jobs' ranges (the first four). Returns -1. */
static int frames_error(const cli *c, sl_scene *const *scenes)
{
    char list[1200] = "", frames[32], range[32];
    size_t len = 0, shown = 0, j;
    int k;
    for (k = 0; k < c->nfiles && shown < 5; k++)
        for (j = 0; j < sl_scene_job_count(scenes[k]) && shown < 5; j++, shown++) {
            sl_job_info info;
            sl_scene_job(scenes[k], j, &info);
            if (shown == 4)
                snprintf(list + len, sizeof list - len, ", ...");
            else
                len += (size_t)snprintf(list + len, sizeof list - len, "%s%.200s job %zu: %s",
                                        shown ? ", " : "", cli_scene_name(c->files[k]), j + 1,
                                        range_text(range, info.first, info.last));
        }
    cli_message("scanlit", "error", "-f %s: no job has these frames (%s)",
                range_text(frames, c->first, c->last), list);
    return -1;
}

/* A frame of the list, as plan_unique sorts them. */
typedef struct task_ref {
    const sl_task *task;
} task_ref;

/* Orders frames by output, then by their place in the list. */
static int by_output(const void *a, const void *b)
{
    const sl_task *x = ((const task_ref *)a)->task, *y = ((const task_ref *)b)->task;
    int c = strcmp(x->output, y->output);
    return c ? c : x < y ? -1 : x > y;
}

/* Two frames that write one output would overwrite each other, and
 * shards would race for it: the first such frame of the list is reported
 * with the one before it. Outputs are compared as written ("a/x.png" and
 * "./a/x.png" are not seen to be one). Returns 0, or -1. */
static int plan_unique(const plan *p)
{
    task_ref *order = malloc((p->n ? p->n : 1) * sizeof *order);
    const sl_task *first = NULL, *again = NULL;
    size_t i;
    if (!order) {
        cli_usage_error("%s", "out of memory");
        return -1;
    }
    for (i = 0; i < p->n; i++) order[i].task = &p->tasks[i];
    qsort(order, p->n, sizeof *order, by_output);
    for (i = 1; i < p->n; i++)
        if (strcmp(order[i - 1].task->output, order[i].task->output) == 0 &&
            (!again || order[i].task < again)) {
            first = order[i - 1].task;
            again = order[i].task;
        }
    free(order);
    if (!again) return 0;
    cli_message(p->files[again - p->tasks], "error",
                "job %zu frame %d writes '%s', which job %zu frame %d of %s writes too",
                again->job + 1, again->frame, again->output, first->job + 1, first->frame,
                p->files[first - p->tasks]);
    return -1;
}

/* The whole frame list, each output written by one frame, then only this
 * shard's share of it: frame i belongs to share i mod N + 1, so shares
 * differ in size by one at most and each gets its part of every job. */
static int plan_build(plan *p, const cli *c, sl_scene *const *scenes)
{
    size_t jobs = 0, i, kept = 0;
    int k;
    for (k = 0; k < c->nfiles; k++) jobs += sl_scene_job_count(scenes[k]);
    if (c->output && jobs != 1) {
        cli_usage_error("%s", "-o names one output, but there are several jobs");
        return -1;
    }
    for (k = 0; k < c->nfiles; k++) {
        size_t j, n = sl_scene_job_count(scenes[k]);
        for (j = 0; j < n; j++)
            if (plan_job(p, c, cli_scene_name(c->files[k]), scenes[k], j) != 0) return -1;
    }
    if (c->has_frames && p->n == 0) return frames_error(c, scenes);
    if (plan_unique(p) != 0) return -1;
    if (!c->shard_n) return 0;
    for (i = 0; i < p->n; i++) {
        if (i % (size_t)c->shard_n == (size_t)(c->shard_k - 1)) {
            p->tasks[kept] = p->tasks[i];
            p->files[kept++] = p->files[i];
        } else {
            free((char *)p->tasks[i].output);
        }
    }
    p->n = kept;
    return 0;
}


/* Whether e was printed before (counting one more repeat), else
 * remembers it. Returns 1 when it was. */
static int seen_before(progress *g, const sl_error *e)
{
    char text[4096];
    seen_error *s;
    size_t i;
    sl_error_format(e, text, sizeof text);
    for (i = 0; i < g->nseen; i++)
        if (strcmp(g->seen[i].text, text) == 0) {
            g->seen[i].repeats++;
            return 1;
        }
    s = realloc(g->seen, (g->nseen + 1) * sizeof *s);
    if (!s) return 0;
    g->seen = s;
    s += g->nseen;
    if (!(s->text = strdup(text))) return 0;
    s->repeats = 0;
    if (e->line > 0) snprintf(s->where, sizeof s->where, "%s:%d:%d", e->file, e->line, e->column);
    else snprintf(s->where, sizeof s->where, "%s", e->file[0] ? e->file : "above");
    g->nseen++;
    return 0;
}

/* A frame that failed: its error, unless an earlier frame or the load
 * printed it already (a missing mesh fails every frame of its jobs). */
static void report_failure(progress *g, const sl_task_result *r)
{
    const sl_task *t = &g->p->tasks[r->index];
    sl_error e = r->error;
    char msg[4096];
    cli_unplace(&e, g->p->files[r->index]);
    if (seen_before(g, &e)) return;
    sl_error_format(&e, msg, sizeof msg);
    prog_interrupt_line(&g->bar);
    cli_message(g->p->files[r->index], "error", "job %zu frame %d: %s", t->job + 1, t->frame,
                msg);
}

/* One line for each error printed once that failed more frames. */
static void report_repeats(const progress *g)
{
    size_t i;
    for (i = 0; i < g->nseen; i++)
        if (g->seen[i].repeats > 0)
            fprintf(stderr, "scanlit: %zu frame%s not rendered because of the error at %s\n",
                    g->seen[i].repeats, g->seen[i].repeats == 1 ? "" : "s",
                    g->seen[i].where);
}

/* Remembers the errors printed at load, so frames failing with one of
 * them are only counted. */
static void seed_seen(progress *g, const sl_diag *loaded, int n)
{
    size_t i;
    int k;
    for (k = 0; k < n; k++)
        for (i = 0; i < loaded[k].count; i++)
            if (loaded[k].items[i].severity == SL_ERROR) seen_before(g, &loaded[k].items[i]);
}

static void seen_free(progress *g)
{
    size_t i;
    for (i = 0; i < g->nseen; i++) free(g->seen[i].text);
    free(g->seen);
}

/* Whether task t's job was warned about for drawing nothing before,
 * else remembers it. Returns 1 when it was. */
static int blank_before(progress *g, const sl_task *t)
{
    blank_job *b;
    size_t i;
    for (i = 0; i < g->nblank; i++)
        if (g->blank[i].scene == t->scene && g->blank[i].job == t->job) return 1;
    if (!(b = realloc(g->blank, (g->nblank + 1) * sizeof *b))) return 0;
    g->blank = b;
    b[g->nblank].scene = t->scene;
    b[g->nblank++].job = t->job;
    return 0;
}

/* Appends "SEP N WHAT" to buf (len bytes used) when n is not 0: SEP is
 * ':' for the first count, ',' after. */
static size_t add_count(char *buf, size_t size, size_t len, long long n, const char *what)
{
    if (n == 0 || len >= size) return len;
    return len + (size_t)snprintf(buf + len, size - len, "%s %lld %s",
                                  strchr(buf, ':') ? "," : ":", n, what);
}

/* A frame that drew no pixel: why, from its figures, once per job. The
 * polygons not left out for a reason were too small or thin to cover a
 * pixel centre. */
static void warn_blank(progress *g, const sl_task_result *r)
{
    const sl_task *t = &g->p->tasks[r->index];
    const sl_stats *st = &r->stats;
    long long small = st->faces_in - st->outside - st->clipped - st->culled;
    char why[512];
    size_t len;
    if (blank_before(g, t)) return;
    prog_interrupt_line(&g->bar);
    if (st->faces_in == 0) {
        cli_message(g->p->files[r->index], "warning",
                    "job %zu frame %d drew nothing: there are no polygons", t->job + 1, t->frame);
        return;
    }
    len = (size_t)snprintf(why, sizeof why, "of its %lld polygons", st->faces_in);
    len = add_count(why, sizeof why, len, st->outside, "behind the camera or outside its view");
    len = add_count(why, sizeof why, len, st->clipped,
                    "nearer than camera.near or beyond camera.far");
    len = add_count(why, sizeof why, len, st->culled, "culled by render.cull");
    add_count(why, sizeof why, len, small, "too small to cover a pixel centre");
    cli_message(g->p->files[r->index], "warning", "job %zu frame %d drew nothing: %s",
                t->job + 1, t->frame, why);
    cli_message(g->p->files[r->index], "note", "--fit (camera.fit) points the camera at everything");
}

/* Called by sl_run for each finished frame, one at a time. */
static void on_done(void *ctx, const sl_task_result *r)
{
    progress *g = ctx;
    const sl_task *t = &g->p->tasks[r->index];
    if (r->probe) cli_print_probe(r->probe, t->output, t->frame);
    if (r->failed) {
        report_failure(g, r);
    } else if (!r->skipped && r->stats.samples == 0 && !g->c->quiet) {
        warn_blank(g, r);
    }
    prog_frame(&g->bar, t->output, r);
}

/* Called by sl_run as a frame's bands are filled, one at a time. */
static void on_bands(void *ctx, size_t index, int done, int total)
{
    progress *g = ctx;
    prog_band(&g->bar, index, done, total);
}

/* band_done of the one frame -o - renders. */
static void on_stdout_bands(void *ctx, int done, int total)
{
    on_bands(ctx, 0, done, total);
}

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* sl_write_fn over a FILE (ctx). */
static int put_file(void *ctx, const void *data, size_t n)
{
    return fwrite(data, 1, n, ctx) == n ? 0 : -1;
}

/* -o -: the plan's one frame (if the shard kept it), rendered on every
 * core unless -j says otherwise and encoded to standard output as
 * --format says, then reported as sl_run would. Returns the number of
 * frames that failed, or -1 when the run was cancelled. */
static long render_to_stdout(progress *g, const plan *p)
{
    const sl_task *t = p->tasks;
    sl_render_options ro;
    sl_task_result r;
    sl_image *im;
    if (p->n == 0) return 0;
    memset(&ro, 0, sizeof ro);
    memset(&r, 0, sizeof r);
    ro.threads = cli_threads(g->c);
    ro.cancel = &stop;
    ro.max_memory = g->c->max_memory;
    ro.band_done = on_stdout_bands;
    ro.band_ctx = g;
    im = sl_render(t->scene, t->job, t->frame, &ro, &r.stats, &r.error);
    if (sl_cancel_reason(&stop)) {
        sl_image_free(im);
        return -1;
    }
    if (!im || sl_image_encode(im, g->c->format, put_file, stdout, &r.error) != 0) {
        r.failed = 1;
    } else if (fflush(stdout) != 0) {
        r.failed = 1;
        snprintf(r.error.message, sizeof r.error.message, "cannot write to standard output: %s",
                 strerror(errno));
    }
    sl_image_free(im);
    on_done(g, &r);
    return r.failed;
}

static int render_plan(const cli *c, const plan *p, const sl_diag *loaded)
{
    sl_run_options opt;
    progress g;
    cli pc = *c;
    long failed;
    memset(&g, 0, sizeof g);
    if (pc.progress < 0) pc.progress = isatty(STDERR_FILENO) && !c->quiet;
    g.c = &pc;
    g.p = p;
    if (prog_init(&g.bar, p->n, pc.progress && isatty(STDERR_FILENO), pc.progress, c->stats)) {
        cli_usage_error("%s", "out of memory");
        return EXIT_FRAME_FAILED;
    }
    seed_seen(&g, loaded, c->nfiles);
    memset(&opt, 0, sizeof opt);
    opt.threads = c->threads;
    opt.max_memory = c->max_memory;
    opt.resume = c->resume;
    opt.view = c->view;
    opt.probe = c->probe;
    opt.probe_x = c->probe_x;
    opt.probe_y = c->probe_y;
    opt.cancel = &stop;
    opt.done = on_done;
    opt.frame_progress = pc.progress ? on_bands : NULL;
    opt.ctx = &g;
    catch_signals();
    failed = cli_to_stdout(c) ? render_to_stdout(&g, p) : sl_run(p->tasks, p->n, &opt);
    report_repeats(&g);
    seen_free(&g);
    free(g.blank);
    if (!(failed < 0 || sl_cancel_reason(&stop))) prog_finish(&g.bar);
    prog_free(&g.bar);
    if (c->stats) {
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        printf("peak memory: %.1f MiB\n", (double)ru.ru_maxrss / 1024.0);
    }
    if (failed < 0 || sl_cancel_reason(&stop)) {
        prog_interrupt_line(&g.bar);
        fprintf(stderr, "scanlit: interrupted by signal %d\n", sl_cancel_reason(&stop));
        return 128 + sl_cancel_reason(&stop);
    }
    return failed ? EXIT_FRAME_FAILED : 0;
}

/* Writes path as make reads it: spaces and '#' escaped, '$' doubled. */
static void put_make_word(const char *path)
{
    for (; *path; path++) {
        if (*path == ' ' || *path == '#' || *path == '\\') putchar('\\');
        if (*path == '$') putchar('$');
        putchar(*path);
    }
}

/* Prints "OUTPUT: FILES" for every frame, then an empty rule for each
 * file (as gcc -MP does), so that make does not stop when one is removed. */
static void print_deps(const plan *p, const cli *c, sl_scene *const *scenes)
{
    size_t i, k;
    int f;
    for (i = 0; i < p->n; i++) {
        const char *dep;
        put_make_word(p->tasks[i].output);
        putchar(':');
        for (k = 0; (dep = sl_scene_dep(p->tasks[i].scene, k)); k++) {
            putchar(' ');
            put_make_word(dep);
        }
        putchar('\n');
    }
    for (f = 0; f < c->nfiles; f++) {
        const char *dep;
        for (k = 0; (dep = sl_scene_dep(scenes[f], k)); k++) {
            putchar('\n');
            put_make_word(dep);
            fputs(":\n", stdout);
        }
    }
}

/* Whether path's output check says nothing new after the one of prev,
 * which passed: the same directory and extension (so the same format and
 * the same directory probe), and path is not a directory. A job's frames
 * are checked this way at the cost of one stat each, not a probe file. */
static int same_check(const char *path, const char *prev)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    size_t dir = slash ? (size_t)(slash - path) + 1 : 0;
    struct stat st;
    if (!prev || strncmp(path, prev, dir) != 0 || strchr(prev + dir, '/') ||
        !dot || dot < path + dir)
        return 0;
    if (!strrchr(prev, '.') || strcmp(dot, strrchr(prev, '.')) != 0) return 0;
    return !(stat(path, &st) == 0 && S_ISDIR(st.st_mode));
}

/* Every output checked before anything is rendered (sl_output_check):
 * the first bad one of each job is reported. Returns 0, or -1. */
static int plan_check(const plan *p)
{
    const sl_task *bad = NULL;
    const char *good = NULL;
    size_t i;
    for (i = 0; i < p->n; i++) {
        const sl_task *t = &p->tasks[i];
        sl_error e;
        /* a job's frames are next to each other in the list; standard
         * output was checked with the options */
        if ((bad && bad->scene == t->scene && bad->job == t->job) ||
            strcmp(t->output, "-") == 0)
            continue;
        if (same_check(t->output, good) || sl_output_check(t->output, &e) == 0) {
            good = t->output;
            continue;
        }
        cli_message(p->files[i], "error", "job %zu: output '%s': %s", t->job + 1, t->output,
                    e.message);
        bad = t;
    }
    return bad ? -1 : 0;
}

int cli_run(const cli *c, sl_scene *const *scenes, const sl_diag *loaded)
{
    plan p;
    size_t i;
    int status = 0;
    memset(&p, 0, sizeof p);
    if (plan_build(&p, c, scenes) != 0 || plan_check(&p) != 0) {
        plan_free(&p);
        return EXIT_USAGE;
    }
    if (c->check)
        ;
    else if (c->deps)
        print_deps(&p, c, scenes);
    else if (c->list)
        for (i = 0; i < p.n; i++) printf("%s\n", p.tasks[i].output);
    else
        status = render_plan(c, &p, loaded);
    plan_free(&p);
    return status;
}
