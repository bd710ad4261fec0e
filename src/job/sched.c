/* sched.c - worker pool, FIFO queue, completion list and wake pipe.
 *
 * One mutex guards the three intrusive lists (queue, every job, completions)
 * and each job's link fields; the job's own state, progress and times are
 * atomics so job_state()/job_fraction() need no lock.  Context and result
 * frees happen outside the mutex (why: freeing a half-gigabyte volume must
 * not stall the UI thread's snapshot).
 */
#include "../core/par.h"
#include "sched.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../core/alloc.h"
#include "job_impl.h"

struct Sched {
    pthread_mutex_t mu;
    pthread_cond_t work_cv;   /* queue not empty, or stopping */
    pthread_cond_t idle_cv;   /* n_active reached 0 */
    Job *q_head, *q_tail;
    Job *all_head, *all_tail;
    Job *c_head, *c_tail;
    int n_active;             /* queued + running (not yet on the completion list) */
    bool stopping;
    int n_workers;
    pthread_t *threads;
    int wake[2];
};

static void
sched_queue_remove(Sched *s, Job *j)
{
    if (j->q_prev) {
        j->q_prev->q_next = j->q_next;
    } else {
        s->q_head = j->q_next;
    }
    if (j->q_next) {
        j->q_next->q_prev = j->q_prev;
    } else {
        s->q_tail = j->q_prev;
    }
    j->q_next = j->q_prev = NULL;
    j->in_queue = false;
}

static void
sched_all_remove(Sched *s, Job *j)
{
    if (j->all_prev) {
        j->all_prev->all_next = j->all_next;
    } else {
        s->all_head = j->all_next;
    }
    if (j->all_next) {
        j->all_next->all_prev = j->all_prev;
    } else {
        s->all_tail = j->all_prev;
    }
    j->all_next = j->all_prev = NULL;
    j->in_all = false;
}

static void
sched_wake_write(Sched *s)
{
    char c = 'j';
    ssize_t n;
    do {
        n = write(s->wake[1], &c, 1);
    } while (n < 0 && errno == EINTR);
    /* EAGAIN: the pipe is full, so the UI is woken anyway */
}

/* Under the mutex: the settled job goes on the completion list (with its own
 * reference) and the UI is woken.  The byte is written under the mutex so a
 * caller of sched_wait_idle sees every byte already in the pipe. */
static void
sched_complete_locked(Sched *s, Job *j)
{
    j->finished = true;
    j->c_next = NULL;
    job_ref(j);
    if (s->c_tail) {
        s->c_tail->c_next = j;
    } else {
        s->c_head = j;
    }
    s->c_tail = j;
    s->n_active--;
    if (s->n_active == 0) {
        pthread_cond_broadcast(&s->idle_cv);
    }
    sched_wake_write(s);
}

static void *
sched_worker(void *arg)
{
    Sched *s = arg;
    pthread_mutex_lock(&s->mu);
    for (;;) {
        while (!s->q_head && !s->stopping) {
            pthread_cond_wait(&s->work_cv, &s->mu);
        }
        if (!s->q_head) {
            break;
        }
        Job *j = s->q_head;
        sched_queue_remove(s, j);
        atomic_store(&j->state, JOB_RUNNING);
        pthread_mutex_unlock(&s->mu);

        void *out;
        int rc = job_exec(j, &out);

        pthread_mutex_lock(&s->mu);
        /* why under the mutex: sched_cancel sets the flag under it too, so
         * a cancel that returned true is always seen here */
        JobState st = job_outcome(j, rc);
        j->final = (int)st;
        pthread_mutex_unlock(&s->mu);

        job_settle(j, st, out);

        pthread_mutex_lock(&s->mu);
        sched_complete_locked(s, j);
    }
    pthread_mutex_unlock(&s->mu);
    return NULL;
}

static int
sched_pipe_init(Sched *s, Err *e)
{
    if (pipe(s->wake) != 0) {
        return err_set(e, ERR_IO, "scheduler: cannot make the wake pipe: %s",
                       strerror(errno));
    }
    for (int i = 0; i < 2; i++) {
        int fl = fcntl(s->wake[i], F_GETFL);
        if (fl < 0 || fcntl(s->wake[i], F_SETFL, fl | O_NONBLOCK) < 0 ||
            fcntl(s->wake[i], F_SETFD, FD_CLOEXEC) < 0) {
            int rc = err_set(e, ERR_IO, "scheduler: cannot set up the wake pipe: %s",
                             strerror(errno));
            close(s->wake[0]);
            close(s->wake[1]);
            return rc;
        }
    }
    return ERR_OK;
}

