#include "histeq.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../core/alloc.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HISTEQ_X86 1
#include <immintrin.h>
#define HISTEQ_AVX2 __attribute__((target("avx2")))
#endif

/* two sub-histograms, each with a spare last slot for pixels not counted */
enum { HISTEQ_SUB = 2, HISTEQ_STRIDE = HISTEQ_BINS + 1 };

typedef struct HisteqMap {
    const float *src;
    float *dst;
    size_t n;
    float lo, hi, scale;
    uint32_t *cnt;      /* HISTEQ_SUB sub-histograms, summed afterwards */
    float *lut;
} HisteqMap;

/* The bin of v (which lies in [lo, hi]); the same float operations in both
 * passes and both code paths. */
static inline int
histeq_bin(const HisteqMap *m, float v, float *t)
{
    *t = (v - m->lo) * m->scale;
    int b = (int)*t;
    return b < HISTEQ_BINS ? b : HISTEQ_BINS - 1;
}

static inline float
histeq_value(const HisteqMap *m, float v)
{
    float t;
    int b = histeq_bin(m, v, &t);
    float r = m->lut[2 * b] + m->lut[2 * b + 1] * (t - (float)b);
    /* rounding must not push a value past the ends */
    return r < m->lo ? m->lo : (r > m->hi ? m->hi : r);
}

static void
histeq_count_c(const HisteqMap *m, size_t i0)
{
    for (size_t i = i0; i < m->n; i++) {
        float v = m->src[i], t;
        if (v >= m->lo && v <= m->hi) {
            m->cnt[(i & 1) * HISTEQ_STRIDE + histeq_bin(m, v, &t)]++;
        }
    }
}

static void
histeq_apply_c(const HisteqMap *m, size_t i0)
{
    for (size_t i = i0; i < m->n; i++) {
        float v = m->src[i];
        m->dst[i] = v >= m->lo && v <= m->hi ? histeq_value(m, v) : v;
    }
}

#ifdef HISTEQ_X86
/* Bins of 8 pixels at once; pixels outside [lo, hi] (and NaN) get the
 * spare slot HISTEQ_BINS, which is never read.  Runs of 8 pixels in one bin
 * (air, background) are counted in a register: incrementing the same counter
 * over and over waits on its store each time (3x slower on a CT slice). */
HISTEQ_AVX2 static void
histeq_count_avx2(const HisteqMap *m)
{
    __m256 lo = _mm256_set1_ps(m->lo), hi = _mm256_set1_ps(m->hi);
    __m256 sc = _mm256_set1_ps(m->scale);
    __m256i last = _mm256_set1_epi32(HISTEQ_BINS - 1), spare = _mm256_set1_epi32(HISTEQ_BINS);
    uint32_t *c0 = m->cnt, *c1 = m->cnt + HISTEQ_STRIDE;
    const float *src = m->src;
    size_t i = 0, n = m->n;
    int32_t b[8];
    int run_bin = HISTEQ_BINS;
    uint32_t run_n = 0;
    for (; i + 8 <= n; i += 8) {
        __m256 v = _mm256_loadu_ps(src + i);
        __m256 in = _mm256_and_ps(_mm256_cmp_ps(v, lo, _CMP_GE_OQ),
                                  _mm256_cmp_ps(v, hi, _CMP_LE_OQ));
        __m256i k = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(_mm256_sub_ps(v, lo), sc)),
                                     last);
        k = _mm256_blendv_epi8(spare, k, _mm256_castps_si256(in));
        __m256i k0 = _mm256_permutevar8x32_epi32(k, _mm256_setzero_si256());
        if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(k, k0)) == -1) {
            int bin = _mm256_cvtsi256_si32(k);
            if (bin != run_bin) {
                c0[run_bin] += run_n;
                run_bin = bin;
                run_n = 0;
            }
            run_n += 8;
            continue;
        }
        _mm256_storeu_si256((__m256i *)b, k);
        c0[b[0]]++;
        c1[b[1]]++;
        c0[b[2]]++;
        c1[b[3]]++;
        c0[b[4]]++;
        c1[b[5]]++;
        c0[b[6]]++;
        c1[b[7]]++;
    }
    c0[run_bin] += run_n;
    /* gcc 12 leaves out vzeroupper before a tail call: a dirty upper state
     * slows every later SSE instruction of the process (zoom by 4x) */
    _mm256_zeroupper();
    histeq_count_c(m, i);
}

/* lut[2k], lut[2k+1] as one 8-byte value (memcpy: no aliasing games) */
static inline double
histeq_pair(const float *lut, int k)
{
    double d;
    memcpy(&d, lut + 2 * k, sizeof d);
    return d;
}

