/* filt.c - the 2-D filters of filt.h: separable Gaussian and box, Sobel,
 * Laplacian; AVX2 inner loops with a plain C twin, row bands on par_for. */
#include "filt.h"

#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/par.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FILT_X86 1
#include <immintrin.h>
#define FILT_AVX2 __attribute__((target("avx2")))
#endif

static atomic_int filt_simd_on = 1;

int
filt_simd_set(int on)
{
    return atomic_exchange(&filt_simd_on, on ? 1 : 0);
}

int
filt_simd_active(void)
{
#ifdef FILT_X86
    return atomic_load(&filt_simd_on) && __builtin_cpu_supports("avx2");
#else
    return 0;
#endif
}

const char *
filt_sobel_name(FiltSobel s)
{
    static const char *const names[FILT_SOBEL_COUNT] = { "mag", "x", "y" };
    return (unsigned)s < FILT_SOBEL_COUNT ? names[s] : "?";
}

FiltSobel
filt_sobel_from_name(const char *s)
{
    for (int k = 0; k < FILT_SOBEL_COUNT; k++) {
        if (s && strcmp(s, filt_sobel_name((FiltSobel)k)) == 0) {
            return (FiltSobel)k;
        }
    }
    return FILT_SOBEL_COUNT;
}

/* ---- shared plumbing ------------------------------------------------------ */

static int
filt_check(const Img *in, const char *op, Err *e)
{
    if (in->nc != 1) {
        return err_set(e, ERR_UNSUPPORTED, "%s: the image has %d channels; filters take grey "
                       "images (one channel)", op, in->nc);
    }
    return ERR_OK;
}

/* A new grey image with in's size, spacing, position and edge letters.  The
 * samples are left uninitialised (every filter writes all of them): zeroing
 * a 512x512 image first costs as much as a Laplacian. */
static Img *
filt_new_like(const Img *in, Err *e)
{
    Img *o = alloc_array(1, sizeof *o, "image header", e);
    if (!o) {
        return NULL;
    }
    *o = *in;
    o->nc = 1;
    o->data = alloc_array((size_t)in->w * (size_t)in->h, sizeof(float), "image", e);
    if (!o->data) {
        alloc_free(o);
        return NULL;
    }
    return o;
}

typedef int (*FiltRows)(void *ctx, int y0, int y1, Err *e);

typedef struct FiltBands {
    FiltRows fn;
    void *ctx;
    int rc[FILT_THREADS_MAX];
    Err err[FILT_THREADS_MAX];
} FiltBands;

static void
filt_band(void *p, int y0, int y1, int t)
{
    FiltBands *b = p;
    err_clear(&b->err[t]);
    b->rc[t] = b->fn(b->ctx, y0, y1, &b->err[t]);
}

/* Runs fn over rows [0, h) split into bands, one per thread (par_for); the
 * first failing band's error is reported.  Small images stay on one thread. */
static int
filt_run(FiltRows fn, void *ctx, int w, int h, int threads, Err *e)
{
    int n = par_threads(threads, FILT_THREADS_MAX);
    long px = (long)w * h;
    if (n > h / 8) {
        n = h / 8;
    }
    if (px < FILT_PAR_PIXELS || n <= 1) {
        return fn(ctx, 0, h, e);
    }
    FiltBands b;
    b.fn = fn;
    b.ctx = ctx;
    par_for(n, h, filt_band, &b);
    for (int t = 0; t < n; t++) {
        if (b.rc[t]) {
            if (e) {
                *e = b.err[t];
            }
            return b.rc[t];
        }
    }
    return ERR_OK;
}

/* ---- separable symmetric convolution (Gaussian, box) ---------------------- */

/* out[x] = w[0]*p[x] + sum_k w[k]*(p[x-k] + p[x+k]); p has r valid samples
 * before p[0] and after p[n-1]. */
static void
filt_sym_row_c(float *out, const float *p, int n, const float *w, int r)
{
    for (int x = 0; x < n; x++) {
        float acc = w[0] * p[x];
        for (int k = 1; k <= r; k++) {
            acc = acc + w[k] * (p[x - k] + p[x + k]);
        }
        out[x] = acc;
    }
}

