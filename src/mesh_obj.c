/* Wavefront OBJ import (mesh_).
 *
 * Read: v (x y z, then an optional w or r g b that are checked and
 * dropped), vt (u [v [w]]), vn, f (v, v/vt, v//vn, v/vt/vn, negative
 * indices relative to the attributes read so far, any number of corners).
 * Accepted and ignored: o g s usemtl mtllib l p, and the free-form geometry
 * and display statements of the OBJ specification (vp cstype deg bmat step
 * curv curv2 surf parm trim hole scrv sp end con mg bevel c_interp d_interp
 * lod maplib usemap shadow_obj trace_obj ctech stech). '#' starts a comment
 * anywhere. Any other statement, a malformed number or an index out of
 * range is an error naming file:line.
 *
 * Two passes over the buffer: the first counts statements and corners so
 * that every array is allocated once at its exact size. Each pass gives
 * back the file's pages behind it as it goes (mesh_src_done), so the peak
 * is the mesh and a step of the file, not both whole. A mesh has uvs when
 * any corner names a vt (others get uv 0 0) and normals only when every
 * corner names a vn. With neither, an index is the v number itself; else
 * each distinct (v, vt, vn) triple becomes one vertex, found through a hash
 * table over the triples, and the attributes are gathered at the end.
 */
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "error.h"
#include "mem.h"
#include "mesh.h"
#include "mesh_io.h"
#include "pool.h"

#define NONE UINT32_MAX

enum { KW_NONE, KW_V, KW_VT, KW_VN, KW_F, KW_IGNORED, KW_UNKNOWN };

typedef struct obj_counts {
    uint64_t v, vt, vn, f, corners, with_vt, with_vn;
} obj_counts;

/* State of the second pass. raw_* are the attributes as read (raw_v is
 * the mesh's own array when indices are v numbers); key holds (v, vt, vn)
 * per output vertex, table the output vertex + 1 of each triple (0 empty). */
typedef struct obj_reader {
    const char *path;
    sl_error *err;
    int line;
    mesh *m;
    int use_vt, use_vn;
    vec3 *raw_v, *raw_vn;
    vec2 *raw_vt;
    uint32_t nv, nvt, nvn, tv, tvt, tvn; /* read so far, total in file */
    uint32_t nf, nc;
    uint32_t nf_end, nc_end;             /* where this reader's faces and corners end */
    uint32_t *key, nkeys;
    size_t cap_keys;                     /* keys key has room for */
    uint32_t *table, mask;
} obj_reader;

static const char *const ignored[] = {
    "o", "g", "s", "usemtl", "mtllib", "l", "p", "vp", "cstype", "deg", "bmat",
    "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end",
    "con", "mg", "bevel", "c_interp", "d_interp", "lod", "maplib", "usemap",
    "shadow_obj", "trace_obj", "ctech", "stech"};

/* Character classes, one lookup per character in the hot loops. '\r'
 * counts as a blank so that CRLF files read like LF ones; a line's data
 * ends at '\n', '#' or the NUL after the buffer. */
enum { BLANK = 1, EOL = 2 };
static const unsigned char cclass[256] = {
    [' '] = BLANK, ['\t'] = BLANK, ['\r'] = BLANK, ['\n'] = EOL, ['\0'] = EOL, ['#'] = EOL};

static int is_blank(char c) { return cclass[(unsigned char)c] & BLANK; }
static int is_eol(char c) { return cclass[(unsigned char)c] & EOL; }
/* The end of a word: a blank or the end of the line. */
static int is_end(char c) { return cclass[(unsigned char)c] != 0; }

/* Classifies the statement whose keyword starts at p; *after is set to
 * the first character after the keyword. */
