/* Internal to the mesh importers (mesh_): the loaders behind
 * mesh_load_file, the file source they read, and the number scanners the
 * text formats share. */
#ifndef SL_MESH_IO_H
#define SL_MESH_IO_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "file.h"
#include "mesh.h"

/* A mesh file's bytes as the importers see them (file.h): a NUL after
 * them as a sentinel, and pages that can be given back while parsing. */
typedef file_buf mesh_src;

/* Each returns 0 with m a valid mesh, or -1 with err filled and m empty.
 * An OBJ file of some megabytes is read in pieces on up to threads threads
 * (the mesh and the first error are the same on any number). */
int mesh_load_obj(mesh *m, const char *path, const mesh_src *src, int threads, sl_error *err);
int mesh_load_ply(mesh *m, const char *path, const mesh_src *src, sl_error *err);

/* How many parsed bytes a parser lets pile up before giving their pages
 * back: the file's share of the peak memory, against one system call per
 * step (cheap at this size next to faulting the step's pages in). */
#define MESH_RELEASE_STEP ((size_t)256 << 10)

/* The call a parser makes as it goes: kept is where the pages it still
 * holds start (data at the start of a pass), at where it has parsed to.
 * Returns the new kept; the bytes before at stay readable either way. */
static inline const char *mesh_src_done(const mesh_src *src, const char *kept, const char *at)
{
    return (size_t)(at - kept) < MESH_RELEASE_STEP ? kept : file_release(src, kept, at);
}

/* Scans a decimal number at s: [+-] digits [. digits] [(e|E) [+-] digits],
 * digits possibly all after the point. Returns the end of the number with
 * the value in *out, or NULL when s holds no number or it does not fit a
 * finite float ("nan" and "inf" are not numbers). The caller checks what
 * follows. Up to 19 significant digits are kept as an integer and scaled
 * by an exact power of ten, so the usual short numbers convert exactly
 * before the final rounding to float; no locale is involved. */
static inline const char *mesh_scan_float(const char *s, float *out)
{
    static const double p10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                 1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char *p = s;
    uint64_t mant = 0;
    int neg = 0, ndig = 0, any = 0, e = 0;
    double d;
    if (*p == '-' || *p == '+') neg = *p++ == '-';
    for (; (unsigned)(*p - '0') < 10; p++, any = 1) {
        if (ndig < 19) {
            mant = mant * 10 + (uint64_t)(*p - '0');
            ndig += mant != 0;
        } else {
            e++;
        }
    }
    if (*p == '.')
        for (p++; (unsigned)(*p - '0') < 10; p++, any = 1)
            if (ndig < 19) {
                mant = mant * 10 + (uint64_t)(*p - '0');
                ndig += mant != 0;
                e--;
            }
    if (!any) return NULL;
    if ((*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        int eneg = 0, x = 0;
        if (*q == '-' || *q == '+') eneg = *q++ == '-';
        if ((unsigned)(*q - '0') >= 10) return NULL;
        for (; (unsigned)(*q - '0') < 10; q++)
            if (x < 100000) x = x * 10 + (*q - '0');
        e += eneg ? -x : x;
        p = q;
    }
    d = (double)mant;
    if (mant == 0) d = 0.0;
    else if (e >= 0 && e <= 22) d *= p10[e];
    else if (e < 0 && e >= -22) d /= p10[-e];
    else d *= pow(10.0, e);
    if (!(d <= FLT_MAX)) return NULL;
    *out = neg ? -(float)d : (float)d;
    return p;
}

/* Scans [+-] digits at s into *out, saturating far beyond any index.
 * Returns the end, or NULL when there are no digits. */
static inline const char *mesh_scan_int(const char *s, long long *out)
{
    const char *p = s;
    long long v = 0;
    int neg = 0;
    if (*p == '-' || *p == '+') neg = *p++ == '-';
    if ((unsigned)(*p - '0') >= 10) return NULL;
    for (; (unsigned)(*p - '0') < 10; p++)
        if (v < 1000000000000LL) v = v * 10 + (*p - '0');
    *out = neg ? -v : v;
    return p;
}

#endif
