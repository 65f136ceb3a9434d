/* The scene inputs of the fuzz targets: a scene, the files it refers to
 * and its overrides in one input (fuzz.h), loaded from a directory that
 * lives as long as the process. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "fuzz.h"
#include "mem.h"

#define FUZZ_MAX_FILES 8
#define FUZZ_MAX_SETS 16
#define FUZZ_NAME_MAX 32
#define FUZZ_FINEST 64
#define FUZZ_FINEST_SUB 4

file_buf fuzz_buf(const uint8_t *data, size_t size)
{
    file_buf b = {NULL, 0, 0};
    b.data = mem_malloc(size + 1);
    if (!b.data) return b;
    if (size) memcpy(b.data, data, size);
    b.data[size] = '\0';
    b.len = size;
    return b;
}

/* The directory the inputs' files go to, made on first use with links to
 * the fixed files; "" when it could not be made. */
static char dir[64];
/* The names written for the last input, removed before the next. */
static char written[FUZZ_MAX_FILES][FUZZ_NAME_MAX + 1];
static int nwritten;

/* Links dir/name to the absolute path of target, when target exists. */
static void link_fixed(const char *target, const char *name)
{
    char abs[PATH_MAX], link[PATH_MAX];
    if (!realpath(target, abs)) return;
    snprintf(link, sizeof link, "%s/%s", dir, name);
    if (symlink(abs, link) != 0 && errno != EEXIST) perror(link);
}

/* The files of tests/scenes, each linked under its own name. */
static void link_test_scenes(void)
{
    DIR *d = opendir("tests/scenes");
    struct dirent *e;
    char path[PATH_MAX];
    if (!d) return;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.') {
            snprintf(path, sizeof path, "tests/scenes/%s", e->d_name);
            link_fixed(path, e->d_name);
        }
    closedir(d);
}

static void remove_dir(void)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char path[PATH_MAX];
    if (!d) return;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.') {
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
        }
    closedir(d);
    rmdir(dir);
}

static const char *fuzz_dir(void)
{
    if (dir[0]) return dir;
    snprintf(dir, sizeof dir, "/tmp/scanlit-fuzz-XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        dir[0] = '\0';
        return dir;
    }
    link_fixed("tests/bad/parts", "parts");
    link_fixed("scenes/textures", "textures");
    link_test_scenes();
    atexit(remove_dir);
    return dir;
}

static int name_ok(const char *s, size_t n)
{
    size_t i;
    if (n == 0 || n > FUZZ_NAME_MAX || s[0] == '.') return 0;
    for (i = 0; i < n; i++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-", s[i]) ||
            s[i] == '\0')
            return 0;
    return 1;
}

/* Writes n bytes at text to dir/name, unless name is taken (a fixed
 * link, or a file of this input). */
static void put_file(const char *name, size_t nlen, const char *text, size_t n)
{
    char path[PATH_MAX];
    int fd;
    if (nwritten == FUZZ_MAX_FILES || !name_ok(name, nlen)) return;
    memcpy(written[nwritten], name, nlen);
    written[nwritten][nlen] = '\0';
    snprintf(path, sizeof path, "%s/%s", dir, written[nwritten]);
    fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0644);
    if (fd < 0) return;
    nwritten++;
    while (n > 0) {
        ssize_t w = write(fd, text, n);
        if (w <= 0) break;
        text += w;
        n -= (size_t)w;
    }
    close(fd);
}

static void clear_files(void)
{
    char path[PATH_MAX];
    while (nwritten > 0) {
        snprintf(path, sizeof path, "%s/%s", dir, written[--nwritten]);
        unlink(path);
    }
}

/* The next line of the section [p, end) after the one at p: its start,
 * end when there is none. */
static const char *next_line(const char *p, const char *end)
{
    const char *nl = memchr(p, '\n', (size_t)(end - p));
    return nl ? nl + 1 : end;
}

/* The start of the next section header at or after p (at a line start),
 * end when there is none. */
static const char *next_section(const char *p, const char *end)
{
    for (; p < end; p = next_line(p, end))
        if (end - p >= 2 && p[0] == '%' && p[1] == '%') return p;
    return end;
}

