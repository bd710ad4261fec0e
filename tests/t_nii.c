/* Tests of the NIfTI-1 reader and writer: round trips of every type, byte
 * order and layout, the real samples (values cross-checked with nibabel 5.0),
 * and malformed headers built byte by byte. */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/alloc.h"
#include "core/err.h"
#include "core/mat.h"
#include "core/vol.h"
#include "io/nii.h"
#include "t.h"

/* ---- helpers ---- */

static uint8_t *
slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    *n = 0;
    if (!f) {
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = malloc(len > 0 ? (size_t)len : 1);
    if (b && fread(b, 1, (size_t)len, f) != (size_t)len) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *n = b ? (size_t)len : 0;
    return b;
}

static bool
exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Counts entries of the temporary folder whose name contains `part`. */
static int
tmp_count(const char *part)
{
    char dir[600];
    snprintf(dir, sizeof dir, "%s", t_tmp("x"));
    *strrchr(dir, '/') = '\0';
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *de;
    while (d && (de = readdir(d)) != NULL) {
        n += strstr(de->d_name, part) != NULL;
    }
    if (d) {
        closedir(d);
    }
    return n;
}

/* An oblique matrix (rotation about a tilted axis, flipped third column, so
 * det < 0) with spacing 0.9, 1.1, 2.5 and a non-zero origin. */
static void
oblique(Mat4 *m)
{
    double ax[3] = { 1, 2, 3 }, len = sqrt(14.0), th = 0.6;
    for (int i = 0; i < 3; i++) {
        ax[i] /= len;
    }
    double c = cos(th), s = sin(th), t = 1 - c, x = ax[0], y = ax[1], z = ax[2];
    double r[3][3] = {
        { t * x * x + c, t * x * y - s * z, t * x * z + s * y },
        { t * x * y + s * z, t * y * y + c, t * y * z - s * x },
        { t * x * z - s * y, t * y * z + s * x, t * z * z + c },
    };
    double sp[3] = { 0.9, 1.1, -2.5 }, org[3] = { -90.5, 12.25, 40.75 };
    mat4_identity(m);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            m->m[i][j] = r[i][j] * sp[j];
        }
        m->m[i][3] = org[i];
    }
}

static double
mat_diff(const Mat4 *a, const Mat4 *b)
{
    double d = 0;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            d = fmax(d, fabs(a->m[i][j] - b->m[i][j]));
        }
    }
    return d;
}

/* A volume of type t whose bytes cover the type's range (finite floats). */
static Vol *
pattern_vol(VolType t, size_t nx, size_t ny, size_t nz)
{
    Err e;
    size_t d[3] = { nx, ny, nz };
    Vol *v = vol_new(t, d, "pattern", &e);
    if (!v) {
        return NULL;
    }
    uint32_t s = 12345u + (uint32_t)t;
    uint8_t *b = v->data;
    for (size_t i = 0; i < vol_bytes(v); i++) {
        s = s * 1103515245u + 12345u;
        b[i] = (uint8_t)(s >> 16);
    }
    for (size_t i = 0; i < vol_count(v); i++) {
        if (t == VOL_F32) {
            ((float *)v->data)[i] = (float)((double)i * 0.37 - 5.0) * (i % 7 == 0 ? 1e30f : 1);
        } else if (t == VOL_F64) {
            ((double *)v->data)[i] = ((double)i * 0.37 - 5.0) * (i % 5 == 0 ? 1e-300 : 1);
        }
    }
    return v;
}

/* NIfTI-1 header fields for hand-made fixtures. */
typedef struct H {
    int32_t sizeof_hdr;
    int16_t dim[8];
    int16_t datatype, bitpix;
    float pixdim[8];
    float vox_offset, slope, inter;
    uint8_t units;
    int16_t qcode, scode;
    float quat[6];              /* b, c, d, qoffset x, y, z */
    float srow[12];
    char magic[4];
    char descrip[81];
} H;

static void
h_default(H *h)
{
    memset(h, 0, sizeof *h);
    h->sizeof_hdr = 348;
    int16_t dim[8] = { 3, 4, 3, 2, 1, 1, 1, 1 };
    memcpy(h->dim, dim, sizeof dim);
    h->datatype = 4;
    h->bitpix = 16;
    for (int i = 0; i < 8; i++) {
        h->pixdim[i] = 1;
    }
    h->vox_offset = 352;
    h->slope = 1;
    memcpy(h->magic, "n+1", 4);
}

static void
put(uint8_t *b, size_t off, const void *v, size_t n, bool be)
{
    for (size_t i = 0; i < n; i++) {
        b[off + i] = ((const uint8_t *)v)[be ? n - 1 - i : i];
    }
}

/* Writes header (padded to pad bytes) + data to tmp file `name`. */
static const char *
h_write(const char *name, const H *h, bool be, size_t pad, const void *data, size_t n)
{
    size_t len = pad + n;
    uint8_t *b = calloc(1, len > 352 ? len : 352);
    put(b, 0, &h->sizeof_hdr, 4, be);
    for (int i = 0; i < 8; i++) {
        put(b, 40 + 2 * (size_t)i, &h->dim[i], 2, be);
        put(b, 76 + 4 * (size_t)i, &h->pixdim[i], 4, be);
    }
    put(b, 70, &h->datatype, 2, be);
    put(b, 72, &h->bitpix, 2, be);
    put(b, 108, &h->vox_offset, 4, be);
    put(b, 112, &h->slope, 4, be);
    put(b, 116, &h->inter, 4, be);
    b[123] = h->units;
    memcpy(b + 148, h->descrip, strlen(h->descrip));
    put(b, 252, &h->qcode, 2, be);
    put(b, 254, &h->scode, 2, be);
    for (int i = 0; i < 6; i++) {
        put(b, 256 + 4 * (size_t)i, &h->quat[i], 4, be);
    }
    for (int i = 0; i < 12; i++) {
        put(b, 280 + 4 * (size_t)i, &h->srow[i], 4, be);
    }
    memcpy(b + 344, h->magic, 4);
    if (n) {
        memcpy(b + pad, data, n);
    }
    const char *p = t_write_file(t_tmp(name), b, len);
    free(b);
    return p;
}

