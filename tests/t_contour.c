/* t_contour.c - the contours file reader of `measure volume` (io/contour.c):
 * the values read, the keys skipped, and each fault a clean error naming the
 * file and line (every prefix of a good file included). */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../src/io/contour.h"
#include "t.h"

static int
parse(Contours *ct, const char *s, Err *e)
{
    err_clear(e);
    return contour_parse(ct, s, strlen(s), "c.json", e);
}

static void
tc_values(void)
{
    const char *s = "{\"note\": {\"a\": [1, {\"b\": null}], \"s\": \"x\\\"y\"}, \"axis\": \"y\",\n"
                    " \"contours\": [ {\"slice\": 4, \"points\": [[1.5, 2], [3, -4e1], [5, 0]],"
                    " \"who\": true},\n {\"points\": [[0, 0], [1, 0], [1, 1], [0, 1]], "
                    "\"slice\": 5} ], \"more\": false}";
    Contours ct;
    Err e;
    T_EQ(parse(&ct, s, &e), ERR_OK);
    T_EQ(ct.axis, 1);
    T_EQ(ct.n, 2);
    T_EQ(ct.n_pts, 7);
    T_EQ(ct.c[0].slice, 4);
    T_EQ(ct.c[0].n, 3);
    T_NEAR(ct.c[0].xy[0], 1.5, 0);
    T_NEAR(ct.c[0].xy[3], -40, 0);
    T_EQ(ct.c[1].slice, 5);
    T_EQ(ct.c[1].n, 4);
    T_NEAR(ct.c[1].xy[5], 1, 0);
    contour_free(&ct);
    contour_free(&ct); /* twice is safe */
    T_EQ(parse(&ct, "{\"contours\": [{\"slice\": 0, \"points\": [[1, 2]]}]}", &e), ERR_OK);
    T_EQ(ct.axis, 2); /* the default */
    contour_free(&ct);
}

