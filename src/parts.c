/* A frame made in parts, on threads: see parts.h.
 *
 * Part j is made into slot j % PARTS_SLOTS by one thread at a time (the
 * geometry's passes then run on that thread alone), once the slot's
 * previous part is wholly filled. Band b of part j can be filled once
 * band b has every earlier part, so that each band sees the parts in
 * order while the other bands go on: no thread waits for a part to end
 * before it takes the next part's bands. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "mem.h"
#include "parts.h"
#include "pool.h"

/* One slot: the part it holds and how many of its bands are still to
 * be filled. */
typedef struct part_slot {
    geo_frame *geo;
    ras_table *table;
    int pending;
} part_slot;

/* The parts of one frame, guarded by the pool's lock but for the slots'
 * contents, which the counts hand from the maker to the fillers and
 * back. */
typedef struct parts_run {
    band_pool *pool;
    frame_ctx *fc;
    geo_setup setup;        /* fc's, on one thread */
    geo_parts parts;        /* touched by the maker alone */
    part_slot slot[PARTS_SLOTS];
    int nbands;
    int *upto;              /* per band: the parts filled into it */
    unsigned char *busy;    /* per band: being filled */
    int oldest;             /* the first part not wholly filled */
    int made;               /* the parts made: the next one's number */
    int making, no_more;    /* a part is being made; none is left */
    pthread_cond_t wake;    /* a task ended */
} parts_run;

/* Makes the next part into slot k with its edge table: 1, 0 (no part
 * left) or -1 (out of memory). */
static int make_part(parts_run *r, part_slot *k)
{
    frame_ctx *fc = r->fc;
    int made = geo_part(k->geo, &r->parts);
    if (made <= 0) return made;
    if (band_table(fc, k->geo, k->table)) return -1;
    fc->polys += (long long)k->geo->npolys;
    fc->parts++;
    return 1;
}

/* Counts band b filled with part j; parts wholly filled free their
 * slots. */
static void band_done(parts_run *r, int j, int b)
{
    r->upto[b]++;
    r->slot[j % PARTS_SLOTS].pending--;
    while (r->oldest < r->made && r->slot[r->oldest % PARTS_SLOTS].pending == 0) r->oldest++;
}

/* The next band to fill, oldest part first, into *j and *b: 1, or 0
 * when none can be filled yet. Bands a part does not reach and that
 * have been filled before are counted done on the way (*counted set),
 * which may free a slot. */
static int next_band(parts_run *r, int *j, int *b, int *counted)
{
    int part, k;
    *counted = 0;
    for (part = r->oldest; part < r->made; part++) {
        const ras_table *t = r->slot[part % PARTS_SLOTS].table;
        for (k = 0; k < r->nbands; k++) {
            if (r->upto[k] != part || r->busy[k]) continue;
            if (r->fc->filled[k] && ras_band_empty(t, k)) {
                band_done(r, part, k);
                *counted = 1;
                continue;
            }
            *j = part;
            *b = k;
            return 1;
        }
    }
    return 0;
}

/* Fills band b of part j, the pool's lock held but let go meanwhile. */
static void fill_band(parts_run *r, band_buf *bb, int j, int b)
{
    const part_slot *k = &r->slot[j % PARTS_SLOTS];
    band_pool *p = r->pool;
    int failed;
    r->busy[b] = 1;
    pthread_mutex_unlock(&p->lock);
    failed = band_render(r->fc, k->table, k->geo->surfs, b, bb);
    if (!failed) band_finished(p, bb);
    pthread_mutex_lock(&p->lock);
    r->busy[b] = 0;
    if (failed) p->failed = failed;
    else band_done(r, j, b);
}

/* Makes the next part, the pool's lock held but let go meanwhile. */
static void make_next(parts_run *r)
{
    part_slot *k = &r->slot[r->made % PARTS_SLOTS];
    band_pool *p = r->pool;
    int made;
    r->making = 1;
    pthread_mutex_unlock(&p->lock);
    made = make_part(r, k);
    pthread_mutex_lock(&p->lock);
    r->making = 0;
    if (made < 0) p->failed = 1;
    if (made == 0) r->no_more = 1;
    if (made > 0) {
        k->pending = r->nbands;
        r->made++;
    }
}

/* One task of a worker, the pool's lock held: the next part when its
 * slot is free, else a band, else a wait. Returns 0 when the worker is
 * done. */