/* 4x3x2 int16 samples 0..23 (little-endian host bytes). */
static int16_t small_data[24];

static void
small_init(void)
{
    for (int i = 0; i < 24; i++) {
        small_data[i] = (int16_t)(i * 100 - 1000);
    }
}

/* Expects nii_read of path to fail with code and a message containing both
 * the file name and `part`. */
static void
expect_fail(const char *path, int frame, int code, const char *part)
{
    Err e;
    err_clear(&e);
    Vol *v = (Vol *)1;
    int rc = nii_read(&v, path, frame, &e);
    T_EQ(rc, code);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, part);
    const char *base = strrchr(path, '/');
    T_CONTAINS(e.msg, base ? base + 1 : path);
    if (rc == ERR_OK) {
        vol_unref(v);
    }
}

/* ---- round trips ---- */

static void
round_trip_every_type_order_layout(void)
{
    static const VolType types[] = { VOL_U8, VOL_I8, VOL_I16, VOL_U16,
                                     VOL_I32, VOL_U32, VOL_F32, VOL_F64 };
    static const char *const sfx[] = { ".nii", ".nii.gz", ".hdr" };
    Mat4 m;
    oblique(&m);
    int n_ok = 0;
    for (size_t t = 0; t < sizeof types / sizeof types[0]; t++) {
        Vol *v = pattern_vol(types[t], 7, 5, 3);
        T_CHECK(v != NULL);
        if (!v) {
            return;
        }
        vol_geometry_set(v, &m, VOL_XFORM_SFORM);
        v->slope = t % 2 ? 0.5 : 1.0;
        v->inter = t % 2 ? -1024.0 : 0.0;
        snprintf(v->descrip, sizeof v->descrip, "round trip %s", vol_type_name(types[t]));
        for (int be = 0; be < 2; be++) {
            for (int s = 0; s < 3; s++) {
                char name[64];
                snprintf(name, sizeof name, "rt_%s_%s%s", vol_type_name(types[t]),
                         be ? "be" : "le", sfx[s]);
                const char *p = t_tmp(name);
                Err e;
                err_clear(&e);
                T_EQ(nii_write_ex(p, v, be, &e), ERR_OK);
                Vol *r = NULL;
                T_EQ(nii_read(&r, p, -1, &e), ERR_OK);
                T_STREQ(e.msg, "");
                if (!r) {
                    continue;
                }
                T_EQ(r->type, types[t]);
                T_EQ(r->dim[0], 7);
                T_EQ(r->dim[1], 5);
                T_EQ(r->dim[2], 3);
                T_EQ(memcmp(r->data, v->data, vol_bytes(v)), 0);
                T_NEAR(mat_diff(&r->ijk_to_ras, &m), 0, 1e-5);
                T_EQ(r->xform, VOL_XFORM_SFORM);
                for (int c = 0; c < 3; c++) {
                    T_NEAR(r->spacing[c], v->spacing[c], 1e-5);
                }
                T_NEAR(r->slope, v->slope, 0);
                T_NEAR(r->inter, v->inter, 0);
                T_EQ(r->n_frames, 1);
                T_EQ(r->frame, 0);
                T_STREQ(r->descrip, v->descrip);
                T_STREQ(r->format, s == 0 ? "NIfTI-1" : s == 1 ? "NIfTI-1 (gzip)"
                                                                : "NIfTI-1 pair (.hdr/.img)");
                n_ok += memcmp(r->data, v->data, vol_bytes(v)) == 0;
                vol_unref(r);
            }
        }
        vol_unref(v);
    }
    T_EQ(n_ok, 48);
}

static void
write_byte_order_and_layout(void)
{
    Vol *v = pattern_vol(VOL_I16, 3, 2, 1);
    if (!v) {
        T_CHECK(0);
        return;
    }
    Err e;
    const char *be = t_tmp("order_be.nii"), *le = t_tmp("order_le.hdr");
    T_EQ(nii_write_ex(be, v, true, &e), ERR_OK);
    T_EQ(nii_write_ex(le, v, false, &e), ERR_OK);
    size_t n;
    uint8_t *b = slurp(be, &n);
    T_EQ(n, 352 + 12);
    if (b && n == 364) {
        T_CHECK(b[0] == 0 && b[1] == 0 && b[2] == 1 && b[3] == 0x5c);
        T_CHECK(b[40] == 0 && b[41] == 2);           /* dim[0] = 2 when nz == 1 */
        T_CHECK(memcmp(b + 344, "n+1", 4) == 0);
        T_EQ(b[123], 2);                              /* mm */
        const uint8_t *raw = v->data;
        T_CHECK(b[352] == raw[1] && b[353] == raw[0]); /* samples swapped */
    }
    free(b);
    b = slurp(le, &n);
    T_EQ(n, 352);
    if (b && n == 352) {
        T_CHECK(b[0] == 0x5c && b[1] == 1);
        T_CHECK(memcmp(b + 344, "ni1", 4) == 0);
    }
    free(b);
    b = slurp(t_tmp("order_le.img"), &n);
    T_EQ(n, 12);
    T_CHECK(b && memcmp(b, v->data, 12) == 0);
    free(b);
    /* The written volume is untouched by a big-endian write. */
    Vol *w = pattern_vol(VOL_I16, 3, 2, 1);
    T_CHECK(w && memcmp(w->data, v->data, 12) == 0);
    vol_unref(w);
    vol_unref(v);
}

