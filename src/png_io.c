/* The PNG writer. The container (signature, IHDR, sRGB or gAMA, IDAT,
 * IEND) is written here and the image data deflated by zlib, in pieces
 * of whole rows: libpng would deflate one stream on one thread, which for
 * a 1080p frame takes as long as rendering it. Each piece is a raw
 * deflate stream of its own, ended on a byte boundary (Z_SYNC_FLUSH), the
 * last with the final block (Z_FINISH). Behind one zlib header and
 * followed by the Adler-32 of the whole, combined from the pieces', they
 * are one valid zlib stream, each piece one IDAT chunk. Pieces are cut by
 * the row size alone and every row is given to deflate by a call of its
 * own, so the bytes written are the same whether the pieces are deflated
 * several at once on threads (img_png_write) or one after the other as
 * the rows are rendered (img_png_stream). */
#include <errno.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <zlib.h>
#include "array.h"
#include "image_io.h"
#include "mem.h"
#include "pool.h"

/* Filtered bytes per piece, about: pieces enough for two threads to share
 * a 640x480 frame, each long enough that starting deflate's window afresh
 * costs under 1% of the file. */
enum { PNG_PIECE_BYTES = 1 << 17 };

/* zlib level 1 with the Up filter: in batch work the time counts more
 * than the size. A 1080p frame of shaded spheres deflates in about half
 * the time of level 3 and a fifth of level 6, for a file some 10% larger
 * than level 3's and 30% larger than level 6's (Blender's default PNG
 * compression is about level 1 too). FLEVEL 0 in the zlib header says
 * "fastest" (RFC 1950). */
enum { PNG_LEVEL = 1, PNG_FILTER_UP = 2 };
static const unsigned char png_zlib_header[2] = {0x78, 0x01};

/* How an image's rows are cut: a row's samples (without its filter
 * byte), rows per piece, pieces. */
typedef struct png_layout {
    int width, height;
    size_t rowbytes;
    int per_piece, pieces;
} png_layout;

/* A piece deflated: its bytes, the Adler-32 of the filtered bytes they
 * stand for, and how many those are. */
typedef struct png_deflated {
    unsigned char *out;
    size_t cap, len;
    uLong adler;
    size_t raw;
} png_deflated;

/* What deflates one piece at a time: its stream, the piece so far, the
 * row being filtered (cur), the one above it and the filtered row (one
 * byte longer). */
typedef struct png_slot {
    z_stream z;
    int z_ready;
    png_deflated d;
    unsigned char *block, *cur, *above, *filt; /* the rows, in one block */
} png_slot;

/* The sink, what went wrong on it, and the bytes gathered for it: small
 * ones (a chunk's length, type and CRC, the header) go out together, so a
 * frame takes a few writes rather than three a chunk. */
enum { PNG_OUT_BYTES = 1 << 14 };
typedef struct png_out {
    const img_sink *sink;
    int failed;         /* errno of the first failed write */
    size_t len;
    unsigned char buf[PNG_OUT_BYTES];
} png_out;

static voidpf png_zalloc(voidpf opaque, uInt items, uInt size)
{
    (void)opaque;
    return mem_calloc(items, size);
}

static void png_zfree(voidpf opaque, voidpf p)
{
    (void)opaque;
    mem_free(p);
}

/* Checks fmt and cuts a width x height image. Returns 0, or -1 with msg
 * saying what is wrong. */
static int png_layout_of(png_layout *l, int width, int height, const img_format *fmt, char *msg,
                         size_t size)
{
    if (fmt->png_bits != 8 && fmt->png_bits != 16) {
        snprintf(msg, size, "PNG bit depth must be 8 or 16, not %d", fmt->png_bits);
        return -1;
    }
    l->width = width;
    l->height = height;
    l->rowbytes = (size_t)width * (fmt->alpha ? 4 : 3) * (size_t)(fmt->png_bits / 8);
    /* a row longer than a piece is a piece */
    l->per_piece = l->rowbytes < PNG_PIECE_BYTES ? (int)(PNG_PIECE_BYTES / (l->rowbytes + 1)) : 1;
    l->pieces = (height + l->per_piece - 1) / l->per_piece;
    return 0;
}