static int keyword(const char *p, const char **after)
{
    const char *q = p;
    size_t n, i;
    while (!is_end(*q)) q++;
    *after = q;
    n = (size_t)(q - p);
    if (n == 0) return KW_NONE;
    if (p[0] == 'v' && n <= 2) {
        if (n == 1) return KW_V;
        if (p[1] == 't') return KW_VT;
        if (p[1] == 'n') return KW_VN;
    }
    if (n == 1 && p[0] == 'f') return KW_F;
    for (i = 0; i < sizeof ignored / sizeof *ignored; i++)
        if (strlen(ignored[i]) == n && memcmp(ignored[i], p, n) == 0) return KW_IGNORED;
    return KW_UNKNOWN;
}

static const char *skip_blanks(const char *p)
{
    while (is_blank(*p)) p++;
    return p;
}

/* Counts the corners of the face line at p, and those naming a vt and a
 * vn (a non-empty field after the first and second '/'). */
static void count_face(const char *p, obj_counts *n)
{
    for (p = skip_blanks(p); !is_eol(*p); p = skip_blanks(p)) {
        int slash = 0;
        n->corners++;
        for (; !is_end(*p); p++)
            if (*p == '/') {
                slash++;
                if (!is_end(p[1]) && p[1] != '/')
                    slash == 1 ? n->with_vt++ : n->with_vn++;
            }
    }
}

/* A piece of the file, whole lines, that both passes read on a thread of
 * their own: the first pass's counts of its statements and lines, and the
 * second pass's reader, set to start where the pieces before it end. */
typedef struct obj_piece {
    const mesh_src *src;
    const char *begin, *end;
    obj_counts n;
    uint64_t lines;
    obj_reader r;
    sl_error err;
    int failed;
} obj_piece;

/* The first pass over [begin, end) of src into n, and its lines. */
static void count_lines(const mesh_src *src, const char *begin, const char *end, obj_counts *n,
                        uint64_t *lines)
{
    const char *p = begin, *kept = p, *after;
    memset(n, 0, sizeof *n);
    *lines = 0;
    for (; p < end; ++*lines) {
        const char *nl;
        switch (keyword(skip_blanks(p), &after)) {
        case KW_V: n->v++; break;
        case KW_VT: n->vt++; break;
        case KW_VN: n->vn++; break;
        case KW_F: n->f++; count_face(after, n); break;
        default: break;
        }
        nl = memchr(after, '\n', (size_t)(end - after));
        p = nl ? nl + 1 : end;
        kept = mesh_src_done(src, kept, p);
    }
}

/* Whether the file's counts fit a mesh: 0, or -1 with err filled. */
static int counts_fit(const obj_counts *n, const char *path, sl_error *err)
{
    if (n->v >= NONE || n->vt >= NONE || n->vn >= NONE || n->f >= NONE || n->corners >= NONE)
        return err_set(err, path, 0, 0, NULL, "too large: more than %u vertices or corners",
                       NONE - 1);
    return 0;
}

static int bad(obj_reader *r, const char *msg, const char *at)
{
    int n = 0;
    while (n < 24 && !is_end(at[n])) n++;
    return err_set(r->err, r->path, r->line, 0, NULL, "%s '%.*s'", msg, n, at);
}

/* Reads between min and max numbers up to the end of the line into out.
 * Returns the end of the line, or NULL with the error set. */
static const char *numbers(obj_reader *r, const char *p, float *out, int min, int max,
                           const char *what)
{
    int k = 0;
    for (p = skip_blanks(p); !is_eol(*p); p = skip_blanks(p)) {
        float x;
        const char *q = mesh_scan_float(p, &x);
        if (!q || !is_end(*q)) return bad(r, "bad number", p), NULL;
        if (k == max) {
            err_set(r->err, r->path, r->line, 0, NULL, "'%s' takes at most %d numbers", what, max);
            return NULL;
        }
        out[k++] = x;
        p = q;
    }
    if (k < min) {
        err_set(r->err, r->path, r->line, 0, NULL, "'%s' needs %d numbers, found %d", what, min, k);
        return NULL;
    }
    return p;
}

