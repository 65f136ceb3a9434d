/* Tests of the scanline fill (src/raster.c) through its span callback,
 * used here as a coverage counter: every span adds one to each pixel it
 * covers, with no depth test, so a mesh that tiles the viewport must leave
 * exactly 1 in every pixel. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "raster.h"
#include "testsuite.h"

#define W 97
#define H 61

/* A polygon soup under construction, in pixel coordinates. */
typedef struct soup {
    ras_vert v[4096];
    uint32_t idx[16384];
    ras_poly p[4096];
    int nv, ni, np;
} soup;

static int add_vert(soup *s, double x, double y, float attr)
{
    ras_vert *v = &s->v[s->nv];
    memset(v, 0, sizeof *v);
    v->x = ras_snap(x);
    v->y = ras_snap(y);
    v->a[0] = attr;
    return s->nv++;
}

static void add_poly(soup *s, const int *corners, int n)
{
    int i;
    s->p[s->np].first = (uint32_t)s->ni;
    s->p[s->np].n = (uint32_t)n;
    s->p[s->np].tag = (uint32_t)s->np;
    s->p[s->np].na = 1;
    for (i = 0; i < n; i++) s->idx[s->ni++] = (uint32_t)corners[i];
    s->np++;
}

static void add_tri(soup *s, int a, int b, int c)
{
    int k[3];
    k[0] = a; k[1] = b; k[2] = c;
    add_poly(s, k, 3);
}

/* Coverage counts, filled by count_span. */
typedef struct cover {
    int width, height;
    int *n;
    long spans;
} cover;

static void count_span(void *ctx, const ras_span *sp)
{
    cover *c = ctx;
    int x;
    ck_assert_int_ge(sp->y, 0);
    ck_assert_int_lt(sp->y, c->height);
    ck_assert_int_ge(sp->x0, 0);
    ck_assert_int_le(sp->x1, c->width);
    ck_assert_int_lt(sp->x0, sp->x1);
    for (x = sp->x0; x < sp->x1; x++) c->n[sp->y * c->width + x]++;
    c->spans++;
}

/* The raster input of soup s over a width x height image in bands of
 * band_rows rows. */
static ras_input input_of(const soup *s, int width, int height, int band_rows)
{
    ras_input in;
    in.verts = s->v;
    in.vstride = sizeof *s->v;
    in.index = s->idx;
    in.polys = s->p;
    in.npolys = (size_t)s->np;
    in.width = width;
    in.height = height;
    in.band_rows = band_rows;
    in.rows = NULL;
    return in;
}

/* Rasterises soup s over a width x height image in bands of band_rows
 * rows, handing every span to fn with ctx. */
static void scan(const soup *s, int width, int height, int band_rows,
                 ras_span_fn fn, void *ctx)
{
    ras_input in = input_of(s, width, height, band_rows);
    ras_table t;
    ras_work w;
    int b;
    ck_assert_int_eq(ras_table_build(&t, &in), 0);
    ras_work_init(&w);
    for (b = 0; b < t.nbands; b++)
        ck_assert_int_eq(ras_band(&t, b, &w, fn, ctx), 0);
    ras_work_free(&w);
    ras_table_free(&t);
}

/* Fills soup s over a width x height image in bands of band_rows rows and
 * returns the per-pixel counts (caller frees). */
static int *fill(const soup *s, int width, int height, int band_rows)
{
    cover c;
    c.width = width;
    c.height = height;
    c.spans = 0;
    c.n = calloc((size_t)width * height, sizeof *c.n);
    ck_assert_ptr_nonnull(c.n);
    scan(s, width, height, band_rows, count_span, &c);
    return c.n;
}

/* Fills soup s over the W x H viewport in bands of band_rows rows and
 * checks that it covers every pixel exactly once. */
static void assert_covers_once(const soup *s, int band_rows)
{
    int i, *n = fill(s, W, H, band_rows);
    for (i = 0; i < W * H; i++)
        ck_assert_msg(n[i] == 1, "pixel (%d,%d) covered %d times", i % W, i / W, n[i]);
    free(n);
}

static int total(const int *n, int count)
{
    int i, s = 0;
    for (i = 0; i < count; i++) s += n[i];
    return s;
}

