/* job.c - the Job record: creation, references, outcome, result hand-over. */
#include "job.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/alloc.h"
#include "job_impl.h"

static atomic_ullong job_next_id = 1;

static const char *const job_state_names[JOB_STATE_COUNT] = {
    "queued", "running", "done", "failed", "cancelled",
};

long long
job_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

Job *
job_new(const char *name, JobRunFn run, void *ctx, JobFreeFn ctx_free, JobFreeFn result_free,
        Err *e)
{
    /* why alloc_zero: the checked allocation every module uses, whose
     * fault injection (alloc_fail_after) the tests arm to reach this path */
    Job *j = alloc_zero(1, sizeof *j, "job", NULL);
    if (!j) {
        /* the message first: the name may live in ctx (the viewer's title) */
        err_set(e, ERR_NOMEM, "job '%s': out of memory", name ? name : "?");
        if (ctx && ctx_free) {
            ctx_free(ctx);
        }
        return NULL;
    }
    atomic_init(&j->refs, 1);
    j->id = atomic_fetch_add(&job_next_id, 1);
    snprintf(j->name, sizeof j->name, "%s", name ? name : "job");
    j->run = run;
    j->ctx = ctx;
    j->ctx_free = ctx_free;
    atomic_init(&j->result, NULL);
    j->result_free = result_free;
    atomic_init(&j->state, JOB_QUEUED);
    atomic_init(&j->start_ns, 0);
    atomic_init(&j->end_ns, 0);
    progress_init(&j->pg, 0);
    err_clear(&j->err);
    j->final = -1;
    return j;
}

Job *
job_ref(Job *j)
{
    if (j) {
        atomic_fetch_add(&j->refs, 1);
    }
    return j;
}

void
job_unref(Job *j)
{
    if (!j || atomic_fetch_sub(&j->refs, 1) != 1) {
        return;
    }
    void *r = atomic_exchange(&j->result, NULL);
    if (r && j->result_free) {
        j->result_free(r);
    }
    if (j->ctx && j->ctx_free) {
        j->ctx_free(j->ctx);
    }
    alloc_free(j);
}

JobState
job_outcome(Job *j, int rc)
{
    if (progress_cancelled(&j->pg) || rc == ERR_CANCELLED) {
        return JOB_CANCELLED;
    }
    return rc == ERR_OK ? JOB_DONE : JOB_FAILED;
}

int
job_exec(Job *j, void **out)
{
    *out = NULL;
    atomic_store(&j->start_ns, job_now_ns());
    atomic_store(&j->state, JOB_RUNNING);
    if (!j->run) {
        return err_set(&j->err, ERR_USAGE, "job '%s' has no run function", j->name);
    }
    int rc = j->run(out, j->ctx, &j->pg, &j->err);
    if (rc != ERR_OK && j->err.code == ERR_OK) {
        /* why: the job list must say something even for a silent failure */
        err_set(&j->err, (ErrCode)rc, "job '%s' failed (%s)", j->name,
                err_code_name((ErrCode)rc));
    }
    return rc;
}

void
job_settle(Job *j, JobState st, void *result)
{
    if (j->ctx && j->ctx_free) {
        j->ctx_free(j->ctx);
    }
    j->ctx = NULL;
    if (st == JOB_DONE) {
        atomic_store(&j->result, result);
        err_clear(&j->err);
    } else {
        if (result && j->result_free) {
            j->result_free(result);
        }
        if (st == JOB_CANCELLED) {
            err_set(&j->err, ERR_CANCELLED, "%s: cancelled", j->name);
        }
    }
    atomic_store(&j->end_ns, job_now_ns());
    atomic_store(&j->state, st);
}

JobState
job_run_here(Job *j)
{
    if (atomic_load(&j->state) != JOB_QUEUED) {
        return (JobState)atomic_load(&j->state);
    }
    if (progress_cancelled(&j->pg)) {
        job_settle(j, JOB_CANCELLED, NULL);
        return JOB_CANCELLED;
    }
    void *out;
    int rc = job_exec(j, &out);
    JobState st = job_outcome(j, rc);
    job_settle(j, st, out);
    return st;
}

const char *
job_name(const Job *j)
{
    return j->name;
}

void
job_set_kind(Job *j, int kind)
{
    j->kind = kind;
}

int
job_kind(const Job *j)
{
    return j->kind;
}

uint64_t
job_id(const Job *j)
{
    return j->id;
}

JobState
job_state(const Job *j)
{
    return (JobState)atomic_load(&((Job *)j)->state);
}

Progress *
job_progress(Job *j)
{
    return &j->pg;
}

double
job_fraction(Job *j)
{
    if (job_state(j) == JOB_DONE) {
        return 1.0;
    }
    return progress_fraction(&j->pg);
}

double
job_elapsed(const Job *j)
{
    Job *m = (Job *)j;   /* why: atomic_load takes a non-const pointer in C11 */
    long long s = atomic_load(&m->start_ns);
    if (!s) {
        return 0.0;
    }
    long long t = atomic_load(&m->end_ns);
    if (!t) {
        t = job_now_ns();
    }
    return t > s ? (double)(t - s) * 1e-9 : 0.0;
}

const Err *
job_err(const Job *j)
{
    return &j->err;
}

void *
job_take_result(Job *j)
{
    if (job_state(j) != JOB_DONE) {
        return NULL;
    }
    return atomic_exchange(&j->result, NULL);
}

const char *
job_state_name(JobState s)
{
    return (unsigned)s < JOB_STATE_COUNT ? job_state_names[s] : "?";
}
