/* PLY import (mesh_): ascii, binary_little_endian and binary_big_endian.
 *
 * From element "vertex": x y z of any numeric type, nx ny nz when all three
 * are there, uvs as u v, s t, texture_u texture_v or texture_s texture_t.
 * From element "face": the list vertex_indices (or vertex_index). From
 * element "tristrips": the list vertex_indices, where -1 restarts a strip.
 * Every other element and property, lists included, is read past. Errors
 * name the line for ascii data and the byte offset for binary data. One
 * pass, giving back the file's pages behind it as it goes.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "error.h"
#include "mem.h"
#include "mesh.h"
#include "mesh_io.h"

#define MAX_ELEMENTS 16
#define MAX_PROPS 32

typedef enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 } ply_type;
typedef enum { FMT_ASCII, FMT_LE, FMT_BE } ply_format;
typedef enum { EL_OTHER, EL_VERTEX, EL_FACE, EL_STRIPS } ply_kind;
/* What a property feeds: a vertex attribute, the corner list, or nothing. */
enum { R_NONE = -1, R_X, R_Y, R_Z, R_NX, R_NY, R_NZ, R_U, R_V, R_INDICES, NROLES };

typedef struct ply_prop {
    ply_type type;       /* the value, or a list's items */
    ply_type count_type; /* T_NONE unless a list */
    int role;
} ply_prop;

typedef struct ply_element {
    ply_kind kind;
    char name[32];       /* as the header names it (cut), for messages */
    int line;            /* of its "element" line in the header */
    uint32_t count;
    int nprops;
    ply_prop props[MAX_PROPS];
} ply_element;

typedef struct ply_header {
    ply_format format;
    int has_format, has_vertex;
    int nelements;
    ply_element el[MAX_ELEMENTS];
    int has_role[NROLES];
    uint32_t nverts;
} ply_header;

/* Where the data is being read. line counts newlines for ascii data;
 * kept is where the pages not yet given back start; el is the element
 * whose data is being read (NULL in the header). */
typedef struct ply_reader {
    const char *path;
    sl_error *err;
    const mesh_src *src;
    const unsigned char *base, *p, *end, *kept;
    ply_format format;
    int line;
    const ply_element *el;
} ply_reader;

/* Faces as they are read, in arrays that grow; they become the mesh's. */
typedef struct face_list {
    uint32_t *start, *index;
    uint32_t nf, nc;
    size_t cap_f, cap_c; /* entries start and index have room for */
} face_list;

static const struct {
    const char *name, *alias;
    int size;
} type_info[] = {{"", "", 0},          {"char", "int8", 1},   {"uchar", "uint8", 1},
                 {"short", "int16", 2}, {"ushort", "uint16", 2}, {"int", "int32", 4},
                 {"uint", "uint32", 4}, {"float", "float32", 4}, {"double", "float64", 8}};

static const char *const role_names[][4] = {
    {"x"}, {"y"}, {"z"}, {"nx"}, {"ny"}, {"nz"},
    {"u", "s", "texture_u", "texture_s"}, {"v", "t", "texture_v", "texture_t"}};

/* Reports an error at `at`: the line for ascii; for binary data, which
 * has no lines, the byte offset, placed at the header line of the
 * element being read, which says what the bytes there should hold. */
static int fail_at(const ply_reader *r, const unsigned char *at, const char *fmt, ...)
    SL_PRINTF(3, 4);
static int fail_at(const ply_reader *r, const unsigned char *at, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (r->format == FMT_ASCII) return err_set(r->err, r->path, r->line, 0, NULL, "%s", msg);
    return err_set(r->err, r->path, r->el->line, 0, NULL, "in element '%s' declared here, "
                   "at byte %ld: %s", r->el->name, (long)(at - r->base), msg);
}

/* ---- header ---- */

static int word_is(const char *w, size_t n, const char *s) { return strlen(s) == n && memcmp(w, s, n) == 0; }

/* The next blank-separated word of the line [*p, end): sets *w and
 * returns its length, 0 at the end of the line. */
static size_t next_word(const char **p, const char *end, const char **w)
{
    const char *q = *p;
    while (q < end && (*q == ' ' || *q == '\t' || *q == '\r')) q++;
    *w = q;
    while (q < end && *q != ' ' && *q != '\t' && *q != '\r') q++;
    *p = q;
    return (size_t)(q - *w);
}

static ply_type type_of(const char *w, size_t n)
{
    int t;
    for (t = T_I8; t <= T_F64; t++)
        if (word_is(w, n, type_info[t].name) || word_is(w, n, type_info[t].alias)) return (ply_type)t;
    return T_NONE;
}

