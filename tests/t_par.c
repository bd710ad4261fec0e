/* Tests of the parallel-for (src/core/par.h): every piece once, ranges in
 * order and covering, the counts clamped, nested and concurrent callers. */
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>

#include "core/par.h"
#include "t.h"

enum { TP_N = 1000 };

typedef struct TpCount {
    atomic_int hits[TP_N];
    atomic_int calls;
    int begin[PAR_THREADS_MAX], end[PAR_THREADS_MAX];
} TpCount;

static void
tp_range(void *ctx, int begin, int end, int t)
{
    TpCount *c = ctx;
    c->begin[t] = begin;
    c->end[t] = end;
    atomic_fetch_add(&c->calls, 1);
    for (int i = begin; i < end; i++) {
        atomic_fetch_add(&c->hits[i], 1);
    }
}

static void
tp_reset(TpCount *c)
{
    memset(c, 0, sizeof *c);
}

static int
tp_hits_once(const TpCount *c, int n)
{
    int bad = 0;
    for (int i = 0; i < TP_N; i++) {
        bad += atomic_load(&c->hits[i]) != (i < n ? 1 : 0);
    }
    return bad;
}

static void
ranges_cover_in_order(void)
{
    static TpCount c;
    int counts[] = { 1, 2, 3, 7, 16, 0, -1 };
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        int want = par_threads(counts[k], TP_N);
        tp_reset(&c);
        par_for(counts[k], TP_N, tp_range, &c);
        T_EQ(tp_hits_once(&c, TP_N), 0);
        T_EQ(atomic_load(&c.calls), want);
        bool ok = c.begin[0] == 0 && c.end[want - 1] == TP_N;
        for (int t = 0; t < want; t++) {
            ok = ok && c.begin[t] == (int)((long long)TP_N * t / want);
            ok = ok && (t == 0 || c.begin[t] == c.end[t - 1]);
        }
        T_CHECK(ok);
    }
    /* more threads than items: one item each; none: nothing runs */
    tp_reset(&c);
    par_for(8, 5, tp_range, &c);
    T_EQ(atomic_load(&c.calls), 5);
    T_EQ(tp_hits_once(&c, 5), 0);
    tp_reset(&c);
    par_for(8, 0, tp_range, &c);
    T_EQ(atomic_load(&c.calls), 0);
}

static void
thread_counts(void)
{
    T_EQ(par_threads(3, 0), 3);
    T_EQ(par_threads(3, 2), 2);
    T_CHECK(par_threads(0, 0) >= 1);
    T_CHECK(par_threads(-5, 0) >= 1);
    T_EQ(par_threads(0, 1), 1);
    T_EQ(par_threads(100000, 0), PAR_THREADS_MAX);
}

typedef struct TpRun {
    atomic_int seen[PAR_THREADS_MAX];
    atomic_int inner;   /* pieces of the nested calls */
    bool nest;
} TpRun;

static void
tp_inner(void *ctx, int k)
{
    TpRun *r = ctx;
    atomic_fetch_add(&r->inner, 1);
}

static void
tp_piece(void *ctx, int k)
{
    TpRun *r = ctx;
    atomic_fetch_add(&r->seen[k], 1);
    if (r->nest) {
        par_run(3, tp_inner, r);   /* a caller inside a piece gets threads of its own */
    }
}

static void
every_piece_once(void)
{
    static TpRun r;
    int ns[] = { 1, 2, 5, PAR_THREADS_MAX, PAR_THREADS_MAX + 10, 0 };
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
        memset(&r, 0, sizeof r);
        par_run(ns[k], tp_piece, &r);
        int n = ns[k] < 1 ? 1 : (ns[k] > PAR_THREADS_MAX ? PAR_THREADS_MAX : ns[k]);
        int bad = 0;
        for (int i = 0; i < PAR_THREADS_MAX; i++) {
            bad += atomic_load(&r.seen[i]) != (i < n ? 1 : 0);
        }
        T_EQ(bad, 0);
    }
    memset(&r, 0, sizeof r);
    r.nest = true;
    par_run(4, tp_piece, &r);
    T_EQ(atomic_load(&r.inner), 12);
}

/* Two callers at once: one has the pool, the other threads of its own; both
 * get every piece exactly once, many times over. */
static void *
tp_caller(void *arg)
{
    int *bad = arg;
    static _Thread_local TpCount c;
    for (int rep = 0; rep < 200; rep++) {
        tp_reset(&c);
        par_for(4, TP_N, tp_range, &c);
        *bad += tp_hits_once(&c, TP_N) != 0;
    }
    return NULL;
}

static void
concurrent_callers(void)
{
    int bad[3] = { 0, 0, 0 };
    pthread_t th[2];
    bool started[2];
    for (int i = 0; i < 2; i++) {
        started[i] = pthread_create(&th[i], NULL, tp_caller, &bad[i]) == 0;
    }
    tp_caller(&bad[2]);
    for (int i = 0; i < 2; i++) {
        if (started[i]) {
            pthread_join(th[i], NULL);
        }
    }
    T_EQ(bad[0] + bad[1] + bad[2], 0);
}

void t_par(void);

void
t_par(void)
{
    T_RUN(thread_counts);
    T_RUN(ranges_cover_in_order);
    T_RUN(every_piece_once);
    T_RUN(concurrent_callers);
}
