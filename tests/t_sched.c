/* Tests of the job scheduler: results once, FIFO pool, cancel queued and
 * running jobs, 1000 random cancels, the wake pipe, shutdown.
 *
 * No outcome depends on timing: a job that must be running when the test
 * acts waits at a Gate, and the test waits for it to arrive there (explicit
 * synchronisation, never a sleep long enough "on this machine"). */
#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "job/job.h"
#include "job/sched.h"
#include "t.h"

/* Every context, partial buffer and result is counted, so a leak or a double
 * free shows as unbalanced counters (valgrind sees the rest). */
static atomic_int n_ctx_new, n_ctx_free, n_res_new, n_res_free, n_part_new, n_part_free;
static atomic_int n_runs;

/* A gate jobs wait at until the test opens it or the job is cancelled. */
typedef struct Gate {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int arrived;        /* jobs that have reached it */
    bool open;
} Gate;

typedef struct TJob {
    int units;          /* progress units, each a sleep */
    int sleep_us;
    int value;          /* the result is value * 2 */
    bool ignore_cancel; /* returns OK with a result even when cancelled */
    int fail;           /* return this code (ERR_OK: succeed) */
    int *ran;           /* set to 1 when run starts (may be NULL) */
    Gate *gate;         /* waits there after gate_after units (may be NULL) */
    int gate_after;
} TJob;

static void
t_sleep_us(long us)
{
    struct timespec ts = { us / 1000000, (us % 1000000) * 1000 };
    nanosleep(&ts, NULL);
}

static void
gate_init(Gate *g)
{
    pthread_mutex_init(&g->mu, NULL);
    pthread_cond_init(&g->cv, NULL);
    g->arrived = 0;
    g->open = false;
}

static void
gate_destroy(Gate *g)
{
    pthread_cond_destroy(&g->cv);
    pthread_mutex_destroy(&g->mu);
}

static void
gate_open(Gate *g)
{
    pthread_mutex_lock(&g->mu);
    g->open = true;
    pthread_cond_broadcast(&g->cv);
    pthread_mutex_unlock(&g->mu);
}

static struct timespec
t_deadline(long ms)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    ts.tv_sec += ms / 1000;
    ts.tv_nsec += (ms % 1000) * 1000000L;
    if (ts.tv_nsec >= 1000000000L) {
        ts.tv_sec++;
        ts.tv_nsec -= 1000000000L;
    }
    return ts;
}

/* The job side: counts itself in, then waits until the gate opens or the job
 * is cancelled.  A cancel sets a flag nothing signals, so the wait looks at
 * it every millisecond; the outcome never depends on that period. */
static void
gate_pass(Gate *g, Progress *pg)
{
    pthread_mutex_lock(&g->mu);
    g->arrived++;
    pthread_cond_broadcast(&g->cv);
    while (!g->open && !progress_cancelled(pg)) {
        struct timespec ts = t_deadline(1);
        pthread_cond_timedwait(&g->cv, &g->mu, &ts);
    }
    pthread_mutex_unlock(&g->mu);
}

/* The test side: waits until n jobs have reached the gate; false if that
 * has not happened after 60 s (a broken scheduler fails, never hangs). */
static bool
gate_wait_arrived(Gate *g, int n)
{
    struct timespec ts = t_deadline(60000);
    int rc = 0;
    pthread_mutex_lock(&g->mu);
    while (g->arrived < n && rc != ETIMEDOUT) {
        rc = pthread_cond_timedwait(&g->cv, &g->mu, &ts);
    }
    bool ok = g->arrived >= n;
    pthread_mutex_unlock(&g->mu);
    return ok;
}

static void
tjob_free(void *p)
{
    atomic_fetch_add(&n_ctx_free, 1);
    free(p);
}

static void
tres_free(void *p)
{
    if (!p) {
        return;
    }
    atomic_fetch_add(&n_res_free, 1);
    free(p);
}