/* Turns the OBJ index i (1-based, or negative from the last of the `seen`
 * read so far) of one of `total` attributes into a 0-based index. Returns
 * 0, or -1 with the error set. */
static int resolve(obj_reader *r, long long i, uint32_t seen, uint32_t total, const char *what,
                   uint32_t *out)
{
    if (i > 0 && i <= (long long)total) {
        *out = (uint32_t)(i - 1);
        return 0;
    }
    if (i < 0 && -i <= (long long)seen) {
        *out = (uint32_t)(seen + i);
        return 0;
    }
    if (i == 0) return err_set(r->err, r->path, r->line, 0, NULL, "%s index 0 (OBJ counts from 1)", what);
    return err_set(r->err, r->path, r->line, 0, NULL, "%s index %lld out of range (%u %s)", what, i,
                   i > 0 ? total : seen, i > 0 ? "in the file" : "read so far");
}

/* Parses one index field at *p, moving *p past it. start is the corner,
 * for the message. Returns 0, or -1 with the error set. */
static int field(obj_reader *r, const char **p, uint32_t seen, uint32_t total, const char *what,
                 uint32_t *out, const char *start)
{
    long long i;
    const char *q = mesh_scan_int(*p, &i);
    if (!q) return bad(r, "malformed face corner", start);
    *p = q;
    return resolve(r, i, seen, total, what, out);
}

/* Parses one corner "v[/[vt][/vn]]" at p into t (NONE for an absent
 * field). Returns the end, or NULL with the error set. */
static const char *corner(obj_reader *r, const char *p, uint32_t t[3])
{
    const char *start = p;
    t[1] = t[2] = NONE;
    if (field(r, &p, r->nv, r->tv, "vertex", &t[0], start) < 0) return NULL;
    if (*p == '/') {
        p++;
        if (*p != '/' && field(r, &p, r->nvt, r->tvt, "uv", &t[1], start) < 0) return NULL;
        if (*p == '/') {
            p++;
            if (field(r, &p, r->nvn, r->tvn, "normal", &t[2], start) < 0) return NULL;
        }
    }
    if (!is_end(*p)) return bad(r, "malformed face corner", start), NULL;
    return p;
}

static uint32_t hash3(const uint32_t *t)
{
    uint32_t h = t[0] * 0x9E3779B1u ^ (t[1] + 1) * 0x85EBCA77u ^ (t[2] + 1) * 0xC2B2AE3Du;
    return h ^ (h >> 15);
}

/* Rebuilds the table with cap slots (a power of two) from the keys.
 * Returns 0, or -1 (out of memory) with the old table kept. */
static int rehash(obj_reader *r, uint32_t cap)
{
    uint32_t *t = mem_calloc(cap, sizeof *t), i;
    if (!t) return -1;
    mem_free(r->table);
    r->table = t;
    r->mask = cap - 1;
    for (i = 0; i < r->nkeys; i++) {
        uint32_t h = hash3(r->key + 3 * (size_t)i) & r->mask;
        while (t[h]) h = (h + 1) & r->mask;
        t[h] = i + 1;
    }
    return 0;
}

/* The output vertex of triple t, added when new; the table is kept at
 * most half full. Returns NONE when memory runs out. */
static uint32_t vertex_of(obj_reader *r, const uint32_t t[3])
{
    uint32_t h = hash3(t) & r->mask, id;
    uint32_t *key;
    while ((id = r->table[h]) != 0) {
        const uint32_t *k = r->key + 3 * (size_t)(id - 1);
        if (k[0] == t[0] && k[1] == t[1] && k[2] == t[2]) return id - 1;
        h = (h + 1) & r->mask;
    }
    key = arr_grow(r->key, &r->cap_keys, (size_t)r->nkeys + 1, 3 * sizeof *key);
    if (!key) return NONE;
    r->key = key;
    memcpy(r->key + 3 * (size_t)r->nkeys, t, 3 * sizeof *t);
    r->table[h] = ++r->nkeys;
    if ((uint64_t)r->nkeys * 2 > (uint64_t)r->mask + 1 &&
        (r->mask >= 0x7fffffffu || rehash(r, (r->mask + 1) * 2) < 0))
        return NONE;
    return r->nkeys - 1;
}

