#include "vol.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "alloc.h"

static const struct {
    const char *name;
    size_t size;
} vol_types[VOL_TYPE_COUNT] = {
    [VOL_TYPE_NONE] = { "none", 0 },
    [VOL_U8] = { "uint8", 1 },   [VOL_I8] = { "int8", 1 },
    [VOL_I16] = { "int16", 2 },  [VOL_U16] = { "uint16", 2 },
    [VOL_I32] = { "int32", 4 },  [VOL_U32] = { "uint32", 4 },
    [VOL_F32] = { "float32", 4 }, [VOL_F64] = { "float64", 8 },
};

size_t
vol_type_size(VolType t)
{
    return (t > VOL_TYPE_NONE && t < VOL_TYPE_COUNT) ? vol_types[t].size : 0;
}

const char *
vol_type_name(VolType t)
{
    return (t >= VOL_TYPE_NONE && t < VOL_TYPE_COUNT) ? vol_types[t].name : "unknown";
}

VolType
vol_type_from_name(const char *name)
{
    for (int t = VOL_TYPE_NONE + 1; t < VOL_TYPE_COUNT; t++) {
        if (name && strcmp(name, vol_types[t].name) == 0) {
            return (VolType)t;
        }
    }
    return VOL_TYPE_NONE;
}

int
vol_dims_check(const int64_t dim[3], VolType t, const char *what, Err *e)
{
    static const char axis[] = "xyz";
    if (!what) {
        what = "volume";
    }
    if (vol_type_size(t) == 0) {
        return err_set(e, ERR_UNSUPPORTED, "%s: unknown sample type", what);
    }
    for (int i = 0; i < 3; i++) {
        if (dim[i] < 1) {
            return err_set(e, ERR_FORMAT, "%s: %c dimension is %lld; it must be at least 1",
                           what, axis[i], (long long)dim[i]);
        }
        if (dim[i] > VOL_DIM_MAX) {
            return err_set(e, ERR_RANGE, "%s: %c dimension %lld is larger than %d",
                           what, axis[i], (long long)dim[i], VOL_DIM_MAX);
        }
    }
    /* Each factor is <= 65535, so the product of three fits in 64 bits. */
    uint64_t n = (uint64_t)dim[0] * (uint64_t)dim[1] * (uint64_t)dim[2];
    double bytes = (double)n * (double)vol_type_size(t);
    if (bytes > (double)alloc_limit_get() || bytes > (double)SIZE_MAX) {
        char b1[32], b2[32];
        return err_set(e, ERR_NOMEM, "%s: %lldx%lldx%lld %s would need %s, more than the %s "
                       "anamica may use (set ANAMICA_MEM_LIMIT to change)", what,
                       (long long)dim[0], (long long)dim[1], (long long)dim[2],
                       vol_type_name(t), alloc_size_str(b1, sizeof b1, bytes),
                       alloc_size_str(b2, sizeof b2, (double)alloc_limit_get()));
    }
    return ERR_OK;
}

Vol *
vol_new(VolType t, const size_t dim[3], const char *what, Err *e)
{
    int64_t d[3] = { (int64_t)dim[0], (int64_t)dim[1], (int64_t)dim[2] };
    if (dim[0] > VOL_DIM_MAX || dim[1] > VOL_DIM_MAX || dim[2] > VOL_DIM_MAX) {
        d[0] = d[0] > VOL_DIM_MAX ? VOL_DIM_MAX + 1 : d[0];
        d[1] = d[1] > VOL_DIM_MAX ? VOL_DIM_MAX + 1 : d[1];
        d[2] = d[2] > VOL_DIM_MAX ? VOL_DIM_MAX + 1 : d[2];
    }
    if (vol_dims_check(d, t, what, e)) {
        return NULL;
    }
    Vol *v = alloc_zero(1, sizeof *v, "volume header", e);
    if (!v) {
        return NULL;
    }
    memcpy(v->dim, dim, sizeof v->dim);
    v->type = t;
    v->data = alloc_array(dim[0] * dim[1] * dim[2], vol_type_size(t), what, e);
    if (!v->data) {
        alloc_free(v);
        return NULL;
    }
    atomic_init(&v->refs, 1);
    atomic_init(&v->fview, NULL);
    v->slope = 1.0;
    v->inter = 0.0;
    v->n_frames = 1;
    vol_spacing_set(v, 1.0, 1.0, 1.0);
    return v;
}

Vol *
vol_new_like(const Vol *like, VolType t, Err *e)
{
    Vol *v = vol_new(t, like->dim, "volume", e);
    if (v) {
        v->ijk_to_ras = like->ijk_to_ras;
        memcpy(v->spacing, like->spacing, sizeof v->spacing);
        v->xform = like->xform;
        v->slope = like->slope;
        v->inter = like->inter;
        /* a result keeps its source's unknown spacing: it is still no length */
        memcpy(v->spacing_unknown, like->spacing_unknown, sizeof v->spacing_unknown);
    }
    return v;
}