/* out[x] = w[0]*c[x] + sum_k w[k]*(up[k][x] + dn[k][x]) for rows k = 1..r. */
static void
filt_sym_col_c(float *out, const float *const *up, const float *const *dn, int n,
               const float *w, int r)
{
    for (int x = 0; x < n; x++) {
        float acc = w[0] * up[0][x];
        for (int k = 1; k <= r; k++) {
            acc = acc + w[k] * (up[k][x] + dn[k][x]);
        }
        out[x] = acc;
    }
}

#ifdef FILT_X86
/* The same float operations in the same order, 8 and 32 lanes at a time. */
FILT_AVX2 static void
filt_sym_row_avx2(float *out, const float *p, int n, const float *w, int r)
{
    int x = 0;
    __m256 w0 = _mm256_set1_ps(w[0]);
    for (; x + 32 <= n; x += 32) {
        __m256 a0 = _mm256_mul_ps(w0, _mm256_loadu_ps(p + x));
        __m256 a1 = _mm256_mul_ps(w0, _mm256_loadu_ps(p + x + 8));
        __m256 a2 = _mm256_mul_ps(w0, _mm256_loadu_ps(p + x + 16));
        __m256 a3 = _mm256_mul_ps(w0, _mm256_loadu_ps(p + x + 24));
        for (int k = 1; k <= r; k++) {
            __m256 wk = _mm256_set1_ps(w[k]);
            const float *l = p + x - k, *h = p + x + k;
            a0 = _mm256_add_ps(a0, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l),
                                                                   _mm256_loadu_ps(h))));
            a1 = _mm256_add_ps(a1, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l + 8),
                                                                   _mm256_loadu_ps(h + 8))));
            a2 = _mm256_add_ps(a2, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l + 16),
                                                                   _mm256_loadu_ps(h + 16))));
            a3 = _mm256_add_ps(a3, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l + 24),
                                                                   _mm256_loadu_ps(h + 24))));
        }
        _mm256_storeu_ps(out + x, a0);
        _mm256_storeu_ps(out + x + 8, a1);
        _mm256_storeu_ps(out + x + 16, a2);
        _mm256_storeu_ps(out + x + 24, a3);
    }
    for (; x + 8 <= n; x += 8) {
        __m256 a0 = _mm256_mul_ps(w0, _mm256_loadu_ps(p + x));
        for (int k = 1; k <= r; k++) {
            __m256 s = _mm256_add_ps(_mm256_loadu_ps(p + x - k), _mm256_loadu_ps(p + x + k));
            a0 = _mm256_add_ps(a0, _mm256_mul_ps(_mm256_set1_ps(w[k]), s));
        }
        _mm256_storeu_ps(out + x, a0);
    }
    /* gcc 12 leaves out vzeroupper before a tail call: a dirty upper state
     * slows every later SSE instruction of the process (zoom by 4x) */
    _mm256_zeroupper();
    filt_sym_row_c(out + x, p + x, n - x, w, r);
}

FILT_AVX2 static void
filt_sym_col_avx2(float *out, const float *const *up, const float *const *dn, int n,
                  const float *w, int r)
{
    int x = 0;
    __m256 w0 = _mm256_set1_ps(w[0]);
    for (; x + 32 <= n; x += 32) {
        const float *c = up[0] + x;
        __m256 a0 = _mm256_mul_ps(w0, _mm256_loadu_ps(c));
        __m256 a1 = _mm256_mul_ps(w0, _mm256_loadu_ps(c + 8));
        __m256 a2 = _mm256_mul_ps(w0, _mm256_loadu_ps(c + 16));
        __m256 a3 = _mm256_mul_ps(w0, _mm256_loadu_ps(c + 24));
        for (int k = 1; k <= r; k++) {
            __m256 wk = _mm256_set1_ps(w[k]);
            const float *l = up[k] + x, *h = dn[k] + x;
            a0 = _mm256_add_ps(a0, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l),
                                                                   _mm256_loadu_ps(h))));
            a1 = _mm256_add_ps(a1, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l + 8),
                                                                   _mm256_loadu_ps(h + 8))));
            a2 = _mm256_add_ps(a2, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l + 16),
                                                                   _mm256_loadu_ps(h + 16))));
            a3 = _mm256_add_ps(a3, _mm256_mul_ps(wk, _mm256_add_ps(_mm256_loadu_ps(l + 24),
                                                                   _mm256_loadu_ps(h + 24))));
        }
        _mm256_storeu_ps(out + x, a0);
        _mm256_storeu_ps(out + x + 8, a1);
        _mm256_storeu_ps(out + x + 16, a2);
        _mm256_storeu_ps(out + x + 24, a3);
    }
    for (; x < n; x++) {
        float acc = w[0] * up[0][x];
        for (int k = 1; k <= r; k++) {
            acc = acc + w[k] * (up[k][x] + dn[k][x]);
        }
        out[x] = acc;
    }
}
#endif

