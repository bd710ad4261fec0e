/* alloc.h - the one checked allocation wrapper.
 *
 * Layer: core.  Allocation failure is an ordinary error in anamica, never an
 * abort: a 512^3 float volume is half a gigabyte.  alloc_array() checks the
 * n*size product for overflow and a process-wide budget: the bytes of all
 * live blocks together (a scan, its float view, meshes, images) stay within
 * the limit, so an absurd header is refused before the allocation, with the
 * size it would need and what is in use.  It has a countdown for
 * fault-injection tests.  Large blocks are asked to use
 * transparent huge pages, since first-touch page faults dominate load time.
 * Thread safety: all functions may be called from any thread.
 */
#ifndef ANAMICA_ALLOC_H
#define ANAMICA_ALLOC_H

#include <stddef.h>

#include "err.h"

/* Returns n*size bytes (uninitialised) or NULL with e set (ERR_NOMEM, naming
 * `what` and the size it would need).  n == 0 returns a valid 1-byte block. */
void *alloc_array(size_t n, size_t size, const char *what, Err *e);

/* As alloc_array, zero-filled. */
void *alloc_zero(size_t n, size_t size, const char *what, Err *e);

/* Frees a block from alloc_array/alloc_zero (only those: the block keeps its
 * size in a header, and free() of it would be wrong); its bytes go back to
 * the budget.  NULL is a no-op. */
void alloc_free(void *p);

/* The budget (bytes) that all live alloc_array blocks share.  Default: the
 * ANAMICA_MEM_LIMIT environment variable, else 3/4 of physical memory.
 * alloc_limit_set replaces it (tests); blocks in use stay counted. */
size_t alloc_limit_get(void);
void alloc_limit_set(size_t bytes);

/* Bytes of the alloc_array blocks not yet freed (their sizes as asked). */
size_t alloc_in_use(void);

/* Parses a size: a positive whole number of bytes, optionally followed by K,
 * M, G or T (either case; powers of 1024: 512M = 512 MiB).  Anything else
 * (a sign, a fraction, 0, other letters, a value past SIZE_MAX) is an error
 * that quotes s.  Returns ERR_OK and sets *bytes, or the error. */
int alloc_limit_parse(const char *s, size_t *bytes, Err *e);

/* For a program's main, at start-up: reads ANAMICA_MEM_LIMIT (unset or empty:
 * the default).  A value alloc_limit_parse refuses is an error naming the
 * variable and the value (main exits 2); alloc_limit_get alone would fall
 * back to the default. */
int alloc_limit_init(Err *e);

/* Fault injection, for tests: the n-th alloc_array / alloc_zero from now,
 * on any thread, fails as a real shortage does (NULL, ERR_NOMEM, "... out of
 * memory (injected fault)"); n <= 0 disarms.  Unarmed it costs one atomic
 * load per allocation.  A test arms it right before the calls it examines
 * and disarms it after (the countdown is process-wide). */
void alloc_fail_after(long n);

/* The countdown left: armed with n, n minus the allocations made since
 * (0 once the fault has fired, or when disarmed).  A test arms LONG_MAX to
 * count a run's allocations, and reads it after a run to tell whether the
 * fault fired. */
long alloc_fail_left(void);

/* For a program's main: image-sized blocks (a frame, a slice) that come and
 * go at every redraw are served from the heap and kept, not mapped afresh
 * (their pages faulted in and zeroed) each time.  glibc only; else nothing. */
void alloc_keep_heap(void);

/* Formats a byte count as "1.5 GiB" into buf. */
const char *alloc_size_str(char *buf, size_t len, double bytes);

#endif
