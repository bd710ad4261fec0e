#include "dcm.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/bswap.h"
#include "dcmparse.h"
#include "rfile.h"

/* DICOM files are a few MB in practice; the cap only bounds hostile input. */
#define DCM_FILE_MAX ((size_t)1 << 30)
#define DCM_IOP_TOL 1e-4 /* direction cosines of one series agree this well */
#define DCM_POS_TOL 1e-3 /* mm: closer slice positions are duplicates */

typedef struct DcmSlice {
    char *path;
    DcmInfo in;
    double key;      /* sort key: position along the normal or instance number */
} DcmSlice;

bool
dcm_probe(const char *path)
{
    RFile f;
    Err e;
    if (rfile_open(&f, path, &e)) {
        return false;
    }
    uint8_t b[132];
    size_t n = 0, got = 1;
    while (n < sizeof b && got > 0) {
        if (rfile_read_some(&f, b + n, sizeof b - n, &got, &e)) {
            break;
        }
        n += got;
    }
    rfile_close(&f);
    return dcm_detect(b, n);
}

/* Checks the image attributes of one parsed file and picks the sample type. */
static int
dcm_image_check(const DcmInfo *in, const char *path, VolType *type, Err *e)
{
    if (!in->has_pixels) {
        return err_set(e, ERR_FORMAT, "%s: no Pixel Data element (7FE0,0010)", path);
    }
    if (in->rows <= 0 || in->cols <= 0) {
        return err_set(e, ERR_FORMAT,
                       "%s: Rows (0028,0010) and Columns (0028,0011) are %d and %d; both must "
                       "be >= 1",
                       path, in->rows, in->cols);
    }
    if (in->spp != 1) {
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: Samples per Pixel is %d (photometric %s); anamica reads greyscale "
                       "images only",
                       path, in->spp, in->photometric);
    }
    if (strcmp(in->photometric, "MONOCHROME1") != 0
        && strcmp(in->photometric, "MONOCHROME2") != 0) {
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: photometric interpretation %s is not supported (MONOCHROME1 or "
                       "MONOCHROME2 only)",
                       path, in->photometric);
    }
    int ba = in->bits_alloc, bs = in->bits_stored;
    if (ba != 8 && ba != 16 && ba != 32) {
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: Bits Allocated (0028,0100) is %d; anamica reads 8, 16 or 32", path,
                       ba);
    }
    if (bs < 1 || bs > ba) {
        return err_set(e, ERR_FORMAT, "%s: Bits Stored is %d with Bits Allocated %d", path, bs,
                       ba);
    }
    if (in->high_bit >= 0 && in->high_bit != bs - 1) {
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: High Bit %d with Bits Stored %d is not supported (High Bit must "
                       "be Bits Stored - 1)",
                       path, in->high_bit, bs);
    }
    if (in->pixel_rep != 0 && in->pixel_rep != 1) {
        return err_set(e, ERR_FORMAT, "%s: Pixel Representation is %d; must be 0 or 1", path,
                       in->pixel_rep);
    }
    if (in->frames < 1 || in->frames > VOL_DIM_MAX) {
        return err_set(e, ERR_FORMAT, "%s: Number of Frames is %ld; must be 1 to %d", path,
                       in->frames, VOL_DIM_MAX);
    }
    uint64_t need = (uint64_t)in->rows * (uint64_t)in->cols * (uint64_t)in->frames
                    * (uint64_t)(ba / 8);
    if (in->pixel_len < need) {
        return err_set(e, ERR_FORMAT,
                       "%s: Pixel Data has %zu bytes but %d rows x %d columns x %ld frames x %d "
                       "bytes need %llu",
                       path, in->pixel_len, in->rows, in->cols, in->frames, ba / 8,
                       (unsigned long long)need);
    }
    bool sgn = in->pixel_rep == 1;
    *type = ba == 8 ? (sgn ? VOL_I8 : VOL_U8)
            : ba == 16 ? (sgn ? VOL_I16 : VOL_U16) : (sgn ? VOL_I32 : VOL_U32);
    return ERR_OK;
}

/* Rescale Slope/Intercept, with MONOCHROME1 (minimum = white) turned into
 * MONOCHROME2 through the scaling: value' = (vmin + vmax) - value over the
 * stored range, i.e. slope' = -slope, inter' = slope * (rawmin + rawmax) +
 * inter.  The raw samples stay as stored. */