/* With the sform code cleared the qform alone must give the same matrix
 * (qfac -1 for the negative determinant); with both cleared, pixdim only. */
static void
written_qform_matches_sform(void)
{
    Mat4 m;
    oblique(&m);
    Vol *v = pattern_vol(VOL_U8, 4, 4, 4);
    if (!v) {
        T_CHECK(0);
        return;
    }
    vol_geometry_set(v, &m, VOL_XFORM_QFORM);
    Err e;
    const char *p = t_tmp("qform.nii");
    T_EQ(nii_write(p, v, &e), ERR_OK);
    size_t n;
    uint8_t *b = slurp(p, &n);
    if (!b || n < 352) {
        T_CHECK(0);
        free(b);
        vol_unref(v);
        return;
    }
    float qfac;
    memcpy(&qfac, b + 76, 4);
    T_NEAR(qfac, -1, 0);
    b[254] = 0;                  /* sform_code */
    t_write_file(p, b, n);
    Vol *r = NULL;
    T_EQ(nii_read(&r, p, 0, &e), ERR_OK);
    if (r) {
        T_EQ(r->xform, VOL_XFORM_QFORM);
        T_NEAR(mat_diff(&r->ijk_to_ras, &m), 0, 1e-5);
        vol_unref(r);
    }
    b[252] = 0;                  /* qform_code */
    t_write_file(p, b, n);
    T_EQ(nii_read(&r, p, 0, &e), ERR_OK);
    if (r) {
        T_EQ(r->xform, VOL_XFORM_NONE);
        T_NEAR(r->ijk_to_ras.m[0][0], 0.9, 1e-6);
        T_NEAR(r->ijk_to_ras.m[1][1], 1.1, 1e-6);
        T_NEAR(r->ijk_to_ras.m[2][2], 2.5, 1e-6);
        T_NEAR(r->ijk_to_ras.m[0][3], 0, 0);
        T_NEAR(r->ijk_to_ras.m[0][1], 0, 0);
        vol_unref(r);
    }
    free(b);
    /* A volume without orientation is written with both codes 0. */
    vol_spacing_set(v, 0.5, 0.75, 3);
    T_EQ(nii_write(p, v, &e), ERR_OK);
    b = slurp(p, &n);
    T_CHECK(b && n == 352 + 64 && b[252] == 0 && b[254] == 0);
    free(b);
    T_EQ(nii_read(&r, p, 0, &e), ERR_OK);
    if (r) {
        T_EQ(r->xform, VOL_XFORM_NONE);
        T_NEAR(r->spacing[0], 0.5, 0);
        T_NEAR(r->spacing[1], 0.75, 0);
        T_NEAR(r->spacing[2], 3, 0);
        vol_unref(r);
    }
    vol_unref(v);
}

/* Rotations near 180 degrees exercise every branch of the quaternion code. */
static void
qform_of_half_turns(void)
{
    static const double rots[4][9] = {
        { -1, 0, 0, 0, -1, 0, 0, 0, 1 },
        { 1, 0, 0, 0, -1, 0, 0, 0, -1 },
        { -1, 0, 0, 0, 1, 0, 0, 0, -1 },
        { 0, 1, 0, 1, 0, 0, 0, 0, -1 },
    };
    for (int k = 0; k < 4; k++) {
        Vol *v = pattern_vol(VOL_U8, 2, 2, 2);
        if (!v) {
            T_CHECK(0);
            return;
        }
        Mat4 m;
        mat4_identity(&m);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                m.m[i][j] = rots[k][3 * i + j] * (j + 1);
            }
            m.m[i][3] = 10.0 * i - 7;
        }
        vol_geometry_set(v, &m, VOL_XFORM_SFORM);
        Err e;
        const char *p = t_tmp("half.nii");
        T_EQ(nii_write(p, v, &e), ERR_OK);
        size_t n;
        uint8_t *b = slurp(p, &n);
        if (b && n > 254) {
            b[254] = 0;
            t_write_file(p, b, n);
        }
        free(b);
        Vol *r = NULL;
        T_EQ(nii_read(&r, p, 0, &e), ERR_OK);
        if (r) {
            T_EQ(r->xform, VOL_XFORM_QFORM);
            T_NEAR(mat_diff(&r->ijk_to_ras, &m), 0, 1e-6);
            vol_unref(r);
        }
        vol_unref(v);
    }
}

static void
write_failures_leave_nothing(void)
{
    Vol *v = pattern_vol(VOL_I16, 4, 4, 4);
    if (!v) {
        T_CHECK(0);
        return;
    }
    Err e;
    err_clear(&e);
    const char *p = t_tmp("no_such_dir/out.nii");
    T_EQ(nii_write(p, v, &e), ERR_IO);
    T_CONTAINS(e.msg, "out.nii");
    T_CHECK(!exists(p));
    T_CHECK(!exists(t_tmp("no_such_dir")));
    T_EQ(nii_write(t_tmp("no_such_dir/out.hdr"), v, &e), ERR_IO);
    T_CONTAINS(e.msg, "out.hdr");
    /* The .img cannot replace a folder: neither file may appear. */
    mkdir(t_tmp("blocked.img"), 0755);
    T_CHECK(nii_write(t_tmp("blocked.hdr"), v, &e) != ERR_OK);
    T_CONTAINS(e.msg, "blocked.img");
    T_CHECK(!exists(t_tmp("blocked.hdr")));
    T_EQ(tmp_count(".tmp"), 0);
    vol_unref(v);
}

