#define _GNU_SOURCE
#include "alloc.h"

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
#ifdef __GLIBC__   /* defined by the headers above */
#include <malloc.h>
#endif

static atomic_size_t g_limit;      /* 0 = not yet initialised */
static atomic_int g_limit_env;     /* 1: g_limit came from ANAMICA_MEM_LIMIT */
static atomic_size_t g_in_use;     /* bytes of the live alloc_array blocks */
static atomic_long g_fail_after;   /* fault injection countdown */

enum { ALLOC_HUGE_MIN = 4u << 20 };  /* blocks this big are page aligned for THP */

/* Each block starts with a header that keeps its size, so that alloc_free
 * can give the bytes back to the budget; 64 bytes keep the data aligned to
 * a cache line (and to malloc's own alignment). */
typedef union {
    size_t bytes;
    unsigned char pad[64];
} AllocHdr;

int
alloc_limit_parse(const char *s, size_t *bytes, Err *e)
{
    const char *p = s ? s : "";
    uint64_t v = 0;
    int digits = 0;
    for (; *p >= '0' && *p <= '9'; p++, digits++) {
        unsigned d = (unsigned)(*p - '0');
        if (v > (UINT64_MAX - d) / 10) {
            return err_set(e, ERR_RANGE, "ANAMICA_MEM_LIMIT '%.64s' is too large", s);
        }
        v = v * 10 + d;
    }
    int shift = 0;
    switch (*p) {
    case 'k': case 'K': shift = 10; p++; break;
    case 'm': case 'M': shift = 20; p++; break;
    case 'g': case 'G': shift = 30; p++; break;
    case 't': case 'T': shift = 40; p++; break;
    default: break;
    }
    if (digits == 0 || *p != '\0') {
        return err_set(e, ERR_FORMAT, "ANAMICA_MEM_LIMIT '%.64s' is not a size: give a "
                       "positive whole number of bytes, or with K, M, G or T (powers of "
                       "1024), e.g. 512M", s ? s : "");
    }
    if (v == 0) {
        return err_set(e, ERR_RANGE, "ANAMICA_MEM_LIMIT '%.64s' must be more than 0", s);
    }
    if (v > (UINT64_MAX >> shift) || (v << shift) > (uint64_t)SIZE_MAX) {
        return err_set(e, ERR_RANGE, "ANAMICA_MEM_LIMIT '%.64s' is too large", s);
    }
    *bytes = (size_t)(v << shift);
    return ERR_OK;
}

/* 3/4 of physical memory: the budget when ANAMICA_MEM_LIMIT is not set. */
static size_t
limit_default(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), psz = sysconf(_SC_PAGESIZE);
    double phys = (pages > 0 && psz > 0) ? (double)pages * (double)psz : 4e9;
    double lim = phys * 0.75;
    return lim >= (double)SIZE_MAX ? SIZE_MAX : (size_t)lim;
}

int
alloc_limit_init(Err *e)
{
    const char *env = getenv("ANAMICA_MEM_LIMIT");
    size_t lim;
    if (env && *env) {
        int rc = alloc_limit_parse(env, &lim, e);
        if (rc) {
            return rc;
        }
        atomic_store(&g_limit_env, 1);
    } else {
        lim = limit_default();
        atomic_store(&g_limit_env, 0);
    }
    atomic_store(&g_limit, lim);
    return ERR_OK;
}

size_t
alloc_limit_get(void)
{
    size_t lim = atomic_load(&g_limit);
    if (lim) {
        return lim;
    }
    /* A program that did not call alloc_limit_init (a test, a fuzz target):
     * a value it cannot use leaves the default; main refuses it at start-up. */
    if (alloc_limit_init(NULL)) {
        atomic_store(&g_limit, limit_default());
    }
    return atomic_load(&g_limit);
}

void
alloc_limit_set(size_t bytes)
{
    atomic_store(&g_limit_env, 0);
    atomic_store(&g_limit, bytes);
}