typedef struct FiltSym {
    const Img *in;
    Img *out;
    const float *w;     /* w[0..rmax] */
    int rh, rv;         /* radius used along x and y (<= the image side) */
    float tail_h, tail_v; /* kernel mass beyond rh / rv on one side */
    bool simd;
} FiltSym;

static void
filt_sym_hrow(const FiltSym *s, float *dst, const float *src, float *pad)
{
    int w = s->in->w, r = s->rh;
    for (int k = 0; k < r; k++) {
        pad[k] = src[0];
        pad[r + w + k] = src[w - 1];
    }
    memcpy(pad + r, src, (size_t)w * sizeof *src);
#ifdef FILT_X86
    if (s->simd) {
        filt_sym_row_avx2(dst, pad + r, w, s->w, r);
    } else
#endif
    {
        filt_sym_row_c(dst, pad + r, w, s->w, r);
    }
    if (s->tail_h != 0) {
        /* beyond the image width every tap reads the edge pixel */
        float edge = src[0] + src[w - 1];
        for (int x = 0; x < w; x++) {
            dst[x] = dst[x] + s->tail_h * edge;
        }
    }
}

static int
filt_sym_rows(void *ctx, int y0, int y1, Err *e)
{
    const FiltSym *s = ctx;
    int w = s->in->w, h = s->in->h, rv = s->rv;
    int nslots = 2 * rv + 1 < h ? 2 * rv + 1 : h;
    size_t npad = (size_t)w + 2 * (size_t)s->rh;
    float *buf = alloc_array(npad + (size_t)nslots * (size_t)w, sizeof(float),
                             "filter row buffers", e);
    const float **up = alloc_array(2 * ((size_t)rv + 1), sizeof *up, "filter row pointers", e);
    if (!buf || !up) {
        alloc_free(buf);
        alloc_free((void *)up);
        return ERR_NOMEM;
    }
    const float **dn = up + rv + 1;
    float *pad = buf, *ring = buf + npad;
    int next = y0 - rv < 0 ? 0 : y0 - rv;
    for (int y = y0; y < y1; y++) {
        int last = y + rv < h ? y + rv : h - 1;
        for (; next <= last; next++) {
            filt_sym_hrow(s, ring + (size_t)(next % nslots) * (size_t)w,
                          s->in->data + (size_t)next * (size_t)w, pad);
        }
        for (int k = 0; k <= rv; k++) {
            int a = y - k < 0 ? 0 : y - k, b = y + k >= h ? h - 1 : y + k;
            up[k] = ring + (size_t)(a % nslots) * (size_t)w;
            dn[k] = ring + (size_t)(b % nslots) * (size_t)w;
        }
        float *o = s->out->data + (size_t)y * (size_t)w;
#ifdef FILT_X86
        if (s->simd) {
            filt_sym_col_avx2(o, up, dn, w, s->w, rv);
        } else
#endif
        {
            filt_sym_col_c(o, up, dn, w, s->w, rv);
        }
        if (s->tail_v != 0) {
            /* rv == h here, so rows 0 and h-1 are in the ring */
            const float *f = ring, *l = ring + (size_t)((h - 1) % nslots) * (size_t)w;
            for (int x = 0; x < w; x++) {
                o[x] = o[x] + s->tail_v * (f[x] + l[x]);
            }
        }
    }
    alloc_free(buf);
    alloc_free((void *)up);
    return ERR_OK;
}

