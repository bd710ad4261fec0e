/* Tests of the allocation budget (issue 14): ANAMICA_MEM_LIMIT's parser, and
 * one budget that all live alloc_array blocks share, across threads. */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "core/alloc.h"
#include "core/err.h"
#include "t.h"

static void
limit_parses_suffixes(void)
{
    static const struct {
        const char *s;
        unsigned long long want;
    } ok[] = {
        { "1", 1 },         { "4096", 4096 },   { "1k", 1024 },
        { "1K", 1024 },     { "500M", 500ull << 20 }, { "2g", 2ull << 30 },
        { "1T", 1ull << 40 }, { "007", 7 },
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        Err e;
        err_clear(&e);
        size_t got = 0;
        T_EQ(alloc_limit_parse(ok[i].s, &got, &e), ERR_OK);
        T_EQ(got, ok[i].want);
    }
}

static void
limit_refuses_the_rest(void)
{
    /* 1T once meant 1 byte; abc, 0 and -5 were ignored; a huge number
     * overflowed its conversion.  Each is an error that quotes the value. */
    static const char *const bad[] = {
        "abc", "0", "0M", "-5", "+5", "1.5G", "1e9", "12MB", "1KiB", "5 M", " 5",
        "M", "", "99999999999999999999999", "18446744073709551615K", "17179869184G",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        Err e;
        err_clear(&e);
        size_t got = 12345;
        T_CHECK(alloc_limit_parse(bad[i], &got, &e) != ERR_OK);
        T_EQ(got, 12345);
        T_CONTAINS(e.msg, "ANAMICA_MEM_LIMIT");
        char quoted[64];
        snprintf(quoted, sizeof quoted, "'%s'", bad[i]);
        T_CONTAINS(e.msg, quoted);
    }
    Err e;
    size_t got;
    T_CHECK(alloc_limit_parse(NULL, &got, &e) != ERR_OK);
}

/* The limit is a budget: two blocks that each fit but together do not. */
static void
budget_is_shared(void)
{
    Err e;
    err_clear(&e);
    size_t old = alloc_limit_get(), base = alloc_in_use();
    alloc_limit_set(base + (3u << 20));
    void *a = alloc_array(2u << 20, 1, "scan", &e);
    T_CHECK(a != NULL);
    T_EQ(alloc_in_use(), base + (2u << 20));
    void *b = alloc_array(2u << 20, 1, "float view", &e);
    T_CHECK(b == NULL);
    T_EQ(e.code, ERR_NOMEM);
    T_CONTAINS(e.msg, "float view would need 2.0 MiB");
    T_CONTAINS(e.msg, "(in use ");
    T_EQ(alloc_in_use(), base + (2u << 20));   /* a refusal takes nothing */
    alloc_free(a);
    T_EQ(alloc_in_use(), base);
    b = alloc_zero(2u << 20, 1, "float view", &e);   /* freed bytes come back */
    T_CHECK(b != NULL);
    alloc_free(b);
    /* an injected fault gives back what it took */
    alloc_fail_after(1);
    T_CHECK(alloc_array(100, 1, "x", &e) == NULL);
    alloc_fail_after(0);
    T_EQ(alloc_in_use(), base);
    alloc_limit_set(old);
}

enum { T_THREADS = 8, T_ROUNDS = 2000, T_BLOCK = 64u << 10 };

static void *
churn(void *arg)
{
    long *refused = arg;
    for (int i = 0; i < T_ROUNDS; i++) {
        Err e;
        void *p = alloc_array(T_BLOCK, 1, "churn", &e);
        if (!p) {
            (*refused)++;
            continue;
        }
        memset(p, 1, 64);
        if (alloc_in_use() > alloc_limit_get()) {
            (*refused) += 1000000;   /* the budget was passed */
        }
        alloc_free(p);
    }
    return NULL;
}

/* Threads that allocate and free at once never pass the budget together, and
 * every byte comes back. */
static void
budget_is_thread_safe(void)
{
    size_t old = alloc_limit_get(), base = alloc_in_use();
    alloc_limit_set(base + 4 * T_BLOCK);   /* room for half the threads */
    pthread_t th[T_THREADS];
    long refused[T_THREADS] = { 0 };
    int started = 0;
    for (int i = 0; i < T_THREADS; i++) {
        started += pthread_create(&th[i], NULL, churn, &refused[i]) == 0;
    }
    long total = 0;
    for (int i = 0; i < started; i++) {
        pthread_join(th[i], NULL);
        total += refused[i];
    }
    T_EQ(started, T_THREADS);
    T_CHECK(total < 1000000);
    T_EQ(alloc_in_use(), base);
    alloc_limit_set(old);
}

void t_alloc(void);
void
t_alloc(void)
{
    T_RUN(limit_parses_suffixes);
    T_RUN(limit_refuses_the_rest);
    T_RUN(budget_is_shared);
    T_RUN(budget_is_thread_safe);
}