Vol *
vol_ref(Vol *v)
{
    if (v) {
        atomic_fetch_add(&v->refs, 1);
    }
    return v;
}

void
vol_unref(Vol *v)
{
    if (!v || atomic_fetch_sub(&v->refs, 1) != 1) {
        return;
    }
    float *fv = atomic_load(&v->fview);
    if (fv && (void *)fv != v->data) {
        alloc_free(fv);
    }
    alloc_free(v->data);
    alloc_free(v);
}

size_t
vol_count(const Vol *v)
{
    return v->dim[0] * v->dim[1] * v->dim[2];
}

size_t
vol_bytes(const Vol *v)
{
    return vol_count(v) * vol_type_size(v->type);
}

/* The length of column c, scaled first so that 1e200 mm stays 1e200 (the
 * plain sum of squares overflows to inf and the message would say "inf"). */
static double
vol_col_norm(const Mat4 *m, int c)
{
    double big = 0;
    for (int r = 0; r < 3; r++) {
        double a = fabs(m->m[r][c]);
        big = a > big || isnan(a) ? a : big;
    }
    if (!(big > 0) || !isfinite(big)) {
        return big;
    }
    double s = 0;
    for (int r = 0; r < 3; r++) {
        double x = m->m[r][c] / big;
        s += x * x;
    }
    return big * sqrt(s);
}

void
vol_geometry_set(Vol *v, const Mat4 *ijk_to_ras, VolXform src)
{
    v->ijk_to_ras = *ijk_to_ras;
    v->xform = src;
    for (int c = 0; c < 3; c++) {
        v->spacing[c] = vol_col_norm(ijk_to_ras, c);
    }
}

void
vol_spacing_set(Vol *v, double sx, double sy, double sz)
{
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = sx;
    m.m[1][1] = sy;
    m.m[2][2] = sz;
    vol_geometry_set(v, &m, VOL_XFORM_NONE);
}

double
vol_raw_at(const Vol *v, size_t i)
{
    switch (v->type) {
    case VOL_U8: return ((const uint8_t *)v->data)[i];
    case VOL_I8: return ((const int8_t *)v->data)[i];
    case VOL_I16: return ((const int16_t *)v->data)[i];
    case VOL_U16: return ((const uint16_t *)v->data)[i];
    case VOL_I32: return ((const int32_t *)v->data)[i];
    case VOL_U32: return ((const uint32_t *)v->data)[i];
    case VOL_F32: return ((const float *)v->data)[i];
    case VOL_F64: return ((const double *)v->data)[i];
    default: return NAN;
    }
}

double
vol_value_at(const Vol *v, size_t i)
{
    return vol_raw_at(v, i) * v->slope + v->inter;
}

/* One loop per type so the conversion vectorises; why a macro: eight
 * identical bodies differing only in the element type. */
#define VOL__CONVERT(T)                                             \
    do {                                                            \
        const T *src = (const T *)v->data;                          \
        for (size_t i = 0; i < n; i++) {                            \
            out[i] = (float)((double)src[i] * slope + inter);       \
        }                                                           \
    } while (0)

const float *
vol_values(Vol *v, Err *e)
{
    float *fv = atomic_load(&v->fview);
    if (fv) {
        return fv;
    }
    if (v->type == VOL_F32 && v->slope == 1.0 && v->inter == 0.0) {
        fv = (float *)v->data;
    } else {
        size_t n = vol_count(v);
        float *out = alloc_array(n, sizeof(float), "float copy of the volume", e);
        if (!out) {
            return NULL;
        }
        double slope = v->slope, inter = v->inter;
        switch (v->type) {
        case VOL_U8: VOL__CONVERT(uint8_t); break;
        case VOL_I8: VOL__CONVERT(int8_t); break;
        case VOL_I16: VOL__CONVERT(int16_t); break;
        case VOL_U16: VOL__CONVERT(uint16_t); break;
        case VOL_I32: VOL__CONVERT(int32_t); break;
        case VOL_U32: VOL__CONVERT(uint32_t); break;
        case VOL_F32: VOL__CONVERT(float); break;
        case VOL_F64: VOL__CONVERT(double); break;
        default: break;
        }
        fv = out;
    }
    float *expected = NULL;
    if (!atomic_compare_exchange_strong(&v->fview, &expected, fv)) {
        if ((void *)fv != v->data) {
            alloc_free(fv); /* another thread won the race; use its copy */
        }
        fv = expected;
    }
    return fv;
}