/* A deterministic uniform number in [-1, 1). */
static double jitter(unsigned *state)
{
    *state = *state * 1103515245u + 12345u;
    return ((*state >> 8) & 0xffff) / 32768.0 - 1.0;
}

/* Twice the signed area of triangle abc (> 0 for one winding). */
static double area2(const soup *s, int a, int b, int c)
{
    const ras_vert *A = &s->v[a], *B = &s->v[b], *C = &s->v[c];
    return (double)(B->x - A->x) * (C->y - A->y) - (double)(B->y - A->y) * (C->x - A->x);
}

/* A jittered (GX+1) x (GY+1) grid of points over the viewport: border
 * points stay on the border, row CY lies exactly on the pixel-centre line
 * y = 20.5, column CX exactly on x = 40.5, and every third point sits on
 * a pixel centre. Returns the vertex index of point (i, j) in grid[]. */
enum { GX = 12, GY = 9, CX = 5, CY = 3 };

static void jittered_grid(soup *s, int grid[GY + 1][GX + 1], unsigned seed)
{
    int i, j;
    for (j = 0; j <= GY; j++)
        for (i = 0; i <= GX; i++) {
            double x = (double)W * i / GX, y = (double)H * j / GY;
            if (i > 0 && i < GX) x += jitter(&seed) * 0.3 * W / GX;
            if (j > 0 && j < GY) y += jitter(&seed) * 0.3 * H / GY;
            if ((i + j) % 3 == 0 && i > 0 && i < GX && j > 0 && j < GY) {
                x = (int)x + 0.5;
                y = (int)y + 0.5;
            }
            if (i == CX) x = 40.5;
            if (j == CY) y = 20.5;
            grid[j][i] = add_vert(s, x, y, 0.0f);
        }
}

START_TEST(random_triangulation_covers_every_pixel_once)
{
    static soup s;
    int grid[GY + 1][GX + 1], i, j;
    unsigned seed = 7;
    memset(&s, 0, sizeof s);
    jittered_grid(&s, grid, 12345);
    for (j = 0; j < GY; j++)
        for (i = 0; i < GX; i++) {
            int a = grid[j][i], b = grid[j][i + 1], c = grid[j + 1][i + 1], d = grid[j + 1][i];
            /* either diagonal at random, unless it would fold the cell */
            int flip = jitter(&seed) > 0.0;
            if (area2(&s, a, b, c) * area2(&s, a, c, d) <= 0.0) flip = 1;
            if (area2(&s, a, b, d) * area2(&s, b, c, d) <= 0.0) flip = 0;
            /* alternate windings too: the fill must not care */
            if (flip) { add_tri(&s, a, b, d); add_tri(&s, d, c, b); }
            else { add_tri(&s, a, b, c); add_tri(&s, a, d, c); }
        }
    assert_covers_once(&s, 7);
}
END_TEST

START_TEST(fan_around_interior_point_covers_every_pixel_once)
{
    static soup s;
    int rim[64], k, centre;
    memset(&s, 0, sizeof s);
    centre = add_vert(&s, 37.5, 22.5, 0.0f); /* on a pixel centre */
    for (k = 0; k < 64; k++) {
        /* 16 points per side of the viewport rectangle, corners included */
        double t = (k % 16) / 16.0, x, y;
        switch (k / 16) {
        case 0: x = t * W; y = 0; break;
        case 1: x = W; y = t * H; break;
        case 2: x = W - t * W; y = H; break;
        default: x = 0; y = H - t * H; break;
        }
        rim[k] = add_vert(&s, x, y, 0.0f);
    }
    for (k = 0; k < 64; k++) add_tri(&s, centre, rim[k], rim[(k + 1) % 64]);
    assert_covers_once(&s, 16);
}
END_TEST