static void
dcm_scaling(const DcmInfo *in, double *slope, double *inter)
{
    *slope = in->slope;
    *inter = in->inter;
    if (strcmp(in->photometric, "MONOCHROME1") == 0) {
        double sum = in->pixel_rep ? -1.0 : ldexp(1.0, in->bits_stored) - 1.0;
        *slope = -in->slope;
        *inter = in->slope * sum + in->inter;
    }
}

/* Little endian to host order, then the unused high bits: masked off, or
 * filled with the sign bit of a signed Bits Stored < Bits Allocated. */
static void
dcm_pixels_fix(void *buf, size_t n, const DcmInfo *in)
{
    size_t bps = (size_t)in->bits_alloc / 8;
    if (bps > 1 && !bswap_host_is_little()) {
        bswap_array(buf, n, bps);
    }
    int bs = in->bits_stored;
    if (bs >= in->bits_alloc) {
        return;
    }
    uint32_t mask = ((uint32_t)1 << bs) - 1;
    uint32_t sign = in->pixel_rep ? (uint32_t)1 << (bs - 1) : 0;
    if (bps == 1) {
        uint8_t *p = buf;
        for (size_t i = 0; i < n; i++) {
            p[i] = (uint8_t)((((uint32_t)p[i] & mask) ^ sign) - sign);
        }
    } else if (bps == 2) {
        uint16_t *p = buf;
        for (size_t i = 0; i < n; i++) {
            p[i] = (uint16_t)((((uint32_t)p[i] & mask) ^ sign) - sign);
        }
    } else {
        uint32_t *p = buf;
        for (size_t i = 0; i < n; i++) {
            p[i] = ((p[i] & mask) ^ sign) - sign;
        }
    }
}

static double
dcm_raw(const void *buf, VolType t, size_t i)
{
    switch (t) {
    case VOL_U8:
        return ((const uint8_t *)buf)[i];
    case VOL_I8:
        return ((const int8_t *)buf)[i];
    case VOL_U16:
        return ((const uint16_t *)buf)[i];
    case VOL_I16:
        return ((const int16_t *)buf)[i];
    case VOL_U32:
        return ((const uint32_t *)buf)[i];
    case VOL_I32:
        return ((const int32_t *)buf)[i];
    default:
        return 0.0;
    }
}

/* Unit row, column and normal cosines; the DICOM default (axial) when the
 * file has no usable Image Orientation.  Returns whether it had one. */
static bool
dcm_orient(const DcmInfo *in, double r[3], double c[3], double n[3])
{
    static const double def[6] = { 1, 0, 0, 0, 1, 0 };
    const double *o = in->has_iop ? in->iop : def;
    double lr = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
    double lc = sqrt(o[3] * o[3] + o[4] * o[4] + o[5] * o[5]);
    bool ok = in->has_iop && lr > 1e-6 && lc > 1e-6;
    if (ok) {
        for (int a = 0; a < 3; a++) {
            r[a] = o[a] / lr;
            c[a] = o[3 + a] / lc;
        }
        n[0] = r[1] * c[2] - r[2] * c[1];
        n[1] = r[2] * c[0] - r[0] * c[2];
        n[2] = r[0] * c[1] - r[1] * c[0];
        double ln = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        ok = ln > 1e-6;
        for (int a = 0; ok && a < 3; a++) {
            n[a] /= ln;
        }
    }
    if (!ok) {
        for (int a = 0; a < 3; a++) {
            r[a] = def[a];
            c[a] = def[3 + a];
            n[a] = a == 2;
        }
    }
    return ok;
}

/* The slice spacing of a single file: Spacing Between Slices (centre to
 * centre) if given, else Slice Thickness, else 1 mm. */
static double
dcm_slice_mm(const DcmInfo *in)
{
    return in->has_sbs ? in->sbs : in->has_thick ? in->thick : 1.0;
}

static int
dcm_pixels_load(const char *path, size_t off, void *dst, size_t n, Err *e)
{
    RFile f;
    int rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    rc = rfile_seek(&f, off, "pixel data", e);
    if (!rc) {
        rc = rfile_read(&f, dst, n, "pixel data", e);
    }
    rfile_close(&f);
    return rc;
}