/* Convolves with the symmetric kernel wd[0..r] (normalised over the full
 * radius r; only wd[0..rmax] are given, rmax = min(r, max(w, h)), and
 * beyond is the one-sided mass beyond rmax). */
static int
filt_sym(Img **out, const Img *in, const double *wd, int r, int rmax, double beyond,
         int threads, Err *e)
{
    *out = NULL;
    Img *o = filt_new_like(in, e);
    float *wf = alloc_array((size_t)rmax + 1, sizeof *wf, "filter kernel", e);
    if (!o || !wf) {
        img_free(o);
        alloc_free(wf);
        return ERR_NOMEM;
    }
    for (int k = 0; k <= rmax; k++) {
        wf[k] = (float)wd[k];
    }
    FiltSym s = { in, o, wf, r < in->w ? r : in->w, r < in->h ? r : in->h, 0, 0,
                  filt_simd_active() != 0 };
    double th = beyond, tv = beyond;
    for (int k = s.rh + 1; k <= rmax; k++) {
        th += wd[k];
    }
    for (int k = s.rv + 1; k <= rmax; k++) {
        tv += wd[k];
    }
    s.tail_h = (float)th;
    s.tail_v = (float)tv;
    int rc = filt_run(filt_sym_rows, &s, in->w, in->h, threads, e);
    alloc_free(wf);
    if (rc) {
        img_free(o);
        return rc;
    }
    *out = o;
    return ERR_OK;
}

int
filt_gauss_kernel(double *w, int cap, double sigma, double trunc)
{
    if (!(sigma > 0) || sigma > FILT_SIGMA_MAX || !(trunc > 0) || trunc > 64) {
        return -1;
    }
    double rr = ceil(trunc * sigma);
    int r = (int)rr;
    if (r + 1 > cap) {
        return -1;
    }
    double sum = 0;
    for (int k = 0; k <= r; k++) {
        w[k] = exp(-0.5 * (k / sigma) * (k / sigma));
        sum += k ? 2 * w[k] : w[k];
    }
    for (int k = 0; k <= r; k++) {
        w[k] /= sum;
    }
    return r;
}

int
filt_gauss_trunc(Img **out, const Img *in, double sigma, double trunc, int threads, Err *e)
{
    *out = NULL;
    if (filt_check(in, "gaussian", e)) {
        return ERR_UNSUPPORTED;
    }
    if (!(sigma >= 0) || sigma > FILT_SIGMA_MAX) {
        return err_set(e, ERR_RANGE, "gaussian: sigma %g is out of range (0 .. %g pixels)",
                       sigma, FILT_SIGMA_MAX);
    }
    if (!(trunc > 0) || trunc > 64) {
        return err_set(e, ERR_RANGE, "gaussian: truncation %g is out of range (0 .. 64 "
                       "sigma)", trunc);
    }
    if (sigma == 0) {
        *out = img_dup(in, e);
        return *out ? ERR_OK : ERR_NOMEM;
    }
    int r = (int)ceil(trunc * sigma);
    int side = in->w > in->h ? in->w : in->h;
    int rmax = r < side ? r : side;
    /* only the taps that can reach inside the image are stored; the rest
     * is summed into the edge weights */
    double *wd = alloc_array((size_t)rmax + 1, sizeof *wd, "gaussian kernel", e);
    if (!wd) {
        return ERR_NOMEM;
    }
    double sum = 0, beyond = 0;
    for (int k = 0; k <= r; k++) {
        double v = exp(-0.5 * (k / sigma) * (k / sigma));
        sum += k ? 2 * v : v;
        if (k <= rmax) {
            wd[k] = v;
        } else {
            beyond += v;
        }
    }
    for (int k = 0; k <= rmax; k++) {
        wd[k] /= sum;
    }
    int rc = filt_sym(out, in, wd, r, rmax, beyond / sum, threads, e);
    alloc_free(wd);
    return rc;
}

int
filt_gauss(Img **out, const Img *in, double sigma, int threads, Err *e)
{
    return filt_gauss_trunc(out, in, sigma, FILT_GAUSS_TRUNC, threads, e);
}