START_TEST(grid_of_hexagons_covers_every_pixel_once)
{
    /* Each cell of the jittered grid becomes a hexagon: its four corners
     * plus a shared, jittered midpoint on its top and bottom edges, so the
     * polygons have six corners and some are not convex. */
    static soup s;
    int grid[GY + 1][GX + 1], mid[GY + 1][GX], i, j;
    unsigned seed = 99;
    memset(&s, 0, sizeof s);
    jittered_grid(&s, grid, 777);
    for (j = 0; j <= GY; j++)
        for (i = 0; i < GX; i++) {
            const ras_vert *a = &s.v[grid[j][i]], *b = &s.v[grid[j][i + 1]];
            double x = ((a->x + b->x) / 2.0) / RAS_SUB + 0.5;
            double y = ((a->y + b->y) / 2.0) / RAS_SUB + 0.5;
            if (j > 0 && j < GY) y += jitter(&seed) * 1.5;
            mid[j][i] = add_vert(&s, x, y, 0.0f);
        }
    for (j = 0; j < GY; j++)
        for (i = 0; i < GX; i++) {
            int k[6];
            k[0] = grid[j][i]; k[1] = mid[j][i]; k[2] = grid[j][i + 1];
            k[3] = grid[j + 1][i + 1]; k[4] = mid[j + 1][i]; k[5] = grid[j + 1][i];
            add_poly(&s, k, 6);
        }
    assert_covers_once(&s, 5);
}
END_TEST

START_TEST(top_left_rule_on_pixel_centre_square)
{
    /* Square with corners on pixel centres (2.5, 3.5) - (6.5, 7.5): the
     * centres on its left (x = 2.5) and top (y = 3.5) edges are in, those
     * on its right (x = 6.5) and bottom (y = 7.5) edges out: columns 2..5,
     * rows 3..6, 16 pixels. */
    static soup s;
    int k[4], x, y, *n;
    memset(&s, 0, sizeof s);
    k[0] = add_vert(&s, 2.5, 3.5, 0.0f);
    k[1] = add_vert(&s, 6.5, 3.5, 0.0f);
    k[2] = add_vert(&s, 6.5, 7.5, 0.0f);
    k[3] = add_vert(&s, 2.5, 7.5, 0.0f);
    add_poly(&s, k, 4);
    n = fill(&s, 10, 10, 4);
    for (y = 0; y < 10; y++)
        for (x = 0; x < 10; x++) {
            int in = x >= 2 && x <= 5 && y >= 3 && y <= 6;
            ck_assert_msg(n[y * 10 + x] == in, "pixel (%d,%d): %d", x, y, n[y * 10 + x]);
        }
    ck_assert_int_eq(total(n, 100), 16);
    free(n);
}
END_TEST

START_TEST(top_left_rule_on_slanted_edges)
{
    /* Triangle (1.5,1.5) (5.5,1.5) (1.5,5.5): its hypotenuse x + y = 7
     * passes through centres (5.5,1.5), (4.5,2.5), (3.5,3.5), (2.5,4.5);
     * it is a right edge, so they are out. Row 1 (y = 1.5, top edge): x
     * from 1.5 to 5.5 -> columns 1..4; row 2: 1..3; row 3: 1..2; row 4:
     * column 1; row 5 (y = 5.5, bottom vertex): none. 10 pixels. */
    static soup s;
    int *n, row, x;
    static const int last[10] = {0, 4, 3, 2, 1, 0, 0, 0, 0, 0};
    memset(&s, 0, sizeof s);
    add_tri(&s, add_vert(&s, 1.5, 1.5, 0.0f), add_vert(&s, 5.5, 1.5, 0.0f),
            add_vert(&s, 1.5, 5.5, 0.0f));
    n = fill(&s, 10, 10, 3);
    for (row = 0; row < 10; row++)
        for (x = 0; x < 10; x++) {
            int in = x >= 1 && x <= last[row];
            ck_assert_msg(n[row * 10 + x] == in, "pixel (%d,%d)", x, row);
        }
    ck_assert_int_eq(total(n, 100), 10);
    free(n);
}
END_TEST

