/* Tests of job creation and submission when memory runs short (issue 13:
 * job_new frees its context when it fails, so a caller that frees it again
 * frees it twice).
 *
 * Each allocation of job_new, sched_new and the submit sequence is made to
 * fail in turn through the allocator's fault injection (alloc_fail_after):
 * the error must be ERR_NOMEM with a message, every context must be freed
 * exactly once (counting free functions), and nothing may leak (the
 * sanitizer build, `make SAN=1`, checks the leaks). */
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "core/alloc.h"
#include "job/job.h"
#include "job/sched.h"
#include "t.h"

static atomic_int n_ctx_new, n_ctx_free, n_res_new, n_res_free;

static void
counters_reset(void)
{
    atomic_store(&n_ctx_new, 0);
    atomic_store(&n_ctx_free, 0);
    atomic_store(&n_res_new, 0);
    atomic_store(&n_res_free, 0);
}

/* A context: an int the result doubles.  malloc, not alloc_*: the test's
 * own blocks must not use up the countdown meant for the code under test. */
static int *
ctx_new(int v)
{
    int *c = malloc(sizeof *c);
    if (c) {
        *c = v;
        atomic_fetch_add(&n_ctx_new, 1);
    }
    return c;
}

static void
ctx_free(void *p)
{
    atomic_fetch_add(&n_ctx_free, 1);
    free(p);
}

static void
res_free(void *p)
{
    atomic_fetch_add(&n_res_free, 1);
    free(p);
}

static int
double_run(void **out, void *ctx, Progress *pg, Err *e)
{
    int *r = malloc(sizeof *r);
    if (!r) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    atomic_fetch_add(&n_res_new, 1);
    *r = *(int *)ctx * 2;
    *out = r;
    return ERR_OK;
}

/* Every allocation of job_new failing in turn: NULL, ERR_NOMEM naming the
 * job, the context freed once by job_new (the caller frees nothing); then
 * the first count that fails nothing gives a job that runs. */
static void
job_new_each_allocation_fails(void)
{
    int fails = 0, k;
    for (k = 1; k <= 8; k++) {
        counters_reset();
        int *c = ctx_new(21);
        T_CHECK(c != NULL);
        Err e;
        err_clear(&e);
        alloc_fail_after(k);
        Job *j = job_new("short", double_run, c, ctx_free, res_free, &e);
        alloc_fail_after(0);
        if (!j) {
            fails++;
            T_EQ(e.code, ERR_NOMEM);
            T_CONTAINS(e.msg, "job 'short': out of memory");
            T_EQ(atomic_load(&n_ctx_free), 1);
            continue;
        }
        T_EQ(atomic_load(&n_ctx_free), 0);
        T_EQ(job_run_here(j), JOB_DONE);
        int *r = job_take_result(j);
        T_CHECK(r && *r == 42);
        res_free(r);
        job_unref(j);
        T_EQ(atomic_load(&n_ctx_free), 1);
        break;
    }
    T_EQ(fails, 1);    /* job_new makes one allocation: the record */
    T_EQ(k, 2);
    T_EQ(atomic_load(&n_res_new), atomic_load(&n_res_free));
    /* no context, or no function to free it: a clean error, nothing freed */
    Err e;
    counters_reset();
    alloc_fail_after(1);
    T_CHECK(job_new(NULL, double_run, NULL, ctx_free, NULL, &e) == NULL);
    alloc_fail_after(0);
    T_EQ(e.code, ERR_NOMEM);
    T_CONTAINS(e.msg, "job '?': out of memory");
    int keep = 5;
    alloc_fail_after(1);
    T_CHECK(job_new("borrowed", double_run, &keep, NULL, NULL, &e) == NULL);
    alloc_fail_after(0);
    T_EQ(e.code, ERR_NOMEM);
    T_EQ(atomic_load(&n_ctx_free), 0);
    T_EQ(keep, 5);
    /* a NULL Err is allowed */
    alloc_fail_after(1);
    T_CHECK(job_new("no err", double_run, ctx_new(1), ctx_free, NULL, NULL) == NULL);
    alloc_fail_after(0);
    T_EQ(atomic_load(&n_ctx_free), 1);
}

/* Every allocation of sched_new failing in turn: ERR_NOMEM with a message,
 * *out NULL, nothing left (no thread, no descriptor, no block). */
