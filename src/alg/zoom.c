#include "zoom.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

#include "../core/alloc.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ZOOM_X86 1
#include <immintrin.h>
#define ZOOM_AVX2 __attribute__((target("avx2")))
#endif

/* The plan of one zoom: per output column the two source columns and the
 * weight of the right one, computed once (in double, as the mapping is
 * defined) instead of per pixel.  Rows are interpolated horizontally once
 * per source row into a two-row ring, then each output row is one blend of
 * two ring rows: the same float operations in the C and AVX2 paths, so the
 * two are bit-identical. */
typedef struct ZoomPlan {
    const Img *in;
    int w, nc;
    int *x0, *x1;       /* clamped source columns of each output column */
    float *tx;          /* weight of x1 */
    bool perm;          /* every 8 neighbouring outputs span <= 8 source columns */
    bool simd;
} ZoomPlan;

/* dst[x] = a + (b - a) * tx over the output columns [x, w) of one source row. */
static void
zoom_hrow_c(const ZoomPlan *p, float *restrict dst, const float *restrict src, int x)
{
    int nc = p->nc;
    if (nc == 1) {
        for (; x < p->w; x++) {
            float a = src[p->x0[x]], b = src[p->x1[x]];
            dst[x] = a + (b - a) * p->tx[x];
        }
        return;
    }
    for (; x < p->w; x++) {
        const float *pa = src + (size_t)p->x0[x] * (size_t)nc;
        const float *pb = src + (size_t)p->x1[x] * (size_t)nc;
        float t = p->tx[x];
        for (int c = 0; c < nc; c++) {
            /* 0 * NaN is NaN, so a NaN neighbour spreads as intended */
            dst[(size_t)x * (size_t)nc + (size_t)c] = pa[c] + (pb[c] - pa[c]) * t;
        }
    }
}

/* dst[i] = top + (bot - top) * ty over [i, n). */
static void
zoom_vrow_c(float *restrict dst, const float *top, const float *bot, float ty, size_t i,
            size_t n)
{
    for (; i < n; i++) {
        dst[i] = top[i] + (bot[i] - top[i]) * ty;
    }
}

#ifdef ZOOM_X86
/* One grey source row, 8 output columns at a time; returns the first column
 * not done (the C loop finishes the row).  Upscaling: the 8 outputs' left
 * columns lie in one 8-float window, so two loads and two lane permutations
 * replace the gathers; x1 = x0 + 1 wherever this loop runs, since it stops
 * before a load would pass the row's last sample. */
ZOOM_AVX2 static int
zoom_hrow_avx2(const ZoomPlan *p, float *dst, const float *src)
{
    int x = 0, w = p->w, in_w = p->in->w;
    if (p->perm) {
        for (; x + 8 <= w && p->x0[x] + 9 <= in_w; x += 8) {
            int base = p->x0[x];
            __m256i rel = _mm256_sub_epi32(_mm256_loadu_si256((const __m256i *)(p->x0 + x)),
                                           _mm256_set1_epi32(base));
            __m256 a = _mm256_permutevar8x32_ps(_mm256_loadu_ps(src + base), rel);
            __m256 b = _mm256_permutevar8x32_ps(_mm256_loadu_ps(src + base + 1), rel);
            __m256 t = _mm256_loadu_ps(p->tx + x);
            _mm256_storeu_ps(dst + x, _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), t)));
        }
        return x;
    }
    for (; x + 8 <= w; x += 8) {
        __m256i i0 = _mm256_loadu_si256((const __m256i *)(p->x0 + x));
        __m256i i1 = _mm256_loadu_si256((const __m256i *)(p->x1 + x));
        __m256 a = _mm256_i32gather_ps(src, i0, 4), b = _mm256_i32gather_ps(src, i1, 4);
        __m256 t = _mm256_loadu_ps(p->tx + x);
        _mm256_storeu_ps(dst + x, _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), t)));
    }
    return x;
}

ZOOM_AVX2 static size_t
zoom_vrow_avx2(float *dst, const float *top, const float *bot, float ty, size_t n)
{
    __m256 t = _mm256_set1_ps(ty);
    size_t i = 0;
    for (; i + 16 <= n; i += 16) {
        __m256 a0 = _mm256_loadu_ps(top + i), b0 = _mm256_loadu_ps(bot + i);
        __m256 a1 = _mm256_loadu_ps(top + i + 8), b1 = _mm256_loadu_ps(bot + i + 8);
        _mm256_storeu_ps(dst + i, _mm256_add_ps(a0, _mm256_mul_ps(_mm256_sub_ps(b0, a0), t)));
        _mm256_storeu_ps(dst + i + 8,
                         _mm256_add_ps(a1, _mm256_mul_ps(_mm256_sub_ps(b1, a1), t)));
    }
    return i;
}
#endif

static void
zoom_hrow(const ZoomPlan *p, float *dst, int sy)
{
    const float *src = p->in->data + (size_t)sy * (size_t)p->in->w * (size_t)p->nc;
    int x = 0;
#ifdef ZOOM_X86
    if (p->simd && p->nc == 1) {
        x = zoom_hrow_avx2(p, dst, src);
    }
#endif
    zoom_hrow_c(p, dst, src, x);
}

