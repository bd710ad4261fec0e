/* Tests of the core types: errors, allocation limits, volumes, images, meshes. */
#include <math.h>
#include <string.h>

#include "core/alloc.h"
#include "core/err.h"
#include "core/img.h"
#include "core/mat.h"
#include "core/mesh.h"
#include "core/pix.h"
#include "core/vol.h"
#include "io/rfile.h"
#include "t.h"

static void
err_wrap_keeps_code(void)
{
    Err e;
    err_clear(&e);
    T_EQ(err_set(&e, ERR_FORMAT, "%s: bad %d", "x.nii", 3), ERR_FORMAT);
    err_wrap(&e, "loading");
    T_STREQ(e.msg, "loading: x.nii: bad 3");
    T_EQ(e.code, ERR_FORMAT);
    T_EQ(err_set(NULL, ERR_IO, "dropped"), ERR_IO);
}

static void
alloc_refuses_overflow_and_limit(void)
{
    Err e;
    err_clear(&e);
    T_CHECK(alloc_array(SIZE_MAX / 2, 4, "huge", &e) == NULL);
    T_EQ(e.code, ERR_NOMEM);
    size_t old = alloc_limit_get();
    alloc_limit_set(1000);
    T_CHECK(alloc_array(2000, 1, "big buffer", &e) == NULL);
    T_CONTAINS(e.msg, "big buffer would need");
    alloc_limit_set(old);
    alloc_fail_after(1);
    T_CHECK(alloc_array(10, 1, "x", &e) == NULL);
    T_CONTAINS(e.msg, "injected");
    void *p = alloc_array(10, 1, "x", &e);
    T_CHECK(p != NULL);
    alloc_free(p);
}

static void
vol_dims_checked_before_alloc(void)
{
    Err e;
    int64_t zero[3] = { 10, 0, 5 }, neg[3] = { -3, 4, 5 }, big[3] = { 70000, 2, 2 };
    int64_t huge[3] = { 65535, 65535, 65535 }, ok[3] = { 181, 217, 181 };
    T_EQ(vol_dims_check(zero, VOL_I16, "a.nii", &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "a.nii: y dimension is 0");
    T_EQ(vol_dims_check(neg, VOL_I16, "a.nii", &e), ERR_FORMAT);
    T_EQ(vol_dims_check(big, VOL_I16, "a.nii", &e), ERR_RANGE);
    T_EQ(vol_dims_check(huge, VOL_F64, "a.nii", &e), ERR_NOMEM);
    T_CONTAINS(e.msg, "would need");
    T_EQ(vol_dims_check(ok, VOL_U8, "a.nii", &e), ERR_OK);
}

static void
vol_values_apply_scaling(void)
{
    Err e;
    size_t d[3] = { 4, 3, 2 };
    Vol *v = vol_new(VOL_I16, d, "t", &e);
    T_CHECK(v != NULL);
    if (!v) {
        return;
    }
    int16_t *s = v->data;
    for (size_t i = 0; i < vol_count(v); i++) {
        s[i] = (int16_t)(i * 10 - 50);
    }
    v->slope = 0.5;
    v->inter = -1024;
    const float *f = vol_values(v, &e);
    T_CHECK(f != NULL);
    T_NEAR(f[0], -50 * 0.5 - 1024, 0);
    T_NEAR(f[23], (230 - 50) * 0.5 - 1024, 0);
    T_CHECK(vol_values(v, &e) == f); /* made once */
    double lo, hi;
    vol_range(v, &lo, &hi);
    T_NEAR(lo, -1049, 0);
    T_NEAR(hi, -934, 0);
    vol_ref(v);
    vol_unref(v);
    vol_unref(v);
}

static void
vol_f32_view_aliases_data(void)
{
    Err e;
    size_t d[3] = { 2, 2, 2 };
    Vol *v = vol_new(VOL_F32, d, "t", &e);
    T_CHECK(v && vol_values(v, &e) == (const float *)v->data);
    vol_unref(v);
}

static void
mat_inverse_roundtrip(void)
{
    Mat4 a, inv, id;
    mat4_identity(&a);
    a.m[0][0] = -0.9; a.m[0][1] = 0.1; a.m[0][3] = 90;
    a.m[1][1] = 1.2; a.m[1][2] = 0.3; a.m[1][3] = -126;
    a.m[2][0] = 0.2; a.m[2][2] = 2.5; a.m[2][3] = -72;
    T_CHECK(mat4_invert(&inv, &a));
    mat4_mul(&id, &a, &inv);
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            T_NEAR(id.m[i][j], i == j ? 1 : 0, 1e-12);
        }
    }
    T_NEAR(mat4_col_norm(&a, 0), sqrt(0.81 + 0.04), 1e-12);
    Mat4 sing;
    memset(&sing, 0, sizeof sing);
    T_CHECK(!mat4_invert(&inv, &sing));
    T_CHECK(!mat4_is_valid_affine(&sing));
}