static void
sched_new_each_allocation_fails(void)
{
    int fails = 0, k;
    for (k = 1; k <= 8; k++) {
        Err e;
        err_clear(&e);
        Sched *s = (Sched *)&e;   /* must be overwritten */
        alloc_fail_after(k);
        int rc = sched_new(&s, 3, &e);
        alloc_fail_after(0);
        if (rc) {
            fails++;
            T_EQ(rc, ERR_NOMEM);
            T_EQ(e.code, ERR_NOMEM);
            T_CONTAINS(e.msg, "scheduler");
            T_CONTAINS(e.msg, "out of memory");
            T_CHECK(s == NULL);
            continue;
        }
        T_CHECK(s != NULL);
        T_EQ(sched_n_workers(s), 3);
        sched_free(s);
        break;
    }
    T_EQ(fails, 2);    /* the scheduler, its thread table */
    T_EQ(k, 3);
}

/* What a caller such as the viewer does (src/ui/ui_run.c): start a
 * scheduler, make a job from a fresh context, submit it, drop its own
 * reference; on each failure report it and free only what it still owns
 * (after a failed job_new: nothing).  Returns the first error, else the
 * job's result through *value. */
static int
submit_like_a_caller(int *value, Err *e)
{
    Sched *s;
    int rc = sched_new(&s, 1, e);
    if (rc) {
        return rc;
    }
    int *c = ctx_new(*value);
    if (!c) {
        sched_free(s);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    Job *j = job_new("caller", double_run, c, ctx_free, res_free, e);
    if (!j) { /* job_new has freed c */
        sched_free(s);
        return e->code;
    }
    rc = sched_submit(s, j, e);
    job_unref(j);
    alloc_fail_after(0);   /* the job itself runs with memory to spare */
    if (rc) {
        sched_free(s);
        return rc;
    }
    sched_wait_idle(s);
    sched_wake_drain(s);
    Job *done = sched_completed_pop(s);
    rc = done ? ERR_OK : err_set(e, ERR_USAGE, "no finished job");
    if (done) {
        T_EQ(job_state(done), JOB_DONE);
        int *r = job_take_result(done);
        T_CHECK(r != NULL);
        if (r) {
            *value = *r;
            res_free(r);
        }
        job_unref(done);
    }
    T_CHECK(sched_completed_pop(s) == NULL);
    sched_free(s);
    return rc;
}

/* The sequence with each of its allocations failing in turn: an error, the
 * context (once made) freed exactly once, no result made or leaked. */
static void
submit_sequence_each_allocation_fails(void)
{
    int fails = 0, k;
    for (k = 1; k <= 16; k++) {
        counters_reset();
        Err e;
        err_clear(&e);
        int v = 7;
        alloc_fail_after(k);
        int rc = submit_like_a_caller(&v, &e);
        alloc_fail_after(0);
        T_EQ(atomic_load(&n_ctx_free), atomic_load(&n_ctx_new));
        T_CHECK(atomic_load(&n_ctx_new) <= 1);
        T_EQ(atomic_load(&n_res_free), atomic_load(&n_res_new));
        if (rc) {
            fails++;
            T_EQ(rc, ERR_NOMEM);
            T_EQ(e.code, ERR_NOMEM);
            T_CONTAINS(e.msg, "out of memory");
            T_EQ(atomic_load(&n_res_new), 0);
            /* the third allocation is the job's, after its context was made */
            T_EQ(atomic_load(&n_ctx_new), k == 3 ? 1 : 0);
            continue;
        }
        T_EQ(v, 14);
        T_EQ(atomic_load(&n_ctx_new), 1);
        T_EQ(atomic_load(&n_res_new), 1);
        break;
    }
    T_EQ(fails, 3);    /* scheduler, thread table, job; sched_submit allocates nothing */
    T_EQ(k, 4);
}

/* A refused submit (a job that has run): the caller drops its reference and
 * the context, already freed when the job ran, is not freed again. */
static void
refused_submit_frees_once(void)
{
    counters_reset();
    Err e;
    Sched *s;
    T_EQ(sched_new(&s, 1, &e), ERR_OK);
    Job *j = job_new("ran", double_run, ctx_new(2), ctx_free, res_free, &e);
    T_CHECK(j != NULL);
    if (s && j) {
        T_EQ(job_run_here(j), JOB_DONE);
        T_EQ(sched_submit(s, j, &e), ERR_USAGE);
        T_CONTAINS(e.msg, "already submitted or has run");
    }
    job_unref(j);   /* the result not taken goes with the job */
    sched_free(s);
    T_EQ(atomic_load(&n_ctx_new), 1);
    T_EQ(atomic_load(&n_ctx_free), 1);
    T_EQ(atomic_load(&n_res_new), 1);
    T_EQ(atomic_load(&n_res_free), 1);
}

void t_job(void);

void
t_job(void)
{
    T_RUN(job_new_each_allocation_fails);
    T_RUN(sched_new_each_allocation_fails);
    T_RUN(submit_sequence_each_allocation_fails);
    T_RUN(refused_submit_frees_once);
}
