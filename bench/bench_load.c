/* bench_load: times mesh_load_file (and optionally mesh_compute_normals)
 * on mesh files and measures the loader's peak heap against the final
 * mesh.
 *
 *   bench_load FILE [RUNS [SMOOTH_ANGLE [THREADS]]]
 *
 * RUNS defaults to 5; with SMOOTH_ANGLE (negative: none) each run also
 * times mesh_compute_normals at that angle on the loaded mesh. THREADS
 * (default 1) is what both are given.
 * Peak heap is tracked by replacing malloc, calloc, realloc and free with
 * counting wrappers around glibc's __libc_* functions (glibc only). The
 * loader maps the file (not heap) unless mapping fails, when it reads it
 * into a heap buffer that the peak then includes.
 * The process's peak RSS growth over the first load is printed too: it
 * counts the mapped file pages as well, and as ru_maxrss is the kernel's
 * high-water mark it keeps the peak even though the loader gives the
 * file's pages back as it parses. Later loads would not show theirs. */
#include <sys/resource.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "mesh.h"

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);

static size_t live, peak;

static void *track(void *p)
{
    if (p) {
        live += malloc_usable_size(p);
        if (live > peak) peak = live;
    }
    return p;
}

void *malloc(size_t n) { return track(__libc_malloc(n)); }
void *calloc(size_t n, size_t s) { return track(__libc_calloc(n, s)); }
void free(void *p)
{
    if (p) live -= malloc_usable_size(p);
    __libc_free(p);
}
void *realloc(void *p, size_t n)
{
    size_t old = p ? malloc_usable_size(p) : 0;
    void *q = __libc_realloc(p, n);
    if (q || n == 0) live -= old;
    return track(q);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Bytes the mesh's arrays hold. */
static size_t mesh_bytes(const mesh *m)
{
    size_t v = sizeof(vec3) + (m->nrm ? sizeof(vec3) : 0) + (m->uv ? sizeof(vec2) : 0);
    return m->nverts * v + (m->nfaces + 1 + (size_t)mesh_first(m, m->nfaces)) * sizeof(uint32_t);
}

static long max_rss_kb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : 0;
}

static long file_size(const char *path)
{
    FILE *fp = fopen(path, "rb");
    long n = -1;
    if (fp && fseek(fp, 0, SEEK_END) == 0) n = ftell(fp);
    if (fp) fclose(fp);
    return n;
}

/* Loads path runs times; prints one report. Returns 0, or 1 on error. */
static int bench(const char *path, int runs, float angle, int threads)
{
    double *t = calloc((size_t)runs * 2, sizeof *t), *tn = t + runs;
    long bytes = file_size(path);
    size_t base, final = 0, final_n = 0, peak_load = 0, peak_n = 0;
    uint32_t nverts = 0, nfaces = 0;
    mesh m;
    sl_error err;
    long rss0 = max_rss_kb(), rss1 = rss0;
    int i;
    for (i = 0; i < runs; i++) {
        double t0;
        base = peak = live;
        t0 = now();
        if (mesh_load_file(&m, path, threads, &err) < 0) {
            fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.message);
            free(t);
            return 1;
        }
        t[i] = now() - t0;
        if (i == 0) rss1 = max_rss_kb();
        peak_load = peak - base;
        final = mesh_bytes(&m);
        nverts = m.nverts;
        nfaces = m.nfaces;
        if (angle >= 0) {
            peak = live;
            base = live;
            t0 = now();
            if (mesh_compute_normals(&m, angle, threads) < 0) fprintf(stderr, "out of memory\n");
            tn[i] = now() - t0;
            peak_n = peak - base;
            final_n = mesh_bytes(&m);
        }
        mesh_free(&m);
    }
    qsort(t, (size_t)runs, sizeof *t, cmp_double);
    printf("%s: %ld bytes, %u vertices, %u faces, %d thread%s\n", path, bytes, nverts, nfaces,
           threads, threads == 1 ? "" : "s");
    printf("  load: best %.4f s, median %.4f s, %.0f MB/s (best)\n", t[0], t[runs / 2],
           bytes / t[0] / 1e6);
    printf("  memory: final mesh %.2f MB; peak heap during load %.2f MB (%.2f x mesh);\n"
           "          peak RSS growth over the first load %.2f MB (%.2f x mesh, file pages too)\n",
           final / 1e6, peak_load / 1e6, (double)peak_load / final, (rss1 - rss0) / 1e3,
           (rss1 - rss0) * 1e3 / final);
    if (angle >= 0) {
        qsort(tn, (size_t)runs, sizeof *tn, cmp_double);
        printf("  normals (smooth_angle %g): best %.4f s, median %.4f s; %.2f MB extra peak, "
               "mesh now %.2f MB\n",
               angle, tn[0], tn[runs / 2], peak_n / 1e6, final_n / 1e6);
    }
    free(t);
    return 0;
}

int main(int argc, char **argv)
{
    int runs = argc > 2 ? atoi(argv[2]) : 5;
    float angle = argc > 3 ? (float)atof(argv[3]) : -1;
    int threads = argc > 4 ? atoi(argv[4]) : 1;
    if (argc < 2 || argc > 5 || runs < 1 || threads < 1) {
        fprintf(stderr, "usage: bench_load FILE [RUNS [SMOOTH_ANGLE [THREADS]]]\n");
        return 2;
    }
    return bench(argv[1], runs, angle, threads);
}
