/* The library's allocator (mem_): see mem.h. Each block carries its size
 * in a header before it, so that a release credits what was charged. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "mem.h"

/* The header: a size, padded to the strictest alignment, so that what
 * follows it is aligned as malloc's blocks are. */
typedef union mem_head {
    size_t n;
    long double ld;
    long long ll;
    void *p;
} mem_head;

static pthread_key_t budget_key;
static pthread_once_t key_once = PTHREAD_ONCE_INIT;
static int key_ok;

static void make_key(void)
{
    key_ok = pthread_key_create(&budget_key, NULL) == 0;
}

#ifdef SL_MEM_FAULTS
static pthread_mutex_t fault_lock = PTHREAD_MUTEX_INITIALIZER;
static long fault_n, fault_count, live, fault_fired;

void mem_fault_at(long n)
{
    pthread_mutex_lock(&fault_lock);
    fault_n = n;
    fault_count = 0;
    fault_fired = 0;
    pthread_mutex_unlock(&fault_lock);
}

/* One of the counters above, read under their lock. */
static long fault_read(const long *v)
{
    long n;
    pthread_mutex_lock(&fault_lock);
    n = *v;
    pthread_mutex_unlock(&fault_lock);
    return n;
}

long mem_fault_count(void)
{
    return fault_read(&fault_count);
}

int mem_fault_fired(void)
{
    return fault_read(&fault_fired) != 0;
}

long mem_live(void)
{
    return fault_read(&live);
}

/* Counts one allocation; 1 when it is the one to fail. */
static int fault_now(void)
{
    int fail;
    pthread_mutex_lock(&fault_lock);
    fail = ++fault_count == fault_n;
    fault_fired |= fail;
    pthread_mutex_unlock(&fault_lock);
    return fail;
}

static void count_live(long d)
{
    pthread_mutex_lock(&fault_lock);
    live += d;
    pthread_mutex_unlock(&fault_lock);
}
#else
#define fault_now() 0
#define count_live(d) ((void)0)
#endif

mem_budget *mem_current(void)
{
    pthread_once(&key_once, make_key);
    return key_ok ? pthread_getspecific(budget_key) : NULL;
}

mem_budget *mem_enter(mem_budget *b)
{
    mem_budget *prev = mem_current();
    if (key_ok && pthread_setspecific(budget_key, b) != 0) return NULL;
    return prev;
}

void mem_leave(mem_budget *prev)
{
    mem_enter(prev);
}

int mem_budget_init(mem_budget *b, size_t limit)
{
    b->limit = limit;
    b->used = 0;
    b->refused = 0;
    return pthread_mutex_init(&b->lock, NULL) == 0 ? 0 : -1;
}

void mem_budget_destroy(mem_budget *b)
{
    pthread_mutex_destroy(&b->lock);
}

/* Charges grow bytes (and credits shrink) to the thread's budget, unless
 * that would take it past its limit. Returns 0, or -1 charging nothing. */
static int charge(size_t grow, size_t shrink)
{
    mem_budget *b = mem_current();
    int rc = 0;
    if (!b) return 0;
    pthread_mutex_lock(&b->lock);
    if (b->limit && grow > shrink &&
        (grow - shrink > b->limit ||
         b->used + (long long)(grow - shrink) > (long long)b->limit)) {
        if (grow > b->refused) b->refused = grow;
        rc = -1;
    } else {
        b->used += (long long)grow - (long long)shrink;
    }
    pthread_mutex_unlock(&b->lock);
    return rc;
}

/* The block behind user pointer p, and its size. */
static mem_head *head_of(void *p)
{
    return (mem_head *)p - 1;
}

/* Owns the header; a refused or failed allocation charges nothing. A
 * zeroed block comes from calloc, whose fresh pages need no clearing. */
static void *alloc(size_t n, int zero)
{
    mem_head *h;
    if (n > (size_t)-1 - sizeof *h || fault_now() || charge(n, 0) != 0) return NULL;
    if (!(h = zero ? calloc(1, sizeof *h + n) : malloc(sizeof *h + n))) {
        charge(0, n);
        return NULL;
    }
    h->n = n;
    count_live(1);
    return h + 1;
}

void *mem_malloc(size_t n)
{
    return alloc(n, 0);
}

void *mem_calloc(size_t n, size_t size)
{
    if (size && n > (size_t)-1 / size) return NULL;
    return alloc(n * size, 1);
}