/* The role of property name w in an element of kind k. */
static int role_of(ply_kind k, const char *w, size_t n, int list)
{
    int r, i;
    if (k == EL_VERTEX && !list)
        for (r = R_X; r <= R_V; r++)
            for (i = 0; i < 4 && role_names[r][i]; i++)
                if (word_is(w, n, role_names[r][i])) return r;
    if ((k == EL_FACE || k == EL_STRIPS) && list &&
        (word_is(w, n, "vertex_indices") || word_is(w, n, "vertex_index")))
        return R_INDICES;
    return R_NONE;
}

/* Parses "property [list CTYPE] TYPE NAME" after its keyword into the last
 * element. Returns 0, or -1 with the error set. */
static int header_property(ply_reader *r, ply_header *h, const char *p, const char *end)
{
    ply_element *e;
    ply_prop *pr;
    const char *w;
    size_t n = next_word(&p, end, &w);
    if (h->nelements == 0) return fail_at(r, r->p, "property before any element");
    e = h->el + h->nelements - 1;
    if (e->nprops == MAX_PROPS) return fail_at(r, r->p, "more than %d properties", MAX_PROPS);
    pr = e->props + e->nprops++;
    pr->count_type = T_NONE;
    if (word_is(w, n, "list")) {
        n = next_word(&p, end, &w);
        if ((pr->count_type = type_of(w, n)) == T_NONE) goto bad_type;
        n = next_word(&p, end, &w);
    }
    if ((pr->type = type_of(w, n)) == T_NONE) goto bad_type;
    n = next_word(&p, end, &w);
    if (n == 0) return fail_at(r, r->p, "property without a name");
    pr->role = role_of(e->kind, w, n, pr->count_type != T_NONE);
    if (pr->role != R_NONE && pr->role != R_INDICES) {
        if (h->has_role[pr->role]) return fail_at(r, r->p, "property '%.*s' given twice", (int)n, w);
        h->has_role[pr->role] = 1;
    }
    return 0;
bad_type:
    return fail_at(r, r->p, "unknown property type '%.*s'", (int)n, w);
}

/* Parses "element NAME COUNT" after its keyword. Returns 0, or -1. */
static int header_element(ply_reader *r, ply_header *h, const char *p, const char *end)
{
    ply_element *e = h->el + h->nelements;
    const char *w, *c;
    size_t n = next_word(&p, end, &w), nc = next_word(&p, end, &c);
    long long count;
    const char *q = nc ? mesh_scan_int(c, &count) : NULL;
    if (h->nelements == MAX_ELEMENTS) return fail_at(r, r->p, "more than %d elements", MAX_ELEMENTS);
    if (!q || q != c + nc || count < 0 || count >= UINT32_MAX)
        return fail_at(r, r->p, "bad element count '%.*s'", (int)nc, c);
    memset(e, 0, sizeof *e);
    e->count = (uint32_t)count;
    e->line = r->line;
    snprintf(e->name, sizeof e->name, "%.*s", (int)n, w);
    e->kind = word_is(w, n, "vertex") ? EL_VERTEX
              : word_is(w, n, "face") ? EL_FACE
              : word_is(w, n, "tristrips") ? EL_STRIPS
                                       : EL_OTHER;
    if (e->kind == EL_VERTEX) {
        if (h->has_vertex) return fail_at(r, r->p, "a second vertex element");
        h->has_vertex = 1;
        h->nverts = e->count;
    }
    h->nelements++;
    return 0;
}

/* Parses one header line [p, end). Returns 1 at end_header, 0 to go on,
 * -1 with the error set. */
static int header_line(ply_reader *r, ply_header *h, const char *p, const char *end)
{
    const char *w, *f;
    size_t n = next_word(&p, end, &w), nf;
    if (word_is(w, n, "element")) return header_element(r, h, p, end);
    if (word_is(w, n, "property")) return header_property(r, h, p, end);
    if (word_is(w, n, "end_header")) return 1;
    if (n == 0 || word_is(w, n, "comment") || word_is(w, n, "obj_info")) return 0;
    if (!word_is(w, n, "format")) return fail_at(r, r->p, "unknown header line '%.*s'", (int)n, w);
    nf = next_word(&p, end, &f);
    if (word_is(f, nf, "ascii")) h->format = FMT_ASCII;
    else if (word_is(f, nf, "binary_little_endian")) h->format = FMT_LE;
    else if (word_is(f, nf, "binary_big_endian")) h->format = FMT_BE;
    else return fail_at(r, r->p, "unknown format '%.*s'", (int)nf, f);
    h->has_format = 1;
    return 0;
}