START_TEST(degenerate_polygon_covers_nothing)
{
    static soup s;
    int *n;
    int k[4];
    memset(&s, 0, sizeof s);
    /* collinear through pixel centres */
    add_tri(&s, add_vert(&s, 1.5, 1.5, 0.0f), add_vert(&s, 5.5, 5.5, 0.0f),
            add_vert(&s, 9.5, 9.5, 0.0f));
    /* collinear along a pixel-centre row and a column */
    add_tri(&s, add_vert(&s, 0.0, 4.5, 0.0f), add_vert(&s, 7.0, 4.5, 0.0f),
            add_vert(&s, 3.0, 4.5, 0.0f));
    add_tri(&s, add_vert(&s, 6.5, 0.0, 0.0f), add_vert(&s, 6.5, 9.0, 0.0f),
            add_vert(&s, 6.5, 3.0, 0.0f));
    /* all corners at one point, and a quad folded onto a segment */
    k[0] = k[1] = k[2] = add_vert(&s, 3.3, 3.3, 0.0f);
    add_poly(&s, k, 3);
    k[0] = add_vert(&s, 1.0, 8.0, 0.0f);
    k[1] = add_vert(&s, 8.0, 1.0, 0.0f);
    k[2] = k[0];
    k[3] = k[1];
    add_poly(&s, k, 4);
    n = fill(&s, 12, 12, 4);
    ck_assert_int_eq(total(n, 144), 0);
    free(n);
}
END_TEST

START_TEST(offscreen_polygons_cover_nothing)
{
    static soup s;
    int *n;
    memset(&s, 0, sizeof s);
    add_tri(&s, add_vert(&s, -50, 2, 0.0f), add_vert(&s, -10, 5, 0.0f),
            add_vert(&s, -30, 40, 0.0f)); /* left */
    add_tri(&s, add_vert(&s, 20, 2, 0.0f), add_vert(&s, 60, 5, 0.0f),
            add_vert(&s, 30, 9, 0.0f)); /* right, x >= 20 > width */
    add_tri(&s, add_vert(&s, 0, -9, 0.0f), add_vert(&s, 20, -9, 0.0f),
            add_vert(&s, 5, -0.6, 0.0f)); /* above: ends before row 0 centre */
    add_tri(&s, add_vert(&s, 0, 16, 0.0f), add_vert(&s, 20, 10.5, 0.0f),
            add_vert(&s, 5, 1e30, 0.0f)); /* below, one corner far away */
    add_tri(&s, add_vert(&s, -1e30, -1e30, 0.0f), add_vert(&s, -1e20, -1e30, 0.0f),
            add_vert(&s, -1e25, -1e12, 0.0f)); /* huge, clamped */
    n = fill(&s, 16, 10, 4);
    ck_assert_int_eq(total(n, 160), 0);
    free(n);
}
END_TEST

/* Polygons between pixel-centre columns (a sliver down column 3's gap,
 * one whose right edge lies on a centre) or between rows cover no centre
 * and are left out of the edge table; one that holds a centre is kept. */
START_TEST(polygons_between_centres_never_enter_the_edge_table)
{
    static soup s;
    ras_input in;
    ras_table t;
    memset(&s, 0, sizeof s);
    add_tri(&s, add_vert(&s, 3.6, 0.0, 0.0f), add_vert(&s, 4.4, 0.0, 0.0f),
            add_vert(&s, 4.0, 9.0, 0.0f));
    add_tri(&s, add_vert(&s, 5.6, 1.0, 0.0f), add_vert(&s, 6.5, 1.0, 0.0f),
            add_vert(&s, 6.5, 9.0, 0.0f));
    add_tri(&s, add_vert(&s, 0.0, 2.6, 0.0f), add_vert(&s, 9.0, 2.6, 0.0f),
            add_vert(&s, 4.0, 3.4, 0.0f));
    add_tri(&s, add_vert(&s, 7.4, 4.0, 0.0f), add_vert(&s, 7.6, 4.0, 0.0f),
            add_vert(&s, 7.5, 5.0, 0.0f));
    in = input_of(&s, 10, 10, 4);
    ck_assert_int_eq(ras_table_build(&t, &in), 0);
    ck_assert_uint_eq(t.row_start[10], 1);
    ck_assert_uint_eq(t.row_polys[0], 3);
    ras_table_free(&t);
}
END_TEST

START_TEST(huge_polygon_covers_image_once)
{
    /* A triangle a million pixels across contains the image, and so does
     * one whose corners are clamped from 1e30: both cover each pixel once
     * with no overflow in the edge arithmetic. */
    static soup s;
    int k;
    for (k = 0; k < 2; k++) {
        double r = k ? 1e30 : 1e6;
        memset(&s, 0, sizeof s);
        add_tri(&s, add_vert(&s, -r, -r, 0.0f), add_vert(&s, r, -r, 0.0f),
                add_vert(&s, 0.3, r, 0.0f));
        assert_covers_once(&s, 8);
    }
}
END_TEST