/* Whether the NUL-ended text asks for a primitive finer than FUZZ_FINEST
 * (FUZZ_FINEST_SUB for subdivisions): each name of a primitive's size
 * parameter followed, past quotes, colons, '=' and '[', by a larger
 * number, the second of two for divisions. Such a scene is valid but
 * slow to build, so it tells the fuzzer nothing in exchange for seconds. */
static int too_fine(const char *text)
{
    static const char *const params[] = {"segments", "rings", "divisions", "subdivisions"};
    size_t k;
    for (k = 0; k < sizeof params / sizeof *params; k++) {
        const char *p = text;
        double most = k == 3 ? FUZZ_FINEST_SUB : FUZZ_FINEST;
        while ((p = strstr(p, params[k]))) {
            int n;
            p += strlen(params[k]);
            for (n = 0; n < 2; n++) {
                char *end;
                double v;
                p += strspn(p, "\":= \t\n[,");
                v = strtod(p, &end);
                if (end == p) break;
                if (!(v <= most)) return 1;
                p = end;
            }
        }
    }
    return 0;
}

scn_doc *fuzz_scene(const uint8_t *data, size_t size, sl_diag *diag)
{
    const char *text = (const char *)data, *end = text + size;
    const char *p = next_section(text, end);
    char *sets_text = NULL;
    const char *sets[FUZZ_MAX_SETS];
    size_t nsets = 0, scene_len = (size_t)(p - text);
    sl_load_options opt = {0};
    scn_doc *doc;
    file_buf all = fuzz_buf(data, size);
    int fine = all.data && !too_fine(all.data);
    file_free(&all);
    if (!fine) return NULL;
    fuzz_dir();
    clear_files();
    while (p < end) {
        const char *body = next_line(p, end), *stop = next_section(body, end);
        const char *hdr_end = body > p && body[-1] == '\n' ? body - 1 : body;
        if (hdr_end - p > 7 && !memcmp(p, "%%file ", 7)) {
            put_file(p + 7, (size_t)(hdr_end - p - 7), body, (size_t)(stop - body));
        } else if (hdr_end - p == 5 && !memcmp(p, "%%set", 5) && !sets_text) {
            char *q;
            sets_text = malloc((size_t)(stop - body) + 1);
            if (!sets_text) break;
            memcpy(sets_text, body, (size_t)(stop - body));
            sets_text[stop - body] = '\0';
            for (q = sets_text; *q && nsets < FUZZ_MAX_SETS;) {
                char *nl = strchr(q, '\n');
                sets[nsets++] = q;
                if (!nl) break;
                *nl = '\0';
                q = nl + 1;
            }
        }
        p = stop;
    }
    opt.sets = sets;
    opt.nsets = nsets;
    doc = scn_load_text("fuzz.json", text, scene_len, dir, &opt, diag);
    free(sets_text);
    return doc;
}

void fuzz_frames(const uint8_t *data, size_t size, size_t max_jobs,
                 void (*each)(scn_frame *f))
{
    sl_diag diag;
    scn_doc *doc;
    sl_diag_init(&diag);
    doc = fuzz_scene(data, size, &diag);
    if (doc) {
        size_t j, n = scn_job_count(doc);
        for (j = 0; j < n && j < max_jobs; j++) {
            sl_job_info info;
            scn_frame f;
            sl_error err;
            if (scn_job(doc, j, &info) != 0 ||
                scn_frame_build(doc, j, info.first, &f, &err) != 0)
                continue;
            if (each) each(&f);
            scn_frame_free(&f);
        }
    }
    scn_free(doc);
    sl_diag_free(&diag);
}

void fuzz_mesh(const uint8_t *data, size_t size, const char *name,
               int (*load)(mesh *, const char *, const mesh_src *, sl_error *))
{
    file_buf b = fuzz_buf(data, size);
    sl_error err;
    mesh m;
    if (!b.data) return;
    if (load(&m, name, &b, &err) == 0) {
        if (!m.nrm) mesh_compute_normals(&m, 30.0f, 1);
        mesh_free(&m);
    }
    file_free(&b);
}
