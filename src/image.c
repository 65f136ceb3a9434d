/* Image buffers, the sRGB transfer function, and img_write: the choice of
 * format and the safe way onto disk (missing directories created, a
 * temporary file in the target's directory renamed into place, nothing
 * left behind on failure). The encoders are in png_io.c and exr_io.c. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#include "error.h"
#include "image_io.h"
#include "frame.h"
#include "mem.h"

/* Room for a host name in a temporary file's name (POSIX promises 255
 * at most; Linux has 64), with its terminating NUL. */
#define IMG_HOST_MAX 65

/* Allocates the colour plane and the AOV planes asked for, all zeroed.
 * A size that is not positive or whose pixel count overflows is refused
 * like an allocation failure (calloc checks the byte counts). */
int img_alloc(img *im, int width, int height, unsigned aovs)
{
    size_t n;
    memset(im, 0, sizeof *im);
    if (width <= 0 || height <= 0 ||
        (size_t)width > SIZE_MAX / 4 / (size_t)height)
        return -1;
    n = (size_t)width * (size_t)height;
    im->rgba = mem_calloc(n * 4, sizeof(float));
    if (!im->rgba) goto fail;
    if (aovs & AOV_DEPTH) {
        im->depth = mem_calloc(n, sizeof(float));
        if (!im->depth) goto fail;
    }
    if (aovs & AOV_NORMAL) {
        im->normal = mem_calloc(n, sizeof(vec3));
        if (!im->normal) goto fail;
    }
    im->width = width;
    im->height = height;
    return 0;
fail:
    img_free(im);
    return -1;
}

/* One plane, so one failure: nothing to undo. */
int img_alloc_levels(img *im, int width, int height, unsigned char *buffer, size_t stride)
{
    memset(im, 0, sizeof *im);
    if (width <= 0 || height <= 0 || (size_t)width > SIZE_MAX / 4 / (size_t)height) return -1;
    im->lent = buffer != NULL;
    im->stride = buffer ? stride : 4 * (size_t)width;
    im->levels = buffer ? buffer : mem_calloc((size_t)height, im->stride);
    if (!im->levels) return -1;
    im->width = width;
    im->height = height;
    return 0;
}

/* Frees the planes it owns and leaves im empty; an empty im is fine. */
void img_free(img *im)
{
    if (!im->lent) mem_free(im->levels);
    mem_free(im->rgba);
    mem_free(im->depth);
    mem_free(im->normal);
    memset(im, 0, sizeof *im);
}

/* The format named by the extension of path's last component: 0, or -1
 * with err saying which extensions are supported. */
int img_kind_of(const char *path, img_kind *kind, sl_error *err)
{
    const char *base = strrchr(path, '/');
    const char *dot = strrchr(base ? base + 1 : path, '.');
    if (dot && strcasecmp(dot, ".png") == 0) {
        *kind = IMG_PNG;
    } else if (dot && strcasecmp(dot, ".exr") == 0) {
        *kind = IMG_EXR;
    } else {
        return err_set(err, path, 0, 0, NULL,
                       "unsupported image format '%s': use .png or .exr",
                       dot ? dot : "(no extension)");
    }
    return 0;
}

/* Fills err, for path, with the printf-style message and then ": " and
 * the text of errno (read first, before anything can change it). */
static int img_sys_error(sl_error *err, const char *path, const char *fmt,
                         ...) SL_PRINTF(3, 4);
static int img_sys_error(sl_error *err, const char *path, const char *fmt,
                         ...)
{
    char why[256], what[512];
    va_list ap;
    if (strerror_r(errno, why, sizeof why) != 0) why[0] = '\0';
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return err_set(err, path, 0, 0, NULL, "%s: %s", what, why);
}

int (*img_create_hook)(const char *path);

/* Whether the tests' img_create_hook refuses to let path be created. */
static int img_refused(const char *path)
{
    return img_create_hook && img_create_hook(path) != 0;
}

/* Makes dir a directory unless it is one already. 0, or -1 with errno
 * from mkdir, or ENOTDIR when a file is in the way (mkdir's EEXIST would
 * be misleading there). */
static int img_mkdir1(const char *dir)
{
    struct stat st;
    int e;
    if (!img_refused(dir) && mkdir(dir, 0777) == 0) return 0;
    e = errno;
    if (stat(dir, &st) == 0) {
        if (S_ISDIR(st.st_mode)) return 0;
        e = ENOTDIR;
    }
    errno = e;
    return -1;
}

/* A walk down the directories of an image's path (img_walk): the path,
 * where a failure is reported, and how far the checking walk got. */
typedef struct img_dirs {
    const char *path;
    sl_error *err;
    size_t found;    /* length of the deepest directory that exists */
    size_t missing;  /* length of the first that does not, or 0 */
} img_dirs;