/* The fewest bytes the data of element e can take: a list at least its
 * count, an ascii value at least a digit and a separator. */
static uint64_t min_size(const ply_element *e, ply_format f)
{
    uint64_t n = 0;
    int k;
    for (k = 0; k < e->nprops; k++) {
        const ply_prop *pr = e->props + k;
        n += f == FMT_ASCII ? 2 : (uint64_t)type_info[pr->count_type ? pr->count_type : pr->type].size;
    }
    return n * e->count;
}

/* Reads the header; leaves r->p at the first data byte and r->format set.
 * Returns 0, or -1 with the error set. */
static int read_header(ply_reader *r, ply_header *h)
{
    int rc = 0, k;
    uint64_t need = 0;
    memset(h, 0, sizeof *h);
    h->format = FMT_ASCII;
    for (r->line = 1; rc == 0; r->line++) {
        const unsigned char *nl = memchr(r->p, '\n', (size_t)(r->end - r->p));
        if (!nl) return fail_at(r, r->p, "header without end_header");
        rc = r->line == 1 ? 0 : header_line(r, h, (const char *)r->p, (const char *)nl);
        r->p = nl + 1;
    }
    if (rc < 0) return -1;
    if (!h->has_format) return err_set(r->err, r->path, 0, 0, NULL, "header without a format line");
    for (k = R_X; k <= R_Z; k++)
        if (!h->has_role[k])
            return err_set(r->err, r->path, 0, 0, NULL, "no vertex element with x, y and z");
    for (k = 0; k < h->nelements; k++) need += min_size(h->el + k, h->format);
    if (need > (uint64_t)(r->end - r->p) + 1) /* + 1: the last ascii value's separator */
        return err_set(r->err, r->path, 0, 0, NULL,
                       "the header's element counts need more data than the file holds");
    r->format = h->format;
    return 0;
}

/* ---- values ---- */

/* Reads one ascii number of type t. */
static int read_ascii(ply_reader *r, ply_type t, double *out)
{
    const unsigned char *at;
    const char *q;
    while (r->p < r->end && (*r->p == ' ' || *r->p == '\t' || *r->p == '\r' || *r->p == '\n'))
        r->line += *r->p++ == '\n';
    at = r->p;
    if (at == r->end) return fail_at(r, at, "data ends early");
    if (t == T_F32 || t == T_F64) {
        float f = 0;
        q = mesh_scan_float((const char *)at, &f);
        *out = f;
    } else {
        long long i = 0;
        q = mesh_scan_int((const char *)at, &i);
        *out = (double)i;
    }
    if (!q || !(*q == ' ' || *q == '\t' || *q == '\r' || *q == '\n' || q == (const char *)r->end)) {
        int n = 0;
        while (n < 24 && at + n < r->end && at[n] > ' ') n++;
        return fail_at(r, at, "malformed %s '%.*s'", type_info[t].name, n, (const char *)at);
    }
    r->p = (const unsigned char *)q;
    return 0;
}

/* Reads one binary value of type t in the file's byte order. */
static int read_binary(ply_reader *r, ply_type t, double *out)
{
    int size = type_info[t].size, i;
    uint64_t u = 0;
    if (r->end - r->p < size) return fail_at(r, r->p, "data ends early");
    for (i = 0; i < size; i++)
        u |= (uint64_t)r->p[r->format == FMT_LE ? i : size - 1 - i] << (8 * i);
    r->p += size;
    switch (t) {
    case T_I8: *out = (int8_t)u; break;
    case T_U8: *out = (uint8_t)u; break;
    case T_I16: *out = (int16_t)u; break;
    case T_U16: *out = (uint16_t)u; break;
    case T_I32: *out = (int32_t)u; break;
    case T_U32: *out = (uint32_t)u; break;
    case T_F32: {
        uint32_t b = (uint32_t)u;
        float f;
        memcpy(&f, &b, sizeof f);
        *out = f;
        break;
    }
    default: memcpy(out, &u, sizeof *out); break;
    }
    return 0;
}

static int read_value(ply_reader *r, ply_type t, double *out)
{
    return r->format == FMT_ASCII ? read_ascii(r, t, out) : read_binary(r, t, out);
}

/* Reads the item count of list pr, refusing one that the rest of the file
 * cannot hold before anything is sized by it. Returns the count, or -1. */
static long read_count(ply_reader *r, const ply_prop *pr)
{
    const unsigned char *at = r->p;
    /* the least bytes an item takes: its size, or one digit */
    long item = r->format == FMT_ASCII ? 1 : (long)type_info[pr->type].size;
    double n;
    if (read_value(r, pr->count_type, &n) < 0) return -1;
    if (!(n >= 0 && n <= 0x7fffffff) || n != (long)n)
        return fail_at(r, at, "bad list count %g", n);
    if ((long)n > (r->end - r->p) / item)
        return fail_at(r, at, "list of %ld items: more than the file holds", (long)n);
    return (long)n;
}