static int parts_task(parts_run *r, band_buf *bb)
{
    band_pool *p = r->pool;
    int j, b, counted;
    if (!p->failed && p->cancel && sl_cancel_reason(p->cancel)) p->failed = 2;
    if (p->failed) return 0;
    if (!r->making && !r->no_more && r->made - r->oldest < PARTS_SLOTS) {
        make_next(r);
    } else if (next_band(r, &j, &b, &counted)) {
        fill_band(r, bb, j, b);
    } else if (counted) {
        /* a slot may be free now: look again */
    } else if (r->no_more && r->oldest == r->made) {
        return 0;
    } else {
        pthread_cond_wait(&r->wake, &p->lock);
        return 1;
    }
    pthread_cond_broadcast(&r->wake);
    return 1;
}

/* A worker: tasks until none is left. */
static void *parts_worker(void *arg)
{
    parts_run *r = arg;
    band_pool *p = r->pool;
    band_buf own, *bb;
    int failed;
    memset(&own, 0, sizeof own);
    bb = band_take_buffers(p, &own);
    failed = band_reserve(bb, r->fc);
    pthread_mutex_lock(&p->lock);
    if (failed) p->failed = 1;
    while (parts_task(r, bb)) {}
    band_add_totals(p, bb);
    pthread_cond_broadcast(&r->wake);
    pthread_mutex_unlock(&p->lock);
    band_free(&own);
    return NULL;
}

/* Adds the counters of the geometry from to g's. */
static void add_counts(geo_frame *g, const geo_frame *from)
{
    g->faces_in += from->faces_in;
    g->outside += from->outside;
    g->clipped += from->clipped;
    g->culled += from->culled;
    g->ms_vertices += from->ms_vertices;
    g->ms_faces += from->ms_faces;
}

/* Runs the workers over r. Returns as band_fill. */
static int run_parts(parts_run *r, int threads)
{
    band_pool *p = r->pool;
    if (pthread_mutex_init(&p->lock, NULL)) return 1;
    if (pthread_cond_init(&r->wake, NULL)) {
        pthread_mutex_destroy(&p->lock);
        return 1;
    }
    p->fc = r->fc;
    p->kept_taken = p->spare_taken = 0;
    pool_run(threads, parts_worker, r);
    pthread_cond_destroy(&r->wake);
    pthread_mutex_destroy(&p->lock);
    return p->failed;
}

/* Fills the bands no part reached with the background, by filling an
 * empty edge table in g and t (the already filled bands it passes over),
 * and leaves fc's geometry and table pointing there. Returns as
 * band_fill. */
static int fill_unreached(frame_ctx *fc, geo_frame *g, ras_table *t, int threads, band_pool *p)
{
    int b, n = band_count(fc);
    fc->geo = g;
    fc->table = t;
    for (b = 0; b < n && fc->filled[b]; b++) {}
    if (b == n) return 0;
    g->npolys = 0;
    return band_fill_table(fc, threads, p);
}

int parts_fill(frame_ctx *fc, geo_frame geo[PARTS_SLOTS], ras_table table[PARTS_SLOTS],
               int threads, band_pool *p)
{
    parts_run r;
    int k, failed = 1;
    memset(&r, 0, sizeof r);
    r.pool = p;
    r.fc = fc;
    r.setup = fc->setup;
    r.setup.threads = 1;
    r.nbands = band_count(fc);
    for (k = 0; k < PARTS_SLOTS; k++) {
        r.slot[k].geo = &geo[k];
        r.slot[k].table = &table[k];
        geo_reset_counts(&geo[k]);
    }
    geo_begin(&r.parts, fc->f, &r.setup, PARTS_FACES);
    p->nspare = threads > 1 ? threads - 1 : 0;
    p->spare = p->nspare ? mem_calloc((size_t)p->nspare, sizeof *p->spare) : NULL;
    r.upto = mem_calloc((size_t)r.nbands, sizeof *r.upto);
    r.busy = mem_calloc((size_t)r.nbands, 1);
    if ((p->spare || !p->nspare) && r.upto && r.busy && !(failed = run_parts(&r, threads))) {
        for (k = 1; k < PARTS_SLOTS; k++) add_counts(&geo[0], &geo[k]);
        failed = fill_unreached(fc, &geo[0], &table[0], threads, p);
    }
    for (k = 0; k < p->nspare && p->spare; k++) band_free(&p->spare[k]);
    mem_free(p->spare);
    p->spare = NULL;
    p->nspare = 0;
    mem_free(r.upto);
    mem_free(r.busy);
    return failed;
}