/* The table pairs (start, rise) are read as one 8-byte load per pixel into
 * the two halves of a register and split by shuffles: twice as fast here as
 * two 8-lane gathers, with the same float operations (bit-identical). */
HISTEQ_AVX2 static void
histeq_apply_avx2(const HisteqMap *m)
{
    __m256 lo = _mm256_set1_ps(m->lo), hi = _mm256_set1_ps(m->hi);
    __m256 sc = _mm256_set1_ps(m->scale);
    __m256i last = _mm256_set1_epi32(HISTEQ_BINS - 1);
    /* locals: the stores through dst could otherwise alias the struct */
    const float *src = m->src, *lut = m->lut;
    float *dst = m->dst;
    size_t i = 0, n = m->n;
    int32_t k8[8];
    for (; i + 8 <= n; i += 8) {
        __m256 v = _mm256_loadu_ps(src + i);
        __m256 in = _mm256_and_ps(_mm256_cmp_ps(v, lo, _CMP_GE_OQ),
                                  _mm256_cmp_ps(v, hi, _CMP_LE_OQ));
        __m256 t = _mm256_mul_ps(_mm256_sub_ps(v, lo), sc);
        __m256i k = _mm256_min_epi32(_mm256_cvttps_epi32(t), last);
        /* outside pixels read bin 0 (harmless) and keep their value below */
        k = _mm256_and_si256(k, _mm256_castps_si256(in));
        _mm256_storeu_si256((__m256i *)k8, k);
        __m128d q0 = _mm_set_pd(histeq_pair(lut, k8[1]), histeq_pair(lut, k8[0]));
        __m128d q1 = _mm_set_pd(histeq_pair(lut, k8[3]), histeq_pair(lut, k8[2]));
        __m128d q2 = _mm_set_pd(histeq_pair(lut, k8[5]), histeq_pair(lut, k8[4]));
        __m128d q3 = _mm_set_pd(histeq_pair(lut, k8[7]), histeq_pair(lut, k8[6]));
        /* f0 = a0 s0 a1 s1 | a4 s4 a5 s5, f1 = a2 s2 a3 s3 | a6 s6 a7 s7 */
        __m256 f0 = _mm256_castpd_ps(_mm256_insertf128_pd(_mm256_castpd128_pd256(q0), q2, 1));
        __m256 f1 = _mm256_castpd_ps(_mm256_insertf128_pd(_mm256_castpd128_pd256(q1), q3, 1));
        __m256 a = _mm256_shuffle_ps(f0, f1, 0x88), s = _mm256_shuffle_ps(f0, f1, 0xdd);
        __m256 r = _mm256_add_ps(a, _mm256_mul_ps(s, _mm256_sub_ps(t, _mm256_cvtepi32_ps(k))));
        r = _mm256_min_ps(_mm256_max_ps(r, lo), hi);
        _mm256_storeu_ps(dst + i, _mm256_blendv_ps(v, r, in));
    }
    /* gcc 12 leaves out vzeroupper before a tail call: a dirty upper state
     * slows every later SSE instruction of the process (zoom by 4x) */
    _mm256_zeroupper();
    histeq_apply_c(m, i);
}
#endif