/* Makes the volume from slices s[0..n) in k order (each already checked and
 * consistent with s[0]).  n == 1 may be multi-frame: frames become k.  mem,
 * if not NULL, holds the single file's bytes; otherwise pixels are read from
 * each path.  dz is the slice spacing. */
static int
dcm_volume(Vol **out, const DcmSlice *s, size_t n, double dz, const uint8_t *mem,
           const char *what, Err *e)
{
    const DcmInfo *in0 = &s[0].in;
    VolType type;
    int rc = dcm_image_check(in0, s[0].path, &type, e);
    if (rc) {
        return rc;
    }
    double slope0, inter0;
    dcm_scaling(in0, &slope0, &inter0);
    bool mixed = false;
    for (size_t k = 1; k < n; k++) {
        double sl, it;
        dcm_scaling(&s[k].in, &sl, &it);
        mixed |= sl != slope0 || it != inter0;
    }
    size_t frames = n == 1 ? (size_t)in0->frames : 1;
    size_t dim[3] = { (size_t)in0->cols, (size_t)in0->rows, n == 1 ? frames : n };
    Vol *v = vol_new(mixed ? VOL_F32 : type, dim, what, e);
    if (!v) {
        return e ? (int)e->code : ERR_NOMEM;
    }
    size_t per = dim[0] * dim[1] * frames; /* samples per file */
    size_t fbytes = per * vol_type_size(type);
    uint8_t *tmp = NULL;
    if (mixed) {
        tmp = alloc_array(fbytes, 1, "dicom slice", e);
        if (!tmp) {
            vol_unref(v);
            return ERR_NOMEM;
        }
    }
    for (size_t k = 0; k < n && !rc; k++) {
        uint8_t *dst = mixed ? tmp : (uint8_t *)v->data + k * fbytes;
        if (mem) {
            memcpy(dst, mem + s[k].in.pixel_off, fbytes);
        } else {
            rc = dcm_pixels_load(s[k].path, s[k].in.pixel_off, dst, fbytes, e);
            if (rc) {
                break;
            }
        }
        dcm_pixels_fix(dst, per, &s[k].in);
        if (mixed) {
            double sl, it;
            dcm_scaling(&s[k].in, &sl, &it);
            float *f = (float *)v->data + k * per;
            for (size_t i = 0; i < per; i++) {
                f[i] = (float)(dcm_raw(tmp, type, i) * sl + it);
            }
        }
    }
    alloc_free(tmp);
    if (rc) {
        vol_unref(v);
        return rc;
    }
    if (!mixed) {
        v->slope = slope0;
        v->inter = inter0;
    }

    /* ijk_to_ras = diag(-1,-1,1) * [r*dx | c*dy | n*dz | P]: DICOM's LPS to RAS. */
    double r[3], c[3], nn[3];
    bool has_iop = dcm_orient(in0, r, c, nn);
    double dx = in0->has_ps ? in0->ps[1] : 1.0; /* column spacing: along i */
    double dy = in0->has_ps ? in0->ps[0] : 1.0; /* row spacing: along j */
    Mat4 m;
    mat4_identity(&m);
    for (int a = 0; a < 3; a++) {
        double f = a < 2 ? -1.0 : 1.0;
        m.m[a][0] = f * r[a] * dx;
        m.m[a][1] = f * c[a] * dy;
        m.m[a][2] = f * nn[a] * dz;
        m.m[a][3] = in0->has_ipp ? f * in0->ipp[a] : 0.0;
    }
    vol_geometry_set(v, &m, has_iop && in0->has_ipp ? VOL_XFORM_DICOM : VOL_XFORM_NONE);

    if (in0->modality[0] && in0->series_desc[0]) {
        snprintf(v->descrip, sizeof v->descrip, "%.18s: %.60s", in0->modality,
                 in0->series_desc);
    } else {
        snprintf(v->descrip, sizeof v->descrip, "%s", in0->modality[0] ? in0->modality
                                                                        : in0->series_desc);
    }
    *out = v;
    return ERR_OK;
}

int
dcm_read_file(Vol **out, const char *path, Err *e)
{
    *out = NULL;
    char *buf;
    size_t len;
    int rc = rfile_slurp(path, DCM_FILE_MAX, &buf, &len, e);
    if (rc) {
        return rc;
    }
    DcmSlice s;
    memset(&s, 0, sizeof s);
    s.path = (char *)path;
    rc = dcm_parse((const uint8_t *)buf, len, path, &s.in, e);
    if (!rc) {
        rc = dcm_volume(out, &s, 1, dcm_slice_mm(&s.in), (const uint8_t *)buf, path, e);
    }
    alloc_free(buf);
    if (!rc) {
        snprintf((*out)->format, sizeof (*out)->format, "DICOM");
    }
    return rc;
}