static int
tjob_run(void **out, void *ctx, Progress *pg, Err *e)
{
    TJob *t = ctx;
    atomic_fetch_add(&n_runs, 1);
    if (t->ran) {
        *t->ran = 1;
    }
    atomic_store(&pg->total, (unsigned long)t->units);
    /* a partial output, as a real kernel would have */
    int *part = malloc(sizeof *part * (size_t)(t->units + 1));
    atomic_fetch_add(&n_part_new, 1);
    for (int i = 0; i < t->units || (t->gate && i == t->gate_after); i++) {
        if (t->gate && i == t->gate_after) {
            gate_pass(t->gate, pg);
            if (i == t->units) {
                break;
            }
        }
        part[i] = i;
        if (t->sleep_us) {
            t_sleep_us(t->sleep_us);
        }
        if (progress_step(pg, 1) && !t->ignore_cancel) {
            free(part);
            atomic_fetch_add(&n_part_free, 1);
            return err_set(e, ERR_CANCELLED, "cancelled after %d units", i + 1);
        }
    }
    free(part);
    atomic_fetch_add(&n_part_free, 1);
    if (t->fail) {
        return err_set(e, (ErrCode)t->fail, "job %d: synthetic failure", t->value);
    }
    int *r = malloc(sizeof *r);
    *r = t->value * 2;
    atomic_fetch_add(&n_res_new, 1);
    *out = r;
    return ERR_OK;
}

static Job *
tjob_new(const char *name, int units, int sleep_us, int value)
{
    TJob *t = calloc(1, sizeof *t);
    t->units = units;
    t->sleep_us = sleep_us;
    t->value = value;
    atomic_fetch_add(&n_ctx_new, 1);
    Err e;
    Job *j = job_new(name, tjob_run, t, tjob_free, tres_free, &e);
    return j;
}

/* A job of `units` quick units that waits at g after `after` of them. */
static Job *
tjob_gated(const char *name, int units, int value, Gate *g, int after)
{
    TJob *t = calloc(1, sizeof *t);
    t->units = units;
    t->value = value;
    t->gate = g;
    t->gate_after = after;
    atomic_fetch_add(&n_ctx_new, 1);
    Err e;
    return job_new(name, tjob_run, t, tjob_free, tres_free, &e);
}

static TJob *
tjob_ctx_new(int units, int sleep_us, int value)
{
    TJob *t = calloc(1, sizeof *t);
    t->units = units;
    t->sleep_us = sleep_us;
    t->value = value;
    atomic_fetch_add(&n_ctx_new, 1);
    return t;
}

static void
counters_reset(void)
{
    atomic_store(&n_ctx_new, 0);
    atomic_store(&n_ctx_free, 0);
    atomic_store(&n_res_new, 0);
    atomic_store(&n_res_free, 0);
    atomic_store(&n_part_new, 0);
    atomic_store(&n_part_free, 0);
    atomic_store(&n_runs, 0);
}

/* Everything made was freed exactly once. */
static void
counters_balanced(void)
{
    T_EQ(atomic_load(&n_ctx_free), atomic_load(&n_ctx_new));
    T_EQ(atomic_load(&n_res_free), atomic_load(&n_res_new));
    T_EQ(atomic_load(&n_part_free), atomic_load(&n_part_new));
}

static void
results_arrive_once(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 2, &e), ERR_OK);
    T_EQ(sched_n_workers(s), 2);
    Job *jobs[3];
    for (int i = 0; i < 3; i++) {
        jobs[i] = tjob_new("t", 3, 100, 10 + i);
        T_EQ(sched_submit(s, jobs[i], &e), ERR_OK);
    }
    sched_wait_idle(s);
    int seen[3] = { 0, 0, 0 };
    Job *j;
    int n = 0;
    while ((j = sched_completed_pop(s))) {
        T_EQ(job_state(j), JOB_DONE);
        T_NEAR(job_fraction(j), 1.0, 0);
        T_EQ(job_err(j)->code, ERR_OK);
        int *r = job_take_result(j);
        T_CHECK(r != NULL);
        if (r) {
            T_CHECK(*r >= 20 && *r <= 24);
            seen[(*r - 20) / 2]++;
            tres_free(r);
        }
        T_CHECK(job_take_result(j) == NULL);   /* exactly once */
        job_unref(j);
        n++;
    }
    T_EQ(n, 3);
    T_EQ(seen[0] + seen[1] * 10 + seen[2] * 100, 111);
    T_CHECK(sched_completed_pop(s) == NULL);
    /* the caller's own references still work after the pop */
    T_EQ(job_state(jobs[1]), JOB_DONE);
    T_CHECK(job_take_result(jobs[1]) == NULL);
    T_CHECK(job_elapsed(jobs[1]) > 0.0002);
    for (int i = 0; i < 3; i++) {
        job_unref(jobs[i]);
    }
    sched_free(s);
    counters_balanced();
    T_EQ(atomic_load(&n_runs), 3);
}

