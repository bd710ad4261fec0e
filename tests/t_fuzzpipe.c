/* The pipeline past the readers (issue 14) under `make check`: the seeds of
 * fuzz_pipeline (tests/fuzz/corpus/pipeline/) and the inputs it broke
 * (tests/data/fuzzcrash/pipeline/) through the same harness
 * (tests/fuzz/pipeline.h): a small volume and numeric options, then slice,
 * iso, render (every mode), section, rehearse, measure voxels and distance,
 * and compare through their run functions; each gives a result or an error
 * with a message.  The seeds are also cut and mutated a little, so the
 * harness runs without clang. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "alg/hist.h"
#include "alg/pctl.h"
#include "core/alloc.h"
#include "fuzz/pipeline.h"
#include "t.h"

typedef struct {
    int inputs, runs, ok, bad;
    char first[1700];
} FpTally;

static void
fp_one(FpTally *t, const uint8_t *p, size_t n, const char *name)
{
    PlIn s = { .p = p, .n = n };
    int bad = pl_pipeline(&s);
    t->inputs++;
    t->runs += s.runs;
    t->ok += s.ok;
    if (bad) {
        t->bad += bad;
        if (!t->first[0]) {
            snprintf(t->first, sizeof t->first, "%s: %s", name, s.why);
        }
    }
}

/* Every file of dir through the harness; mutate: also cut and with bytes
 * flipped.  Returns the files read. */
static int
fp_dir(FpTally *t, const char *dir, bool mutate)
{
    static uint8_t buf[1 << 16], mut[1 << 16];
    DIR *dp = opendir(dir);
    int files = 0;
    for (struct dirent *de; dp && (de = readdir(dp)) != NULL;) {
        char f[1024];
        snprintf(f, sizeof f, "%s/%s", dir, de->d_name);
        FILE *fp = de->d_name[0] == '.' ? NULL : fopen(f, "rb");
        if (!fp) {
            continue;
        }
        size_t n = fread(buf, 1, sizeof buf, fp);
        fclose(fp);
        files++;
        fp_one(t, buf, n, f);
        for (size_t k = 0; mutate && k < 24; k++) {
            size_t cut = n * k / 24;
            fp_one(t, buf, cut, f);
            memcpy(mut, buf, n);
            uint32_t h = 2166136261u ^ (uint32_t)k;
            for (int j = 0; j < 4 && n > 0; j++) {
                h = (h ^ (uint32_t)j) * 16777619u;
                mut[h % n] ^= (uint8_t)(1u << (h >> 29));
            }
            fp_one(t, mut, n, f);
        }
    }
    if (dp) {
        closedir(dp);
    }
    return files;
}

static void
seeds_run_clean(void)
{
    size_t old = alloc_limit_get();
    alloc_limit_set((size_t)64 << 20); /* as fuzz_pipeline runs */
    FpTally t = { 0 };
    int seeds = fp_dir(&t, "tests/fuzz/corpus/pipeline", true);
    alloc_limit_set(old);
    T_CHECK(seeds >= 5);
    T_CHECK(t.runs > 10 * seeds);
    T_CHECK(t.ok > t.runs / 4); /* most inputs get past vol_check and the options */
    T_STREQ(t.first, "");
    T_EQ(t.bad, 0);
}

static void
kept_inputs_run_clean(void)
{
    size_t old = alloc_limit_get();
    alloc_limit_set((size_t)64 << 20);
    FpTally t = { 0 };
    int n = fp_dir(&t, "tests/data/fuzzcrash/pipeline", false);
    alloc_limit_set(old);
    if (n == 0) {
        t_skip("tests/data/fuzzcrash/pipeline holds no input");
        return;
    }
    T_STREQ(t.first, "");
    T_EQ(t.bad, 0);
}

/* What fuzz_pipeline found in compare: a constant ROI of 1e20 made the
 * automatic range lo = hi (0.5 is lost at that size), the bin (0 * inf)
 * NaN and its index LONG_MIN (a write far before the counts). */
static void
hist_constant_huge_value(void)
{
    Err e = { 0 };
    Img *im = img_new(3, 2, 1, &e);
    T_CHECK(im != NULL);
    if (!im) {
        return;
    }
    for (int i = 0; i < 6; i++) {
        im->data[i] = 1e20f;
    }
    Hist h;
    T_EQ(hist_img(&h, im, NULL, 1, NAN, NAN, &e), ERR_OK);
    T_CHECK(h.hi > h.lo);
    T_EQ(h.n_in, 6);
    T_EQ(h.count[0], 6);
    hist_free(&h);
    T_EQ(hist_img(&h, im, NULL, 4, NAN, NAN, &e), ERR_OK);
    T_EQ(h.n_in, 6);
    hist_free(&h);
    img_free(im);
}

/* What fuzz_pipeline found in slice: a float64 volume spanning -1e308 ..
 * 1e308 made the percentile span b - a infinite, the bin inf * 0 = NaN and
 * the window NaN. */
static void
pctl_span_near_dbl_max(void)
{
    Err e = { 0 };
    Vol *v = vol_new(VOL_F64, (size_t[3]){ 4, 1, 1 }, "t", &e);
    T_CHECK(v != NULL);
    if (!v) {
        return;
    }
    double *d = v->data;
    d[0] = -1e308, d[1] = 1e308, d[2] = 0, d[3] = 1.7e308;
    double lo, hi;
    T_EQ(pctl_vol(v, 0, 100, &lo, &hi, &e), ERR_OK);
    T_CHECK(isfinite(lo) && isfinite(hi));
    T_NEAR(lo, -1e308, 1e305);
    T_NEAR(hi, 1.7e308, 1e305);
    vol_unref(v);
}

void t_fuzzpipe(void);

void
t_fuzzpipe(void)
{
    T_RUN(seeds_run_clean);
    T_RUN(kept_inputs_run_clean);
    T_RUN(hist_constant_huge_value);
    T_RUN(pctl_span_near_dbl_max);
}
