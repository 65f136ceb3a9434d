/* Edge table, active edge table and span walking. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "mem.h"
#include "raster.h"

/* An edge of an active polygon, from its upper to its lower end whichever
 * polygon owns it. Its x at the current row is the exact rational
 * ei + ef / dy grid units (0 <= ef < dy), stepped by qi + qf / dy per
 * row; attributes a[] are stepped by da[]. */
typedef struct ras_edge {
    int64_t ei, ef, qi, qf, dy;
    int32_t ys, ye; /* rows ys <= row < ye, within the band */
    double a[ATTR_MAX], da[ATTR_MAX];
} ras_edge;

/* An active polygon: its edges are edges[e0 .. e0+ne-1]. */
typedef struct ras_active {
    uint32_t poly;
    int32_t y1; /* one past its last row in the band */
    size_t e0, ne;
} ras_active;

/* Floor and ceiling of a / b for b > 0 (C division truncates). */
static int64_t floor_div(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

static int64_t ceil_div(int64_t a, int64_t b) { return -floor_div(-a, b); }

void ras_poly_rows(const ras_input *in, const ras_poly *p, int32_t *rows)
{
    int32_t xlo = RAS_LIMIT, xhi = -RAS_LIMIT, ylo = RAS_LIMIT, yhi = -RAS_LIMIT;
    int y0, y1;
    uint32_t i;
    rows[0] = rows[1] = 0;
    if (p->n < 3) return;
    for (i = 0; i < p->n; i++) {
        const ras_vert *v = ras_vert_at(in, in->index[p->first + i]);
        if (v->x < xlo) xlo = v->x;
        if (v->x > xhi) xhi = v->x;
        if (v->y < ylo) ylo = v->y;
        if (v->y > yhi) yhi = v->y;
    }
    if (!ras_box_holds_centre(xlo, xhi, ylo, yhi, in->width, in->height)) return;
    ras_centres(ylo, yhi, in->height, &y0, &y1);
    rows[0] = y0;
    rows[1] = y1;
}

/* Counts (pass 0) or files (pass 1) every polygon into its first row and
 * into each later band it reaches. Filing walks backwards, decrementing
 * the inclusive prefix sums, so each bucket keeps submission order. */
static void table_pass(ras_table *t, int pass)
{
    const int32_t *band_of = t->band_of;
    size_t k;
    for (k = t->in.npolys; k-- > 0;) {
        int y0 = t->rows[2 * k], y1 = t->rows[2 * k + 1], b;
        if (y0 >= y1) continue;
        if (pass == 0) t->row_start[y0]++;
        else t->row_polys[--t->row_start[y0]] = (uint32_t)k;
        for (b = band_of[y0] + 1; b <= band_of[y1 - 1]; b++) {
            if (pass == 0) t->carry_start[b]++;
            else t->carry_polys[--t->carry_start[b]] = (uint32_t)k;
        }
    }
}

static void prefix_sum(size_t *a, size_t n)
{
    size_t i;
    for (i = 1; i < n; i++) a[i] += a[i - 1];
}

int ras_table_rebuild(ras_table *t, const ras_input *in)
{
    int h = in->height > 0 ? in->height : 0, r, b, next;
    size_t k;
    void *tmp;
    if (in->npolys > UINT32_MAX) return -1;
    t->in = *in;
    if (t->in.band_rows < 1) t->in.band_rows = 1;
    t->nbands = (h + t->in.band_rows - 1) / t->in.band_rows;
    if (ARR_RESERVE(t->row_start, t->cap_row_start, (size_t)h + 1, tmp) ||
        ARR_RESERVE(t->carry_start, t->cap_carry_start, (size_t)t->nbands + 1, tmp) ||
        ARR_RESERVE(t->band_of, t->cap_band_of, (size_t)h + 1, tmp) ||
        (!in->rows && ARR_RESERVE(t->own_rows, t->cap_own_rows, 2 * in->npolys + 2, tmp)))
        goto fail;
    for (r = b = 0, next = t->in.band_rows; r < h; r++) {
        if (r == next) b++, next += t->in.band_rows;
        t->band_of[r] = b;
    }
    memset(t->row_start, 0, ((size_t)h + 1) * sizeof *t->row_start);
    memset(t->carry_start, 0, ((size_t)t->nbands + 1) * sizeof *t->carry_start);
    if (!in->rows)
        for (k = 0; k < in->npolys; k++) ras_poly_rows(in, &in->polys[k], &t->own_rows[2 * k]);
    t->rows = in->rows ? in->rows : t->own_rows;
    table_pass(t, 0);
    prefix_sum(t->row_start, (size_t)h + 1);
    prefix_sum(t->carry_start, (size_t)t->nbands + 1);
    if (ARR_RESERVE(t->row_polys, t->cap_row_polys, t->row_start[h] + 1, tmp) ||
        ARR_RESERVE(t->carry_polys, t->cap_carry_polys, t->carry_start[t->nbands] + 1, tmp))
        goto fail;
    table_pass(t, 1);
    return 0;
fail:
    t->in.npolys = 0;
    t->nbands = 0;
    return -1;
}

int ras_table_build(ras_table *t, const ras_input *in)
{
    memset(t, 0, sizeof *t);
    if (ras_table_rebuild(t, in) == 0) return 0;
    ras_table_free(t);
    return -1;
}

void ras_table_free(ras_table *t)
{
    mem_free(t->row_start);
    mem_free(t->row_polys);
    mem_free(t->carry_start);
    mem_free(t->carry_polys);
    mem_free(t->own_rows);
    mem_free(t->band_of);
    memset(t, 0, sizeof *t);
}

void ras_work_init(ras_work *w) { memset(w, 0, sizeof *w); }

void ras_work_free(ras_work *w)
{
    mem_free(w->act);
    mem_free(w->edges);
    mem_free(w->order);
    ras_work_init(w);
}

/* Makes e the edge top -> bot positioned at row ys: x exactly, attributes
 * prestepped from the upper vertex to the row's pixel centres. */
static void edge_init(ras_edge *e, const ras_vert *top, const ras_vert *bot,
                      int ys, int ye, int na)
{
    int64_t dy = (int64_t)bot->y - top->y, dx = (int64_t)bot->x - top->x;
    int64_t off = (int64_t)ys * RAS_SUB - top->y;
    int64_t num = (int64_t)top->x * dy + off * dx;
    double t = (double)off / (double)dy;
    int k;
    e->dy = dy;
    e->ei = floor_div(num, dy);
    e->ef = num - e->ei * dy;
    e->qi = floor_div(dx * RAS_SUB, dy);
    e->qf = dx * RAS_SUB - e->qi * dy;
    e->ys = ys;
    e->ye = ye;
    for (k = 0; k < na; k++) {
        double d = (double)bot->a[k] - (double)top->a[k];
        e->a[k] = top->a[k] + t * d;
        e->da[k] = d * RAS_SUB / (double)dy;
    }
}

static void edge_step(ras_edge *e, int na)
{
    int k;
    e->ei += e->qi;
    e->ef += e->qf;
    if (e->ef >= e->dy) { e->ef -= e->dy; e->ei++; }
    for (k = 0; k < na; k++) e->a[k] += e->da[k];
}

/* The first column whose centre is at or right of the edge: ceil(x / SUB).
 * A non-zero ef means x lies strictly between two grid points. */
static int64_t edge_col(const ras_edge *e)
{
    return e->ef ? floor_div(e->ei, RAS_SUB) + 1 : ceil_div(e->ei, RAS_SUB);
}

/* The edge's x in pixels from the column-0 centre, for attribute prestep. */
static double edge_x(const ras_edge *e)
{
    return ((double)e->ei + (double)e->ef / (double)e->dy) / RAS_SUB;
}

/* Exact x order (ef < dy, so the products fit: see lim.h). */
static int edge_less(const ras_edge *a, const ras_edge *b)
{
    if (a->ei != b->ei) return a->ei < b->ei;
    return a->ef * b->dy < b->ef * a->dy;
}

/* Makes room in w for n more edges, a crossing order of n and one more
 * active polygon. Returns -1 when out of memory (w stays valid). */
static int work_reserve(ras_work *w, size_t n)
{
    ras_edge *e = arr_grow(w->edges, &w->cap_edges, w->nedges + n, sizeof *e);
    uint32_t *o;
    ras_active *a;
    if (!e) return -1;
    w->edges = e;
    o = arr_grow(w->order, &w->cap_order, n, sizeof *o);
    if (!o) return -1;
    w->order = o;
    a = arr_grow(w->act, &w->cap_act, w->nact + 1, sizeof *a);
    if (!a) return -1;
    w->act = a;
    return 0;
}

/* Makes the edges of polygon pi, which becomes active at row (the row of
 * its first centre, or the band's first row), and appends it to the
 * active list. Returns -1 when out of memory. */
static int activate(const ras_table *t, ras_work *w, uint32_t pi, int row, int r1)
{
    const ras_input *in = &t->in;
    const ras_poly *p = &in->polys[pi];
    size_t e0 = w->nedges;
    uint32_t i;
    int y1 = t->rows[2 * (size_t)pi + 1];
    if (y1 > r1) y1 = r1;
    if (row >= y1) return 0; /* also every polygon of fewer than 3 corners */
    if (work_reserve(w, p->n)) return -1;
    for (i = 0; i < p->n; i++) {
        /* the next corner, the first after the last: no division */
        const ras_vert *a = ras_vert_at(in, in->index[p->first + i]);
        const ras_vert *b = ras_vert_at(in, in->index[p->first + (i + 1 < p->n ? i + 1 : 0)]);
        const ras_vert *top = a->y < b->y ? a : b, *bot = a->y < b->y ? b : a;
        int64_t ys = ceil_div(top->y, RAS_SUB), ye = ceil_div(bot->y, RAS_SUB);
        if (ys < row) ys = row;
        if (ye > y1) ye = y1;
        if (ys >= ye) continue; /* horizontal, or between row centres */
        edge_init(&w->edges[w->nedges++], top, bot, (int)ys, (int)ye, (int)p->na);
    }
    if (w->nedges == e0) return 0;
    w->act[w->nact].poly = pi;
    w->act[w->nact].y1 = y1;
    w->act[w->nact].e0 = e0;
    w->act[w->nact].ne = w->nedges - e0;
    w->nact++;
    return 0;
}

/* Hands the span between crossings l and r of row to fn: the columns
 * whose centres satisfy l <= x < r, scissored to the image, with the
 * attributes prestepped to the first centre. */
static void emit_span(const ras_input *in, const ras_poly *p, const ras_edge *l,
                      const ras_edge *r, int row, ras_span_fn fn, void *ctx)
{
    int64_t c0 = edge_col(l), c1 = edge_col(r);
    double xl, dx, inv, t, lstep;
    ras_span s;
    int k;
    if (c0 < 0) c0 = 0;
    if (c1 > in->width) c1 = in->width;
    if (c0 >= c1) return;
    xl = edge_x(l);
    dx = edge_x(r) - xl;
    inv = dx > 0.0 ? 1.0 / dx : 0.0; /* a sliver may round to zero width */
    t = ((double)c0 - xl) * inv;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    s.y = row;
    s.x0 = (int)c0;
    s.x1 = (int)c1;
    s.poly = (uint32_t)(p - in->polys);
    s.tag = p->tag;
    s.na = (int)p->na;
    for (k = 0; k < s.na; k++) {
        double d = r->a[k] - l->a[k];
        s.a[k] = l->a[k] + t * d;
        s.da[k] = d * inv;
    }
    /* down the left edge: the row's step less the x it moves by */
    lstep = p->dady ? ((double)l->qi + (double)l->qf / (double)l->dy) / RAS_SUB : 0.0;
    for (k = 0; p->dady && k < s.na; k++) s.dady[k] = l->da[k] - s.da[k] * lstep;
    fn(ctx, &s);
}

/* One row of active polygon a: sorts the crossings of its edges that span
 * this row, pairs them even-odd into spans, then steps those edges. */
static void scan_poly(const ras_table *t, ras_work *w, const ras_active *a,
                      int row, ras_span_fn fn, void *ctx)
{
    const ras_poly *p = &t->in.polys[a->poly];
    ras_edge *e = w->edges + a->e0;
    uint32_t *ord = w->order;
    size_t i, m = 0;
    for (i = 0; i < a->ne; i++) {
        size_t pos;
        if (row < e[i].ys || row >= e[i].ye) continue;
        for (pos = m++; pos > 0 && edge_less(&e[i], &e[ord[pos - 1]]); pos--)
            ord[pos] = ord[pos - 1];
        ord[pos] = (uint32_t)i;
    }
    for (i = 0; i + 1 < m; i += 2)
        emit_span(&t->in, p, &e[ord[i]], &e[ord[i + 1]], row, fn, ctx);
    for (i = 0; i < m; i++) edge_step(&e[ord[i]], (int)p->na);
}

/* Moves the active polygons' edges to the front of the edge array, in
 * order (survivors only move towards the front). */
static void compact(ras_work *w)
{
    size_t i, ne = 0;
    for (i = 0; i < w->nact; i++) {
        ras_active *a = &w->act[i];
        if (ne != a->e0) memmove(w->edges + ne, w->edges + a->e0, a->ne * sizeof *w->edges);
        a->e0 = ne;
        ne += a->ne;
    }
    w->nedges = ne;
}

/* Drops polygons that end before next_row. Their edges stay where they
 * are until they outnumber the live ones: moving every edge behind a
 * finished polygon on each row would cost more than the spans. */
static void retire(ras_work *w, int next_row)
{
    size_t i, nact = 0, live = 0;
    for (i = 0; i < w->nact; i++) {
        if (w->act[i].y1 <= next_row) continue;
        live += w->act[i].ne;
        w->act[nact++] = w->act[i];
    }
    w->nact = nact;
    if (2 * live < w->nedges) compact(w);
}

int ras_band(const ras_table *t, int b, ras_work *w, ras_span_fn fn, void *ctx)
{
    int r0 = b * t->in.band_rows, r1 = r0 + t->in.band_rows, row;
    size_t i;
    if (b < 0 || b >= t->nbands) return 0;
    if (r1 > t->in.height) r1 = t->in.height;
    w->nact = w->nedges = 0;
    for (i = t->carry_start[b]; i < t->carry_start[b + 1]; i++)
        if (activate(t, w, t->carry_polys[i], r0, r1)) return -1;
    for (row = r0; row < r1; row++) {
        for (i = t->row_start[row]; i < t->row_start[row + 1]; i++)
            if (activate(t, w, t->row_polys[i], row, r1)) return -1;
        for (i = 0; i < w->nact; i++) scan_poly(t, w, &w->act[i], row, fn, ctx);
        retire(w, row + 1);
    }
    return 0;
}

int ras_band_empty(const ras_table *t, int b)
{
    int r0 = b * t->in.band_rows, r1 = r0 + t->in.band_rows;
    if (b < 0 || b >= t->nbands) return 1;
    if (r1 > t->in.height) r1 = t->in.height;
    return t->carry_start[b] == t->carry_start[b + 1] &&
           t->row_start[r0] == t->row_start[r1];
}