static void
many_jobs_pool_of_two(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 2, &e), ERR_OK);
    enum { N = 200 };
    long want = 0;
    for (int i = 0; i < N; i++) {
        Job *j = tjob_new("many", i % 3, 50, i);
        T_EQ(sched_submit(s, j, &e), ERR_OK);
        job_unref(j);   /* the scheduler keeps its own reference */
        want += 2 * i;
    }
    sched_wait_idle(s);
    static SchedInfo rows[N];
    T_EQ(sched_snapshot(s, rows, N), N);
    T_EQ(sched_snapshot(s, NULL, 0), N);
    bool ok = true;
    for (int i = 0; i < N; i++) {
        ok = ok && rows[i].state == JOB_DONE && rows[i].fraction == 1.0;
        ok = ok && (i == 0 || rows[i].id > rows[i - 1].id);   /* oldest first */
    }
    T_CHECK(ok);
    T_STREQ(rows[7].name, "many");
    int counts[JOB_STATE_COUNT];
    sched_counts(s, counts);
    T_EQ(counts[JOB_DONE], N);
    T_EQ(counts[JOB_QUEUED] + counts[JOB_RUNNING], 0);
    long got = 0;
    int n = 0;
    Job *j;
    while ((j = sched_completed_pop(s))) {
        int *r = job_take_result(j);
        got += r ? *r : -1000000;
        tres_free(r);
        job_unref(j);
        n++;
    }
    T_EQ(n, N);
    T_EQ(got, want);
    T_EQ(sched_forget_finished(s), N);
    T_EQ(sched_snapshot(s, rows, N), 0);
    sched_free(s);
    counters_balanced();
}

static void
cancel_queued_and_running(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 1, &e), ERR_OK);
    int ran_b = 0;
    Gate g;
    gate_init(&g);
    Job *a = tjob_gated("long", 10000, 1, &g, 1);   /* the one worker waits in a */
    TJob *tb = tjob_ctx_new(5, 0, 2);
    tb->ran = &ran_b;
    Job *b = job_new("queued", tjob_run, tb, tjob_free, tres_free, &e);
    T_EQ(sched_submit(s, a, &e), ERR_OK);
    T_EQ(sched_submit(s, b, &e), ERR_OK);
    T_CHECK(gate_wait_arrived(&g, 1));
    T_EQ(job_state(a), JOB_RUNNING);
    T_EQ(job_state(b), JOB_QUEUED);

    /* queued: removed at once, never runs, its context freed */
    T_CHECK(sched_cancel(s, b));
    T_EQ(job_state(b), JOB_CANCELLED);
    T_CHECK(sched_cancel(s, b));          /* again: still cancelled */
    T_EQ(atomic_load(&n_ctx_free), 1);
    T_NEAR(job_elapsed(b), 0, 0);
    T_EQ(sched_wake_drain(s), 1);
    Job *c = sched_completed_pop(s);
    T_CHECK(c == b);
    job_unref(c);

    /* running: the flag is set and the job ends at its next unit */
    T_CHECK(sched_cancel(s, a));
    sched_wait_idle(s);
    T_EQ(job_state(a), JOB_CANCELLED);
    T_EQ(job_err(a)->code, ERR_CANCELLED);
    T_EQ(atomic_load(&job_progress(a)->done), 2);
    T_CHECK(job_take_result(a) == NULL);
    T_CHECK(!sched_cancel(s, b) || job_state(b) == JOB_CANCELLED);
    c = sched_completed_pop(s);
    T_CHECK(c == a);
    job_unref(c);
    T_CHECK(sched_completed_pop(s) == NULL);
    T_EQ(ran_b, 0);
    T_EQ(atomic_load(&n_runs), 1);
    job_unref(a);
    job_unref(b);
    sched_free(s);
    gate_destroy(&g);
    counters_balanced();
}

