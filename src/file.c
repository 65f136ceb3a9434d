/* Whole files: mapped with a NUL after them, or read when mapping fails
 * (a pipe has no pages to map, a full address space no room). */
/* For madvise and MAP_ANONYMOUS, which POSIX lacks (posix_madvise's
 * DONTNEED does nothing in glibc). */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include "error.h"
#include "file.h"
#include "mem.h"

/* Maps the file with a NUL after it: a private mapping over a zero-filled
 * anonymous one a byte longer, so that the sentinel is there even when
 * the file fills its last page. Returns 0, or -1 to read instead. */
static int map_file(int fd, file_buf *b)
{
    void *p;
    if (b->len == 0) return -1;
    p = mmap(NULL, b->len + 1, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return -1;
    if (mmap(p, b->len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_FIXED, fd, 0) == MAP_FAILED) {
        munmap(p, b->len + 1);
        return -1;
    }
    b->data = p;
    b->mapped = 1;
    return 0;
}

/* Reads the file into a new buffer with a NUL after it. Returns 0, or an
 * errno value. */
static int read_whole(int fd, file_buf *b)
{
    size_t got = 0;
    if (!(b->data = mem_malloc(b->len + 1))) return ENOMEM;
    while (got < b->len) {
        ssize_t n = read(fd, b->data + got, b->len - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return errno;
        if (n == 0) return EIO; /* the file shrank while being read */
        got += (size_t)n;
    }
    b->data[b->len] = '\0';
    return 0;
}

const char *file_reason(int e, char *buf, size_t size)
{
    if (strerror_r(e, buf, size) != 0) snprintf(buf, size, "error %d", e);
    return buf;
}

int file_read(const char *path, file_buf *out, sl_error *err)
{
    struct stat st;
    char why[256];
    int fd = open(path, O_RDONLY), e = 0;
    memset(out, 0, sizeof *out);
    if (fd < 0) return err_set(err, path, 0, 0, "", "cannot read: %s", file_reason(errno, why, sizeof why));
    if (fstat(fd, &st) != 0) e = errno;
    else if (S_ISDIR(st.st_mode)) e = EISDIR;
    else if (!S_ISREG(st.st_mode)) e = EINVAL;
    else if ((uintmax_t)st.st_size >= SIZE_MAX) e = EFBIG;
    if (!e) {
        out->len = (size_t)st.st_size;
        /* a mapping's pages are the page cache's, a read's are ours */
        if (map_file(fd, out) != 0)
            e = mem_afford((double)out->len + 1, err, path, "reading the file") ? -1
                                                                                 : read_whole(fd, out);
    }
    close(fd);
    if (!e) return 0;
    file_free(out);
    if (e < 0) return -1;
    if (e == EINVAL) return err_set(err, path, 0, 0, "", "cannot read: not a regular file");
    return err_set(err, path, 0, 0, "", "cannot read: %s", file_reason(e, why, sizeof why));
}

void file_free(file_buf *b)
{
    if (b->mapped) munmap(b->data, b->len + 1);
    else mem_free(b->data);
    memset(b, 0, sizeof *b);
}

/* MADV_DONTNEED drops the pages of a private mapping: for file pages never
 * written that only unmaps them, so the peak holds a step of the file
 * rather than all of it, and a later pass faults them back in from the
 * page cache. On a heap buffer (or pages written to) it would lose the
 * data, hence mapped, and only parsers that never write call it. */
const char *file_release(const file_buf *b, const char *from, const char *to)
{
    size_t page = (size_t)sysconf(_SC_PAGESIZE);
    const char *end = b->data + (size_t)(to - b->data) / page * page;
    if (b->mapped && end > from) madvise((void *)from, (size_t)(end - from), MADV_DONTNEED);
    return end > from ? end : from;
}