void
vol_range(const Vol *v, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    size_t n = vol_count(v);
    for (size_t i = 0; i < n; i++) {
        double x = vol_raw_at(v, i);
        if (x < a) {
            a = x;
        }
        if (x > b) {
            b = x;
        }
    }
    if (a > b) {
        *lo = *hi = NAN;
        return;
    }
    a = a * v->slope + v->inter;
    b = b * v->slope + v->inter;
    *lo = a < b ? a : b;
    *hi = a < b ? b : a;
}

void
vol_range_once(const Vol *v, double *lo, double *hi)
{
    Vol *m = (Vol *)v; /* the cache is not part of the value */
    if (atomic_load_explicit(&m->range_state, memory_order_acquire) == 2) {
        *lo = m->range_c[0];
        *hi = m->range_c[1];
        return;
    }
    vol_range(v, lo, hi);
    int idle = 0; /* the first to finish keeps it; the others just return theirs */
    if (atomic_compare_exchange_strong(&m->range_state, &idle, 1)) {
        m->range_c[0] = *lo;
        m->range_c[1] = *hi;
        atomic_store_explicit(&m->range_state, 2, memory_order_release);
    }
}

void
vol_index_to_ras(const Vol *v, const double ijk[3], double ras[3])
{
    mat4_apply(ras, &v->ijk_to_ras, ijk);
}

int
vol_check(const Vol *v, const char *what, Err *e)
{
    static const char axis[] = "xyz";
    if (!what) {
        what = "volume";
    }
    int64_t d[3] = { (int64_t)v->dim[0], (int64_t)v->dim[1], (int64_t)v->dim[2] };
    for (int i = 0; i < 3; i++) {
        d[i] = v->dim[i] > VOL_DIM_MAX ? VOL_DIM_MAX + 1 : d[i];
    }
    int rc = vol_dims_check(d, v->type, what, e);
    if (rc) {
        return rc;
    }
    if (!v->data) {
        return err_set(e, ERR_FORMAT, "%s: the volume has no samples", what);
    }
    for (int c = 0; c < 3; c++) {
        double s = v->spacing[c];
        if (!(s >= VOL_SPACING_MIN && s <= VOL_SPACING_MAX)) {
            return err_set(e, ERR_RANGE, "%s: voxel spacing %g mm is out of range "
                           "%g .. %g (%c axis)", what, s, VOL_SPACING_MIN, VOL_SPACING_MAX,
                           axis[c]);
        }
    }
    const double (*m)[4] = v->ijk_to_ras.m;
    for (int r = 0; r < 4; r++) {
        for (int c = 0; c < 4; c++) {
            if (!isfinite(m[r][c])) {
                return err_set(e, ERR_RANGE, "%s: the index-to-patient matrix holds %g "
                               "(row %d, column %d)", what, m[r][c], r + 1, c + 1);
            }
        }
    }
    /* Independent columns: the determinant against the product of the column
     * lengths is the volume of the unit cell over that of a box, 1 for
     * orthogonal axes and 0 for a flat cell. */
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
               - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
               + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    double box = v->spacing[0] * v->spacing[1] * v->spacing[2];
    if (!(fabs(det) > 1e-6 * box)) {
        return err_set(e, ERR_RANGE, "%s: the index-to-patient matrix is singular "
                       "(determinant %g mm3 for a %g mm3 voxel)", what, det, box);
    }
    if (m[3][0] != 0 || m[3][1] != 0 || m[3][2] != 0 || m[3][3] != 1) {
        return err_set(e, ERR_RANGE, "%s: the index-to-patient matrix is not affine (last "
                       "row %g %g %g %g)", what, m[3][0], m[3][1], m[3][2], m[3][3]);
    }
    return ERR_OK;
}

bool
vol_spacing_known(const Vol *v)
{
    return v->spacing_unknown[0] == '\0';
}

int
vol_mm_check(const Vol *v, const char *what, Err *e)
{
    if (vol_spacing_known(v)) {
        return ERR_OK;
    }
    return err_set(e, ERR_UNSUPPORTED, "%s needs the voxel size in mm, and this volume's is "
                   "unknown (%s)", what ? what : "a measure in mm", v->spacing_unknown);
}

static void
vol_vappend(char *buf, size_t size, const char *fmt, va_list ap)
{
    size_t n = strlen(buf);
    if (n && n + 2 < size) {
        memcpy(buf + n, "; ", 3);
        n += 2;
    }
    if (n + 1 < size) {
        vsnprintf(buf + n, size - n, fmt, ap);
    }
}

void
vol_spacing_unknown_set(Vol *v, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vol_vappend(v->spacing_unknown, sizeof v->spacing_unknown, fmt, ap);
    va_end(ap);
    vol_warn(v, "voxel size unknown (%s); shown as 1 mm, measures in mm refused",
             v->spacing_unknown);
}

void
vol_warn(Vol *v, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vol_vappend(v->warn, sizeof v->warn, fmt, ap);
    va_end(ap);
}