/* ---- series ---- */

typedef struct DcmList {
    DcmSlice *s;
    size_t n, cap;
} DcmList;

static void
dcm_list_free(DcmList *l)
{
    for (size_t i = 0; i < l->n; i++) {
        alloc_free(l->s[i].path);
    }
    alloc_free(l->s);
    l->s = NULL;
    l->n = l->cap = 0;
}

/* Appends a slice; takes ownership of path (freed on failure too). */
static int
dcm_list_add(DcmList *l, char *path, const DcmInfo *in, Err *e)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? l->cap * 2 : 64;
        DcmSlice *ns = alloc_array(cap, sizeof *ns, "dicom file list", e);
        if (!ns) {
            alloc_free(path);
            return ERR_NOMEM;
        }
        if (l->n) {
            memcpy(ns, l->s, l->n * sizeof *ns);
        }
        alloc_free(l->s);
        l->s = ns;
        l->cap = cap;
    }
    l->s[l->n].path = path;
    l->s[l->n].in = *in;
    l->s[l->n].key = 0.0;
    l->n++;
    return ERR_OK;
}

static int
dcm_cmp_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int
dcm_cmp_uid(const void *a, const void *b)
{
    const DcmSlice *x = a, *y = b;
    int c = strcmp(x->in.series_uid, y->in.series_uid);
    return c ? c : strcmp(x->path, y->path);
}

static int
dcm_cmp_key(const void *a, const void *b)
{
    const DcmSlice *x = a, *y = b;
    if (x->key != y->key) {
        return x->key < y->key ? -1 : 1;
    }
    return strcmp(x->path, y->path);
}

static int
dcm_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Sorted full paths of the regular, non-hidden files in dir. */
static int
dcm_dir_list(const char *dir, char ***names, size_t *count, Err *e)
{
    *names = NULL;
    *count = 0;
    DIR *d = opendir(dir);
    if (!d) {
        return err_set(e, ERR_IO, "%s: cannot open folder: %s", dir, strerror(errno));
    }
    char **v = NULL;
    size_t n = 0, cap = 0;
    int rc = ERR_OK;
    struct dirent *de;
    while ((de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.') {
            continue;
        }
        if (n == cap) {
            size_t ncap = cap ? cap * 2 : 256;
            char **nv = alloc_array(ncap, sizeof *nv, "folder listing", e);
            if (!nv) {
                rc = ERR_NOMEM;
                break;
            }
            if (n) {
                memcpy(nv, v, n * sizeof *nv);
            }
            alloc_free(v);
            v = nv;
            cap = ncap;
        }
        size_t len = strlen(dir) + strlen(de->d_name) + 2;
        char *p = alloc_array(len, 1, "file name", e);
        if (!p) {
            rc = ERR_NOMEM;
            break;
        }
        snprintf(p, len, "%s/%s", dir, de->d_name);
        v[n++] = p;
    }
    closedir(d);
    if (rc) {
        for (size_t i = 0; i < n; i++) {
            alloc_free(v[i]);
        }
        alloc_free(v);
        return rc;
    }
    if (n) {
        qsort(v, n, sizeof *v, dcm_cmp_name);
    }
    *names = v;
    *count = n;
    return ERR_OK;
}

/* Reads the headers of every DICOM image in dir into l.  Files that are not
 * DICOM, and DICOM files without pixels (DICOMDIR, reports), are skipped;
 * *other counts the latter. */