int
sched_new(Sched **out, int n_workers, Err *e)
{
    *out = NULL;
    if (n_workers < 0 || n_workers > SCHED_MAX_WORKERS) {
        return err_set(e, ERR_RANGE, "scheduler: %d workers asked; give 0 (one per core) "
                       "to %d", n_workers, SCHED_MAX_WORKERS);
    }
    if (n_workers == 0) {
        n_workers = par_threads(0, SCHED_MAX_WORKERS);
    }
    Sched *s = alloc_zero(1, sizeof *s, "scheduler", e);
    if (!s) {
        return ERR_NOMEM;
    }
    s->threads = alloc_zero((size_t)n_workers, sizeof *s->threads, "scheduler threads", e);
    if (!s->threads) {
        alloc_free(s);
        return ERR_NOMEM;
    }
    int rc = sched_pipe_init(s, e);
    if (rc) {
        alloc_free(s->threads);
        alloc_free(s);
        return rc;
    }
    pthread_mutex_init(&s->mu, NULL);
    pthread_cond_init(&s->work_cv, NULL);
    pthread_cond_init(&s->idle_cv, NULL);

    /* why: signals (SIGWINCH, SIGINT) must reach the UI thread, not a worker */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    for (int i = 0; i < n_workers; i++) {
        int perr = pthread_create(&s->threads[i], NULL, sched_worker, s);
        if (perr != 0) {
            pthread_sigmask(SIG_SETMASK, &old, NULL);
            s->n_workers = i;
            sched_free(s);
            return err_set(e, ERR_NOMEM, "scheduler: cannot start worker %d of %d: %s", i + 1,
                           n_workers, strerror(perr));
        }
        s->n_workers = i + 1;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    *out = s;
    return ERR_OK;
}

int
sched_n_workers(const Sched *s)
{
    return s->n_workers;
}

int
sched_submit(Sched *s, Job *j, Err *e)
{
    pthread_mutex_lock(&s->mu);
    if (j->owner || job_state(j) != JOB_QUEUED || s->stopping) {
        pthread_mutex_unlock(&s->mu);
        return err_set(e, ERR_USAGE, "job '%s' was already submitted or has run", j->name);
    }
    j->owner = s;
    job_ref(j);
    j->in_all = true;
    j->all_prev = s->all_tail;
    j->all_next = NULL;
    if (s->all_tail) {
        s->all_tail->all_next = j;
    } else {
        s->all_head = j;
    }
    s->all_tail = j;
    j->in_queue = true;
    j->q_prev = s->q_tail;
    j->q_next = NULL;
    if (s->q_tail) {
        s->q_tail->q_next = j;
    } else {
        s->q_head = j;
    }
    s->q_tail = j;
    s->n_active++;
    pthread_cond_signal(&s->work_cv);
    pthread_mutex_unlock(&s->mu);
    return ERR_OK;
}

/* Under the mutex; returns true when j ends CANCELLED.  *unqueued is set when
 * j was taken off the queue (the caller settles it outside the mutex). */
static bool
sched_cancel_locked(Sched *s, Job *j, bool *unqueued)
{
    *unqueued = false;
    if (j->owner != s) {
        return false;
    }
    if (j->in_queue) {
        sched_queue_remove(s, j);
        j->final = JOB_CANCELLED;
        progress_cancel(&j->pg);
        *unqueued = true;
        return true;
    }
    if (j->final >= 0) {
        return j->final == JOB_CANCELLED;
    }
    if (job_state(j) == JOB_RUNNING) {
        progress_cancel(&j->pg);
        return true;
    }
    return job_state(j) == JOB_CANCELLED;
}

static void
sched_finish_unqueued(Sched *s, Job *j)
{
    job_settle(j, JOB_CANCELLED, NULL);
    pthread_mutex_lock(&s->mu);
    sched_complete_locked(s, j);
    pthread_mutex_unlock(&s->mu);
}

bool
sched_cancel(Sched *s, Job *j)
{
    bool unqueued;
    pthread_mutex_lock(&s->mu);
    bool r = sched_cancel_locked(s, j, &unqueued);
    if (unqueued) {
        job_ref(j);   /* why: the job list may forget it while we settle */
    }
    pthread_mutex_unlock(&s->mu);
    if (unqueued) {
        sched_finish_unqueued(s, j);
        job_unref(j);
    }
    return r;
}

bool
sched_cancel_id(Sched *s, uint64_t id)
{
    Job *found = NULL;
    pthread_mutex_lock(&s->mu);
    for (Job *j = s->all_head; j; j = j->all_next) {
        if (j->id == id) {
            found = job_ref(j);
            break;
        }
    }
    pthread_mutex_unlock(&s->mu);
    if (!found) {
        return false;
    }
    bool r = sched_cancel(s, found);
    job_unref(found);
    return r;
}

/* Cancels every job; unqueued jobs are chained through q_next into *list. */
static int
sched_cancel_all_locked(Sched *s, Job **list)
{
    int n = 0;
    *list = NULL;
    Job *tail = NULL;
    for (Job *j = s->all_head; j; j = j->all_next) {
        bool unq;
        if (j->final < 0 && !j->finished && sched_cancel_locked(s, j, &unq)) {
            n++;
            if (unq) {
                job_ref(j);
                if (tail) {
                    tail->q_next = j;
                } else {
                    *list = j;
                }
                tail = j;
            }
        }
    }
    return n;
}

static void
sched_finish_list(Sched *s, Job *list)
{
    while (list) {
        Job *next = list->q_next;
        list->q_next = NULL;
        sched_finish_unqueued(s, list);
        job_unref(list);
        list = next;
    }
}

int
sched_cancel_all(Sched *s)
{
    Job *list;
    pthread_mutex_lock(&s->mu);
    int n = sched_cancel_all_locked(s, &list);
    pthread_mutex_unlock(&s->mu);
    sched_finish_list(s, list);
    return n;
}

void
sched_free(Sched *s)
{
    if (!s) {
        return;
    }
    Job *list;
    pthread_mutex_lock(&s->mu);
    s->stopping = true;
    sched_cancel_all_locked(s, &list);
    pthread_cond_broadcast(&s->work_cv);
    pthread_mutex_unlock(&s->mu);
    sched_finish_list(s, list);
    for (int i = 0; i < s->n_workers; i++) {
        pthread_join(s->threads[i], NULL);
    }
    while (s->c_head) {
        Job *j = s->c_head;
        s->c_head = j->c_next;
        job_unref(j);
    }
    while (s->all_head) {
        Job *j = s->all_head;
        sched_all_remove(s, j);
        job_unref(j);
    }
    close(s->wake[0]);
    close(s->wake[1]);
    pthread_cond_destroy(&s->idle_cv);
    pthread_cond_destroy(&s->work_cv);
    pthread_mutex_destroy(&s->mu);
    alloc_free(s->threads);
    alloc_free(s);
}

int
sched_wake_fd(const Sched *s)
{
    return s->wake[0];
}

int
sched_wake_drain(Sched *s)
{
    char buf[256];
    int total = 0;
    for (;;) {
        ssize_t n = read(s->wake[0], buf, sizeof buf);
        if (n > 0) {
            total += (int)n;
        } else if (n < 0 && errno == EINTR) {
            continue;
        } else {
            break;
        }
    }
    return total;
}

Job *
sched_completed_pop(Sched *s)
{
    pthread_mutex_lock(&s->mu);
    Job *j = s->c_head;
    if (j) {
        s->c_head = j->c_next;
        if (!s->c_head) {
            s->c_tail = NULL;
        }
        j->c_next = NULL;
    }
    pthread_mutex_unlock(&s->mu);
    return j;
}

int
sched_snapshot(Sched *s, SchedInfo *out, int max)
{
    int n = 0;
    pthread_mutex_lock(&s->mu);
    for (Job *j = s->all_head; j; j = j->all_next, n++) {
        if (n < max) {
            SchedInfo *r = &out[n];
            r->id = j->id;
            memcpy(r->name, j->name, sizeof r->name);
            r->state = job_state(j);
            r->fraction = job_fraction(j);
            r->elapsed_s = job_elapsed(j);
        }
    }
    pthread_mutex_unlock(&s->mu);
    return n;
}

void
sched_counts(Sched *s, int counts[JOB_STATE_COUNT])
{
    for (int i = 0; i < JOB_STATE_COUNT; i++) {
        counts[i] = 0;
    }
    pthread_mutex_lock(&s->mu);
    for (Job *j = s->all_head; j; j = j->all_next) {
        counts[job_state(j)]++;
    }
    pthread_mutex_unlock(&s->mu);
}

int
sched_forget_finished(Sched *s)
{
    Job *drop = NULL;
    int n = 0;
    pthread_mutex_lock(&s->mu);
    for (Job *j = s->all_head, *next; j; j = next) {
        next = j->all_next;
        if (j->finished) {
            sched_all_remove(s, j);
            j->all_next = drop;   /* reuse the link for the drop list */
            drop = j;
            n++;
        }
    }
    pthread_mutex_unlock(&s->mu);
    while (drop) {
        Job *next = drop->all_next;
        drop->all_next = NULL;
        job_unref(drop);
        drop = next;
    }
    return n;
}

void
sched_wait_idle(Sched *s)
{
    pthread_mutex_lock(&s->mu);
    while (s->n_active > 0) {
        pthread_cond_wait(&s->idle_cv, &s->mu);
    }
    pthread_mutex_unlock(&s->mu);
}