/* Calls step with each directory on the way down dir ("a", then "a/b"
 * for "a/b/"; dir is cut at each '/' for the call and restored) until one
 * returns non-zero; returns that, or 0. */
static int img_walk(char *dir, int (*step)(const char *dir, img_dirs *d), img_dirs *d)
{
    char *p = dir + strspn(dir, "/");
    int rc = 0;
    while (*p && rc == 0) {
        char saved;
        p += strcspn(p, "/");
        saved = *p;
        *p = '\0';
        rc = step(dir, d);
        *p = saved;
        p += strspn(p, "/");
    }
    return rc;
}

/* mkdir -p, one directory: 0, or -1 with the error naming it. */
static int img_make_step(const char *dir, img_dirs *d)
{
    if (img_mkdir1(dir) == 0) return 0;
    return img_sys_error(d->err, d->path, "cannot create directory '%s'", dir);
}

/* The checking walk, one directory: 0 when it is one, 1 (stop) when it
 * does not exist, -1 with the error naming it when something else is in
 * the way or it cannot be looked at. */
static int img_find_step(const char *dir, img_dirs *d)
{
    struct stat st;
    if (stat(dir, &st) != 0) {
        if (errno != ENOENT)
            return img_sys_error(d->err, d->path, "cannot create directory '%s'", dir);
        d->missing = strlen(dir);
        return 1;
    }
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return img_sys_error(d->err, d->path, "cannot create directory '%s'", dir);
    }
    d->found = strlen(dir);
    return 0;
}

/* This machine's name, cut to fit buf ("" when it has none): a pid in a
 * temporary file's name means something only on the machine that made it. */
static void img_host(char *buf, size_t size)
{
    if (gethostname(buf, size) != 0) buf[0] = '\0';
    buf[size - 1] = '\0';
}

char *img_temp_name(const char *dir, size_t dirlen, const char *base, long pid)
{
    char host[IMG_HOST_MAX], *name;
    size_t size;
    img_host(host, sizeof host);
    size = dirlen + strlen(base) + strlen(host) + sizeof "..tmp---XXXXXX" + 3 * sizeof pid;
    if (!(name = mem_malloc(size))) return NULL;
    memcpy(name, dir, dirlen);
    snprintf(name + dirlen, size - dirlen, ".%s.tmp-%s-%ld-XXXXXX", base, host, pid);
    return name;
}

/* The pid in name when it is a temporary file's name that this machine
 * made (marker is ".tmp-HOST-"), else 0. The last marker counts: the
 * image's own name may hold one. */
static long img_temp_pid(const char *name, const char *marker)
{
    const char *s, *last = NULL, *digits;
    char *end;
    long pid;
    if (name[0] != '.') return 0;
    for (s = strstr(name, marker); s; s = strstr(s + 1, marker)) last = s;
    if (!last) return 0;
    digits = last + strlen(marker);
    if (*digits < '0' || *digits > '9') return 0;
    errno = 0;
    pid = strtol(digits, &end, 10);
    if (errno != 0 || *end != '-' || strlen(end + 1) != 6) return 0;
    return pid;
}

int img_remove_leftovers(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char host[IMG_HOST_MAX], marker[IMG_HOST_MAX + 8], *dir = mem_malloc(dirlen + 2);
    struct dirent *e;
    DIR *d;
    int removed = 0;
    if (!dir) return 0;
    memcpy(dir, path, dirlen);
    strcpy(dir + dirlen, ".");
    img_host(host, sizeof host);
    snprintf(marker, sizeof marker, ".tmp-%s-", host);
    if ((d = opendir(dir))) {
        while ((e = readdir(d))) {
            long pid = img_temp_pid(e->d_name, marker);
            if (pid <= 0 || pid > INT_MAX || pid == (long)getpid()) continue;
            if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
            removed += unlinkat(dirfd(d), e->d_name, 0) == 0;
        }
        closedir(d);
    }
    mem_free(dir);
    return removed;
}

/* Creates the temporary file of img_temp_name next to path, making
 * missing directories first. Returns its descriptor with the name in *tmp
 * (to be freed), or -1 with err filled and no file created. */