static void
pix_window_and_outside(void)
{
    Err e;
    Img *im = img_new(3, 1, 1, &e);
    T_CHECK(im != NULL);
    if (!im) {
        return;
    }
    im->data[0] = -100;
    im->data[1] = 50;
    im->data[2] = NAN;
    Pix *p = pix_from_img(im, 0, 100, &e);
    T_CHECK(p && p->nc == 3);
    if (p) {
        T_EQ(p->data[0], 0);
        T_NEAR(p->data[3], 127.5, 0.5);
        T_EQ(p->data[6], PIX_OUTSIDE_RGB[0]);
        T_EQ(p->data[8], PIX_OUTSIDE_RGB[2]);
    }
    pix_free(p);
    T_CHECK(img_new(0, 5, 1, &e) == NULL);
    T_CHECK(img_new(5, 5, 2, &e) == NULL);
    img_free(im);
}

static void
mesh_grows(void)
{
    Err e;
    Mesh m;
    mesh_init(&m);
    for (int i = 0; i < 5000; i++) {
        float p[3] = { (float)i, 0, 0 };
        T_EQ(mesh_vert_add(&m, p, NULL, &e), i);
    }
    T_EQ(mesh_tri_add(&m, 0, 1, 2, &e), 0);
    T_EQ(m.n_vert, 5000);
    T_NEAR(m.pos[3 * 4999], 4999, 0);
    mesh_done(&m);
    T_EQ(m.n_vert, 0);
}

/* An offset past the end of the file is reported as that offset, not as the
 * end of the 8 KiB chunk the skip was reading when the file ran out. */
static void
rfile_seek_past_end_names_the_offset(void)
{
    static unsigned char buf[8540];
    memset(buf, 7, sizeof buf);
    const char *path = t_write_file(t_tmp("short.bin"), buf, sizeof buf);
    RFile f;
    Err e;
    err_clear(&e);
    T_EQ(rfile_open(&f, path, &e), ERR_OK);
    T_EQ(rfile_seek(&f, 100000, "pixel data", &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "file ends after 8540 bytes, short of offset 100000 (pixel data)");
    rfile_close(&f);
    T_EQ(rfile_open(&f, path, &e), ERR_OK);
    T_EQ(rfile_seek(&f, 8540, "pixel data", &e), ERR_OK);   /* exactly at the end */
    rfile_close(&f);
}

void t_core(void);
void
t_core(void)
{
    T_RUN(err_wrap_keeps_code);
    T_RUN(alloc_refuses_overflow_and_limit);
    T_RUN(vol_dims_checked_before_alloc);
    T_RUN(vol_values_apply_scaling);
    T_RUN(vol_f32_view_aliases_data);
    T_RUN(mat_inverse_roundtrip);
    T_RUN(pix_window_and_outside);
    T_RUN(mesh_grows);
    T_RUN(rfile_seek_past_end_names_the_offset);
}