/* A run that ignores the flag and returns OK with a result still ends
 * CANCELLED, and the result is freed, never handed over. */
static void
cancel_ignored_result_freed(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 1, &e), ERR_OK);
    Gate g;
    gate_init(&g);
    TJob *t = tjob_ctx_new(40, 0, 5);
    t->ignore_cancel = true;
    t->gate = &g;
    t->gate_after = 1;
    Job *j = job_new("stubborn", tjob_run, t, tjob_free, tres_free, &e);
    T_EQ(sched_submit(s, j, &e), ERR_OK);
    T_CHECK(gate_wait_arrived(&g, 1));
    T_CHECK(sched_cancel(s, j));
    sched_wait_idle(s);
    T_EQ(job_state(j), JOB_CANCELLED);
    T_EQ(atomic_load(&job_progress(j)->done), 40);   /* it ran to the end */
    T_EQ(atomic_load(&n_res_new), 1);
    T_EQ(atomic_load(&n_res_free), 1);                /* freed by the scheduler */
    T_CHECK(job_take_result(j) == NULL);
    T_CHECK(!sched_cancel(s, j) || job_state(j) == JOB_CANCELLED);
    Job *c = sched_completed_pop(s);
    T_CHECK(c == j);
    job_unref(c);
    job_unref(j);
    sched_free(s);
    gate_destroy(&g);
    counters_balanced();
}

static void
failed_job_keeps_message(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 2, &e), ERR_OK);
    TJob *t = tjob_ctx_new(2, 0, 7);
    t->fail = ERR_FORMAT;
    Job *j = job_new("bad", tjob_run, t, tjob_free, tres_free, &e);
    T_EQ(sched_submit(s, j, &e), ERR_OK);
    T_EQ(sched_submit(s, j, &e), ERR_USAGE);      /* never twice */
    T_CONTAINS(e.msg, "already submitted");
    sched_wait_idle(s);
    T_EQ(job_state(j), JOB_FAILED);
    T_EQ(job_err(j)->code, ERR_FORMAT);
    T_STREQ(job_err(j)->msg, "job 7: synthetic failure");
    T_CHECK(job_take_result(j) == NULL);
    T_CHECK(!sched_cancel(s, j));                 /* finished: not cancelled */
    T_STREQ(job_state_name(job_state(j)), "failed");
    job_unref(j);
    sched_free(s);                                /* drops the unpopped completion */
    counters_balanced();
}

static uint32_t
t_rand(uint32_t *seed)
{
    *seed = *seed * 1103515245u + 12345u;
    return (*seed >> 16) & 0x7fff;
}

/* 1000 jobs, cancelled and let go at random points (fixed seed).  Each job
 * waits at its own gate until the test lets it go, so a cancel before that
 * finds it queued or waiting: it must succeed and the job must end
 * CANCELLED.  A cancel after the release may come too late (it then returns
 * false).  Every job arrives once, it ends CANCELLED exactly when a cancel of
 * it returned true (else DONE, with the right result), nothing leaks, and
 * how many jobs are sure to end each way follows from the seed alone. */
static void
thousand_random_cancels(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 3, &e), ERR_OK);
    enum { N = 1000 };
    static Job *jobs[N];
    static Gate gates[N];
    static bool cancelled[N], released[N], sure[N], tried[N];
    uint32_t seed = 12345;
