/* job.h - one unit of background work: a run function, its context, its result.
 *
 * Layer: job (above core; pthreads and C11 atomics, never curses, never prints).
 * A Job wraps a computation in the shape of every anamica algorithm,
 * `int run(void **out, void *ctx, Progress *pg, Err *e)`: destination first,
 * ERR_OK or an error code, the job's own Progress for the progress bar and the
 * cancel flag, and the job's own Err for the message.  The scheduler
 * (sched.h) runs it on a worker thread; the batch CLI may call job_run_here()
 * on the calling thread instead (one code path, no scheduler in the tests).
 *
 * States: JOB_QUEUED -> JOB_RUNNING -> JOB_DONE | JOB_FAILED | JOB_CANCELLED
 * (a queued job that is cancelled goes straight to JOB_CANCELLED, never runs).
 * The outcome of a run is decided once, when run returns:
 *   - cancel was requested (the Progress flag is set) -> JOB_CANCELLED, whatever
 *     run returned; a result it produced anyway is freed at once (why: a
 *     cancelled job must leave nothing half-made and nothing reaches the UI);
 *   - run returned ERR_CANCELLED -> JOB_CANCELLED (any result freed);
 *   - run returned ERR_OK -> JOB_DONE; the result waits for job_take_result();
 *   - any other code -> JOB_FAILED, job_err() says why (any result freed).
 * The context is freed (ctx_free) as soon as the job has finished or was
 * removed from the queue, on whichever thread did so.
 *
 * Ownership: jobs are reference counted.  job_new() returns one reference
 * owned by the caller; the scheduler takes its own while it knows the job, so
 * the caller may drop its reference (job_unref) at any time.
 *
 * Threading: job_state, job_progress, job_fraction, job_elapsed and job_cancel
 * (through the scheduler) are safe from any thread at any time.  job_err() and
 * job_take_result() are meant for the thread that received the finished job
 * from sched_completed_pop() (or from job_run_here()); job_take_result() is
 * atomic, so even a race hands the result over once.
 */
#ifndef ANAMICA_JOB_H
#define ANAMICA_JOB_H

#include <stdbool.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/progress.h"

typedef enum {
    JOB_QUEUED,
    JOB_RUNNING,
    JOB_DONE,
    JOB_FAILED,
    JOB_CANCELLED,
    JOB_STATE_COUNT
} JobState;

/* The computation.  *out receives the result (may stay NULL); ctx is the
 * job's input, owned by the job.  Must call progress_step() at safe points and
 * return ERR_CANCELLED (after freeing its partial output) once it says stop. */
typedef int (*JobRunFn)(void **out, void *ctx, Progress *pg, Err *e);
/* Frees a context or a result; NULL pointers are never passed. */
typedef void (*JobFreeFn)(void *p);

typedef struct Job Job;

/* Longest job name kept (longer names are cut). */
#define JOB_NAME_MAX 64

/* A new job in state JOB_QUEUED with one reference owned by the caller.  It
 * owns ctx from now on, also when this fails (ctx is then freed with ctx_free
 * before returning NULL with e set, ERR_NOMEM).  ctx_free and result_free may
 * be NULL (nothing to free). */
Job *job_new(const char *name, JobRunFn run, void *ctx, JobFreeFn ctx_free,
             JobFreeFn result_free, Err *e);

/* Adds / drops a reference; the job is freed (with any result not taken and
 * any context not yet freed) when the last reference goes.  NULL is a no-op. */
Job *job_ref(Job *j);
void job_unref(Job *j);

/* Runs a queued job on the calling thread (batch CLI, tests) and returns its
 * final state; cancel works through job_progress(j) from another thread. */
JobState job_run_here(Job *j);

const char *job_name(const Job *j);
/* A tag the caller sets before submitting, saying what type its result has
 * (the viewer routes results to windows by it); 0 unless set. */
void job_set_kind(Job *j, int kind);
int job_kind(const Job *j);
/* A number unique among all jobs of this process, from 1 up. */
uint64_t job_id(const Job *j);
JobState job_state(const Job *j);
/* The job's own Progress (for the kernels; the job list reads it). */
Progress *job_progress(Job *j);
/* Fraction done in [0, 1]; 1 once DONE. */
double job_fraction(Job *j);
/* Seconds from start to end (or to now while running); 0 while queued and for
 * a job cancelled before it started. */
double job_elapsed(const Job *j);
/* The job's error: ERR_OK unless FAILED (ERR_CANCELLED, "cancelled", when
 * CANCELLED).  Valid once the job has finished. */
const Err *job_err(const Job *j);

/* Hands the result of a DONE job to the caller, exactly once: later calls,
 * and calls on a job in any other state, return NULL.  The caller frees it. */
void *job_take_result(Job *j);

/* "queued", "running", "done", "failed", "cancelled". */
const char *job_state_name(JobState s);

#endif