int
filt_lowpass(Img **out, const Img *in, int size, int threads, Err *e)
{
    *out = NULL;
    if (filt_check(in, "lowpass", e)) {
        return ERR_UNSUPPORTED;
    }
    if (size < 1 || size > FILT_SIZE_MAX || size % 2 == 0) {
        return err_set(e, ERR_RANGE, "lowpass: size %d must be odd, 1 .. %d", size,
                       FILT_SIZE_MAX);
    }
    int r = size / 2, side = in->w > in->h ? in->w : in->h;
    int rmax = r < side ? r : side;
    double wd[FILT_SIZE_MAX / 2 + 1];
    for (int k = 0; k <= rmax; k++) {
        wd[k] = 1.0 / size;
    }
    return filt_sym(out, in, wd, r, rmax, (double)(r - rmax) / size, threads, e);
}

/* out = a + k * (a - b), pixel by pixel (both paths: plain C is vectorised
 * well enough here, and the order of operations is fixed). */
static void
filt_sharpen(Img *dst, const Img *a, const Img *b, float k)
{
    size_t n = (size_t)a->w * (size_t)a->h;
    for (size_t i = 0; i < n; i++) {
        float x = a->data[i];
        dst->data[i] = x + k * (x - b->data[i]);
    }
}

int
filt_invgauss(Img **out, const Img *in, double sigma, double amount, int threads, Err *e)
{
    *out = NULL;
    if (!isfinite(amount)) {
        return err_set(e, ERR_RANGE, "invgauss: amount %g is not a finite number", amount);
    }
    Img *g;
    int rc = filt_gauss(&g, in, sigma, threads, e);
    if (rc) {
        return rc;
    }
    filt_sharpen(g, in, g, (float)amount);
    *out = g;
    return ERR_OK;
}

int
filt_highpass(Img **out, const Img *in, int size, int threads, Err *e)
{
    *out = NULL;
    Img *g;
    int rc = filt_lowpass(&g, in, size, threads, e);
    if (rc) {
        return rc;
    }
    size_t n = (size_t)in->w * (size_t)in->h;
    for (size_t i = 0; i < n; i++) {
        g->data[i] = in->data[i] - g->data[i];
    }
    *out = g;
    return ERR_OK;
}

/* ---- 3x3 stencils (Sobel, Laplacian) ------------------------------------- */

typedef struct FiltSten {
    const Img *in;
    Img *out;
    int kind;   /* 0..2: FiltSobel; 4, 8: Laplacian */
    bool simd;
} FiltSten;

/* One output pixel in plain C; l, c, r are the clamped column indices. */
static inline float
filt_sten_px(int kind, const float *u, const float *m, const float *d, int l, int c, int r)
{
    if (kind == 4) {
        return ((u[c] + d[c]) + (m[l] + m[r])) - 4.0f * m[c];
    }
    if (kind == 8) {
        return ((((u[l] + u[c]) + u[r]) + ((d[l] + d[c]) + d[r])) + (m[l] + m[r]))
               - 8.0f * m[c];
    }
    float gx = ((u[r] - u[l]) + 2.0f * (m[r] - m[l])) + (d[r] - d[l]);
    float gy = ((d[l] - u[l]) + 2.0f * (d[c] - u[c])) + (d[r] - u[r]);
    if (kind == FILT_SOBEL_X) {
        return gx;
    }
    if (kind == FILT_SOBEL_Y) {
        return gy;
    }
    return sqrtf(gx * gx + gy * gy);
}

#ifdef FILT_X86
/* Interior columns [1, w-2] of one row, 8 at a time; returns the first
 * column not done. */
