/* par.h - the one parallel-for of the kernels.
 *
 * Layer: core.  The thread count is an argument of every call, never a
 * process-wide setting, so the command line, the viewer and the tests each
 * pass their own.  The helpers only decide where each piece runs; a kernel
 * whose pieces write disjoint outputs (rows, slabs, tiles, a thread's own
 * bins) gives bit-identical results for any count.
 *
 * Threads come from a pool started on first use and kept (starting a thread
 * costs about 50 us, as much as a Laplacian of a 512x512 image); its workers
 * spin a little after a piece before sleeping, so chained calls find them
 * awake.  The pool holds at most one worker a processor besides the caller;
 * one caller uses it at a time, and a concurrent or nested caller, or one
 * asking for more threads than processors, gets threads of its own.  A
 * thread that cannot start leaves its piece to the caller, so every piece
 * runs exactly once.
 */
#ifndef ANAMICA_PAR_H
#define ANAMICA_PAR_H

/* Most threads one call uses. */
#define PAR_THREADS_MAX 256

/* The count for a request: want >= 1 as given, want <= 0 the online
 * processors; then at most cap (when cap >= 1) and PAR_THREADS_MAX. */
int par_threads(int want, int cap);

/* Runs fn(ctx, k) for k = 0 .. n-1 at once, each on its own thread (k = 0 on
 * the caller's), and returns when all have returned.  n is clamped to
 * 1 .. PAR_THREADS_MAX.  Pieces must not wait for one another. */
typedef void (*ParTask)(void *ctx, int k);
void par_run(int n, ParTask fn, void *ctx);

/* Splits [0, n) into min(threads, n) contiguous ranges in order (range t is
 * [n*t/T, n*(t+1)/T)) and runs fn(ctx, begin, end, t) for each through
 * par_run.  threads <= 0: the online processors.  n <= 0: nothing runs. */
typedef void (*ParRange)(void *ctx, int begin, int end, int t);
void par_for(int threads, int n, ParRange fn, void *ctx);

#endif