/* On failure p stays as it was, charged as it was. */
void *mem_realloc(void *p, size_t n)
{
    mem_head *h, *q;
    size_t old;
    if (!p) return mem_malloc(n);
    h = head_of(p);
    old = h->n;
    if (n > (size_t)-1 - sizeof *h || fault_now() || charge(n, old) != 0) return NULL;
    if (!(q = realloc(h, sizeof *q + n))) {
        charge(old, n);
        return NULL;
    }
    q->n = n;
    return q + 1;
}

void mem_free(void *p)
{
    mem_head *h;
    if (!p) return;
    h = head_of(p);
    charge(0, h->n);
    count_live(-1);
    free(h);
}

void *mem_plain_malloc(size_t n)
{
    void *p = fault_now() ? NULL : malloc(n);
    if (p) count_live(1);
    return p;
}

void mem_plain_free(void *p)
{
    if (p) count_live(-1);
    free(p);
}

char *mem_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = mem_malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* realpath's own buffer is the C library's: the path is copied into one
 * of ours. */
char *mem_realpath(const char *path)
{
    char *r = realpath(path, NULL), *d;
    if (!r) return NULL;
    d = mem_strdup(r);
    free(r);
    if (!d) errno = ENOMEM;
    return d;
}

void mem_size_text(double n, char *buf, size_t size)
{
    static const char *const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = -1;
    while (n >= 1024 && u < 5) {
        n /= 1024;
        u++;
    }
    if (u < 0) snprintf(buf, size, "%.0f bytes", n);
    else snprintf(buf, size, n < 10 && n != (int)n ? "%.1f %s" : "%.0f %s", n, units[u]);
}

/* The budget is read under its lock; the answer may be stale by the time
 * the allocation is made, which then fails as any other would. */
int mem_afford(double n, sl_error *err, const char *file, const char *what, ...)
{
    mem_budget *b = mem_current();
    char desc[400], need[32], limit[32], used[32];
    long long in_use;
    va_list ap;
    if (!b || !b->limit) return 0;
    pthread_mutex_lock(&b->lock);
    in_use = b->used;
    pthread_mutex_unlock(&b->lock);
    if (n <= (double)b->limit - (double)in_use) return 0;
    va_start(ap, what);
    vsnprintf(desc, sizeof desc, what, ap);
    va_end(ap);
    mem_size_text(n, need, sizeof need);
    mem_size_text((double)b->limit, limit, sizeof limit);
    if (in_use <= 0 || n > (double)b->limit)
        return err_set(err, file, 0, 0, "", "%s needs %s, more than the memory limit of %s allows",
                       desc, need, limit);
    mem_size_text((double)in_use, used, sizeof used);
    return err_set(err, file, 0, 0, "", "%s needs %s, more than the memory limit of %s allows "
                   "with %s of it in use", desc, need, limit, used);
}

void mem_scope_begin(mem_scope *s, size_t limit, size_t held, int count)
{
    s->prev = NULL;
    s->held = held;
    s->entered = (limit || count) && mem_budget_init(&s->budget, limit) == 0;
    if (!s->entered) return;
    s->budget.used = (long long)held;
    s->prev = mem_enter(&s->budget);
}

size_t mem_scope_bytes(mem_scope *s)
{
    long long used;
    if (!s->entered) return 0;
    pthread_mutex_lock(&s->budget.lock);
    used = s->budget.used - (long long)s->held;
    pthread_mutex_unlock(&s->budget.lock);
    return used > 0 ? (size_t)used : 0;
}

void mem_scope_explain(mem_scope *s, char *msg, size_t size)
{
    char limit[32];
    size_t len = strlen(msg), refused;
    if (!s->entered || !s->budget.limit || !strstr(msg, "out of memory")) return;
    pthread_mutex_lock(&s->budget.lock);
    refused = s->budget.refused;
    pthread_mutex_unlock(&s->budget.lock);
    if (!refused) return;
    mem_size_text((double)s->budget.limit, limit, sizeof limit);
    snprintf(msg + len, size - len, " (the memory limit of %s was reached)", limit);
}

void mem_scope_end(mem_scope *s)
{
    if (!s->entered) return;
    mem_leave(s->prev);
    mem_budget_destroy(&s->budget);
    s->entered = 0;
}