static void
write_replaces_existing_file(void)
{
    Err e;
    const char *p = t_tmp("replace.nii.gz");
    t_write_file(p, "old contents", 12);
    Vol *a = pattern_vol(VOL_U8, 10, 10, 10), *b = pattern_vol(VOL_F32, 3, 4, 5);
    if (!a || !b) {
        T_CHECK(0);
        vol_unref(a);
        vol_unref(b);
        return;
    }
    T_EQ(nii_write(p, a, &e), ERR_OK);
    T_EQ(nii_write(p, b, &e), ERR_OK);
    Vol *r = NULL;
    T_EQ(nii_read(&r, p, 0, &e), ERR_OK);
    if (r) {
        T_EQ(r->type, VOL_F32);
        T_EQ(r->dim[2], 5);
        T_EQ(memcmp(r->data, b->data, vol_bytes(b)), 0);
        vol_unref(r);
    }
    T_EQ(tmp_count(".tmp"), 0);
    vol_unref(a);
    vol_unref(b);
}

/* ---- hand-made headers ---- */

static void
reads_handmade_big_endian_4d(void)
{
    small_init();
    H h;
    h_default(&h);
    h.dim[0] = 4;
    h.dim[4] = 3;
    h.vox_offset = 400;          /* extension bytes to skip */
    h.slope = 0;                 /* means no scaling */
    h.inter = 7;
    h.pixdim[1] = 1500;          /* micron */
    h.pixdim[2] = 2000;
    h.pixdim[3] = -3;            /* negative: 3 micron, as nibabel reads it */
    h.units = 3 | 8;
    snprintf(h.descrip, sizeof h.descrip, "  hand\tmade  ");
    int16_t be[72];
    for (int i = 0; i < 72; i++) {
        uint16_t u = (uint16_t)(i * 3 - 50);
        be[i] = (int16_t)(uint16_t)((u >> 8) | (u << 8));
    }
    const char *p = h_write("hand4d.nii", &h, true, 400, be, sizeof be);
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, 2, &e), ERR_OK);
    if (v) {
        T_EQ(v->n_frames, 3);
        T_EQ(v->frame, 2);
        T_EQ(vol_raw_at(v, 0), 48 * 3 - 50);
        T_EQ(vol_raw_at(v, 23), 71 * 3 - 50);
        T_NEAR(v->slope, 1, 0);
        T_NEAR(v->inter, 0, 0);
        T_NEAR(v->spacing[0], 1.5, 1e-9);
        T_NEAR(v->spacing[1], 2.0, 1e-9);
        T_NEAR(v->spacing[2], 0.003, 1e-12);
        T_CONTAINS(v->warn, "negative voxel size pixdim[3] = -3");
        T_CHECK(vol_spacing_known(v));
        T_EQ(v->xform, VOL_XFORM_NONE);
        T_STREQ(v->descrip, "hand made");
        vol_unref(v);
    }
    expect_fail(p, 3, ERR_RANGE, "the file has 3 frames");
    expect_fail(p, -2, ERR_RANGE, "frame -2 is out of range");
}

/* pixdim with no qform or sform (issue 14): negative sizes by their absolute
 * values with a warning; NaN, Inf and 0 are 1 mm stand-ins with the spacing
 * marked unknown; a qform takes the same sizes; an sform needs no pixdim. */
static void
pixdim_negative_and_unusable(void)
{
    small_init();
    static const struct {
        float p[3];
        short qcode, scode;
        double want[3];
        const char *warn, *unknown;
    } c[] = {
        { { -1, -2, -3 }, 0, 0, { 1, 2, 3 }, "pixdim[1] = -1, pixdim[2] = -2, pixdim[3] = -3: "
          "the absolute values are used", "" },
        { { NAN, 2, 3 }, 0, 0, { 1, 2, 3 }, "voxel size unknown (pixdim[1] = nan",
          "pixdim[1] = nan in the header" },
        { { 2, INFINITY, 0 }, 0, 0, { 2, 1, 1 }, "pixdim[2] = inf, pixdim[3] = 0",
          "pixdim[2] = inf, pixdim[3] = 0 in the header" },
        { { 2, -3, 0 }, 1, 0, { 2, 3, 1 }, "pixdim[2] = -3", "pixdim[3] = 0 in the header" },
        { { 0, 0, 0 }, 0, 1, { 1, 1, 1 }, "", "" }, /* srow_x: (1,0,0) ... */
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        H h;
        h_default(&h);
        for (int k = 0; k < 3; k++) {
            h.pixdim[k + 1] = c[i].p[k];
        }
        h.qcode = c[i].qcode;
        h.scode = c[i].scode;
        h.srow[0] = h.srow[5] = h.srow[10] = 1;
        const char *p = h_write("pixdim.nii", &h, false, 352, small_data, sizeof small_data);
        Vol *v = NULL;
        Err e;
        T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
        if (!v) {
            continue;
        }
        for (int k = 0; k < 3; k++) {
            T_NEAR(v->spacing[k], c[i].want[k], 1e-9);
        }
        T_CONTAINS(v->warn, c[i].warn);
        T_CONTAINS(v->spacing_unknown, c[i].unknown);
        T_EQ(vol_spacing_known(v), c[i].unknown[0] == '\0');
        T_EQ(v->warn[0] == '\0', c[i].warn[0] == '\0');
        vol_unref(v);
    }
}