static int img_open_temp(const char *path, char **tmp, sl_error *err)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char *name = img_temp_name(path, dirlen, path + dirlen, (long)getpid());
    img_dirs d = {path, err, 0, 0};
    int fd = -1;
    char saved;
    if (!name) return err_set(err, path, 0, 0, NULL, "out of memory");
    saved = name[dirlen];
    name[dirlen] = '\0';
    if (img_walk(name, img_make_step, &d) != 0) goto fail;
    name[dirlen] = saved;
    fd = img_refused(name) ? -1 : mkstemp(name);
    if (fd < 0) {
        img_sys_error(err, path, "cannot create a temporary file");
        goto fail;
    }
    /* mkstemp makes the file 0600; an image is for everyone to view. The
     * umask cannot be read without changing it, which is process-wide. */
    if (fchmod(fd, 0644) != 0) {
        img_sys_error(err, path, "cannot set the file mode");
        goto fail;
    }
    *tmp = name;
    return fd;
fail:
    if (fd >= 0) {
        close(fd);
        unlink(name);
    }
    mem_free(name);
    return -1;
}

/* Makes and removes the temporary file img_write would make, but in
 * path[0..d->found) (the current directory, or "/", when d->found is 0),
 * the deepest directory that exists, after which a file or directory can
 * be made there. Only trying says so: permissions do not bind root, a
 * read-only mount has any, and the name may be too long. 0, or -1 with
 * err naming the directory that could not be written, or made. */
static int img_probe(const img_dirs *d, sl_error *err)
{
    const char *slash = strrchr(d->path, '/');
    size_t at = d->found ? d->found + 1 : d->path[0] == '/';
    char *name = img_temp_name(d->path, at, slash ? slash + 1 : d->path, (long)getpid());
    int fd;
    if (!name) return err_set(err, d->path, 0, 0, NULL, "out of memory");
    fd = img_refused(name) ? -1 : mkstemp(name);
    if (fd >= 0) {
        close(fd);
        unlink(name);
        mem_free(name);
        return 0;
    }
    mem_free(name);
    if (d->missing)
        return img_sys_error(err, d->path, "cannot create directory '%.*s'",
                             (int)d->missing, d->path);
    if (at == 0) return img_sys_error(err, d->path, "cannot create files in directory '.'");
    return img_sys_error(err, d->path, "cannot create files in directory '%.*s'",
                         (int)(d->found ? d->found : 1), d->path);
}

int img_check_path(const char *path, sl_error *err)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char *dir = mem_malloc(dirlen + 1);
    img_dirs d = {path, err, 0, 0};
    struct stat st;
    img_kind kind;
    int rc = -1;
    if (!dir) return err_set(err, path, 0, 0, NULL, "out of memory");
    memcpy(dir, path, dirlen);
    dir[dirlen] = '\0';
    if (img_kind_of(path, &kind, err) == 0) {
        if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
            err_set(err, path, 0, 0, NULL, "is a directory: the output must be an image file's path");
        else if (img_walk(dir, img_find_step, &d) >= 0)
            rc = img_probe(&d, err);
    }
    mem_free(dir);
    return rc;
}

int img_encode(const img *im, img_kind kind, const img_format *fmt, int threads,
               const img_sink *out, const char *name, sl_error *err)
{
    char msg[512];
    int rc;
    msg[0] = '\0';
    if (im->levels && (kind != IMG_PNG || fmt->png_bits != 8))
        return err_set(err, name, 0, 0, NULL, "an image of 8-bit levels is written as 8-bit PNG only");
    if (kind == IMG_PNG)
        rc = img_png_write(im, fmt, threads, out, msg, sizeof msg);
    else
        rc = img_exr_write(im, fmt, out, name, msg, sizeof msg);
    if (rc != 0)
        return err_set(err, name, 0, 0, NULL, "cannot write %s: %s",
                       kind == IMG_PNG ? "PNG" : "OpenEXR", msg);
    return 0;
}

/* The sink of a file descriptor (ctx points to it): all of data,
 * retrying short writes. */