/* Converts one row of linear RGBA floats to PNG samples (img_png_level;
 * alpha is always linear). 16-bit samples are big-endian, as PNG stores
 * them. */
static void png_fill_row(const float *src, int width, const img_format *fmt,
                         const img_srgb8 *srgb8, unsigned char *row)
{
    int nch = fmt->alpha ? 4 : 3, x, c;
    float max = fmt->png_bits == 16 ? 65535.0f : 255.0f;
    for (x = 0; x < width; x++)
        for (c = 0; c < nch; c++) {
            float v = src[x * 4 + c];
            unsigned q = c < 3 ? img_png_level(v, fmt, srgb8) : img_quantise(v, max);
            if (fmt->png_bits == 16) *row++ = (unsigned char)(q >> 8);
            *row++ = (unsigned char)(q & 0xff);
        }
}

/* A row of 8-bit RGBA levels as PNG samples: as they are, or without
 * alpha. */
static void png_level_row(const unsigned char *src, int width, bool alpha, unsigned char *row)
{
    int x;
    if (alpha) {
        memcpy(row, src, 4 * (size_t)width);
        return;
    }
    for (x = 0; x < width; x++, src += 4, row += 3) {
        row[0] = src[0];
        row[1] = src[1];
        row[2] = src[2];
    }
}

/* Deflates the n bytes at data into s's output, growing it, with flush
 * (Z_NO_FLUSH, Z_SYNC_FLUSH or Z_FINISH). Returns Z_OK, or a zlib error
 * (Z_MEM_ERROR when the output cannot grow). */
static int png_deflate(png_slot *s, const unsigned char *data, size_t n, int flush)
{
    int rc;
    void *tmp;
    s->z.next_in = (Bytef *)data;
    s->z.avail_in = (uInt)n;
    do {
        png_deflated *d = &s->d;
        if (d->cap - d->len < 64 && ARR_RESERVE(d->out, d->cap, d->len + PNG_PIECE_BYTES / 8, tmp))
            return Z_MEM_ERROR;
        s->z.next_out = d->out + d->len;
        s->z.avail_out = (uInt)(d->cap - d->len);
        rc = deflate(&s->z, flush);
        d->len = d->cap - s->z.avail_out;
        if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) return rc;
    } while (s->z.avail_out == 0 || s->z.avail_in > 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
    return Z_OK;
}

/* out = cur - above, byte by byte modulo 256, eight bytes at a time: the
 * high bit of each byte is taken out so that no borrow crosses into the
 * next byte, and put back by the exclusive or. */
static void png_up(unsigned char *out, const unsigned char *cur, const unsigned char *above,
                   size_t n)
{
    const uint64_t high = 0x8080808080808080u;
    size_t k = 0;
    for (; k + 8 <= n; k += 8) {
        uint64_t a, b, d;
        memcpy(&a, cur + k, 8);
        memcpy(&b, above + k, 8);
        d = ((a | high) - (b & ~high)) ^ ((a ^ ~b) & high);
        memcpy(out + k, &d, 8);
    }
    for (; k < n; k++) out[k] = (unsigned char)(cur[k] - above[k]);
}

/* Gives s its rows for rows of rowbytes, the row above zeros. Returns 0,
 * or -1 (out of memory). */
static int slot_init(png_slot *s, size_t rowbytes)
{
    memset(s, 0, sizeof *s);
    if (!(s->block = mem_malloc(3 * rowbytes + 1))) return -1;
    s->cur = s->block;
    s->above = s->cur + rowbytes;
    s->filt = s->above + rowbytes;
    memset(s->above, 0, rowbytes);
    return 0;
}

static void slot_free(png_slot *s)
{
    if (s->z_ready) deflateEnd(&s->z);
    mem_free(s->block);
    mem_free(s->d.out);
    memset(s, 0, sizeof *s);
}

/* Starts a piece in s: a fresh raw deflate stream, nothing out yet.
 * Returns Z_OK or a zlib error. */
