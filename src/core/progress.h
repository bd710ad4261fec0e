/* progress.h - progress and cancellation shared by a job and its kernels.
 *
 * Layer: core (C11 atomics only).  Algorithms take an optional Progress *
 * (NULL = not observed, not cancellable) and call progress_step() at a safe
 * point per row or slice; when it returns true they free their partial output
 * and return ERR_CANCELLED.  Any thread may set cancel; the job list reads
 * done/total without locks.
 */
#ifndef ANAMICA_PROGRESS_H
#define ANAMICA_PROGRESS_H

#include <stdatomic.h>
#include <stdbool.h>

typedef struct Progress {
    atomic_bool cancel;   /* set by any thread; read by the workers */
    atomic_ulong done;    /* work units finished */
    atomic_ulong total;   /* work units in all, set before the work starts */
} Progress;

static inline void
progress_init(Progress *pg, unsigned long total)
{
    if (pg) {
        atomic_store(&pg->cancel, false);
        atomic_store(&pg->done, 0);
        atomic_store(&pg->total, total);
    }
}

/* Adds n finished units; returns true when the caller should stop. */
static inline bool
progress_step(Progress *pg, unsigned long n)
{
    if (!pg) {
        return false;
    }
    atomic_fetch_add(&pg->done, n);
    return atomic_load(&pg->cancel);
}

static inline bool
progress_cancelled(const Progress *pg)
{
    return pg && atomic_load(&pg->cancel);
}

static inline void
progress_cancel(Progress *pg)
{
    if (pg) {
        atomic_store(&pg->cancel, true);
    }
}

/* Fraction done in [0, 1] (0 when total is unknown). */
static inline double
progress_fraction(Progress *pg)
{
    unsigned long t = pg ? atomic_load(&pg->total) : 0;
    if (!t) {
        return 0.0;
    }
    double f = (double)atomic_load(&pg->done) / (double)t;
    return f > 1.0 ? 1.0 : f;
}

#endif