#define T_RAND() t_rand(&seed)
    int refused = 0;
    for (int i = 0; i < N; i++) {
        gate_init(&gates[i]);
        cancelled[i] = released[i] = sure[i] = tried[i] = false;
        int units = (int)(T_RAND() % 8);
        jobs[i] = tjob_gated("rnd", units, i, &gates[i], (int)(T_RAND() % (unsigned)(units + 1)));
        T_EQ(sched_submit(s, jobs[i], &e), ERR_OK);
        if (T_RAND() % 2) {
            int k = (int)(T_RAND() % (unsigned)(i + 1));
            bool ok = sched_cancel(s, jobs[k]);
            if (!released[k]) {
                refused += !ok;   /* held back by its gate: a cancel cannot fail */
                sure[k] = true;
            }
            tried[k] = true;
            cancelled[k] = ok || cancelled[k];
        }
        if (T_RAND() % 3 == 0) {
            int k = (int)(T_RAND() % (unsigned)(i + 1));
            released[k] = true;
            gate_open(&gates[k]);
        }
        if (T_RAND() % 50 == 0) {
            sched_wake_drain(s);   /* the UI drains at random times */
        }
    }
    for (int i = 0; i < N; i++) {
        gate_open(&gates[i]);
    }
    sched_wait_idle(s);
    T_EQ(refused, 0);
    int n_pop = 0, n_can = 0, n_done = 0, bad = 0;
    Job *j;
    while ((j = sched_completed_pop(s))) {
        n_pop++;
        int *r = job_take_result(j);
        if (job_state(j) == JOB_CANCELLED) {
            n_can++;
            bad += r != NULL;
        } else if (job_state(j) == JOB_DONE) {
            n_done++;
            bad += !r;
        } else {
            bad++;
        }
        if (r) {
            int idx = *r / 2;
            bad += idx < 0 || idx >= N || cancelled[idx];
            tres_free(r);
        }
        job_unref(j);
    }
    T_EQ(n_pop, N);
    T_EQ(n_can + n_done, N);
    T_EQ(bad, 0);
    int wrong = 0, n_sure = 0, n_never = 0;
    for (int i = 0; i < N; i++) {
        JobState want = cancelled[i] ? JOB_CANCELLED : JOB_DONE;
        wrong += job_state(jobs[i]) != want;
        n_sure += sure[i];
        n_never += !tried[i];
        job_unref(jobs[i]);
        gate_destroy(&gates[i]);
    }
    T_EQ(wrong, 0);
    T_CHECK(n_can >= n_sure && n_done >= n_never);
    /* both outcomes are exercised, whatever the timing */
    T_CHECK(n_sure > 100 && n_never > 100);
    sched_free(s);
    counters_balanced();
#undef T_RAND
}

static void
wake_pipe_one_byte_per_job(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 2, &e), ERR_OK);
    struct pollfd p = { sched_wake_fd(s), POLLIN, 0 };
    T_EQ(poll(&p, 1, 0), 0);                      /* nothing finished yet */
    Gate g;
    gate_init(&g);
    Job *hold = tjob_gated("hold", 2000, 0, &g, 1);
    T_EQ(sched_submit(s, hold, &e), ERR_OK);
    for (int i = 0; i < 49; i++) {
        Job *j = tjob_new("w", 1, 100, i);
        T_EQ(sched_submit(s, j, &e), ERR_OK);
        job_unref(j);
    }
    T_CHECK(gate_wait_arrived(&g, 1));
    T_CHECK(sched_cancel(s, hold));
    sched_wait_idle(s);
    T_EQ(poll(&p, 1, 1000), 1);
    T_CHECK(p.revents & POLLIN);
    T_EQ(sched_wake_drain(s), 50);
    T_EQ(sched_wake_drain(s), 0);
    p.revents = 0;
    T_EQ(poll(&p, 1, 0), 0);
    Job *j;
    int n = 0;
    while ((j = sched_completed_pop(s))) {
        tres_free(job_take_result(j));
        job_unref(j);
        n++;
    }
    T_EQ(n, 50);
    T_EQ(job_state(hold), JOB_CANCELLED);
    job_unref(hold);
    sched_free(s);
    gate_destroy(&g);
    counters_balanced();
}

static void
shutdown_with_jobs_running(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 2, &e), ERR_OK);
    Gate g;   /* never opened: only the cancel of sched_free lets the two go */
    gate_init(&g);
    Job *jobs[10];
    for (int i = 0; i < 10; i++) {
        jobs[i] = tjob_gated("forever", 100000, i, &g, 1);
        T_EQ(sched_submit(s, jobs[i], &e), ERR_OK);
    }
    T_CHECK(gate_wait_arrived(&g, 2));
    sched_free(s);
    gate_destroy(&g);
    int n_can = 0;
    for (int i = 0; i < 10; i++) {
        n_can += job_state(jobs[i]) == JOB_CANCELLED;
        T_CHECK(job_take_result(jobs[i]) == NULL);
        job_unref(jobs[i]);
    }
    T_EQ(n_can, 10);
    T_EQ(atomic_load(&n_runs), 2);   /* the queued eight never ran */
    counters_balanced();
}