static int slot_begin(png_slot *s)
{
    s->d.len = 0;
    s->d.raw = 0;
    s->d.adler = adler32(0L, Z_NULL, 0);
    if (s->z_ready) return deflateReset(&s->z);
    s->z.zalloc = png_zalloc;
    s->z.zfree = png_zfree;
    if (deflateInit2(&s->z, PNG_LEVEL, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return Z_MEM_ERROR;
    s->z_ready = 1;
    return Z_OK;
}

/* Filters s->cur (n samples) against the row above and deflates it with
 * flush; cur becomes the row above. Returns Z_OK or a zlib error. */
static int slot_row(png_slot *s, size_t n, int flush)
{
    unsigned char *swap = s->cur;
    s->filt[0] = PNG_FILTER_UP;
    png_up(s->filt + 1, s->cur, s->above, n);
    s->d.adler = img_adler32(IMG_ADLER_BEST, s->d.adler, s->filt, n + 1);
    s->d.raw += n + 1;
    s->cur = s->above;
    s->above = swap;
    return png_deflate(s, s->filt, n + 1, flush);
}

/* How the last row of a piece ends its stream. */
static int piece_flush(const png_layout *l, int p, int y, int end)
{
    return y + 1 < end ? Z_NO_FLUSH : p + 1 == l->pieces ? Z_FINISH : Z_SYNC_FLUSH;
}

/* Sends n bytes at data to the sink now. */
static void png_send(png_out *o, const void *data, size_t n)
{
    errno = 0;
    if (!o->failed && n > 0 && o->sink->write(o->sink->ctx, data, n) != 0)
        o->failed = errno ? errno : EIO;
}

/* Sends what is gathered. */
static void png_flush(png_out *o)
{
    png_send(o, o->buf, o->len);
    o->len = 0;
}

/* Gathers data, or sends it at once when it does not fit. */
static void png_put(png_out *o, const void *data, size_t n)
{
    if (o->len + n > sizeof o->buf) png_flush(o);
    if (n > sizeof o->buf) {
        png_send(o, data, n);
        return;
    }
    memcpy(o->buf + o->len, data, n);
    o->len += n;
}

static void png_be32(unsigned char *p, unsigned long v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* A chunk of type whose data are the n spans of part/len, one after the
 * other, with its length and CRC. */
static void png_chunk(png_out *o, const char *type, const unsigned char *const *part,
                      const size_t *len, int n)
{
    unsigned char head[8], crc[4];
    uLong c = crc32(0L, Z_NULL, 0);
    size_t total = 0;
    int i;
    for (i = 0; i < n; i++) total += len[i];
    png_be32(head, (unsigned long)total);
    memcpy(head + 4, type, 4);
    c = crc32(c, head + 4, 4);
    png_put(o, head, 8);
    for (i = 0; i < n; i++) {
        c = crc32(c, part[i], (uInt)len[i]);
        png_put(o, part[i], len[i]);
    }
    png_be32(crc, c);
    png_put(o, crc, 4);
}

/* A chunk of one span. */
static void png_chunk1(png_out *o, const char *type, const unsigned char *data, size_t n)
{
    png_chunk(o, type, &data, &n, 1);
}

/* Signature, header and the colour space: sRGB (perceptual intent), or
 * gAMA 1.0 so that viewers know the samples are linear. */
static void png_head(png_out *o, const png_layout *l, const img_format *fmt)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char srgb[1] = {0};
    unsigned char ihdr[13], gama[4];
    png_put(o, sig, sizeof sig);
    png_be32(ihdr, (unsigned long)l->width);
    png_be32(ihdr + 4, (unsigned long)l->height);
    ihdr[8] = (unsigned char)fmt->png_bits;
    ihdr[9] = fmt->alpha ? 6 : 2;   /* RGBA, RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    png_chunk1(o, "IHDR", ihdr, sizeof ihdr);
    if (fmt->srgb) {
        png_chunk1(o, "sRGB", srgb, sizeof srgb);
    } else {
        png_be32(gama, 100000);
        png_chunk1(o, "gAMA", gama, sizeof gama);
    }
}

/* The IDAT chunk of piece p, deflated as d: the zlib header before the
 * first piece, the Adler-32 of all (*adler, that of the pieces before,
 * combined with this one's) after the last. */
static void png_idat(png_out *o, const png_layout *l, int p, const png_deflated *d, uLong *adler)
{
    const unsigned char *part[3];
    unsigned char tail[4];
    size_t len[3];
    int k = 0;
    *adler = adler32_combine(*adler, d->adler, (z_off_t)d->raw);
    if (p == 0) {
        part[k] = png_zlib_header;
        len[k++] = sizeof png_zlib_header;
    }
    part[k] = d->out;
    len[k++] = d->len;
    if (p + 1 == l->pieces) {
        png_be32(tail, *adler);
        part[k] = tail;
        len[k++] = sizeof tail;
    }
    png_chunk(o, "IDAT", part, len, k);
}

/* The message of a failed write: zlib's failure, else the sink's. */
static int png_failed(int zrc, const png_out *o, char *msg, size_t size)
{
    if (zrc != Z_OK) {
        snprintf(msg, size, "%s", zrc == Z_MEM_ERROR ? "out of memory" : "zlib failed");
        return -1;
    }
    if (!o->failed) return 0;
    if (strerror_r(o->failed, msg, size) != 0) snprintf(msg, size, "write failed");
    return -1;
}

/* ---- a whole image, its pieces deflated several at once ---- */

/* One image's encoding on threads: the pieces are taken in order, each
 * deflated by whichever thread took it, and sent in order, each as soon
 * as those before it are out, so that only a few deflated pieces (about
 * one a thread) wait. Taking, the waiting pieces and the sink are
 * guarded by lock. */
typedef struct png_job {
    const img *im;
    const img_format *fmt;
    const img_srgb8 *srgb8;
    png_layout l;
    png_out *o;
    pthread_mutex_t lock;
    int next, sent;       /* the next piece to take, the pieces out */
    png_deflated *done;   /* per piece: its bytes, deflated and not yet
                           * sent (out not NULL) */
    uLong adler;          /* of the pieces out */
    int failed;           /* a zlib error, Z_OK while none */
} png_job;

/* Row y of the image as PNG samples: its levels, or its floats
 * converted. */
static void png_row(const png_job *j, int y, unsigned char *row)
{
    const img *im = j->im;
    if (im->levels)
        png_level_row(im->levels + (size_t)y * im->stride, im->width, j->fmt->alpha, row);
    else
        png_fill_row(im->rgba + (size_t)y * (size_t)im->width * 4, im->width, j->fmt, j->srgb8,
                     row);
}

/* Filters and deflates piece p into s, the row above its first made
 * again (zeros above the image). */
static int png_piece(const png_job *j, int p, png_slot *s)
{
    int y = p * j->l.per_piece, end = y + j->l.per_piece, rc = slot_begin(s);
    if (end > j->l.height) end = j->l.height;
    if (y > 0) png_row(j, y - 1, s->above);
    for (; y < end && rc == Z_OK; y++) {
        png_row(j, y, s->cur);
        rc = slot_row(s, j->l.rowbytes, piece_flush(&j->l, p, y, end));
    }
    return rc;
}

/* Under the lock: keeps piece p, deflated in s (which grows new bytes
 * for its next piece), and sends the pieces that are next in order. */
static void png_keep(png_job *j, int p, png_slot *s)
{
    j->done[p] = s->d;
    memset(&s->d, 0, sizeof s->d);
    for (; j->sent < j->l.pieces && j->done[j->sent].out; j->sent++) {
        png_idat(j->o, &j->l, j->sent, &j->done[j->sent], &j->adler);
        mem_free(j->done[j->sent].out);
        j->done[j->sent].out = NULL;
    }
}

/* pool_run's worker: a slot of its own, pieces taken until none is left
 * or something failed (a piece, or the sink). */
static void *png_worker(void *arg)
{
    png_job *j = arg;
    png_slot s;
    int p, rc = slot_init(&s, j->l.rowbytes) == 0 ? Z_OK : Z_MEM_ERROR;
    pthread_mutex_lock(&j->lock);
    while (rc == Z_OK && j->failed == Z_OK && !j->o->failed && j->next < j->l.pieces) {
        p = j->next++;
        pthread_mutex_unlock(&j->lock);
        rc = png_piece(j, p, &s);
        pthread_mutex_lock(&j->lock);
        if (rc == Z_OK) png_keep(j, p, &s);
    }
    if (rc != Z_OK && j->failed == Z_OK) j->failed = rc;
    pthread_mutex_unlock(&j->lock);
    slot_free(&s);
    return NULL;
}

/* Owns the job's lists and lock for one write; all are released on
 * every path. */
int img_png_write(const img *im, const img_format *fmt, int threads, const img_sink *out,
                  char *msg, size_t size)
{
    png_job j;
    png_out o;
    int i, rc = Z_MEM_ERROR;
    memset(&j, 0, sizeof j);
    o.sink = out;
    o.failed = 0;
    o.len = 0;
    if (png_layout_of(&j.l, im->width, im->height, fmt, msg, size)) return -1;
    j.im = im;
    j.fmt = fmt;
    j.srgb8 = img_srgb8_for(fmt);
    j.o = &o;
    j.adler = adler32(0L, Z_NULL, 0);
    j.done = mem_calloc((size_t)j.l.pieces, sizeof *j.done);
    if (j.done && pthread_mutex_init(&j.lock, NULL) == 0) {
        png_head(&o, &j.l, fmt);
        pool_run(threads < 1 ? 1 : threads < j.l.pieces ? threads : j.l.pieces, png_worker, &j);
        pthread_mutex_destroy(&j.lock);
        rc = j.failed;
        if (rc == Z_OK) {
            png_chunk(&o, "IEND", NULL, NULL, 0);
            png_flush(&o);
        }
    }
    for (i = 0; j.done && i < j.l.pieces; i++) mem_free(j.done[i].out);
    mem_free(j.done);
    return png_failed(rc, &o, msg, size);
}

/* ---- rows as they are made ---- */

struct img_png_stream {
    png_out o;
    img_format fmt;
    png_layout l;
    png_slot slot;
    int y;              /* rows taken */
    uLong adler;
    int failed;         /* a zlib error, Z_OK while none */
};

img_png_stream *img_png_begin(int width, int height, const img_format *fmt, const img_sink *out,
                              char *msg, size_t size)
{
    img_png_stream *s;
    png_layout l;
    if (png_layout_of(&l, width, height, fmt, msg, size)) return NULL;
    if (fmt->png_bits != 8) {
        snprintf(msg, size, "rows of 8-bit levels are written as 8-bit PNG only");
        return NULL;
    }
    if (!(s = mem_calloc(1, sizeof *s)) || slot_init(&s->slot, l.rowbytes)) {
        mem_free(s);
        snprintf(msg, size, "out of memory");
        return NULL;
    }
    s->o.sink = out;
    s->fmt = *fmt;
    s->l = l;
    s->adler = adler32(0L, Z_NULL, 0);
    png_head(&s->o, &s->l, fmt);
    return s;
}

/* Each row goes through the slot as png_piece would give it: a piece
 * begins at its first row and is written after its last. */
int img_png_rows(img_png_stream *s, const unsigned char *levels, size_t stride, int n,
                 char *msg, size_t size)
{
    int i;
    for (i = 0; i < n && s->failed == Z_OK && !s->o.failed && s->y < s->l.height; i++, s->y++) {
        int p = s->y / s->l.per_piece, end = (p + 1) * s->l.per_piece;
        if (end > s->l.height) end = s->l.height;
        if (s->y % s->l.per_piece == 0 && (s->failed = slot_begin(&s->slot)) != Z_OK) break;
        png_level_row(levels + (size_t)i * stride, s->l.width, s->fmt.alpha, s->slot.cur);
        s->failed = slot_row(&s->slot, s->l.rowbytes, piece_flush(&s->l, p, s->y, end));
        if (s->failed == Z_OK && s->y + 1 == end) png_idat(&s->o, &s->l, p, &s->slot.d, &s->adler);
    }
    return png_failed(s->failed, &s->o, msg, size);
}

int img_png_end(img_png_stream *s, char *msg, size_t size)
{
    if (s->failed == Z_OK && !s->o.failed && s->y != s->l.height) {
        snprintf(msg, size, "%d of %d rows written", s->y, s->l.height);
        return -1;
    }
    png_chunk(&s->o, "IEND", NULL, NULL, 0);
    png_flush(&s->o);
    return png_failed(s->failed, &s->o, msg, size);
}

void img_png_free(img_png_stream *s)
{
    if (!s) return;
    slot_free(&s->slot);
    mem_free(s);
}
