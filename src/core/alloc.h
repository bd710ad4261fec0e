/* alloc.h - the one checked allocation wrapper.
 *
 * Layer: core.  Allocation failure is an ordinary error in anamica, never an
 * abort: a 512^3 float volume is half a gigabyte.  alloc_array() checks the
 * n*size product for overflow and a process-wide byte limit (so an absurd
 * header is refused before the allocation, with the size it would need), and
 * has a countdown for fault-injection tests.  Large blocks are asked to use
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

/* Frees a block from alloc_array/alloc_zero; NULL is a no-op. */
void alloc_free(void *p);

/* The largest single allocation allowed (bytes).  Default: the
 * ANAMICA_MEM_LIMIT environment variable (bytes, or with suffix K/M/G),
 * else 3/4 of physical memory. */
size_t alloc_limit_get(void);
void alloc_limit_set(size_t bytes);

/* Fault injection, for tests: the n-th alloc_array / alloc_zero from now,
 * on any thread, fails as a real shortage does (NULL, ERR_NOMEM, "... out of
 * memory (injected fault)"); n <= 0 disarms.  Unarmed it costs one atomic
 * load per allocation.  A test arms it right before the calls it examines
 * and disarms it after (the countdown is process-wide). */
void alloc_fail_after(long n);

/* For a program's main: image-sized blocks (a frame, a slice) that come and
 * go at every redraw are served from the heap and kept, not mapped afresh
 * (their pages faulted in and zeroed) each time.  glibc only; else nothing. */
void alloc_keep_heap(void);

/* Formats a byte count as "1.5 GiB" into buf. */
const char *alloc_size_str(char *buf, size_t len, double bytes);

#endif
