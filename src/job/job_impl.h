/* job_impl.h - the Job record, shared by job.c and sched.c only.
 *
 * Layer: job (private).  The link fields and `final` are guarded by the
 * owning scheduler's mutex; everything the job list reads without a lock is
 * atomic.  Nothing outside src/job includes this file.
 */
#ifndef ANAMICA_JOB_IMPL_H
#define ANAMICA_JOB_IMPL_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "job.h"

struct Job {
    atomic_int refs;
    uint64_t id;
    char name[JOB_NAME_MAX];
    int kind;                  /* the caller's tag for its result type (job_set_kind) */
    JobRunFn run;
    void *ctx;                 /* NULL once freed */
    JobFreeFn ctx_free;
    _Atomic(void *) result;    /* set before state becomes DONE */
    JobFreeFn result_free;
    atomic_int state;          /* JobState */
    atomic_llong start_ns;     /* CLOCK_MONOTONIC; 0 = not started */
    atomic_llong end_ns;       /* 0 = not finished */
    Progress pg;
    Err err;
    /* Scheduler bookkeeping, under the scheduler's mutex. */
    Job *q_next, *q_prev;      /* FIFO queue while QUEUED */
    Job *all_next, *all_prev;  /* every job the scheduler knows */
    Job *c_next;               /* completion list */
    bool in_queue, in_all;
    bool finished;             /* settled and put on the completion list */
    const void *owner;         /* the Sched it was submitted to, or NULL */
    int final;                 /* -1, or the decided JobState while finishing */
};

/* CLOCK_MONOTONIC in nanoseconds. */
long long job_now_ns(void);

/* The state a run ends in, from its return code and the cancel flag. */
JobState job_outcome(Job *j, int rc);

/* Calls run, stores the start time and state RUNNING; returns run's code and
 * the result in *out.  The state is not yet final. */
int job_exec(Job *j, void **out);

/* Makes st final: frees the context, keeps the result only when st is DONE
 * (frees it otherwise), fills the Err for CANCELLED, sets the end time and
 * publishes the state. */
void job_settle(Job *j, JobState st, void *result);

#endif