static void
snapshot_of_a_running_job(void)
{
    counters_reset();
    Sched *s;
    Err e;
    T_EQ(sched_new(&s, 1, &e), ERR_OK);
    Gate g;
    gate_init(&g);
    Job *a = tjob_gated("render volume", 400, 1, &g, 1);   /* held at 1 of 400 */
    Job *b = tjob_new("filter slice", 1, 0, 2);
    T_EQ(sched_submit(s, a, &e), ERR_OK);
    T_EQ(sched_submit(s, b, &e), ERR_OK);
    T_CHECK(gate_wait_arrived(&g, 1));
    t_sleep_us(20000);   /* at least 20 ms go by while a runs */
    SchedInfo rows[1];
    T_EQ(sched_snapshot(s, rows, 1), 2);          /* tells the caller there are 2 */
    T_STREQ(rows[0].name, "render volume");
    T_EQ(rows[0].state, JOB_RUNNING);
    T_NEAR(rows[0].fraction, 1.0 / 400, 1e-12);
    T_CHECK(rows[0].elapsed_s >= 0.02 && rows[0].elapsed_s < 3600);
    SchedInfo two[2];
    T_EQ(sched_snapshot(s, two, 2), 2);
    T_EQ(two[1].state, JOB_QUEUED);
    T_NEAR(two[1].elapsed_s, 0, 0);
    T_CHECK(sched_cancel_id(s, rows[0].id));
    T_CHECK(!sched_cancel_id(s, 987654321));
    sched_wait_idle(s);
    T_EQ(job_state(a), JOB_CANCELLED);
    T_EQ(job_state(b), JOB_DONE);
    double el = job_elapsed(a);
    t_sleep_us(5000);
    T_NEAR(job_elapsed(a), el, 0);                /* frozen once finished */
    T_EQ(sched_cancel_all(s), 0);
    job_unref(a);
    job_unref(b);
    sched_free(s);
    gate_destroy(&g);
    counters_balanced();
}

static void
run_here_and_arguments(void)
{
    counters_reset();
    Err e;
    Job *j = tjob_new("here", 3, 0, 21);
    T_EQ(job_run_here(j), JOB_DONE);
    int *r = job_take_result(j);
    T_CHECK(r && *r == 42);
    tres_free(r);
    job_unref(j);
    j = tjob_new("precancelled", 3, 0, 1);
    progress_cancel(job_progress(j));
    T_EQ(job_run_here(j), JOB_CANCELLED);
    job_unref(j);
    /* a job never submitted frees its context with its last reference */
    j = tjob_new("never", 3, 0, 1);
    job_unref(j);
    T_EQ(atomic_load(&n_runs), 1);

    Sched *s;
    T_EQ(sched_new(&s, -1, &e), ERR_RANGE);
    T_CHECK(s == NULL);
    T_EQ(sched_new(&s, SCHED_MAX_WORKERS + 1, &e), ERR_RANGE);
    T_EQ(sched_new(&s, 0, &e), ERR_OK);
    T_CHECK(sched_n_workers(s) >= 1);
    /* a job that has run cannot be queued */
    j = tjob_new("ran", 1, 0, 1);
    job_run_here(j);
    T_EQ(sched_submit(s, j, &e), ERR_USAGE);
    T_CHECK(!sched_cancel(s, j));                 /* not this scheduler's */
    tres_free(job_take_result(j));
    job_unref(j);
    sched_free(s);
    sched_free(NULL);
    job_unref(NULL);
    counters_balanced();
}

void t_sched(void);

void
t_sched(void)
{
    T_RUN(results_arrive_once);
    T_RUN(many_jobs_pool_of_two);
    T_RUN(cancel_queued_and_running);
    T_RUN(cancel_ignored_result_freed);
    T_RUN(failed_job_keeps_message);
    T_RUN(thousand_random_cancels);
    T_RUN(wake_pipe_one_byte_per_job);
    T_RUN(shutdown_with_jobs_running);
    T_RUN(snapshot_of_a_running_job);
    T_RUN(run_here_and_arguments);
}