/* Parses the corners of a face line at p. Returns the end of the line, or
 * NULL with the error set. */
static const char *face(obj_reader *r, const char *p)
{
    mesh *m = r->m;
    uint32_t first = r->nc, t[3];
    for (p = skip_blanks(p); !is_eol(*p); p = skip_blanks(p)) {
        if (!(p = corner(r, p, t))) return NULL;
        if (r->nc == r->nc_end || r->nf == r->nf_end) {
            err_set(r->err, r->path, r->line, 0, NULL, "corner count differs between passes (internal error)");
            return NULL;
        }
        if (!r->use_vn) t[2] = NONE;
        if (!r->raw_vt && !r->raw_vn) {
            m->index[r->nc++] = t[0];
        } else if ((m->index[r->nc++] = vertex_of(r, t)) == NONE) {
            err_set(r->err, r->path, r->line, 0, NULL, "out of memory");
            return NULL;
        }
    }
    if (r->nc - first < 3) {
        err_set(r->err, r->path, r->line, 0, NULL, "a face needs at least 3 corners, found %u",
                r->nc - first);
        return NULL;
    }
    m->face_start[r->nf++] = first;
    return p;
}

/* Parses one statement at p (after its blanks). Returns where the line's
 * data ends, or NULL with the error set. */
static const char *statement(obj_reader *r, const char *p)
{
    const char *after;
    float x[7] = {0};
    switch (keyword(p, &after)) {
    case KW_V:
        if ((p = numbers(r, after, x, 3, 7, "v"))) r->raw_v[r->nv++] = v3(x[0], x[1], x[2]);
        return p;
    case KW_VT:
        if ((p = numbers(r, after, x, 1, 3, "vt")) && r->raw_vt) r->raw_vt[r->nvt] = (vec2){x[0], x[1]};
        r->nvt++;
        return p;
    case KW_VN:
        if ((p = numbers(r, after, x, 3, 3, "vn")) && r->raw_vn) r->raw_vn[r->nvn] = v3(x[0], x[1], x[2]);
        r->nvn++;
        return p;
    case KW_F: return face(r, after);
    case KW_IGNORED: return after + strcspn(after, "\n");
    case KW_UNKNOWN: return bad(r, "unknown statement", p), NULL;
    default: return after;
    }
}

/* The second pass over [p, end) of src, r->line being its first line's
 * number. Returns 0, or -1 with the error set. */
static int parse(obj_reader *r, const mesh_src *src, const char *p, const char *end)
{
    const char *kept = p;
    for (; p < end; r->line++, p++) {
        if (!(p = statement(r, skip_blanks(p)))) return -1;
        if (*p == '#') p += strcspn(p, "\n");
        if (p < end && *p != '\n')
            return err_set(r->err, r->path, r->line, 0, NULL, "NUL byte in a text file");
        kept = mesh_src_done(src, kept, p);
    }
    return 0;
}

/* Allocates the arrays of the triple path: the attributes as read, and the
 * keys and table sized for as many vertices as the largest attribute count
 * (the usual result), growing when needed. Returns 0, or -1. */
static int reader_alloc(obj_reader *r, const obj_counts *n)
{
    uint32_t guess = (uint32_t)(n->v > n->vt ? n->v : n->vt), cap = 16;
    if (n->vn > guess) guess = (uint32_t)n->vn;
    while (cap < 2 * (uint64_t)guess) cap *= 2;
    r->raw_v = mem_malloc((n->v ? n->v : 1) * sizeof *r->raw_v);
    r->raw_vt = r->use_vt ? mem_malloc((n->vt ? n->vt : 1) * sizeof *r->raw_vt) : NULL;
    r->raw_vn = r->use_vn ? mem_malloc((n->vn ? n->vn : 1) * sizeof *r->raw_vn) : NULL;
    r->key = arr_grow(NULL, &r->cap_keys, guess, 3 * sizeof *r->key);
    return r->raw_v && (r->raw_vt || !r->use_vt) && (r->raw_vn || !r->use_vn) && r->key
                   ? rehash(r, cap)
                   : -1;
}

