#include "par.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>
#include <unistd.h>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define PAR_PAUSE() _mm_pause()
#else
#define PAR_PAUSE() ((void)0)
#endif

int
par_threads(int want, int cap)
{
    if (want <= 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        want = n > 0 ? (n > PAR_THREADS_MAX ? PAR_THREADS_MAX : (int)n) : 1;
    }
    if (cap >= 1 && want > cap) {
        want = cap;
    }
    return want > PAR_THREADS_MAX ? PAR_THREADS_MAX : want;
}

/* ---- the pool ------------------------------------------------------------ */

static struct {
    pthread_mutex_t mu, busy;   /* busy: held by the one caller using the pool */
    pthread_cond_t go, done;
    int nworkers;               /* workers 1 .. nworkers are running */
    atomic_ulong gen;           /* one step per call */
    ParTask fn;
    void *ctx;
    int n;                      /* pieces of this call that workers run: 1 .. n-1 */
    int pending;                /* of those, not yet finished */
} par_pool = { PTHREAD_MUTEX_INITIALIZER, PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER,
               PTHREAD_COND_INITIALIZER, 0, 0, NULL, NULL, 0, 0 };

enum { PAR_SPIN = 50000 };

/* Most pool workers: the online processors less the caller's (a call for
 * more threads than that gets threads of its own), computed once. */
static int par_pool_cap = -1;
static pthread_once_t par_pool_once = PTHREAD_ONCE_INIT;

static void
par_pool_cap_init(void)
{
    par_pool_cap = par_threads(0, 0) - 1;
}

static void *
par_worker(void *arg)
{
    int idx = (int)(intptr_t)arg;
    unsigned long seen = 0;
    bool spin = false;   /* only a worker that just ran a piece spins */
    for (;;) {
        for (int k = 0; spin && k < PAR_SPIN && atomic_load(&par_pool.gen) == seen; k++) {
            PAR_PAUSE();
        }
        pthread_mutex_lock(&par_pool.mu);
        while (atomic_load(&par_pool.gen) == seen) {
            pthread_cond_wait(&par_pool.go, &par_pool.mu);
        }
        seen = atomic_load(&par_pool.gen);
        bool mine = idx < par_pool.n;
        ParTask fn = par_pool.fn;
        void *ctx = par_pool.ctx;
        pthread_mutex_unlock(&par_pool.mu);
        spin = mine;
        if (mine) {
            fn(ctx, idx);
            pthread_mutex_lock(&par_pool.mu);
            if (--par_pool.pending == 0) {
                pthread_cond_signal(&par_pool.done);
            }
            pthread_mutex_unlock(&par_pool.mu);
        }
    }
    return NULL;
}

/* Pool path (par_pool.busy held, n - 1 <= par_pool_cap): workers run
 * 1 .. m-1, the caller 0 and m .. n-1, where m - 1 is how many workers
 * could be started. */
static void
par_run_pool(int n, ParTask fn, void *ctx)
{
    while (par_pool.nworkers < n - 1) {
        pthread_t t;
        if (pthread_create(&t, NULL, par_worker, (void *)(intptr_t)(par_pool.nworkers + 1))) {
            break;
        }
        pthread_detach(t);
        par_pool.nworkers++;
    }
    int m = n < par_pool.nworkers + 1 ? n : par_pool.nworkers + 1;
    pthread_mutex_lock(&par_pool.mu);
    par_pool.fn = fn;
    par_pool.ctx = ctx;
    par_pool.n = m;
    par_pool.pending = m - 1;
    atomic_fetch_add(&par_pool.gen, 1);
    pthread_cond_broadcast(&par_pool.go);
    pthread_mutex_unlock(&par_pool.mu);
    fn(ctx, 0);
    for (int k = m; k < n; k++) {
        fn(ctx, k);
    }
    pthread_mutex_lock(&par_pool.mu);
    while (par_pool.pending > 0) {
        pthread_cond_wait(&par_pool.done, &par_pool.mu);
    }
    par_pool.fn = NULL;
    par_pool.ctx = NULL;
    par_pool.n = 0;
    pthread_mutex_unlock(&par_pool.mu);
}

/* ---- threads of its own (the pool is in use) ------------------------------ */

typedef struct ParOwn {
    ParTask fn;
    void *ctx;
    int k;
} ParOwn;

static void *
par_own_main(void *p)
{
    ParOwn *a = p;
    a->fn(a->ctx, a->k);
    return NULL;
}

static void
par_run_own(int n, ParTask fn, void *ctx)
{
    pthread_t th[PAR_THREADS_MAX];
    ParOwn arg[PAR_THREADS_MAX];
    bool started[PAR_THREADS_MAX];
    for (int k = 1; k < n; k++) {
        arg[k] = (ParOwn){ fn, ctx, k };
        started[k] = pthread_create(&th[k], NULL, par_own_main, &arg[k]) == 0;
    }
    fn(ctx, 0);
    for (int k = 1; k < n; k++) {
        if (started[k]) {
            pthread_join(th[k], NULL);
        } else {
            fn(ctx, k);
        }
    }
}

void
par_run(int n, ParTask fn, void *ctx)
{
    n = n < 1 ? 1 : (n > PAR_THREADS_MAX ? PAR_THREADS_MAX : n);
    pthread_once(&par_pool_once, par_pool_cap_init);
    if (n == 1) {
        fn(ctx, 0);
    } else if (n - 1 <= par_pool_cap && pthread_mutex_trylock(&par_pool.busy) == 0) {
        par_run_pool(n, fn, ctx);
        pthread_mutex_unlock(&par_pool.busy);
    } else {
        par_run_own(n, fn, ctx);
    }
}

/* ---- ranges ------------------------------------------------------------- */

typedef struct ParFor {
    ParRange fn;
    void *ctx;
    int n, t;
} ParFor;

static void
par_for_piece(void *p, int k)
{
    const ParFor *f = p;
    int b = (int)((long long)f->n * k / f->t), e = (int)((long long)f->n * (k + 1) / f->t);
    f->fn(f->ctx, b, e, k);
}

void
par_for(int threads, int n, ParRange fn, void *ctx)
{
    if (n <= 0) {
        return;
    }
    int t = par_threads(threads, n);
    if (t == 1) {
        fn(ctx, 0, n, 0);
        return;
    }
    ParFor f = { fn, ctx, n, t };
    par_run(t, par_for_piece, &f);
}