static int img_fd_put(void *ctx, const void *data, size_t n)
{
    const char *p = data;
    while (n > 0) {
        ssize_t w = write(*(const int *)ctx, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            if (w == 0) errno = EIO;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

int (*img_sync_hook)(const char *path);

/* fsync(fd) of path, which the tests' img_sync_hook may make fail: 0, or
 * -1 with errno set. */
static int img_sync(int fd, const char *path)
{
    int rc;
    if (img_sync_hook && img_sync_hook(path) != 0) return -1;
    do rc = fsync(fd);
    while (rc != 0 && errno == EINTR);
    return rc;
}

/* Flushes the directory entry of path (just renamed into place) to disk:
 * 0, or -1 with err filled. A file system that cannot sync a directory
 * (EINVAL) keeps its entries as it does, and that is no error. */
static int img_sync_dir(const char *path, sl_error *err)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char *dir = mem_malloc(dirlen + 2);
    int fd, rc = -1;
    if (!dir) return err_set(err, path, 0, 0, NULL, "out of memory");
    memcpy(dir, path, dirlen);
    strcpy(dir + dirlen, ".");
    fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        rc = img_sync(fd, dir);
        if (rc != 0 && errno == EINVAL) rc = 0;
        close(fd);
    }
    if (rc != 0)
        img_sys_error(err, path, "written, but cannot flush directory '%s' to disk", dir);
    mem_free(dir);
    return rc;
}

/* An image file being written: its path, the temporary file's name and
 * descriptor, and the sink that writes to it. */
typedef struct img_file {
    const char *path;
    char *tmp;
    int fd;
    img_sink sink;
} img_file;

/* Opens path's temporary file (img_open_temp) for f, whose sink writes
 * to it. Returns 0, or -1 with err filled and nothing created. */
static int img_file_open(img_file *f, const char *path, sl_error *err)
{
    f->path = path;
    f->tmp = NULL;
    f->fd = img_open_temp(path, &f->tmp, err);
    f->sink.write = img_fd_put;
    f->sink.ctx = &f->fd;
    return f->fd < 0 ? -1 : 0;
}

/* Ends f: with rc 0 its data reaches the disk and the file is renamed
 * onto the path, whose directory entry is flushed; else, or when any of
 * that fails, the temporary file is removed. After a crash the path holds
 * the old file or the new one, whole. When only the directory cannot be
 * flushed, the new file stays (it is complete) and the write is an
 * error. Returns 0, or -1 with err filled (rc non-zero: err as it was). */
static int img_file_close(img_file *f, int rc, sl_error *err)
{
    if (rc == 0 && img_sync(f->fd, f->tmp) != 0)
        rc = img_sys_error(err, f->path, "cannot flush '%s' to disk", f->tmp);
    /* close can be the first to report a failed write (NFS, quotas) */
    if (close(f->fd) != 0 && rc == 0) rc = img_sys_error(err, f->path, "cannot write");
    if (rc == 0 && rename(f->tmp, f->path) != 0)
        rc = img_sys_error(err, f->path, "cannot rename '%s' into place", f->tmp);
    if (rc != 0) unlink(f->tmp);
    mem_free(f->tmp);
    return rc == 0 ? img_sync_dir(f->path, err) : -1;
}

/* The temporary file is the only thing created besides directories, and
 * it is either renamed onto path or unlinked before returning. */
int img_write(const img *im, const char *path, const img_format *fmt, int threads,
              sl_error *err)
{
    img_kind kind = IMG_PNG;
    img_file f;
    if (img_kind_of(path, &kind, err) != 0) return -1;
    if ((!im->rgba && !im->levels) || im->width <= 0 || im->height <= 0)
        return err_set(err, path, 0, 0, NULL, "the image is empty");
    if (img_file_open(&f, path, err) != 0) return -1;
    return img_file_close(&f, img_encode(im, kind, fmt, threads, &f.sink, path, err), err);
}

struct img_stream {
    img_file f;
    img_png_stream *png;
};

/* Owns the file and the encoder from here to commit or abort. */
img_stream *img_stream_open(const char *path, int width, int height, const img_format *fmt,
                            sl_error *err)
{
    img_stream *s = mem_calloc(1, sizeof *s);
    char msg[512] = "";
    if (!s) return err_set(err, path, 0, 0, NULL, "out of memory"), NULL;
    if (img_file_open(&s->f, path, err) != 0) {
        mem_free(s);
        return NULL;
    }
    if (!(s->png = img_png_begin(width, height, fmt, &s->f.sink, msg, sizeof msg))) {
        err_set(err, path, 0, 0, NULL, "cannot write PNG: %s", msg);
        img_stream_abort(s);
        return NULL;
    }
    return s;
}

int img_stream_rows(img_stream *s, const unsigned char *levels, size_t stride, int n,
                    sl_error *err)
{
    char msg[512] = "";
    if (img_png_rows(s->png, levels, stride, n, msg, sizeof msg) == 0) return 0;
    return err_set(err, s->f.path, 0, 0, NULL, "cannot write PNG: %s", msg);
}

int img_stream_finish(img_stream *s, sl_error *err)
{
    char msg[512] = "";
    int rc = s->png ? img_png_end(s->png, msg, sizeof msg) : 0;
    if (rc != 0) return err_set(err, s->f.path, 0, 0, NULL, "cannot write PNG: %s", msg);
    img_png_free(s->png);
    s->png = NULL;
    return 0;
}

int img_stream_commit(img_stream *s, sl_error *err)
{
    int rc = img_file_close(&s->f, img_stream_finish(s, err), err);
    img_png_free(s->png);
    mem_free(s);
    return rc;
}

void img_stream_abort(img_stream *s)
{
    if (!s) return;
    img_file_close(&s->f, -1, NULL);
    img_png_free(s->png);
    mem_free(s);
}
