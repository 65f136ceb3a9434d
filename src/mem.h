/* The library's allocator (mem_): every allocation of the library, and
 * cJSON's, libpng's and OpenEXRCore's on its behalf, goes through these,
 * and a block is released only by mem_free.
 *
 * A memory budget bounds what one call of the public API may allocate:
 * the entry point makes it the current budget of its thread (mem_enter),
 * the pool's workers take their caller's, and every allocation on those
 * threads is charged to it and every release credited, so that the
 * memory held never grows past the start's by more than the limit. An
 * allocation past it fails as if memory had run out. A thread without
 * a budget (the default) allocates without bound. Nothing here is shared
 * between callers: each budget is its caller's. */
#ifndef SL_MEM_H
#define SL_MEM_H

#include <pthread.h>
#include <stddef.h>
#include "scanlit.h"

/* As malloc, calloc, realloc and free of the C library. */
void *mem_malloc(size_t n);
void *mem_calloc(size_t n, size_t size);
void *mem_realloc(void *p, size_t n);
void mem_free(void *p);
/* A copy of s, or NULL. */
char *mem_strdup(const char *s);
/* The canonical absolute path of path (realpath), or NULL with errno
 * set. */
char *mem_realpath(const char *path);

/* For cJSON's hooks: malloc and free, failing as mem_malloc fails under
 * SL_MEM_FAULTS, but charged to no budget and with no header, so that
 * a block of either may go to the other: cJSON's hooks are the whole
 * process's, and a program that uses cJSON itself may free with them
 * what it allocated before scanlit set them, or the other way round.
 * cJSON's trees live only while a scene loads, from text that was
 * charged. */
void *mem_plain_malloc(size_t n);
void mem_plain_free(void *p);

typedef struct mem_budget {
    size_t limit;         /* bytes; 0: no bound, only the count */
    long long used;       /* bytes allocated less bytes released since
                           * mem_budget_init; negative when more was
                           * released than allocated */
    size_t refused;       /* the largest allocation refused; 0: none */
    pthread_mutex_t lock; /* over used and refused */
} mem_budget;

/* Starts b with nothing used. Returns 0, or -1 (no mutex). */
int mem_budget_init(mem_budget *b, size_t limit);
void mem_budget_destroy(mem_budget *b);
/* Makes b (NULL: none) the calling thread's budget and returns the one
 * it had, for mem_leave. Returns NULL too when the thread cannot have
 * one: its allocations are then not bounded. */
mem_budget *mem_enter(mem_budget *b);
void mem_leave(mem_budget *prev);
/* The calling thread's budget, or NULL. */
mem_budget *mem_current(void);

/* One call of the public API under a budget of its own (mem_scope_begin
 * to mem_scope_end, on the calling thread). */
typedef struct mem_scope {
    mem_budget budget;
    mem_budget *prev;
    size_t held;
    int entered;          /* 0: the call runs under its caller's budget */
} mem_scope;

/* Gives the call a budget of limit bytes of which held (what it works
 * on, loaded before) count as used, when limit is non-zero or count
 * asks for the bytes to be counted anyway; otherwise, or when no budget
 * can be made, the call goes on under the thread's budget, if any. */
void mem_scope_begin(mem_scope *s, size_t limit, size_t held, int count);
/* The bytes the call allocated less those it released, held not
 * included; 0 when it counted nothing. */
size_t mem_scope_bytes(mem_scope *s);
/* When the budget has refused an allocation and msg says that memory
 * ran out, adds to it (size bytes, a NUL-terminated message) that the limit
 * was reached. */
void mem_scope_explain(mem_scope *s, char *msg, size_t size);
void mem_scope_end(mem_scope *s);

/* Checks, before a big allocation, that the calling thread's budget has
 * room for n bytes more (a double, so that a caller's product of counts
 * cannot overflow first). Returns 0, or -1 with err filled (for file)
 * naming what needs the memory, which the printf-style what describes
 * ("the frame buffer of 640x480 at 4x4 samples"). */
int mem_afford(double n, sl_error *err, const char *file,
               const char *what, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* n bytes as people read them: "1.9 GiB", "1 GiB", "640 KiB", "12 bytes". */
void mem_size_text(double n, char *buf, size_t size);

#ifdef SL_MEM_FAULTS
/* Test builds only: the nth allocation from now on fails (0: none does),
 * whichever thread makes it; mem_fault_count says how many were made
 * since, mem_fault_fired whether the nth was among them. mem_live counts
 * the blocks not yet released. */
void mem_fault_at(long n);
long mem_fault_count(void);
int mem_fault_fired(void);
long mem_live(void);
#endif

#endif
