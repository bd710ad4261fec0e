/* t_vol.c - vol_check, the one gate a volume from outside passes (issue 14),
 * and the unknown-spacing and warning fields. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/vol.h"
#include "io/mha.h"
#include "io/vio.h"
#include "t.h"

static Vol *
tiny(void)
{
    size_t d[3] = { 2, 3, 4 };
    Vol *v = vol_new(VOL_I16, d, "tiny", NULL);
    if (v) {
        memset(v->data, 0, vol_bytes(v));
    }
    return v;
}

/* Spacing beyond 1e-6..1e6 mm, or not finite, is refused naming the value. */
static void
spacing_bounds(void)
{
    Vol *v = tiny();
    if (!v) {
        T_CHECK(0);
        return;
    }
    Err e;
    T_EQ(vol_check(v, "f.mha", &e), ERR_OK);
    static const double bad[] = { 1e200, 1e308, 1e7, 1e-7, 0, NAN, INFINITY };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        vol_spacing_set(v, 1, bad[i], 1);
        T_EQ(vol_check(v, "f.mha", &e), ERR_RANGE);
        T_CONTAINS(e.msg, "f.mha: voxel spacing");
        T_CONTAINS(e.msg, "out of range 1e-06 .. 1e+06 (y axis)");
    }
    vol_spacing_set(v, 1e200, 1, 1);
    T_EQ(vol_check(v, "f.mha", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "voxel spacing 1e+200 mm"); /* the value, not inf */
    vol_spacing_set(v, 1e-6, 1e6, 1); /* the bounds themselves are fine */
    T_EQ(vol_check(v, "f.mha", &e), ERR_OK);
    vol_unref(v);
}

/* A non-finite, flat or non-affine matrix is refused. */
static void
matrix_checks(void)
{
    Vol *v = tiny();
    if (!v) {
        T_CHECK(0);
        return;
    }
    Err e;
    Mat4 m;
    mat4_identity(&m);
    m.m[0][3] = NAN;
    vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    T_EQ(vol_check(v, "f", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "matrix holds nan");
    mat4_identity(&m);
    m.m[0][1] = 1; /* column 1 = (1,1,0), column 0 = (1,0,0): fine */
    vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    T_EQ(vol_check(v, "f", &e), ERR_OK);
    m.m[1][1] = 0; /* column 1 = column 0: flat */
    vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    T_EQ(vol_check(v, "f", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "singular");
    mat4_identity(&m);
    m.m[3][0] = 1;
    vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    T_EQ(vol_check(v, "f", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "not affine");
    vol_unref(v);
}

/* Random geometries over 12 orders of magnitude, rotated, mirrored and
 * sheared: vol_check accepts exactly those within the bounds with
 * independent columns. */
static void
random_geometries(void)
{
    Vol *v = tiny();
    if (!v) {
        T_CHECK(0);
        return;
    }
    srand(14);
    int ok = 0, refused = 0;
    for (int t = 0; t < 2000; t++) {
        Mat4 m;
        mat4_identity(&m);
        for (int c = 0; c < 3; c++) {
            double s = pow(10.0, -7.0 + 14.0 * rand() / (double)RAND_MAX);
            for (int r = 0; r < 3; r++) {
                double x = (r == c ? 1.0 : 0.0) + 0.6 * (rand() / (double)RAND_MAX - 0.5);
                m.m[r][c] = (rand() & 1 ? -1 : 1) * s * x;
            }
        }
        vol_geometry_set(v, &m, VOL_XFORM_HEADER);
        bool in = true;
        for (int c = 0; c < 3; c++) {
            in &= v->spacing[c] >= VOL_SPACING_MIN && v->spacing[c] <= VOL_SPACING_MAX;
        }
        Err e;
        int rc = vol_check(v, "g", &e);
        /* shear up to 0.3 per entry keeps the columns well apart */
        T_EQ(rc, in ? ERR_OK : ERR_RANGE);
        ok += rc == ERR_OK;
        refused += rc != ERR_OK;
    }
    T_CHECK(ok > 100 && refused > 100);
    vol_unref(v);
}

/* The gate is in vio_read: a MetaImage with ElementSpacing 1e200 is refused
 * by name (it crashed `render` before, issue 14). */
static void
vio_read_checks(void)
{
    const char *p = t_tmp("big.mha");
    FILE *f = fopen(p, "wb");
    if (!f) {
        T_CHECK(0);
        return;
    }
    fputs("NDims = 3\nDimSize = 2 2 2\nElementSpacing = 1e200 1e200 1\n"
          "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", f);
    fwrite("\1\2\3\4\5\6\7\10", 1, 8, f);
    fclose(f);
    Vol *v = (Vol *)1;
    Err e;
    T_EQ(vio_read(&v, p, NULL, &e), ERR_RANGE);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "big.mha: voxel spacing 1e+200 mm is out of range");
}

/* Unknown spacing: measures refuse it; a derived volume keeps the mark. */
static void
unknown_spacing_and_warnings(void)
{
    Vol *v = tiny();
    if (!v) {
        T_CHECK(0);
        return;
    }
    Err e;
    T_CHECK(vol_spacing_known(v));
    T_EQ(vol_mm_check(v, "area", &e), ERR_OK);
    vol_spacing_unknown_set(v, "pixdim[1] is nan");
    T_CHECK(!vol_spacing_known(v));
    T_EQ(vol_mm_check(v, "area", &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "area needs the voxel size in mm");
    T_CONTAINS(e.msg, "pixdim[1] is nan");
    T_CONTAINS(v->warn, "voxel size unknown (pixdim[1] is nan)");
    Vol *w = vol_new_like(v, VOL_F32, &e);
    if (w) {
        T_CHECK(!vol_spacing_known(w));
        vol_unref(w);
    }
    /* warnings join with "; " and a full buffer keeps what fits */
    for (int i = 0; i < 100; i++) {
        vol_warn(v, "warning %d", i);
    }
    T_CHECK(strlen(v->warn) < sizeof v->warn);
    T_CONTAINS(v->warn, "; warning 0; warning 1");
    vol_unref(v);
}

void t_vol(void);
void
t_vol(void)
{
    T_RUN(spacing_bounds);
    T_RUN(matrix_checks);
    T_RUN(random_geometries);
    T_RUN(vio_read_checks);
    T_RUN(unknown_spacing_and_warnings);
}
