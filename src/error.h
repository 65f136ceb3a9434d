/* The error value and the diagnostic list (err_). */
#ifndef SL_ERROR_H
#define SL_ERROR_H

#include "scanlit.h"

#if defined(__GNUC__)
#define SL_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define SL_PRINTF(a, b)
#endif

/* Fills e with an error at file:line:column (0 for unknown), JSON path
 * (NULL or "" for none) and a printf-style message; strings are truncated
 * to fit. Returns -1 so callers can write `return err_set(...)`. */
int err_set(sl_error *e, const char *file, int line, int column,
            const char *path, const char *fmt, ...) SL_PRINTF(6, 7);

/* Appends a copy of e to d. When memory runs out the entry is dropped but
 * the list stays valid; returns -1 then, 0 otherwise. */
int err_push(sl_diag *d, const sl_error *e);

#endif
