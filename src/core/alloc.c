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
static atomic_long g_fail_after;   /* fault injection countdown */

enum { ALLOC_HUGE_MIN = 4u << 20 };  /* blocks this big are page aligned for THP */

size_t
alloc_limit_get(void)
{
    size_t lim = atomic_load(&g_limit);
    if (lim) {
        return lim;
    }
    const char *env = getenv("ANAMICA_MEM_LIMIT");
    if (env && *env) {
        char *end;
        double v = strtod(env, &end);
        switch (*end) {
        case 'k': case 'K': v *= 1024.0; break;
        case 'm': case 'M': v *= 1024.0 * 1024.0; break;
        case 'g': case 'G': v *= 1024.0 * 1024.0 * 1024.0; break;
        default: break;
        }
        if (v >= 1.0) {
            lim = (size_t)v;
        }
    }
    if (!lim) {
        long pages = sysconf(_SC_PHYS_PAGES), psz = sysconf(_SC_PAGESIZE);
        double phys = (pages > 0 && psz > 0) ? (double)pages * (double)psz : 4e9;
        lim = (size_t)(phys * 0.75);
    }
    atomic_store(&g_limit, lim);
    return lim;
}

void
alloc_limit_set(size_t bytes)
{
    atomic_store(&g_limit, bytes);
}

void
alloc_fail_after(long n)
{
    atomic_store(&g_fail_after, n);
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

void *
alloc_array(size_t n, size_t size, const char *what, Err *e)
{
    char b1[32], b2[32];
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
    if (bytes > alloc_limit_get()) {
        err_set(e, ERR_NOMEM, "%s would need %s, more than the %s anamica may use "
                "(set ANAMICA_MEM_LIMIT to change)", what,
                alloc_size_str(b1, sizeof b1, (double)bytes),
                alloc_size_str(b2, sizeof b2, (double)alloc_limit_get()));
        return NULL;
    }
    long f = atomic_load(&g_fail_after);
    if (f > 0 && atomic_fetch_sub(&g_fail_after, 1) == 1) {
        err_set(e, ERR_NOMEM, "%s: out of memory (injected fault)", what);
        return NULL;
    }
    void *p;
    if (bytes >= ALLOC_HUGE_MIN) {
        if (posix_memalign(&p, 2u << 20, bytes) != 0) {
            p = NULL;
        } else {
            madvise(p, bytes, MADV_HUGEPAGE);
        }
    } else {
        p = malloc(bytes);
    }
    if (!p) {
        err_set(e, ERR_NOMEM, "%s: out of memory allocating %s", what,
                alloc_size_str(b1, sizeof b1, (double)bytes));
    }
    return p;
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
    free(p);
}

void
alloc_keep_heap(void)
{
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
#endif
}