FILT_AVX2 static int
filt_sten_avx2(float *o, int kind, const float *u, const float *m, const float *d, int w)
{
    int x = 1;
    __m256 two = _mm256_set1_ps(2.0f), four = _mm256_set1_ps(4.0f);
    __m256 eight = _mm256_set1_ps(8.0f);
    for (; x + 8 <= w - 1; x += 8) {
        __m256 ul = _mm256_loadu_ps(u + x - 1), uc = _mm256_loadu_ps(u + x);
        __m256 ur = _mm256_loadu_ps(u + x + 1), ml = _mm256_loadu_ps(m + x - 1);
        __m256 mc = _mm256_loadu_ps(m + x), mr = _mm256_loadu_ps(m + x + 1);
        __m256 dl = _mm256_loadu_ps(d + x - 1), dc = _mm256_loadu_ps(d + x);
        __m256 dr = _mm256_loadu_ps(d + x + 1), v;
        if (kind == 4) {
            v = _mm256_sub_ps(_mm256_add_ps(_mm256_add_ps(uc, dc), _mm256_add_ps(ml, mr)),
                              _mm256_mul_ps(four, mc));
        } else if (kind == 8) {
            __m256 su = _mm256_add_ps(_mm256_add_ps(ul, uc), ur);
            __m256 sd = _mm256_add_ps(_mm256_add_ps(dl, dc), dr);
            v = _mm256_sub_ps(_mm256_add_ps(_mm256_add_ps(su, sd), _mm256_add_ps(ml, mr)),
                              _mm256_mul_ps(eight, mc));
        } else {
            __m256 gx = _mm256_add_ps(_mm256_add_ps(_mm256_sub_ps(ur, ul),
                                                    _mm256_mul_ps(two, _mm256_sub_ps(mr, ml))),
                                      _mm256_sub_ps(dr, dl));
            __m256 gy = _mm256_add_ps(_mm256_add_ps(_mm256_sub_ps(dl, ul),
                                                    _mm256_mul_ps(two, _mm256_sub_ps(dc, uc))),
                                      _mm256_sub_ps(dr, ur));
            if (kind == FILT_SOBEL_X) {
                v = gx;
            } else if (kind == FILT_SOBEL_Y) {
                v = gy;
            } else {
                v = _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(gx, gx), _mm256_mul_ps(gy, gy)));
            }
        }
        _mm256_storeu_ps(o + x, v);
    }
    return x;
}
#endif

static int
filt_sten_rows(void *ctx, int y0, int y1, Err *e)
{
    const FiltSten *s = ctx;
    int w = s->in->w, h = s->in->h;
    for (int y = y0; y < y1; y++) {
        const float *u = s->in->data + (size_t)(y > 0 ? y - 1 : 0) * (size_t)w;
        const float *m = s->in->data + (size_t)y * (size_t)w;
        const float *d = s->in->data + (size_t)(y + 1 < h ? y + 1 : h - 1) * (size_t)w;
        float *o = s->out->data + (size_t)y * (size_t)w;
        int x = 1;
#ifdef FILT_X86
        if (s->simd && w > 9) {
            x = filt_sten_avx2(o, s->kind, u, m, d, w);
        }
#endif
        for (; x < w - 1; x++) {
            o[x] = filt_sten_px(s->kind, u, m, d, x - 1, x, x + 1);
        }
        o[0] = filt_sten_px(s->kind, u, m, d, 0, 0, w > 1 ? 1 : 0);
        if (w > 1) {
            o[w - 1] = filt_sten_px(s->kind, u, m, d, w - 2, w - 1, w - 1);
        }
    }
    return ERR_OK;
}

static int
filt_sten(Img **out, const Img *in, int kind, const char *op, int threads, Err *e)
{
    *out = NULL;
    if (filt_check(in, op, e)) {
        return ERR_UNSUPPORTED;
    }
    Img *o = filt_new_like(in, e);
    if (!o) {
        return ERR_NOMEM;
    }
    FiltSten s = { in, o, kind, filt_simd_active() != 0 };
    int rc = filt_run(filt_sten_rows, &s, in->w, in->h, threads, e);
    if (rc) {
        img_free(o);
        return rc;
    }
    *out = o;
    return ERR_OK;
}

int
filt_sobel(Img **out, const Img *in, FiltSobel which, int threads, Err *e)
{
    if ((unsigned)which >= FILT_SOBEL_COUNT) {
        *out = NULL;
        return err_set(e, ERR_RANGE, "sobel: component %d is not magnitude, x or y",
                       (int)which);
    }
    return filt_sten(out, in, (int)which, "sobel", threads, e);
}

int
filt_laplace(Img **out, const Img *in, int neighbours, int threads, Err *e)
{
    if (neighbours != 4 && neighbours != 8) {
        *out = NULL;
        return err_set(e, ERR_RANGE, "laplacian: %d neighbours; the stencils have 4 or 8",
                       neighbours);
    }
    return filt_sten(out, in, neighbours, "laplacian", threads, e);
}