/* example4d.nii.gz's quaternion with the sform cleared.  Its a is below float
 * precision (1 - b^2 - c^2 - d^2 = 1e-9), so like nifti1_io we take a = 0, which
 * agrees with the file's sform to 1e-7; nibabel keeps a = 3e-5 and is 1.3e-4 off
 * in m[2][0].  The values are the nifti1_io formula evaluated in numpy. */
static void
reads_qform_like_nibabel(void)
{
    small_init();
    H h;
    h_default(&h);
    h.qcode = 1;
    h.scode = 0;
    float q[6] = { -1.9451068e-26f, -0.9967085f, -0.08106874f, 117.8551f, -35.722942f,
                   -7.2487984f };
    memcpy(h.quat, q, sizeof q);
    h.pixdim[0] = -1;
    h.pixdim[1] = 2;
    h.pixdim[2] = 2;
    h.pixdim[3] = 2.1999990940093994f;
    h.units = 2;
    const char *p = h_write("qform.nii", &h, false, 352, small_data, sizeof small_data);
    static const double want[3][4] = {
        { -2, 0, 0, 117.855103 },
        { 0, 1.97371144, -0.355528225, -35.7229424 },
        { 0, 0.32320761, 2.17108169, -7.24879837 },
    };
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, -1, &e), ERR_OK);
    if (v) {
        T_EQ(v->xform, VOL_XFORM_QFORM);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 4; j++) {
                T_NEAR(v->ijk_to_ras.m[i][j], want[i][j], 1e-6);
            }
        }
        T_EQ(vol_raw_at(v, 23), 1300);
        vol_unref(v);
    }
    /* Same in metres: everything scaled to mm. */
    h.units = 1;
    h.pixdim[1] = h.pixdim[2] = 0.002f;
    h.pixdim[3] = 0.0022f;
    for (int i = 3; i < 6; i++) {
        h.quat[i] /= 1000;
    }
    p = h_write("qform_m.nii", &h, false, 352, small_data, sizeof small_data);
    T_EQ(nii_read(&v, p, -1, &e), ERR_OK);
    if (v) {
        T_NEAR(v->ijk_to_ras.m[1][1], 1.97371144, 1e-5);
        T_NEAR(v->ijk_to_ras.m[0][3], 117.855103, 1e-4);
        T_NEAR(v->spacing[2], 2.2, 1e-5);
        vol_unref(v);
    }
}

/* A singular sform falls back to the qform; a NaN qform then to pixdim. */
static void
broken_orientation_falls_back(void)
{
    small_init();
    H h;
    h_default(&h);
    h.scode = 1;
    h.srow[0] = 1;               /* rank 1: singular */
    h.qcode = 1;
    h.quat[3] = 5;
    h.pixdim[1] = 3;
    const char *p = h_write("fallback.nii", &h, false, 352, small_data, sizeof small_data);
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (v) {
        T_EQ(v->xform, VOL_XFORM_QFORM);
        T_NEAR(v->ijk_to_ras.m[0][3], 5, 0);
        T_NEAR(v->ijk_to_ras.m[0][0], 3, 0);
        vol_unref(v);
    }
    h.quat[0] = NAN;
    p = h_write("fallback2.nii", &h, false, 352, small_data, sizeof small_data);
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (v) {
        T_EQ(v->xform, VOL_XFORM_NONE);
        T_NEAR(v->ijk_to_ras.m[0][3], 0, 0);
        T_NEAR(v->spacing[0], 3, 0);
        T_NEAR(v->spacing[1], 1, 0);
        vol_unref(v);
    }
    /* Scaling kept when the slope is valid. */
    h.slope = 2.5f;
    h.inter = -3;
    p = h_write("scaled.nii", &h, false, 352, small_data, sizeof small_data);
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (v) {
        T_NEAR(v->slope, 2.5, 0);
        T_NEAR(v->inter, -3, 0);
        T_NEAR(vol_value_at(v, 1), -900 * 2.5 - 3, 0);
        vol_unref(v);
    }
}

static void
pair_given_by_either_name(void)
{
    small_init();
    H h;
    h_default(&h);
    memcpy(h.magic, "ni1", 4);
    h.vox_offset = 0;
    const char *hp = h_write("pair.hdr", &h, false, 348, NULL, 0);
    t_write_file(t_tmp("pair.img"), small_data, sizeof small_data);
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, hp, 0, &e), ERR_OK);
    if (v) {
        T_EQ(vol_raw_at(v, 5), -500);
        T_STREQ(v->format, "NIfTI-1 pair (.hdr/.img)");
        vol_unref(v);
    }
    T_EQ(nii_read(&v, t_tmp("pair.img"), 0, &e), ERR_OK);
    if (v) {
        T_EQ(vol_raw_at(v, 23), 1300);
        vol_unref(v);
    }
    /* Compressed pair written by us, read by the .img.gz name. */
    Vol *w = pattern_vol(VOL_U16, 5, 4, 3);
    if (w) {
        T_EQ(nii_write(t_tmp("pairz.hdr.gz"), w, &e), ERR_OK);
        T_CHECK(exists(t_tmp("pairz.img.gz")));
        T_EQ(nii_read(&v, t_tmp("pairz.img.gz"), 0, &e), ERR_OK);
        if (v) {
            T_EQ(memcmp(v->data, w->data, vol_bytes(w)), 0);
            vol_unref(v);
        }
        vol_unref(w);
    }
    /* A .hdr whose .img is missing, and an .img without a .hdr. */
    const char *lone = h_write("lone.hdr", &h, false, 348, NULL, 0);
    expect_fail(lone, 0, ERR_IO, "lone.img is missing");
    t_write_file(t_tmp("orphan.img"), small_data, sizeof small_data);
    expect_fail(t_tmp("orphan.img"), 0, ERR_IO, "orphan.hdr is missing");
}