/* Reads past one property (all the items of a list). */
static int skip_prop(ply_reader *r, const ply_prop *pr)
{
    double x;
    long n = pr->count_type == T_NONE ? 1 : read_count(r, pr);
    if (n < 0) return -1;
    if (r->format != FMT_ASCII) {
        if (r->end - r->p < (ptrdiff_t)n * type_info[pr->type].size)
            return fail_at(r, r->p, "data ends early");
        r->p += (size_t)n * type_info[pr->type].size;
        return 0;
    }
    while (n-- > 0)
        if (read_value(r, pr->type, &x) < 0) return -1;
    return 0;
}

/* ---- elements ---- */

/* Called after each vertex or element item: the data before r->p is done. */
static void done(ply_reader *r)
{
    r->kept = (const unsigned char *)mesh_src_done(r->src, (const char *)r->kept,
                                                   (const char *)r->p);
}

/* Reads the vertex element into m (allocated for it). */
static int read_vertices(ply_reader *r, const ply_element *e, mesh *m)
{
    uint32_t v;
    int k;
    for (v = 0; v < e->count; v++) {
        float a[R_V + 1] = {0};
        for (k = 0; k < e->nprops; k++) {
            const ply_prop *pr = e->props + k;
            const unsigned char *at = r->p;
            double x;
            if (pr->role == R_NONE) {
                if (skip_prop(r, pr) < 0) return -1;
                continue;
            }
            if (read_value(r, pr->type, &x) < 0) return -1;
            if (!(x >= -FLT_MAX && x <= FLT_MAX))
                return fail_at(r, at, "vertex %u: coordinate is not a finite float", v);
            a[pr->role] = (float)x;
        }
        m->pos[v] = v3(a[R_X], a[R_Y], a[R_Z]);
        if (m->nrm) m->nrm[v] = v3(a[R_NX], a[R_NY], a[R_NZ]);
        if (m->uv) m->uv[v] = (vec2){a[R_U], a[R_V]};
        done(r);
    }
    return 0;
}

/* Makes room for nf more faces and nc more corners. Returns 0, or -1. */
static int fl_reserve(face_list *fl, uint64_t nf, uint64_t nc)
{
    uint64_t want_f = (uint64_t)fl->nf + nf + 1, want_c = (uint64_t)fl->nc + nc;
    uint32_t *s, *x;
    if (want_f >= UINT32_MAX || want_c >= UINT32_MAX) return -1;
    if (!(s = arr_grow(fl->start, &fl->cap_f, (size_t)want_f, sizeof *s))) return -1;
    fl->start = s;
    if (!(x = arr_grow(fl->index, &fl->cap_c, (size_t)want_c, sizeof *x))) return -1;
    fl->index = x;
    return 0;
}

/* Reads one vertex index: an integer in range, or -1 when allowed. */
static int read_index(ply_reader *r, ply_type t, uint32_t nverts, int allow_restart, long *out)
{
    const unsigned char *at = r->p;
    double x;
    if (read_value(r, t, &x) < 0) return -1;
    if (allow_restart && x == -1) {
        *out = -1;
        return 0;
    }
    if (!(x >= 0 && x < nverts) || x != (long)x)
        return fail_at(r, at, "index %g out of range (mesh has %u vertices)", x, nverts);
    *out = (long)x;
    return 0;
}

/* Appends the triangles of one strip list. -1 restarts the strip; every
 * second triangle swaps its first two corners so all keep the strip's
 * orientation; a triangle with a repeated corner only joins strips and is
 * dropped, but still counts for the alternation. */
static int read_strip(ply_reader *r, const ply_prop *pr, uint32_t nverts, face_list *fl)
{
    long n = read_count(r, pr), i, k = 0, a = 0, b = 0, c;
    if (n < 0) return -1;
    if (fl_reserve(fl, (uint64_t)n, 3 * (uint64_t)n) < 0)
        return fail_at(r, r->p, "out of memory");
    for (i = 0; i < n; i++) {
        if (read_index(r, pr->type, nverts, 1, &c) < 0) return -1;
        if (c < 0) {
            k = 0;
            continue;
        }
        if (k >= 2 && a != b && b != c && a != c) {
            uint32_t *x = fl->index + fl->nc;
            fl->start[fl->nf++] = fl->nc;
            x[0] = (uint32_t)(k % 2 ? b : a);
            x[1] = (uint32_t)(k % 2 ? a : b);
            x[2] = (uint32_t)c;
            fl->nc += 3;
        }
        a = b;
        b = c;
        k++;
    }
    return 0;
}