static void
zoom_vrow(const ZoomPlan *p, float *dst, const float *top, const float *bot, float ty)
{
    size_t n = (size_t)p->w * (size_t)p->nc, i = 0;
#ifdef ZOOM_X86
    if (p->simd) {
        i = zoom_vrow_avx2(dst, top, bot, ty, n);
    }
#endif
    zoom_vrow_c(dst, top, bot, ty, i, n);
}

static bool
zoom_simd(void)
{
#ifdef ZOOM_X86
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

int
zoom_bilinear(Img **out, const Img *in, int w, int h, Err *e)
{
    *out = NULL;
    Img *o = img_new_uninit(w, h, in->nc, e);
    if (!o) {
        return ERR_NOMEM;
    }
    int nc = in->nc;
    size_t rowf = (size_t)w * (size_t)nc;
    /* x0, x1, tx, then the two ring rows; ints and floats are both 4 bytes */
    float *buf = alloc_array(3 * (size_t)w + 2 * rowf, sizeof(float), "zoom rows", e);
    if (!buf) {
        img_free(o);
        return ERR_NOMEM;
    }
    ZoomPlan p = { in, w, nc, (int *)(void *)buf, (int *)(void *)(buf + w), buf + 2 * (size_t)w,
                   true, zoom_simd() };
    /* Centre-aligned mapping: output pixel centre (x + 0.5) sits at input
     * coordinate (x + 0.5) * in_w / w - 0.5. */
    double fx = (double)in->w / w, fy = (double)in->h / h;
    for (int x = 0; x < w; x++) {
        double sx = (x + 0.5) * fx - 0.5;
        sx = sx < 0 ? 0 : (sx > in->w - 1 ? in->w - 1 : sx);
        int x0 = (int)sx;
        p.x0[x] = x0;
        p.x1[x] = x0 + 1 < in->w ? x0 + 1 : x0;
        p.tx[x] = (float)(sx - x0);
        if (x >= 7 && p.x0[x] - p.x0[x - 7] > 7) {
            p.perm = false;
        }
    }
    /* ring[k] holds source row tag[k] interpolated along x */
    float *ring[2] = { buf + 3 * (size_t)w, buf + 3 * (size_t)w + rowf };
    int tag[2] = { -1, -1 };
    for (int y = 0; y < h; y++) {
        double sy = (y + 0.5) * fy - 0.5;
        sy = sy < 0 ? 0 : (sy > in->h - 1 ? in->h - 1 : sy);
        int y0 = (int)sy, y1 = y0 + 1 < in->h ? y0 + 1 : y0;
        float ty = (float)(sy - y0);
        if (tag[0] != y0 && (tag[1] == y0 || tag[0] == y1)) {
            float *r = ring[0];
            int t = tag[0];
            ring[0] = ring[1];
            tag[0] = tag[1];
            ring[1] = r;
            tag[1] = t;
        }
        if (tag[0] != y0) {
            zoom_hrow(&p, ring[0], y0);
            tag[0] = y0;
        }
        const float *bot = ring[0];
        if (y1 != y0) {
            if (tag[1] != y1) {
                zoom_hrow(&p, ring[1], y1);
                tag[1] = y1;
            }
            bot = ring[1];
        }
        zoom_vrow(&p, o->data + (size_t)y * rowf, ring[0], bot, ty);
    }
    alloc_free(buf);
    o->spacing[0] = in->spacing[0] * fx;
    o->spacing[1] = in->spacing[1] * fy;
    o->has_pos = in->has_pos;
    for (int i = 0; i < 3; i++) {
        o->ux[i] = in->ux[i] * fx;
        o->uy[i] = in->uy[i] * fy;
        /* position of output pixel (0,0)'s centre */
        o->org[i] = in->org[i] + in->ux[i] * (0.5 * fx - 0.5) + in->uy[i] * (0.5 * fy - 0.5);
    }
    for (int k = 0; k < IMG_EDGE_COUNT; k++) {
        for (int c = 0; c < 4; c++) {
            o->edge[k][c] = in->edge[k][c];
        }
    }
    *out = o;
    return ERR_OK;
}

int
zoom_square_pixels(Img **out, const Img *in, Err *e)
{
    double sx = in->spacing[0], sy = in->spacing[1];
    if (!(sx > 0) || !(sy > 0) || fabs(sx - sy) <= 0.005 * (sx < sy ? sx : sy)) {
        *out = img_dup(in, e);
        return *out ? ERR_OK : ERR_NOMEM;
    }
    double s = sx < sy ? sx : sy;
    long w = lround(in->w * sx / s), h = lround(in->h * sy / s);
    if (w > IMG_DIM_MAX || h > IMG_DIM_MAX) {
        return err_set(e, ERR_RANGE, "square-pixel image would be %ldx%ld pixels", w, h);
    }
    return zoom_bilinear(out, in, (int)(w < 1 ? 1 : w), (int)(h < 1 ? 1 : h), e);
}
