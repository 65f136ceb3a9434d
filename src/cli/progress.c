/* Progress and figures of a run (prog_): a live line on a terminal that
 * moves with the bands of a long frame and across frames, rendered and
 * skipped frames counted apart; one line per frame off a terminal; the
 * --stats lines in frame order and their summary. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

/* Redraws of the live line at most this often, in seconds: a terminal is
 * slower than a frame of bands. */
#define REDRAW 0.1

static double since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + (double)(t.tv_nsec - t0->tv_nsec) / 1e9;
}

int prog_init(prog *g, size_t total, int live, int lines, int stats)
{
    memset(g, 0, sizeof *g);
    g->total = total;
    g->live = live;
    g->lines = lines && !live;
    g->stats = stats;
    clock_gettime(CLOCK_MONOTONIC, &g->start);
    if (stats && total && !(g->pending = calloc(total, sizeof *g->pending))) return -1;
    return 0;
}

/* The fraction of the frames in flight that their bands say is done. */
static double partial(const prog *g)
{
    double sum = 0;
    int i;
    for (i = 0; i < PROG_FLIGHT; i++) sum += g->flight[i].fraction;
    return sum;
}

/* "M:SS" of seconds s into buf. */
static const char *clock_text(char *buf, size_t size, double s)
{
    long t = s > 0 ? (long)(s + 0.5) : 0;
    snprintf(buf, size, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

/* The live line: frames rendered and skipped, the share of the frames in
 * flight, the rate of rendering (skipped frames cost nothing, so they do
 * not count) and the time the rest will take at that rate. */
static void draw(prog *g, int force)
{
    double s = since(&g->start), work = (double)g->rendered + partial(g);
    double todo = (double)(g->total - g->rendered - g->skipped - g->failed);
    double rate = s > 0 ? work / s : 0;
    char left[32];
    if (!g->live || (!force && s - g->drawn < REDRAW)) return;
    g->drawn = s;
    g->dirty = 1;
    fprintf(stderr, "\r%zu/%zu rendered", g->rendered, g->total);
    if (g->skipped) fprintf(stderr, ", %zu skipped", g->skipped);
    if (g->failed) fprintf(stderr, ", %zu failed", g->failed);
    if (rate > 0)
        fprintf(stderr, ", %.2f frames/s, %s left ", rate,
                clock_text(left, sizeof left, (todo - partial(g)) / rate));
    else
        fputs(" ", stderr);
    fflush(stderr);
}

/* The slot of in-flight frame index (made when new); NULL when full. */
static prog_flight *slot(prog *g, size_t index)
{
    int i, empty = -1;
    for (i = 0; i < PROG_FLIGHT; i++) {
        if (g->flight[i].busy && g->flight[i].index == index) return &g->flight[i];
        if (!g->flight[i].busy && empty < 0) empty = i;
    }
    if (empty < 0) return NULL;
    g->flight[empty].busy = 1;
    g->flight[empty].index = index;
    return &g->flight[empty];
}

void prog_band(prog *g, size_t index, int done, int total)
{
    prog_flight *f = slot(g, index);
    if (f && total > 0) f->fraction = (double)done / total;
    draw(g, 0);
}

/* The --stats figures of st, the phases' milliseconds last, into s (n
 * bytes: twelve numbers of at most a few dozen characters each fit in
 * STATS_TEXT_MAX). */
#define STATS_TEXT_MAX 640
static void stats_text(char *s, size_t n, const sl_stats *st)
{
    snprintf(s, n, "faces %lld, polygons drawn %lld, spans %lld, samples shaded %lld, "
                    "parts %lld, %.1f ms (evaluate %.1f, vertices %.1f, faces %.1f, "
                    "table %.1f, fill %.1f, write %.1f)", st->faces_in, st->polygons_drawn,
                    st->spans, st->samples, st->parts, st->ms, st->ms_evaluate, st->ms_vertices,
                    st->ms_faces, st->ms_table, st->ms_fill, st->ms_write);
}

/* The --stats line of a rendered frame, malloc'd (NULL: out of memory). */
static char *stats_line(const char *output, const sl_stats *st)
{
    char figures[STATS_TEXT_MAX], *s;
    size_t size;
    stats_text(figures, sizeof figures, st);
    size = strlen(output) + strlen(figures) + sizeof ": \n";
    if (!(s = malloc(size))) return NULL;
    snprintf(s, size, "%s: %s\n", output, figures);
    return s;
}

/* Prints the stats lines that are next in frame order. A frame with no
 * line (skipped or failed) holds an empty string. */
static void flush_stats(prog *g)
{
    while (g->next < g->total && g->pending[g->next]) {
        fputs(g->pending[g->next], stdout);
        free(g->pending[g->next]);
        g->pending[g->next++] = NULL;
    }
    fflush(stdout);
}

/* Records the stats of task index (rendered when st is non-NULL). */
static void add_stats(prog *g, size_t index, const char *output, const sl_stats *st)
{
    char *line = st ? stats_line(output, st) : NULL;
    if (st) {
        g->sum.faces_in += st->faces_in;
        g->sum.polygons_drawn += st->polygons_drawn;
        g->sum.spans += st->spans;
        g->sum.samples += st->samples;
        g->sum.parts += st->parts;
        g->sum.ms += st->ms;
        g->sum.ms_evaluate += st->ms_evaluate;
        g->sum.ms_vertices += st->ms_vertices;
        g->sum.ms_faces += st->ms_faces;
        g->sum.ms_table += st->ms_table;
        g->sum.ms_fill += st->ms_fill;
        g->sum.ms_write += st->ms_write;
    }
    g->pending[index] = line ? line : calloc(1, 1);
    if (g->pending[index]) flush_stats(g);
}

void prog_frame(prog *g, const char *output, const sl_task_result *r)
{
    prog_flight *f = slot(g, r->index);
    if (f) memset(f, 0, sizeof *f);
    if (r->skipped) g->skipped++;
    else if (r->failed) g->failed++;
    else g->rendered++;
    if (g->stats) add_stats(g, r->index, output, r->failed || r->skipped ? NULL : &r->stats);
    if (g->lines)
        fprintf(stderr, "scanlit: %zu/%zu %s %s\n", g->rendered + g->skipped + g->failed,
                g->total, r->skipped ? "skipped" : r->failed ? "failed" : "rendered", output);
    draw(g, 0);
}

void prog_interrupt_line(prog *g)
{
    if (g->dirty) fputc('\n', stderr);
    g->dirty = 0;
}

void prog_finish(prog *g)
{
    char t[32];
    double s = since(&g->start);
    if (g->stats) {
        char line[STATS_TEXT_MAX];
        stats_text(line, sizeof line, &g->sum);
        printf("total: %zu frames rendered, %s\n", g->rendered, line);
        fflush(stdout);
    }
    if (!g->live && !g->lines) return;
    draw(g, 1);
    prog_interrupt_line(g);
    fprintf(stderr, "scanlit: %zu rendered, %zu skipped, %zu failed in %s (%.1f s)\n",
            g->rendered, g->skipped, g->failed, clock_text(t, sizeof t, s), s);
}

void prog_free(prog *g)
{
    size_t i;
    for (i = 0; g->pending && i < g->total; i++) free(g->pending[i]);
    free(g->pending);
    g->pending = NULL;
}