static int
dcm_dir_scan(const char *dir, DcmList *l, size_t *other, Err *e)
{
    char **names;
    size_t count;
    int rc = dcm_dir_list(dir, &names, &count, e);
    if (rc) {
        return rc;
    }
    *other = 0;
    size_t i = 0;
    for (; i < count && !rc; i++) {
        char *path = names[i];
        names[i] = NULL;
        if (!rfile_is_file(path) || !dcm_probe(path)) {
            alloc_free(path);
            continue;
        }
        char *buf;
        size_t len;
        DcmInfo in;
        bool bare_junk = false;
        rc = rfile_slurp(path, DCM_FILE_MAX, &buf, &len, e);
        if (!rc) {
            rc = dcm_parse((const uint8_t *)buf, len, path, &in, e);
            /* Only a file with the DICM magic is surely DICOM; one that
             * merely starts like a bare data set and fails is skipped. */
            if (rc && !(len >= 132 && memcmp(buf + 128, "DICM", 4) == 0)) {
                rc = ERR_OK;
                bare_junk = true;
                err_clear(e);
            }
            alloc_free(buf);
        }
        if (rc || bare_junk) {
            alloc_free(path);
        } else if (!in.has_pixels) {
            (*other)++;
            alloc_free(path);
        } else {
            rc = dcm_list_add(l, path, &in, e);
        }
    }
    for (; i < count; i++) {
        alloc_free(names[i]);
    }
    alloc_free(names);
    return rc;
}

/* Checks that slice b matches the reference slice a. */
static int
dcm_same_image(const DcmSlice *a, const DcmSlice *b, Err *e)
{
    const DcmInfo *x = &a->in, *y = &b->in;
    if (x->rows != y->rows || x->cols != y->cols) {
        return err_set(e, ERR_FORMAT,
                       "%s: image is %d rows x %d columns but %s is %d x %d (a series needs "
                       "one size)",
                       b->path, y->rows, y->cols, a->path, x->rows, x->cols);
    }
    if (x->bits_alloc != y->bits_alloc || x->bits_stored != y->bits_stored
        || x->pixel_rep != y->pixel_rep) {
        return err_set(e, ERR_FORMAT,
                       "%s: Bits Allocated/Stored %d/%d (%s) differ from %s (%d/%d, %s)",
                       b->path, y->bits_alloc, y->bits_stored,
                       y->pixel_rep ? "signed" : "unsigned", a->path, x->bits_alloc,
                       x->bits_stored, x->pixel_rep ? "signed" : "unsigned");
    }
    if (y->frames != 1) {
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: a multi-frame file (%ld frames) in a series of several files", b->path,
                       y->frames);
    }
    bool iop_differs = x->has_iop != y->has_iop;
    for (int a6 = 0; a6 < 6 && x->has_iop && y->has_iop; a6++) {
        iop_differs |= fabs(x->iop[a6] - y->iop[a6]) > DCM_IOP_TOL;
    }
    if (iop_differs) {
        return err_set(e, ERR_FORMAT,
                       "%s: Image Orientation (Patient) differs from that of %s (a series needs "
                       "one orientation)",
                       b->path, a->path);
    }
    return ERR_OK;
}

/* Uneven slice gaps: within DCM_GAP_QUIET of the median they are rounding
 * (positions are stored as decimal text) and load silently; up to
 * DCM_GAP_WARN they load at the median with a warning naming the largest
 * deviation; beyond, the series is refused, since a volume of even slices
 * would put slices where they are not (doc/stability.md, "Geometry checks"). */
#define DCM_GAP_QUIET 0.01
#define DCM_GAP_WARN 0.1

/* How far the even grid at spacing dz from the first slice puts a slice
 * from its own position (mm): what the warning says. */
static double
dcm_max_shift(const DcmSlice *s, size_t n, double dz)
{
    double m = 0;
    for (size_t k = 1; k < n; k++) {
        double d = fabs(s[k].key - (s[0].key + (double)k * dz));
        m = d > m ? d : m;
    }
    return m;
}

/* Sorts the slices into k order and finds the slice spacing: by position
 * along the normal when every slice has one (spacing = median of the gaps,
 * checked against each gap as above; a warning goes to warn), else by
 * Instance Number with the first slice's thickness. */