/* Frees what the reader owns; raw_v belongs to the mesh in the direct case. */
static void reader_free(obj_reader *r)
{
    if (r->raw_v != r->m->pos) mem_free(r->raw_v);
    mem_free(r->raw_vt);
    mem_free(r->raw_vn);
    mem_free(r->key);
    mem_free(r->table);
}

/* Gives the mesh one vertex per key, from the attributes as read; the
 * table goes first so the peak stays low. Returns 0, or -1. */
static int gather(obj_reader *r)
{
    mesh *m = r->m;
    uint32_t i, n = r->nkeys;
    mem_free(r->table);
    r->table = NULL;
    mem_free(m->pos);
    m->pos = mem_malloc((n ? n : 1) * sizeof *m->pos);
    m->uv = r->use_vt ? mem_malloc((n ? n : 1) * sizeof *m->uv) : NULL;
    m->nrm = r->use_vn ? mem_malloc((n ? n : 1) * sizeof *m->nrm) : NULL;
    if (!m->pos || (r->use_vt && !m->uv) || (r->use_vn && !m->nrm)) return -1;
    for (i = 0; i < n; i++) {
        const uint32_t *k = r->key + 3 * (size_t)i;
        m->pos[i] = r->raw_v[k[0]];
        if (m->uv) m->uv[i] = k[1] != NONE ? r->raw_vt[k[1]] : (vec2){0, 0};
        if (m->nrm) m->nrm[i] = r->raw_vn[k[2]];
    }
    m->nverts = n;
    return 0;
}

/* A file under this many bytes a thread is read on one: a thread's start
 * would cost more than its share saves. */
#define OBJ_PIECE_MIN ((size_t)1 << 20)

/* Cuts src into k pieces of whole lines, about equal in bytes. */
static void cut_pieces(const mesh_src *src, obj_piece *pc, int k)
{
    const char *p = src->data, *end = p + src->len;
    int i;
    for (i = 0; i < k; i++) {
        const char *at = src->data + (size_t)((double)src->len * (i + 1) / k), *nl;
        if (at < p) at = p;
        nl = i + 1 < k && at < end ? memchr(at, '\n', (size_t)(end - at)) : NULL;
        pc[i].src = src;
        pc[i].begin = p;
        pc[i].end = i + 1 == k ? end : nl ? nl + 1 : end;
        p = pc[i].end;
    }
}

static void count_range(void *ctx, size_t lo, size_t hi)
{
    obj_piece *pc = ctx;
    for (; lo < hi; lo++)
        count_lines(pc[lo].src, pc[lo].begin, pc[lo].end, &pc[lo].n, &pc[lo].lines);
}

static void parse_range(void *ctx, size_t lo, size_t hi)
{
    obj_piece *pc = ctx;
    for (; lo < hi; lo++)
        pc[lo].failed = parse(&pc[lo].r, pc[lo].src, pc[lo].begin, pc[lo].end) < 0;
}

/* The file's counts: the pieces' summed. */
static void total_counts(const obj_piece *pc, int k, obj_counts *n)
{
    int i;
    memset(n, 0, sizeof *n);
    for (i = 0; i < k; i++) {
        n->v += pc[i].n.v;
        n->vt += pc[i].n.vt;
        n->vn += pc[i].n.vn;
        n->f += pc[i].n.f;
        n->corners += pc[i].n.corners;
        n->with_vt += pc[i].n.with_vt;
        n->with_vn += pc[i].n.with_vn;
    }
}

