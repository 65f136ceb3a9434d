/* The error value and the diagnostic list. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "array.h"
#include "error.h"
#include "mem.h"

static void copy_str(char *dst, size_t size, const char *src)
{
    snprintf(dst, size, "%s", src ? src : "");
}

int err_set(sl_error *e, const char *file, int line, int column,
            const char *path, const char *fmt, ...)
{
    va_list ap;
    if (!e) return -1;
    e->severity = SL_ERROR;
    copy_str(e->file, sizeof e->file, file);
    e->line = line;
    e->column = column;
    copy_str(e->path, sizeof e->path, path);
    va_start(ap, fmt);
    vsnprintf(e->message, sizeof e->message, fmt, ap);
    va_end(ap);
    return -1;
}

/* The list is the caller's, outside every memory budget: a message is
 * never lost to the limit it reports. */
int err_push(sl_diag *d, const sl_error *e)
{
    mem_budget *b = mem_enter(NULL);
    sl_error *items = arr_grow(d->items, &d->cap, d->count + 1, sizeof *items);
    mem_leave(b);
    if (!items) return -1;
    d->items = items;
    d->items[d->count++] = *e;
    return 0;
}

void sl_diag_init(sl_diag *d)
{
    d->items = NULL;
    d->count = d->cap = 0;
}

void sl_diag_free(sl_diag *d)
{
    mem_free(d->items);
    sl_diag_init(d);
}

size_t sl_diag_errors(const sl_diag *d)
{
    size_t i, n = 0;
    for (i = 0; i < d->count; i++) n += d->items[i].severity == SL_ERROR;
    return n;
}

int sl_error_format(const sl_error *e, char *buf, size_t size)
{
    const char *kind = e->severity == SL_WARNING ? "warning"
                       : e->severity == SL_NOTE  ? "note"
                                                 : "error";
    if (e->file[0] && e->line > 0 && e->column > 0)
        return snprintf(buf, size, "%s:%d:%d: %s: %s", e->file, e->line,
                        e->column, kind, e->message);
    if (e->file[0] && e->line > 0)
        return snprintf(buf, size, "%s:%d: %s: %s", e->file, e->line, kind,
                        e->message);
    if (e->file[0])
        return snprintf(buf, size, "%s: %s: %s", e->file, kind, e->message);
    return snprintf(buf, size, "%s: %s", kind, e->message);
}