static void
tc_errors(void)
{
    static const struct {
        const char *text, *msg;
    } bad[] = {
        { "", "line 1: the contours file must be a JSON object" },
        { "[]", "must be a JSON object" },
        { "{\"contours\": []}", "no contours" },
        { "{}", "no contours" },
        { "{\"axis\": \"w\", \"contours\": []}", "\"axis\" must be" },
        { "{\"contours\": [{\"slice\": 1.5, \"points\": []}]}", "whole slice index" },
        { "{\"contours\": [{\"points\": []}]}", "has no \"slice\"" },
        { "{\"contours\": [{\"slice\": 1}]}", "has no \"points\"" },
        { "{\"contours\": [{}]}", "needs \"slice\" and \"points\"" },
        { "{\"contours\": [{\"slice\": 1, \"points\": [], \"points\": []}]}", "given twice" },
        { "{\"contours\": [{\"slice\": 1, \"points\": [[1]]}]}", "a point is [x, y]" },
        { "{\"contours\": [{\"slice\": 1,\n\"points\": [[1, 2, 3]]}]}",
          "line 2: a point is [x, y] (two numbers)" },
        { "{\"contours\": [{\"slice\": 1, \"points\": [[1, 1e999]]}]}", "malformed number" },
        { "{\"contours\": [{\"slice\": 1, \"points\": [[1, 2]]}]} x", "text after" },
        { "{\"contours\": 3}", "must be a list" },
        { "{\"a\": \"\x01\"}", "control character" },
        { "{\"a\": \"abc", "ends inside a string" },
        { "{\"a\": tru}", "expected a number" },
        { "{\"contours\": [], \"contours\": []}", "given twice" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        Contours ct;
        Err e;
        T_EQ(parse(&ct, bad[i].text, &e), ERR_FORMAT);
        T_CONTAINS(e.msg, "c.json");
        T_CONTAINS(e.msg, bad[i].msg);
        T_CHECK(ct.c == NULL && ct.pts == NULL && ct.n == 0);
    }
}

/* Nesting deeper than CONTOUR_MAX_DEPTH in a skipped key is refused (the
 * recursion is bounded). */
static void
tc_depth(void)
{
    char s[256];
    size_t n = 0;
    n += (size_t)snprintf(s + n, sizeof s - n, "{\"x\": ");
    for (int i = 0; i < 40; i++) {
        s[n++] = '[';
    }
    for (int i = 0; i < 40; i++) {
        s[n++] = ']';
    }
    snprintf(s + n, sizeof s - n, "}");
    Contours ct;
    Err e;
    T_EQ(parse(&ct, s, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "nested too deep");
}

/* Every prefix of a good file fails cleanly; the whole file parses. */
static void
tc_prefixes(void)
{
    const char *s = "{\"axis\": \"x\", \"k\": [1, \"a\", {}], \"contours\": [{\"slice\": 2, "
                    "\"points\": [[1, 2], [3, 4], [5, 0]]}, {\"slice\": 3, \"points\": "
                    "[[1, 2], [3, 4], [5, 0]]}]}";
    size_t len = strlen(s);
    int bad = 0;
    for (size_t k = 0; k < len; k++) {
        char *buf = malloc(k + 1); /* exactly k bytes to read: a sanitizer sees any overrun */
        memcpy(buf, s, k);
        Contours ct;
        Err e;
        err_clear(&e);
        int rc = contour_parse(&ct, buf, k, "c.json", &e);
        bad += rc != ERR_FORMAT || e.msg[0] == 0 || ct.c != NULL;
        contour_free(&ct);
        free(buf);
    }
    T_EQ(bad, 0);
    Contours ct;
    Err e;
    T_EQ(parse(&ct, s, &e), ERR_OK);
    T_EQ(ct.axis, 0);
    T_EQ(ct.n, 2);
    contour_free(&ct);
}

/* More than CONTOUR_MAX_ONE points in one contour. */
static void
tc_limits(void)
{
    size_t cap = (size_t)(CONTOUR_MAX_ONE + 2) * 8 + 100;
    char *s = malloc(cap);
    size_t n = (size_t)snprintf(s, cap, "{\"contours\": [{\"slice\": 0, \"points\": [");
    for (int i = 0; i <= CONTOUR_MAX_ONE; i++) {
        n += (size_t)snprintf(s + n, cap - n, "%s[%d,0]", i ? "," : "", i % 10);
    }
    snprintf(s + n, cap - n, "]}]}");
    Contours ct;
    Err e;
    T_EQ(parse(&ct, s, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "more than 65536 points in one contour");
    free(s);
}

static void
tc_read(void)
{
    const char *p = t_tmp("c.json");
    const char *s = "{\"contours\": [{\"slice\": 7, \"points\": [[1, 2], [3, 4], [5, 0]]}]}";
    t_write_file(p, s, strlen(s));
    Contours ct;
    Err e;
    err_clear(&e);
    T_EQ(contour_read(&ct, p, &e), ERR_OK);
    T_EQ(ct.n, 1);
    T_EQ(ct.c[0].slice, 7);
    contour_free(&ct);
    err_clear(&e);
    T_CHECK(contour_read(&ct, t_tmp("missing.json"), &e) != ERR_OK);
    T_CONTAINS(e.msg, "missing.json");
}

/* One input: parsed, or refused cleanly (a message, nothing kept). */
static bool
clean(const char *buf, size_t n)
{
    Contours ct;
    Err e;
    err_clear(&e);
    int rc = contour_parse(&ct, buf, n, "seed", &e);
    bool ok = rc == ERR_OK ? ct.n >= 1 && ct.c != NULL
                           : rc == ERR_FORMAT && e.msg[0] && !ct.c && !ct.pts;
    contour_free(&ct);
    return ok;
}

/* The fuzz seeds (tests/fuzz/corpus/contour) cut and mutated, so make check
 * fuzzes the reader a little without clang. */
static void
tc_corpus(void)
{
    const char *dir = "tests/fuzz/corpus/contour";
    DIR *dp = opendir(dir);
    if (!dp) {
        t_skip("tests/fuzz/corpus/contour is missing");
        return;
    }
    static char buf[1 << 14], mut[1 << 14];
    int seeds = 0, bad = 0, runs = 0;
    for (struct dirent *de; (de = readdir(dp)) != NULL;) {
        char f[1024];
        snprintf(f, sizeof f, "%s/%s", dir, de->d_name);
        FILE *fp = de->d_name[0] == '.' ? NULL : fopen(f, "rb");
        if (!fp) {
            continue;
        }
        size_t n = fread(buf, 1, sizeof buf, fp);
        fclose(fp);
        seeds++;
        for (size_t cut = 0; cut <= n; cut++, runs++) {
            bad += !clean(buf, cut);
        }
        static const char val[3] = { 0x00, '[', '"' };
        for (size_t i = 0; i < n; i++) {
            for (int k = 0; k < 4; k++, runs++) {
                memcpy(mut, buf, n);
                mut[i] = k == 3 ? (char)(buf[i] ^ 0x80) : val[k];
                bad += !clean(mut, n);
            }
        }
    }
    closedir(dp);
    T_CHECK(seeds >= 5);
    T_CHECK(runs > 1000);
    T_EQ(bad, 0);
}

void t_contour(void);

void
t_contour(void)
{
    T_RUN(tc_values);
    T_RUN(tc_errors);
    T_RUN(tc_depth);
    T_RUN(tc_prefixes);
    T_RUN(tc_limits);
    T_RUN(tc_read);
    T_RUN(tc_corpus);
}