static bool
histeq_simd(void)
{
#ifdef HISTEQ_X86
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

static void
histeq_count(const HisteqMap *m, bool simd)
{
#ifdef HISTEQ_X86
    if (simd) {
        histeq_count_avx2(m);
        return;
    }
#endif
    histeq_count_c(m, 0);
}

static void
histeq_apply(const HisteqMap *m, bool simd)
{
#ifdef HISTEQ_X86
    if (simd) {
        histeq_apply_avx2(m);
        return;
    }
#endif
    histeq_apply_c(m, 0);
}

/* Finite min and max (lo > hi when there is no finite pixel). */
static void
histeq_minmax_c(const float *s, size_t i0, size_t n, float *lo, float *hi)
{
    for (size_t i = i0; i < n; i++) {
        float v = s[i];
        if (isfinite(v)) {
            *lo = v < *lo ? v : *lo;
            *hi = v > *hi ? v : *hi;
        }
    }
}

#ifdef HISTEQ_X86
HISTEQ_AVX2 static void
histeq_minmax_avx2(const float *s, size_t n, float *lo, float *hi)
{
    __m256 inf = _mm256_set1_ps(INFINITY), ninf = _mm256_set1_ps(-INFINITY);
    __m256 a0 = inf, a1 = inf, b0 = ninf, b1 = ninf;
    __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    size_t i = 0;
    for (; i + 16 <= n; i += 16) {
        __m256 v = _mm256_loadu_ps(s + i), w = _mm256_loadu_ps(s + i + 8);
        __m256 fv = _mm256_cmp_ps(_mm256_and_ps(v, absmask), inf, _CMP_LT_OQ);
        __m256 fw = _mm256_cmp_ps(_mm256_and_ps(w, absmask), inf, _CMP_LT_OQ);
        a0 = _mm256_min_ps(a0, _mm256_blendv_ps(inf, v, fv));
        a1 = _mm256_min_ps(a1, _mm256_blendv_ps(inf, w, fw));
        b0 = _mm256_max_ps(b0, _mm256_blendv_ps(ninf, v, fv));
        b1 = _mm256_max_ps(b1, _mm256_blendv_ps(ninf, w, fw));
    }
    float ta[8], tb[8];
    _mm256_storeu_ps(ta, _mm256_min_ps(a0, a1));
    _mm256_storeu_ps(tb, _mm256_max_ps(b0, b1));
    for (int k = 0; k < 8; k++) {
        *lo = ta[k] < *lo ? ta[k] : *lo;
        *hi = tb[k] > *hi ? tb[k] : *hi;
    }
    _mm256_zeroupper(); /* see histeq_count_avx2 */
    histeq_minmax_c(s, i, n, lo, hi);
}
#endif

int
histeq_img(Img **out, const Img *in, Err *e)
{
    float flo = INFINITY, fhi = -INFINITY;
    size_t n = (size_t)in->w * (size_t)in->h * (size_t)in->nc;
#ifdef HISTEQ_X86
    if (histeq_simd()) {
        histeq_minmax_avx2(in->data, n, &flo, &fhi);
    } else
#endif
    {
        histeq_minmax_c(in->data, 0, n, &flo, &fhi);
    }
    double lo = flo, hi = fhi;
    if (!(hi >= lo)) {
        lo = hi = 0; /* no finite pixel: nothing to count, a copy */
    }
    return histeq_range(out, in, lo, hi, e);
}

int
histeq_range(Img **out, const Img *in, double lo, double hi, Err *e)
{
    *out = NULL;
    if (in->nc != 1) {
        return err_set(e, ERR_UNSUPPORTED, "equalize: the image has %d channels; equalisation "
                       "takes grey images", in->nc);
    }
    if (!isfinite(lo) || !isfinite(hi)) {
        return err_set(e, ERR_RANGE, "equalize: range %g:%g is not finite", lo, hi);
    }
    if (lo > hi) {
        return err_set(e, ERR_RANGE, "equalize: range %g:%g has lo > hi", lo, hi);
    }
    size_t n = (size_t)in->w * (size_t)in->h;
    Img *o = alloc_array(1, sizeof *o, "image header", e);
    if (!o) {
        return ERR_NOMEM;
    }
    *o = *in;
    o->data = alloc_array(n, sizeof(float), "image", e);
    if (!o->data) {
        alloc_free(o);
        return ERR_NOMEM;
    }
    *out = o;
    float flo = (float)lo, fhi = (float)hi;
    float scale = (float)HISTEQ_BINS / (fhi - flo);
    if (!(fhi > flo) || !isfinite(scale)) {
        memcpy(o->data, in->data, n * sizeof(float));
        return ERR_OK; /* one value: nothing to spread */
    }
    uint32_t *cnt = alloc_zero((size_t)HISTEQ_SUB * HISTEQ_STRIDE, sizeof *cnt, "histogram", e);
    float *lut = alloc_array(2 * HISTEQ_BINS + 2, sizeof *lut, "equalisation table", e);
    if (!cnt || !lut) {
        alloc_free(cnt);
        alloc_free(lut);
        img_free(o);
        *out = NULL;
        return ERR_NOMEM;
    }
    HisteqMap m = { in->data, o->data, n, flo, fhi, scale, cnt, lut };
    bool simd = histeq_simd();
    histeq_count(&m, simd);
    double total = 0;
    for (int b = 0; b < HISTEQ_BINS; b++) {
        total += (double)cnt[b] + cnt[HISTEQ_STRIDE + b];
    }
    if (total > 0) {
        /* lut[2b] = value at the bin's start, lut[2b+1] = rise across the bin */
        double below = 0, span = (double)fhi - flo;
        for (int b = 0; b < HISTEQ_BINS; b++) {
            double c = 0;
            for (int k = 0; k < HISTEQ_SUB; k++) {
                c += cnt[k * HISTEQ_STRIDE + b];
            }
            lut[2 * b] = (float)(flo + span * below / total);
            lut[2 * b + 1] = (float)(span * c / total);
            below += c;
        }
        histeq_apply(&m, simd);
    } else {
        memcpy(o->data, in->data, n * sizeof(float)); /* an empty range: unchanged */
    }
    alloc_free(cnt);
    alloc_free(lut);
    return ERR_OK;
}