static int
dcm_series_sort(DcmSlice *s, size_t n, double *dz, char *warn, size_t wsize, Err *e)
{
    bool all_ipp = true;
    for (size_t k = 0; k < n; k++) {
        all_ipp &= s[k].in.has_ipp;
    }
    double r[3], c[3], nn[3];
    dcm_orient(&s[0].in, r, c, nn);
    for (size_t k = 0; k < n; k++) {
        const double *p = s[k].in.ipp;
        s[k].key = all_ipp ? p[0] * nn[0] + p[1] * nn[1] + p[2] * nn[2]
                           : (double)s[k].in.instance;
    }
    qsort(s, n, sizeof *s, dcm_cmp_key);
    if (!all_ipp || n < 2) {
        *dz = dcm_slice_mm(&s[0].in);
        return ERR_OK;
    }
    double *gap = alloc_array(n - 1, sizeof *gap, "slice gaps", e);
    if (!gap) {
        return ERR_NOMEM;
    }
    for (size_t k = 1; k < n; k++) {
        gap[k - 1] = s[k].key - s[k - 1].key;
        if (gap[k - 1] < DCM_POS_TOL) {
            alloc_free(gap);
            return err_set(e, ERR_FORMAT,
                           "%s and %s have the same slice position (%.6g mm along the slice "
                           "normal)",
                           s[k - 1].path, s[k].path, s[k].key);
        }
    }
    qsort(gap, n - 1, sizeof *gap, dcm_cmp_double);
    size_t h = (n - 1) / 2;
    *dz = (n - 1) % 2 ? gap[h] : 0.5 * (gap[h - 1] + gap[h]);
    alloc_free(gap);
    size_t worst = 1;
    double dev = 0;
    for (size_t k = 1; k < n; k++) {
        double d = fabs((s[k].key - s[k - 1].key) - *dz);
        if (d > dev) {
            dev = d;
            worst = k;
        }
    }
    double g = s[worst].key - s[worst - 1].key;
    if (dev > DCM_GAP_WARN * *dz) {
        return err_set(e, ERR_FORMAT, "%s and %s are %.6g mm apart, but the series' slices are "
                       "%.6g mm apart (the median gap): a series with a gap more than %g%% "
                       "off is refused, not loaded with slices where they are not",
                       s[worst - 1].path, s[worst].path, g, *dz, 100 * DCM_GAP_WARN);
    }
    if (dev > DCM_GAP_QUIET * *dz && warn) {
        snprintf(warn, wsize, "uneven slices: %s and %s are %.6g mm apart, loaded at the median "
                 "%.6g mm (slices up to %.3g mm from their positions)", s[worst - 1].path,
                 s[worst].path, g, *dz, dcm_max_shift(s, n, *dz));
    }
    return ERR_OK;
}

int
dcm_read_series(Vol **out, const char *dir, Err *e)
{
    *out = NULL;
    if (!rfile_is_dir(dir)) {
        return err_set(e, ERR_IO, "%s: not a folder", dir);
    }
    DcmList l = { NULL, 0, 0 };
    size_t other = 0;
    int rc = dcm_dir_scan(dir, &l, &other, e);
    if (rc) {
        dcm_list_free(&l);
        return rc;
    }
    if (l.n == 0) {
        dcm_list_free(&l);
        if (other) {
            return err_set(e, ERR_FORMAT,
                           "%s: no DICOM images in the folder (%zu DICOM files without Pixel "
                           "Data)",
                           dir, other);
        }
        return err_set(e, ERR_FORMAT, "%s: no DICOM files in the folder", dir);
    }
    /* The largest Series Instance UID group; ties go to the first UID. */
    qsort(l.s, l.n, sizeof *l.s, dcm_cmp_uid);
    size_t best = 0, best_n = 0;
    for (size_t i = 0; i < l.n;) {
        size_t j = i + 1;
        while (j < l.n && strcmp(l.s[j].in.series_uid, l.s[i].in.series_uid) == 0) {
            j++;
        }
        if (j - i > best_n) {
            best = i;
            best_n = j - i;
        }
        i = j;
    }
    DcmSlice *s = l.s + best;
    size_t n = best_n;
    VolType type;
    for (size_t k = 0; k < n && !rc; k++) {
        rc = dcm_image_check(&s[k].in, s[k].path, &type, e);
        if (!rc && k > 0) {
            rc = dcm_same_image(&s[0], &s[k], e);
        }
    }
    double dz = 1.0;
    char warn[sizeof (*out)->warn] = "";
    if (!rc) {
        rc = dcm_series_sort(s, n, &dz, warn, sizeof warn, e);
    }
    if (!rc) {
        rc = dcm_volume(out, s, n, dz, NULL, dir, e);
    }
    dcm_list_free(&l);
    if (!rc) {
        snprintf((*out)->format, sizeof (*out)->format, "DICOM series (%zu files)", n);
        if (warn[0]) {
            vol_warn(*out, "%s", warn);
        }
    }
    return rc;
}