/* Checks every span of the triangle below against a = x + 2 y at the
 * pixel centre. */
static void check_linear(void *ctx, const ras_span *sp)
{
    int x, *count = ctx;
    for (x = sp->x0; x < sp->x1; x++) {
        double expect = (x + 0.5) + 2.0 * (sp->y + 0.5);
        ck_assert_double_eq_tol(sp->a[0] + (x - sp->x0) * sp->da[0], expect, 1e-6);
        (*count)++;
    }
}

START_TEST(attributes_are_prestepped_to_pixel_centres)
{
    /* Vertices on the subpixel grid carrying a = x + 2 y: a linear function
     * must be reproduced exactly at every covered centre, whichever row
     * and column the spans start on. */
    static soup s;
    int count = 0;
    memset(&s, 0, sizeof s);
    add_tri(&s, add_vert(&s, 1.25, 0.75, 1.25f + 1.5f),
            add_vert(&s, 30.0625, 9.5, 30.0625f + 19.0f),
            add_vert(&s, 7.5, 27.125, 7.5f + 54.25f));
    scan(&s, 32, 32, 8, check_linear, &count);
    /* area = |(28.8125)(26.375) - (8.75)(6.25)| / 2 = 352.62...; the count
     * of covered centres is within a perimeter of it */
    ck_assert_int_gt(count, 300);
    ck_assert_int_lt(count, 400);
}
END_TEST

START_TEST(snap_centre_is_the_centre_of_the_snap)
{
    /* ras_snap_centre is the shortcut of the geometry's face rejection:
     * it must give what snapping and then taking the centre does, for
     * every coordinate: around every centre and grid step, far outside,
     * and not finite. */
    static const int sizes[] = {0, 1, 7, 64, LIM_IMAGE_MAX * LIM_SAMPLES_MAX};
    static const double odd[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e9, -1e9,
                                 0.5, 0.5 - 1.0 / 512, 0.5 + 1.0 / 512, -0.0, 0.0};
    size_t k, i;
    long j;
    for (k = 0; k < sizeof sizes / sizeof *sizes; k++) {
        int n = sizes[k];
        double lo = n > 64 ? n - 3.0 : -3.0, p;
        /* steps of 1/1024 (exact in a double), counted in integers */
        for (j = 0; lo + j / 1024.0 <= n + 3.0; j++) {
            p = lo + j / 1024.0;
            ck_assert_int_eq(ras_snap_centre(p, n), ras_centre_in(ras_snap(p), n));
        }
        for (j = -3 * 1024; j <= 3 * 1024; j++) {
            p = j / 1024.0;
            ck_assert_int_eq(ras_snap_centre(p, n), ras_centre_in(ras_snap(p), n));
        }
        for (i = 0; i < sizeof odd / sizeof *odd; i++) {
            p = odd[i];
            ck_assert_int_eq(ras_snap_centre(p, n), ras_centre_in(ras_snap(p), n));
            p = nextafter(n + 0.5 - 1.0 / 512, -INFINITY);
            ck_assert_int_eq(ras_snap_centre(p, n), ras_centre_in(ras_snap(p), n));
        }
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("raster");
    ts_add(s, "random_triangulation",
           random_triangulation_covers_every_pixel_once, 0);
    ts_add(s, "fan", fan_around_interior_point_covers_every_pixel_once, 0);
    ts_add(s, "hexagon_grid", grid_of_hexagons_covers_every_pixel_once, 0);
    ts_add(s, "top_left_square", top_left_rule_on_pixel_centre_square, 0);
    ts_add(s, "top_left_slanted", top_left_rule_on_slanted_edges, 0);
    ts_add(s, "degenerate", degenerate_polygon_covers_nothing, 0);
    ts_add(s, "offscreen", offscreen_polygons_cover_nothing, 0);
    ts_add(s, "between_centres", polygons_between_centres_never_enter_the_edge_table, 0);
    ts_add(s, "huge", huge_polygon_covers_image_once, 0);
    ts_add(s, "prestep", attributes_are_prestepped_to_pixel_centres, 0);
    ts_add(s, "snap_centre", snap_centre_is_the_centre_of_the_snap, 0);
    return ts_run(s);
}
