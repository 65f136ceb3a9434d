/* Reading a whole file (file_): the one reader behind scene files and mesh
 * files, and the textures to come. */
#ifndef SL_FILE_H
#define SL_FILE_H

#include <stddef.h>
#include "scanlit.h"

/* A file's len bytes followed by a NUL, which parsers use as a sentinel.
 * mapped says data is a private mapping of the file: writing to it
 * changes only this copy, and its pages can be given back while parsing
 * (file_release) and are read again from the page cache if touched. */
typedef struct file_buf {
    char *data;
    size_t len;
    int mapped;
} file_buf;

/* Reads the regular file at path into out, mapping it when it can (no
 * copy, and no fresh memory to fault in, which is most of the cost of
 * reading a large file). Returns 0, or -1 with err filled ("cannot read:
 * REASON" at path) and out empty. */
int file_read(const char *path, file_buf *out, sl_error *err);

/* The system's message for errno value e, as strerror_r gives it, into
 * buf ("error E" when it has none); returns buf. Unlike strerror, safe
 * on any thread. */
const char *file_reason(int e, char *buf, size_t size);

/* Frees what file_read made (an empty buffer is fine). */
void file_free(file_buf *b);

/* Gives back the whole pages of a mapped buffer in [from, to), from being
 * data or a value this returned; should the system refuse, they are only
 * kept. Returns the end of that range (to rounded down to a page), also
 * for a heap buffer, which is always kept. */
const char *file_release(const file_buf *b, const char *from, const char *to);

#endif