size_t
alloc_in_use(void)
{
    return atomic_load(&g_in_use);
}

void
alloc_fail_after(long n)
{
    atomic_store(&g_fail_after, n);
}

long
alloc_fail_left(void)
{
    return atomic_load(&g_fail_after);
}

const char *
alloc_size_str(char *buf, size_t len, double bytes)
{
    static const char *const unit[] = { "bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB" };
    int u = 0;
    while (bytes >= 1024.0 && u < 6) {
        bytes /= 1024.0;
        u++;
    }
    snprintf(buf, len, u ? "%.1f %s" : "%.0f %s", bytes, unit[u]);
    return buf;
}

/* Takes bytes from the budget, or says why not. */
static int
budget_take(size_t bytes, const char *what, Err *e)
{
    size_t lim = alloc_limit_get();
    size_t cur = atomic_load(&g_in_use);
    do {
        if (bytes > lim || cur > lim - bytes) {
            char b1[32], b2[32], b3[32];
            alloc_size_str(b1, sizeof b1, (double)bytes);
            alloc_size_str(b2, sizeof b2, (double)lim);
            alloc_size_str(b3, sizeof b3, (double)cur);
            if (atomic_load(&g_limit_env)) {
                return err_set(e, ERR_NOMEM, "%s would need %s, which would pass "
                               "ANAMICA_MEM_LIMIT %s (in use %s)", what, b1, b2, b3);
            }
            return err_set(e, ERR_NOMEM, "%s would need %s, more than the %s anamica may "
                           "use (in use %s; set ANAMICA_MEM_LIMIT to change)", what, b1,
                           b2, b3);
        }
    } while (!atomic_compare_exchange_weak(&g_in_use, &cur, cur + bytes));
    return ERR_OK;
}

void *
alloc_array(size_t n, size_t size, const char *what, Err *e)
{
    char b1[32];
    if (!what) {
        what = "buffer";
    }
    if (size && n > SIZE_MAX / size) {
        err_set(e, ERR_NOMEM, "%s: size overflows (%zu x %zu bytes)", what, n, size);
        return NULL;
    }
    size_t bytes = n * size;
    if (bytes == 0) {
        bytes = 1;
    }
    if (bytes > SIZE_MAX - sizeof(AllocHdr)) {
        err_set(e, ERR_NOMEM, "%s: size overflows (%zu bytes)", what, bytes);
        return NULL;
    }
    if (budget_take(bytes, what, e)) {
        return NULL;
    }
    long f = atomic_load(&g_fail_after);
    if (f > 0 && atomic_fetch_sub(&g_fail_after, 1) == 1) {
        atomic_fetch_sub(&g_in_use, bytes);
        err_set(e, ERR_NOMEM, "%s: out of memory (injected fault)", what);
        return NULL;
    }
    size_t total = bytes + sizeof(AllocHdr);
    void *p;
    if (total >= ALLOC_HUGE_MIN) {
        if (posix_memalign(&p, 2u << 20, total) != 0) {
            p = NULL;
        } else {
            madvise(p, total, MADV_HUGEPAGE);
        }
    } else {
        p = malloc(total);
    }
    if (!p) {
        atomic_fetch_sub(&g_in_use, bytes);
        err_set(e, ERR_NOMEM, "%s: out of memory allocating %s", what,
                alloc_size_str(b1, sizeof b1, (double)bytes));
        return NULL;
    }
    ((AllocHdr *)p)->bytes = bytes;
    return (AllocHdr *)p + 1;
}

void *
alloc_zero(size_t n, size_t size, const char *what, Err *e)
{
    void *p = alloc_array(n, size, what, e);
    if (p) {
        memset(p, 0, n * size > 0 ? n * size : 1);
    }
    return p;
}

void
alloc_free(void *p)
{
    if (p) {
        AllocHdr *h = (AllocHdr *)p - 1;
        atomic_fetch_sub(&g_in_use, h->bytes);
        free(h);
    }
}

void
alloc_keep_heap(void)
{
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
#endif
}