/* The second pass, the pieces at once when every index is a v number (no
 * table to share): each reader starts where the counts of the pieces
 * before it end and writes only its own part of the mesh. The error is the
 * first piece's that failed, which is the file's first. Else the whole
 * file in order. Returns 0, or -1 with r->err set. */
static int parse_pieces(obj_reader *r, obj_piece *pc, int k, int threads, const mesh_src *src)
{
    obj_reader at = *r;
    int i;
    if (k == 1 || r->use_vt || r->use_vn) {
        r->line = 1;
        r->nc_end = (uint32_t)r->m->face_start[r->m->nfaces];
        r->nf_end = r->m->nfaces;
        return parse(r, src, src->data, src->data + src->len);
    }
    at.line = 1;
    for (i = 0; i < k; i++) {
        pc[i].r = at;
        pc[i].r.err = &pc[i].err;
        pc[i].r.nf_end = at.nf + (uint32_t)pc[i].n.f;
        pc[i].r.nc_end = at.nc + (uint32_t)pc[i].n.corners;
        at.line += (int)pc[i].lines;
        at.nv += (uint32_t)pc[i].n.v;
        at.nvt += (uint32_t)pc[i].n.vt;
        at.nvn += (uint32_t)pc[i].n.vn;
        at.nf = pc[i].r.nf_end;
        at.nc = pc[i].r.nc_end;
    }
    pool_for(threads, (size_t)k, 1, parse_range, pc);
    for (i = 0; i < k; i++)
        if (pc[i].failed) {
            *r->err = pc[i].err;
            return -1;
        }
    return 0;
}

int mesh_load_obj(mesh *m, const char *path, const mesh_src *src, int threads, sl_error *err)
{
    obj_piece *pc = NULL, one;
    obj_counts n;
    obj_reader r;
    size_t most = src->len / OBJ_PIECE_MIN;
    int direct, k = threads < 1 ? 1 : threads;
    memset(m, 0, sizeof *m);
    memset(&r, 0, sizeof r);
    r.path = path;
    r.err = err;
    r.m = m;
    /* pieces of OBJ_PIECE_MIN bytes at least */
    if ((size_t)k > most) k = most > 1 ? (int)most : 1;
    if (k == 1) pc = &one;
    else if (!(pc = mem_calloc((size_t)k, sizeof *pc)))
        return err_set(err, path, 0, 0, NULL, "out of memory");
    cut_pieces(src, pc, k);
    pool_for(threads, (size_t)k, 1, count_range, pc);
    total_counts(pc, k, &n);
    if (counts_fit(&n, path, err) < 0 ||
        mesh_afford(path, (double)(n.v > n.vt ? n.v : n.vt), (double)n.f, (double)n.corners,
                    err) < 0)
        goto fail;
    r.use_vt = n.with_vt > 0;
    r.use_vn = n.corners > 0 && n.with_vn == n.corners;
    r.tv = (uint32_t)n.v;
    r.tvt = (uint32_t)n.vt;
    r.tvn = (uint32_t)n.vn;
    direct = !r.use_vt && !r.use_vn;
    if (mesh_alloc(m, direct ? r.tv : 0, (uint32_t)n.f, (uint32_t)n.corners, 0, 0) < 0 ||
        (direct ? (r.raw_v = m->pos, 0) : reader_alloc(&r, &n)) < 0) {
        err_set(err, path, 0, 0, NULL, "out of memory");
        goto fail;
    }
    if (parse_pieces(&r, pc, k, threads, src) < 0) goto fail;
    if (!direct && gather(&r) < 0) {
        err_set(err, path, 0, 0, NULL, "out of memory");
        goto fail;
    }
    reader_free(&r);
    if (pc != &one) mem_free(pc);
    return 0;
fail:
    reader_free(&r);
    mesh_free(m);
    if (pc != &one) mem_free(pc);
    return -1;
}