/* Appends one face list as a polygon. */
static int read_polygon(ply_reader *r, const ply_prop *pr, uint32_t nverts, face_list *fl)
{
    const unsigned char *at = r->p;
    long n = read_count(r, pr), i, c;
    if (n < 0) return -1;
    if (n < 3) return fail_at(r, at, "face %u: %ld corners (a face needs at least 3)", fl->nf, n);
    if (fl_reserve(fl, 1, (uint64_t)n) < 0) return fail_at(r, at, "out of memory");
    for (i = 0; i < n; i++) {
        if (read_index(r, pr->type, nverts, 0, &c) < 0) return -1;
        fl->index[fl->nc + i] = (uint32_t)c;
    }
    fl->start[fl->nf++] = fl->nc;
    fl->nc += (uint32_t)n;
    return 0;
}

/* Reads a face or tristrips element, or reads past any other. An element
 * without properties holds no data, however many items it counts. */
static int read_element(ply_reader *r, const ply_element *e, uint32_t nverts, face_list *fl)
{
    uint32_t i;
    int k;
    if (e->nprops == 0) return 0;
    if (e->kind == EL_FACE && fl_reserve(fl, e->count, 3 * (uint64_t)e->count) < 0)
        return fail_at(r, r->p, "out of memory");
    for (i = 0; i < e->count; i++) {
        for (k = 0; k < e->nprops; k++) {
            const ply_prop *pr = e->props + k;
            int rc = pr->role != R_INDICES ? skip_prop(r, pr)
                     : e->kind == EL_FACE  ? read_polygon(r, pr, nverts, fl)
                                           : read_strip(r, pr, nverts, fl);
            if (rc < 0) return -1;
        }
        done(r);
    }
    return 0;
}

/* Hands the face arrays, shrunk to size, to the mesh. */
static void fl_move(face_list *fl, mesh *m)
{
    uint32_t *s = mem_realloc(fl->start, ((size_t)fl->nf + 1) * sizeof *s);
    uint32_t *x = mem_realloc(fl->index, (fl->nc ? fl->nc : 1) * sizeof *x);
    mem_free(m->face_start);
    mem_free(m->index);
    m->face_start = s ? s : fl->start;
    m->index = x ? x : fl->index;
    m->nfaces = fl->nf;
    m->face_start[fl->nf] = fl->nc;
    memset(fl, 0, sizeof *fl);
}

/* The faces the header promises, strips counted as one each. */
static double faces_of(const ply_header *h)
{
    double n = 0;
    int k;
    for (k = 0; k < h->nelements; k++)
        if (h->el[k].kind == EL_FACE || h->el[k].kind == EL_STRIPS) n += h->el[k].count;
    return n;
}

int mesh_load_ply(mesh *m, const char *path, const mesh_src *src, sl_error *err)
{
    ply_reader r;
    ply_header *h = mem_malloc(sizeof *h);
    face_list fl = {0};
    int k;
    memset(m, 0, sizeof *m);
    r.path = path;
    r.err = err;
    r.src = src;
    r.base = r.p = r.kept = (const unsigned char *)src->data;
    r.end = r.base + src->len;
    r.format = FMT_ASCII;
    r.el = NULL;
    if (!h) {
        err_set(err, path, 0, 0, NULL, "out of memory");
        goto fail;
    }
    if (read_header(&r, h) < 0 || mesh_afford(path, h->nverts, faces_of(h), 3 * faces_of(h),
                                              err) < 0)
        goto fail;
    if (mesh_alloc(m, h->nverts, 0, 0, h->has_role[R_NX] && h->has_role[R_NY] && h->has_role[R_NZ],
                   h->has_role[R_U] && h->has_role[R_V]) < 0 ||
        fl_reserve(&fl, 0, 0) < 0) {
        err_set(err, path, 0, 0, NULL, "out of memory");
        goto fail;
    }
    for (k = 0; k < h->nelements; k++) {
        int rc;
        r.el = h->el + k;
        rc = h->el[k].kind == EL_VERTEX ? read_vertices(&r, h->el + k, m)
                                            : read_element(&r, h->el + k, h->nverts, &fl);
        if (rc < 0) goto fail;
    }
    fl_move(&fl, m);
    mem_free(h);
    return 0;
fail:
    mem_free(fl.start);
    mem_free(fl.index);
    mem_free(h);
    mesh_free(m);
    return -1;
}