static void
probe_by_name_and_content(void)
{
    small_init();
    T_CHECK(nii_probe("x/y.nii"));
    T_CHECK(nii_probe("Y.NII.GZ"));
    T_CHECK(nii_probe("a.hdr"));
    T_CHECK(nii_probe("a.img.gz"));
    T_CHECK(!nii_probe("a.mha"));
    H h;
    h_default(&h);
    const char *p = h_write("noext", &h, false, 352, small_data, sizeof small_data);
    T_CHECK(nii_probe(p));
    p = h_write("noext_be", &h, true, 352, small_data, sizeof small_data);
    T_CHECK(nii_probe(p));
    T_CHECK(!nii_probe(t_write_file(t_tmp("text"), "hello world, not a scan", 23)));
    T_CHECK(!nii_probe(t_tmp("does_not_exist")));
}

/* ---- malformed input ---- */

static void
malformed_headers(void)
{
    small_init();
    H h;
    const char *p;

    h_default(&h);
    p = h_write("trunc_hdr.nii", &h, false, 352, small_data, sizeof small_data);
    size_t n;
    uint8_t *b = slurp(p, &n);
    if (b) {
        t_write_file(p, b, 200);
        free(b);
    }
    expect_fail(p, 0, ERR_FORMAT, "file ends after 200 bytes while reading the header");

    p = h_write("trunc_data.nii", &h, false, 352, small_data, 30);
    expect_fail(p, 0, ERR_FORMAT, "while reading voxel data");

    h_default(&h);
    h.dim[1] = 0;
    p = h_write("dim0.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_FORMAT, "dim[1] = 0; every dimension must be >= 1");

    h_default(&h);
    h.dim[2] = -5;
    p = h_write("dimneg.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_FORMAT, "dim[2] = -5");

    h_default(&h);
    h.dim[0] = 9;
    p = h_write("ndim.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_FORMAT, "dim[0] = 9");

    h_default(&h);
    h.dim[0] = 5;
    h.dim[5] = 2;
    p = h_write("dim5.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "more than 4 dimensions");

    h_default(&h);
    h.dim[1] = h.dim[2] = h.dim[3] = 32767;
    h.datatype = 64;
    h.bitpix = 64;
    p = h_write("huge.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_NOMEM, "would need");

    h_default(&h);
    h.vox_offset = 100;
    p = h_write("voxoff.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_FORMAT, "vox_offset 100 is inside the header");

    h.vox_offset = NAN;
    p = h_write("voxnan.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_FORMAT, "vox_offset");

    h_default(&h);
    h.datatype = 999;
    p = h_write("dtype.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "unknown datatype code 999");

    h.datatype = 32;
    h.bitpix = 64;
    p = h_write("complex.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "datatype 32 (complex64) is not supported");

    h.datatype = 128;
    h.bitpix = 24;
    p = h_write("rgb.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "(rgb24)");

    h_default(&h);
    h.bitpix = 8;
    p = h_write("bitpix.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_FORMAT, "bitpix 8 but datatype 4 (int16) has 16 bits");

    h_default(&h);
    h.sizeof_hdr = 540;
    p = h_write("nifti2.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "NIfTI-2 is not supported");
    p = h_write("nifti2be.nii", &h, true, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "NIfTI-2 is not supported");

    h_default(&h);
    memcpy(h.magic, "\0\0\0\0", 4);
    p = h_write("analyze.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 0, ERR_UNSUPPORTED, "not a NIfTI-1 file");

    char junk[2000];
    for (size_t i = 0; i < sizeof junk; i++) {
        junk[i] = (char)(i * 7 + 3);
    }
    p = t_write_file(t_tmp("junk.nii"), junk, sizeof junk);
    expect_fail(p, 0, ERR_FORMAT, "not a NIfTI-1 file");
    p = t_write_file(t_tmp("tiny.nii"), "ab", 2);
    expect_fail(p, 0, ERR_FORMAT, "not a NIfTI-1 file");
    p = t_write_file(t_tmp("empty.nii"), "", 0);
    expect_fail(p, 0, ERR_FORMAT, "not a NIfTI-1 file");
    expect_fail(t_tmp("missing.nii"), 0, ERR_IO, "cannot open");

    h_default(&h);
    p = h_write("frame.nii", &h, false, 352, small_data, sizeof small_data);
    expect_fail(p, 1, ERR_RANGE, "the file has 1 frame (0 to 0)");
}

/* Flips 16 bytes in the middle of a written .nii.gz and expects an error. */
static void
corrupt_one(Vol *v, const char *name)
{
    Err e;
    const char *p = t_tmp(name);
    T_EQ(nii_write(p, v, &e), ERR_OK);
    size_t n;
    uint8_t *b = slurp(p, &n);
    T_CHECK(b && n > 1000);
    if (b && n > 1000) {
        for (size_t i = n / 2; i < n / 2 + 16; i++) {
            b[i] ^= 0x5a;
        }
        t_write_file(p, b, n);
        expect_fail(p, 0, ERR_FORMAT, "gzip data");
        /* A truncated stream is an error too. */
        t_write_file(p, b, n / 3);
        expect_fail(p, 0, ERR_FORMAT, "gzip stream is truncated");
    }
    free(b);
}

static void
corrupt_gzip_is_an_error(void)
{
    /* Random samples are stored uncompressed inside the deflate stream, so
     * only the CRC in the gzip trailer can notice the flipped bytes. */
    Vol *v = pattern_vol(VOL_I16, 100, 100, 50);
    if (v) {
        corrupt_one(v, "corrupt_stored.nii.gz");
        /* Smooth samples compress: the flips land in Huffman-coded data. */
        for (size_t i = 0; i < vol_count(v); i++) {
            ((int16_t *)v->data)[i] = (int16_t)(i / 97 % 300);
        }
        corrupt_one(v, "corrupt_deflate.nii.gz");
    }
    T_CHECK(v != NULL);
    vol_unref(v);
}

/* Injected allocation failures are reported, leak nothing and leave no file. */
static void
allocation_failures(void)
{
    small_init();
    H h;
    h_default(&h);
    const char *p = h_write("alloc.nii", &h, false, 352, small_data, sizeof small_data);
    int n_fail = 0;
    for (int k = 1; k <= 3; k++) {
        Err e;
        err_clear(&e);
        Vol *v = NULL;
        alloc_fail_after(k);
        int rc = nii_read(&v, p, 0, &e);
        alloc_fail_after(0);
        T_CHECK(rc == ERR_OK || rc == ERR_NOMEM);
        T_CHECK((rc == ERR_OK) == (v != NULL));
        n_fail += rc == ERR_NOMEM;
        vol_unref(v);
    }
    T_EQ(n_fail, 2);             /* the volume record and its samples */
    Vol *v = pattern_vol(VOL_F64, 4, 4, 4);
    if (v) {
        Err e;
        const char *q = t_tmp("alloc_be.nii");
        alloc_fail_after(1);     /* the byte-swap buffer */
        T_EQ(nii_write_ex(q, v, true, &e), ERR_NOMEM);
        alloc_fail_after(0);
        T_CHECK(!exists(q));
        T_EQ(tmp_count("alloc_be.nii.tmp"), 0);
        vol_unref(v);
    }
}

/* ---- the samples (reference values from nibabel 5.0) ---- */

static double
vol_sum(const Vol *v)
{
    double s = 0;
    for (size_t i = 0; i < vol_count(v); i++) {
        s += vol_raw_at(v, i);
    }
    return s;
}

static void
check_matrix(const Vol *v, const double want[3][4], double tol)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 4; j++) {
            T_NEAR(v->ijk_to_ras.m[i][j], want[i][j], tol);
        }
    }
}

static void
sample_ch2(void)
{
    const char *p = t_sample("ch2.nii.gz");
    if (!p) {
        return;
    }
    T_CHECK(nii_probe(p));
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, -1, &e), ERR_OK);
    if (!v) {
        return;
    }
    static const double want[3][4] = {
        { 1, 0, 0, -90 }, { 0, 1, 0, -125 }, { 0, 0, 1, -71 },
    };
    T_EQ(v->dim[0], 181);
    T_EQ(v->dim[1], 217);
    T_EQ(v->dim[2], 181);
    T_EQ(v->type, VOL_U8);
    T_EQ(v->xform, VOL_XFORM_SFORM);
    check_matrix(v, want, 0);
    T_NEAR(v->spacing[0], 1, 0);
    T_NEAR(v->spacing[2], 1, 0);
    T_EQ(vol_raw_at(v, vol_index(v, 90, 108, 90)), 33);
    T_EQ(vol_raw_at(v, vol_index(v, 100, 120, 60)), 100);
    T_EQ(vol_raw_at(v, vol_index(v, 45, 150, 100)), 87);
    T_EQ(vol_raw_at(v, 0), 0);
    T_NEAR(vol_sum(v), 317151210, 0);
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, 0, 0);
    T_EQ(v->n_frames, 1);
    T_STREQ(v->format, "NIfTI-1 (gzip)");
    T_STREQ(v->descrip, "spm - algebra");
    vol_unref(v);
}

static void
sample_stent(void)
{
    const char *p = t_sample("stent.nii.gz");
    if (!p) {
        return;
    }
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (!v) {
        return;
    }
    static const double want[3][4] = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 } };
    T_EQ(v->dim[0], 128);
    T_EQ(v->dim[1], 128);
    T_EQ(v->dim[2], 256);
    T_EQ(v->type, VOL_I16);
    /* The file has qform_code 0 and sform_code 2 with an identity srow. */
    T_EQ(v->xform, VOL_XFORM_SFORM);
    check_matrix(v, want, 0);
    T_EQ(vol_raw_at(v, vol_index(v, 10, 20, 30)), 62);
    T_EQ(vol_raw_at(v, vol_index(v, 100, 50, 200)), 62);
    T_EQ(vol_raw_at(v, vol_index(v, 64, 64, 128)), 0);
    T_NEAR(vol_sum(v), 148470906, 0);
    T_STREQ(v->descrip, "imageio stent.npz; voxel size unknown (1mm placeholder)");
    vol_unref(v);
}

static void
sample_example4d(void)
{
    const char *p = t_sample("example4d.nii.gz");
    if (!p) {
        return;
    }
    Err e;
    Vol *a = NULL, *b = NULL;
    T_EQ(nii_read(&a, p, -1, &e), ERR_OK);
    T_EQ(nii_read(&b, p, 1, &e), ERR_OK);
    if (!a || !b) {
        vol_unref(a);
        vol_unref(b);
        return;
    }
    static const double want[3][4] = {
        { -2, 6.71471565e-19, 9.08102451e-18, 117.855103 },
        { -6.71471565e-19, 1.97371149, -0.355528235, -35.7229424 },
        { 8.25548089e-18, 0.323207617, 2.17108178, -7.24879837 },
    };
    T_EQ(a->dim[0], 128);
    T_EQ(a->dim[1], 96);
    T_EQ(a->dim[2], 24);
    T_EQ(a->type, VOL_I16);
    T_EQ(a->n_frames, 2);
    T_EQ(a->frame, 0);
    T_EQ(b->frame, 1);
    T_EQ(a->xform, VOL_XFORM_SFORM);
    check_matrix(a, want, 1e-6);
    T_NEAR(a->spacing[0], 2, 1e-6);
    T_NEAR(a->spacing[1], 2, 1e-6);
    T_NEAR(a->spacing[2], 2.2, 1e-5);
    T_EQ(vol_raw_at(a, vol_index(a, 64, 48, 12)), 265);
    T_EQ(vol_raw_at(b, vol_index(b, 64, 48, 12)), 266);
    T_EQ(vol_raw_at(a, vol_index(a, 30, 40, 10)), 93);
    T_EQ(vol_raw_at(b, vol_index(b, 30, 40, 10)), 98);
    T_NEAR(vol_sum(a), 50994397, 0);
    T_NEAR(vol_sum(b), 50990959, 0);
    T_CHECK(memcmp(a->data, b->data, vol_bytes(a)) != 0);
    T_STREQ(a->descrip, "FSL3.3");
    vol_unref(a);
    vol_unref(b);
    expect_fail(p, 2, ERR_RANGE, "the file has 2 frames (0 to 1)");
}

static void
sample_small_64d(void)
{
    const char *p = t_sample("small_64D.nii");
    if (!p) {
        return;
    }
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, 64, &e), ERR_OK);
    if (!v) {
        return;
    }
    static const double want[3][4] = {
        { 0, -2, 0, 20 },
        { -1.939744, 0, -0.48723051, 25.1705437 },
        { -0.487230003, 0, 1.93974388, 12.3204947 },
    };
    T_EQ(v->dim[0], 10);
    T_EQ(v->dim[2], 10);
    T_EQ(v->n_frames, 65);
    T_EQ(v->frame, 64);
    check_matrix(v, want, 1e-6);
    T_EQ(vol_raw_at(v, vol_index(v, 5, 5, 5)), 79);
    T_NEAR(vol_sum(v), 85031, 0);
    T_STREQ(v->format, "NIfTI-1");
    T_STREQ(v->descrip, "");
    vol_unref(v);
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (v) {
        T_EQ(vol_raw_at(v, vol_index(v, 5, 5, 5)), 140);
        T_NEAR(vol_sum(v), 378474, 0);
        vol_unref(v);
    }
    T_EQ(nii_read(&v, p, 10, &e), ERR_OK);
    if (v) {
        T_EQ(vol_raw_at(v, vol_index(v, 2, 3, 4)), 81);
        vol_unref(v);
    }
    expect_fail(p, 65, ERR_RANGE, "65 frames");
}

static void
sample_aniso(void)
{
    const char *p = t_sample("aniso_vox.nii.gz");
    if (!p) {
        return;
    }
    Err e;
    Vol *v = NULL;
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (!v) {
        return;
    }
    static const double want[3][4] = {
        { -3.99978662, -5.81755376e-06, -0.0516360588, 118.763443 },
        { 0.0239939056, -3.25639296, -2.90348101, 132.198181 },
        { -0.0336260833, -2.32290864, 4.07027435, 22.8195553 },
    };
    T_EQ(v->dim[0], 58);
    T_EQ(v->dim[1], 58);
    T_EQ(v->dim[2], 24);
    check_matrix(v, want, 1e-6);
    T_NEAR(v->spacing[0], 4, 1e-6);
    T_NEAR(v->spacing[1], 4, 1e-6);
    T_NEAR(v->spacing[2], 5, 1e-6);
    T_EQ(vol_raw_at(v, vol_index(v, 29, 29, 12)), 900);
    T_EQ(vol_raw_at(v, vol_index(v, 10, 20, 5)), 19);
    T_EQ(vol_raw_at(v, vol_index(v, 40, 30, 20)), 352);
    T_NEAR(vol_sum(v), 7763280, 0);
    vol_unref(v);
}

/* A sample written back and re-read is identical. */
static void
sample_rewrite_is_exact(void)
{
    const char *p = t_sample("aniso_vox.nii.gz");
    if (!p) {
        return;
    }
    Err e;
    Vol *v = NULL, *r = NULL;
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    if (!v) {
        return;
    }
    const char *q = t_tmp("aniso_copy_be.nii.gz");
    T_EQ(nii_write_ex(q, v, true, &e), ERR_OK);
    T_EQ(nii_read(&r, q, 0, &e), ERR_OK);
    if (r) {
        T_EQ(memcmp(r->data, v->data, vol_bytes(v)), 0);
        T_NEAR(mat_diff(&r->ijk_to_ras, &v->ijk_to_ras), 0, 1e-5);
        vol_unref(r);
    }
    vol_unref(v);
}

void t_nii(void);

void
t_nii(void)
{
    T_RUN(round_trip_every_type_order_layout);
    T_RUN(write_byte_order_and_layout);
    T_RUN(written_qform_matches_sform);
    T_RUN(qform_of_half_turns);
    T_RUN(write_failures_leave_nothing);
    T_RUN(write_replaces_existing_file);
    T_RUN(reads_handmade_big_endian_4d);
    T_RUN(pixdim_negative_and_unusable);
    T_RUN(reads_qform_like_nibabel);
    T_RUN(broken_orientation_falls_back);
    T_RUN(pair_given_by_either_name);
    T_RUN(probe_by_name_and_content);
    T_RUN(malformed_headers);
    T_RUN(corrupt_gzip_is_an_error);
    T_RUN(allocation_failures);
    T_RUN(sample_ch2);
    T_RUN(sample_stent);
    T_RUN(sample_example4d);
    T_RUN(sample_small_64d);
    T_RUN(sample_aniso);
    T_RUN(sample_rewrite_is_exact);
}
