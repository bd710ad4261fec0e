/* Format dispatch: every bundled scan read through vio_read with the dims,
 * spacing, datatype and orientation its README gives; hostile files refused
 * with the file's name; writers chosen by name. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/alloc.h"
#include "core/orient.h"
#include "io/rfile.h"
#include "io/vio.h"
#include "t.h"

static const struct {
    const char *name;
    size_t dim[3];
    double sp[3];
    VolType type;
    const char *codes;
    int frames;
} vio_samples[] = {
    { "ch2.nii.gz", { 181, 217, 181 }, { 1, 1, 1 }, VOL_U8, "RAS", 1 },
    { "stent.nii.gz", { 128, 128, 256 }, { 1, 1, 1 }, VOL_I16, "RAS", 1 },
    { "example4d.nii.gz", { 128, 96, 24 }, { 2, 2, 2.2 }, VOL_I16, "LAS", 2 },
    { "small_64D.nii", { 10, 10, 10 }, { 2, 2, 2 }, VOL_I16, "PLS", 65 },
    { "aniso_vox.nii.gz", { 58, 58, 24 }, { 4, 4, 5 }, VOL_I16, "LPS", 1 },
    { "CT_small.dcm", { 128, 128, 1 }, { 0.661468, 0.661468, 5 }, VOL_I16, "LPS", 1 },
    { "MR_small.dcm", { 64, 64, 1 }, { 0.3125, 0.3125, 0.8 }, VOL_I16, "LPS", 1 },
    { "CT-MONO2-16-ankle.dcm", { 512, 512, 1 }, { 1, 1, 1 }, VOL_I16, "LPS", 1 },
    { "dicom_series_CT5N", { 16, 16, 5 }, { 0.488281, 0.488281, 2.5 }, VOL_I16, "LPS", 1 },
    { "FatMRISlice.png", { 256, 256, 1 }, { 1, 1, 1 }, VOL_U8, "LPS", 1 },
};

static void
every_sample_reads(void)
{
    Err e;
    for (size_t k = 0; k < sizeof vio_samples / sizeof vio_samples[0]; k++) {
        const char *p = t_sample(vio_samples[k].name);
        if (!p) {
            continue;
        }
        Vol *v = NULL;
        int rc = vio_read(&v, p, NULL, &e);
        T_EQ(rc, ERR_OK);
        if (rc) {
            printf("  %s: %s\n", p, e.msg);
            continue;
        }
        for (int i = 0; i < 3; i++) {
            T_EQ(v->dim[i], vio_samples[k].dim[i]);
            T_NEAR(v->spacing[i], vio_samples[k].sp[i], 1e-5);
        }
        T_EQ(v->type, vio_samples[k].type);
        T_EQ(v->n_frames, vio_samples[k].frames);
        char codes[4];
        orient_codes(&v->ijk_to_ras, codes);
        T_STREQ(codes, vio_samples[k].codes);
        T_CHECK(v->format[0] != '\0');
        vol_unref(v);
    }
}

static void
ct_rescale_gives_hounsfield(void)
{
    Err e;
    const char *p = t_sample("CT_small.dcm");
    Vol *v = NULL;
    if (!p || vio_read(&v, p, NULL, &e)) {
        T_CHECK(p == NULL);
        return;
    }
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, -1024, 0);
    double lo, hi;
    vol_range(v, &lo, &hi);
    /* fat and lung near -900 HU at the bottom of the range, bone at the top */
    T_CHECK(lo < -800 && hi > 300);
    vol_unref(v);
}

