/* sched.h - the job scheduler: a fixed pool of workers, a FIFO queue, a wake pipe.
 *
 * Layer: job (pthreads + C11 atomics; never curses, never prints).  The UI
 * submits jobs (job.h) and never blocks on them: N worker threads take jobs
 * from a FIFO queue and run them, several at once.  A worker that finishes a
 * job (DONE, FAILED or CANCELLED) puts it on the completion list and writes
 * one byte to a pipe; the UI poll()s the pipe's read end (sched_wake_fd)
 * together with the keyboard, drains it, and calls sched_completed_pop()
 * until it returns NULL.  Workers never touch the screen.
 *
 * Typical UI loop:
 *     Sched *s;  sched_new(&s, 0, &e);             0 = one worker per core
 *     Job *j = job_new("gaussian", run, ctx, ctx_free, img_free, &e);
 *     sched_submit(s, j, &e);  job_unref(j);        the scheduler keeps its own
 *     ... poll({ stdin, sched_wake_fd(s) }) ...
 *     sched_wake_drain(s);
 *     while ((j = sched_completed_pop(s))) {
 *         if (job_state(j) == JOB_DONE) { show(job_take_result(j)); }
 *         else if (job_state(j) == JOB_FAILED) { status(job_err(j)->msg); }
 *         job_unref(j);
 *     }
 *     sched_free(s);                                cancels everything, joins
 *
 * Cancel: a queued job is taken off the queue and never runs (its context is
 * freed, it goes on the completion list as CANCELLED); a running job gets its
 * Progress cancel flag and ends CANCELLED when its run function returns,
 * whatever that returns, with any result freed: no result of a cancelled job
 * ever reaches the UI (see job.h for the exact rule).
 *
 * The job list: the scheduler remembers every job it was given, finished ones
 * too, until sched_forget_finished(); sched_snapshot() copies name, state,
 * fraction and elapsed time of each under the mutex, so the window renders
 * from its copy with no lock held.
 *
 * Threading: every function here may be called from any thread except
 * sched_free (the owner, once, when no other call is in progress).
 */
#ifndef ANAMICA_SCHED_H
#define ANAMICA_SCHED_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"
#include "job.h"

typedef struct Sched Sched;

/* Most workers a pool may have. */
#define SCHED_MAX_WORKERS 256

/* Starts n_workers threads (0 = the number of online cores, at most
 * SCHED_MAX_WORKERS).  ERR_NOMEM / ERR_IO (pipe or thread creation failed,
 * nothing left running) / ERR_RANGE (n_workers < 0 or too many). */
int sched_new(Sched **out, int n_workers, Err *e);

/* Cancels every queued and running job, waits for the workers, and frees the
 * scheduler with its references; jobs the caller still holds stay valid (in a
 * final state).  NULL is a no-op. */
void sched_free(Sched *s);

int sched_n_workers(const Sched *s);

/* Queues a JOB_QUEUED job that was never submitted (ERR_USAGE otherwise);
 * the scheduler takes its own reference. */
int sched_submit(Sched *s, Job *j, Err *e);

/* Cancels a queued or running job; returns true when the job will end (or
 * ended) CANCELLED because of this call or an earlier one, false when it had
 * already finished otherwise or is not this scheduler's. */
bool sched_cancel(Sched *s, Job *j);
/* The same by job_id() (for the job-list window, which holds only copies). */
bool sched_cancel_id(Sched *s, uint64_t id);
/* Cancels every job; returns how many were queued or running. */
int sched_cancel_all(Sched *s);

/* The read end of the wake pipe (non-blocking): readable after a job has
 * finished.  One byte is written per finished job; the bytes only wake, the
 * completion list is the truth (a full pipe drops bytes, never jobs). */
int sched_wake_fd(const Sched *s);
/* Reads every pending byte; returns how many. */
int sched_wake_drain(Sched *s);

/* The oldest finished job not yet popped, with a reference the caller now
 * owns (job_unref it), or NULL.  Each finished job is popped exactly once. */
Job *sched_completed_pop(Sched *s);

/* One row of the job list, copied. */
typedef struct SchedInfo {
    uint64_t id;
    char name[JOB_NAME_MAX];
    JobState state;
    double fraction;    /* [0, 1] */
    double elapsed_s;
} SchedInfo;

/* Copies up to max rows, oldest job first, into out (may be NULL when max
 * is 0); returns the number of jobs known (compare with max to resize). */
int sched_snapshot(Sched *s, SchedInfo *out, int max);

/* Counts of jobs known in each state (array of JOB_STATE_COUNT). */
void sched_counts(Sched *s, int counts[JOB_STATE_COUNT]);

/* Drops finished jobs from the job list (popped or not; a finished job not
 * yet popped stays on the completion list).  Returns how many. */
int sched_forget_finished(Sched *s);

/* Blocks until no job is queued or running (tests, batch use). */
void sched_wait_idle(Sched *s);

#endif
