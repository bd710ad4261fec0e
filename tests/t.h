/* t.h - the tiny test runner: table-registered groups, cases, value checks.
 *
 * Each tests/t_NAME.c defines `void t_NAME(void)` (found by the Makefile, no
 * table to edit) which runs its cases with T_RUN(fn).  A case passes when
 * it makes at least one check and none fails (a case that makes no check and
 * is not skipped fails); a failed check prints file:line, the expression,
 * and the values got and wanted.  The run ends with "N passed, N failed".
 *   build/tests/run            all groups
 *   build/tests/run nii dcm    some groups (an unknown name fails: exit 2)
 */
#ifndef ANAMICA_T_H
#define ANAMICA_T_H

#include <stdbool.h>
#include <stddef.h>

void t_case_run(void (*fn)(void), const char *name);
void t_check(bool ok, const char *expr, const char *file, int line);
void t_near(double got, double want, double tol, const char *expr, const char *file, int line);
void t_eq_int(long long got, long long want, const char *expr, const char *file, int line);
void t_eq_str(const char *got, const char *want, const char *expr, const char *file, int line);
void t_contains(const char *hay, const char *needle, const char *expr, const char *file,
                int line);
/* Marks the running case skipped (reported, never counted as passed). */
void t_skip(const char *why);
bool t_case_failed(void);

/* Path of a file in samples/ (e.g. "ch2.nii.gz"); NULL (and a skip) when absent. */
const char *t_sample(const char *name);
/* Path of a fresh file name inside this run's temporary folder. */
const char *t_tmp(const char *name);
/* Writes n bytes to path; returns path. */
const char *t_write_file(const char *path, const void *buf, size_t n);

#define T_RUN(fn) t_case_run(fn, #fn)
#define T_CHECK(c) t_check((c), #c, __FILE__, __LINE__)
#define T_NEAR(g, w, tol) t_near((double)(g), (double)(w), (double)(tol), #g, __FILE__, __LINE__)
#define T_EQ(g, w) t_eq_int((long long)(g), (long long)(w), #g, __FILE__, __LINE__)
#define T_STREQ(g, w) t_eq_str((g), (w), #g, __FILE__, __LINE__)
#define T_CONTAINS(h, n) t_contains((h), (n), #h, __FILE__, __LINE__)

#endif