static void
hostile_files_name_the_file(void)
{
    Err e;
    Vol *v = NULL;
    const char *junk = t_write_file(t_tmp("junk.dat"), "not a scan at all", 17);
    T_EQ(vio_read(&v, junk, NULL, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "junk.dat: unknown file format");
    T_EQ(vio_read(&v, t_tmp("missing.nii"), NULL, &e), ERR_IO);
    T_CONTAINS(e.msg, "missing.nii");
    /* a gzip stream corrupted in the middle */
    const char *p = t_sample("aniso_vox.nii.gz");
    if (p) {
        static char buf[1 << 18];
        FILE *f = fopen(p, "rb");
        size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
        if (f) {
            fclose(f);
        }
        T_CHECK(n > 1000 && n < sizeof buf);
        for (size_t i = n / 2; i < n / 2 + 64; i++) {
            buf[i] ^= 0x5a;
        }
        const char *bad = t_write_file(t_tmp("bad.nii.gz"), buf, n);
        T_CHECK(vio_read(&v, bad, NULL, &e) != ERR_OK);
        T_CONTAINS(e.msg, "bad.nii.gz");
        T_CHECK(v == NULL);
    }
    /* zero-length and one-byte files */
    const char *empty = t_write_file(t_tmp("empty.nii"), "", 0);
    T_CHECK(vio_read(&v, empty, NULL, &e) != ERR_OK);
    T_CONTAINS(e.msg, "empty.nii");
}

static void
writer_by_name(void)
{
    Err e;
    size_t d[3] = { 3, 2, 2 };
    Vol *v = vol_new(VOL_I16, d, "t", &e);
    memset(v->data, 0, vol_bytes(v));
    T_EQ(vio_write(t_tmp("a.png"), v, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "a.png");
    T_CHECK(vio_is_volume_name("x.nii.gz") && vio_is_volume_name("X.MHA"));
    T_CHECK(!vio_is_volume_name("x.png"));
    const char *names[] = { "w.nii", "w.nii.gz", "w.hdr", "w.mha", "w.mhd" };
    for (size_t k = 0; k < 5; k++) {
        Vol *r = NULL;
        T_EQ(vio_write(t_tmp(names[k]), v, &e), ERR_OK);
        T_EQ(vio_read(&r, t_tmp(names[k]), NULL, &e), ERR_OK);
        T_CHECK(r && r->type == VOL_I16 && r->dim[0] == 3);
        vol_unref(r);
    }
    vol_unref(v);
}

/* A 2-D result written as a volume keeps values, spacing and position. */
static void
img_as_volume(void)
{
    Err e;
    Img *im = img_new(4, 3, 1, &e);
    for (int i = 0; i < 12; i++) {
        im->data[i] = (float)i * 0.25f - 1.0f;
    }
    im->spacing[0] = 0.5;
    im->spacing[1] = 2;
    im->has_pos = true;
    double org[3] = { 10, 20, 30 }, ux[3] = { -0.5, 0, 0 }, uy[3] = { 0, 0, -2 };
    memcpy(im->org, org, sizeof org);
    memcpy(im->ux, ux, sizeof ux);
    memcpy(im->uy, uy, sizeof uy);
    const char *names[] = { "i.mha", "i.nii" };
    for (int k = 0; k < 2; k++) {
        Vol *v = NULL;
        T_EQ(vio_write_img(t_tmp(names[k]), im, &e), ERR_OK);
        T_EQ(vio_read(&v, t_tmp(names[k]), NULL, &e), ERR_OK);
        if (!v) {
            continue;
        }
        T_EQ(v->type, VOL_F32);
        T_CHECK(memcmp(v->data, im->data, 12 * sizeof(float)) == 0);
        T_NEAR(v->spacing[0], 0.5, 1e-6);
        T_NEAR(v->spacing[1], 2, 1e-6);
        double ijk[3] = { 3, 2, 0 }, p[3];
        vol_index_to_ras(v, ijk, p);
        T_NEAR(p[0], 10 - 1.5, 1e-4);
        T_NEAR(p[2], 30 - 4, 1e-4);
        vol_unref(v);
    }
    img_free(im);
}

void t_vio(void);
void
t_vio(void)
{
    T_RUN(every_sample_reads);
    T_RUN(ct_rescale_gives_hounsfield);
    T_RUN(hostile_files_name_the_file);
    T_RUN(writer_by_name);
    T_RUN(img_as_volume);
}
