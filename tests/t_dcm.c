/* Tests of the DICOM reader: the bundled samples (values found by walking
 * their bytes with a separate script) and synthetic files built here. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "core/err.h"
#include "core/vol.h"
#include "io/dcm.h"
#include "t.h"

#define TS_IMPLICIT "1.2.840.10008.1.2"
#define TS_EXPLICIT "1.2.840.10008.1.2.1"
#define UNDEF 0xFFFFFFFFu

/* ---- a tiny DICOM writer ---- */

typedef struct TDcm {
    uint8_t b[16384];
    size_t n;
    int ex;       /* data set in explicit VR */
} TDcm;

static void
td_bytes(TDcm *t, const void *p, size_t n)
{
    if (t->n + n > sizeof t->b) {
        printf("test dicom buffer overflow\n");
        return;
    }
    memcpy(t->b + t->n, p, n);
    t->n += n;
}

static void
td_u16(TDcm *t, unsigned v)
{
    uint8_t b[2] = { (uint8_t)v, (uint8_t)(v >> 8) };
    td_bytes(t, b, 2);
}

static void
td_u32(TDcm *t, uint32_t v)
{
    td_u16(t, v & 0xFFFF);
    td_u16(t, v >> 16);
}

static int
td_long_vr(const char *vr)
{
    return strstr("OB OD OF OL OV OW SQ SV UC UN UR UT UV", vr) != NULL;
}

/* An element header: explicit VR for group 0002 and explicit data sets. */
static void
td_head(TDcm *t, unsigned g, unsigned el, const char *vr, uint32_t len)
{
    td_u16(t, g);
    td_u16(t, el);
    if (g == 0xFFFE || !(t->ex || g == 0x0002)) {
        td_u32(t, len);
    } else if (td_long_vr(vr)) {
        td_bytes(t, vr, 2);
        td_u16(t, 0);
        td_u32(t, len);
    } else {
        td_bytes(t, vr, 2);
        td_u16(t, len);
    }
}

static void
td_elem(TDcm *t, unsigned g, unsigned el, const char *vr, const void *v, size_t n)
{
    td_head(t, g, el, vr, (uint32_t)n);
    td_bytes(t, v, n);
}

/* A string element, padded to even length (UI with NUL, others with space). */
static void
td_str(TDcm *t, unsigned g, unsigned el, const char *vr, const char *s)
{
    size_t n = strlen(s);
    td_head(t, g, el, vr, (uint32_t)(n + n % 2));
    td_bytes(t, s, n);
    if (n % 2) {
        td_bytes(t, strcmp(vr, "UI") == 0 ? "\0" : " ", 1);
    }
}

static void
td_us(TDcm *t, unsigned g, unsigned el, unsigned v)
{
    td_head(t, g, el, "US", 2);
    td_u16(t, v);
}

static void
td_meta(TDcm *t, const char *ts)
{
    static const uint8_t pre[128];
    t->n = 0;
    td_bytes(t, pre, sizeof pre);
    td_bytes(t, "DICM", 4);
    td_elem(t, 0x0002, 0x0001, "OB", "\0\1", 2);
    td_str(t, 0x0002, 0x0010, "UI", ts);
    t->ex = strcmp(ts, TS_IMPLICIT) != 0;
}

static void
td_image(TDcm *t, int rows, int cols, int ba, int bs, int pr, const char *photo)
{
    td_us(t, 0x0028, 0x0002, 1);
    td_str(t, 0x0028, 0x0004, "CS", photo);
    td_us(t, 0x0028, 0x0010, (unsigned)rows);
    td_us(t, 0x0028, 0x0011, (unsigned)cols);
    td_us(t, 0x0028, 0x0100, (unsigned)ba);
    td_us(t, 0x0028, 0x0101, (unsigned)bs);
    td_us(t, 0x0028, 0x0102, (unsigned)bs - 1);
    td_us(t, 0x0028, 0x0103, (unsigned)pr);
}

static void
td_pixels16(TDcm *t, const uint16_t *v, size_t n)
{
    td_head(t, 0x7FE0, 0x0010, "OW", (uint32_t)(2 * n));
    for (size_t i = 0; i < n; i++) {
        td_u16(t, v[i]);
    }
}

static const char *
td_save(const TDcm *t, const char *path)
{
    return t_write_file(path, t->b, t->n);
}

/* One 2-row x 3-column int16 slice of a series; pixel idx holds base + idx. */
static void
td_slice(TDcm *t, const char *uid, int rows, const char *ipp, const char *iop, int inst,
         int base, const char *inter)
{
    td_meta(t, TS_EXPLICIT);
    td_str(t, 0x0008, 0x0060, "CS", "CT");
    td_str(t, 0x0018, 0x0050, "DS", "3");
    td_str(t, 0x0020, 0x000E, "UI", uid);
    char s[16];
    snprintf(s, sizeof s, "%d", inst);
    td_str(t, 0x0020, 0x0013, "IS", s);
    if (ipp) {
        td_str(t, 0x0020, 0x0032, "DS", ipp);
    }
    if (iop) {
        td_str(t, 0x0020, 0x0037, "DS", iop);
    }
    td_image(t, rows, 3, 16, 16, 1, "MONOCHROME2");
    td_str(t, 0x0028, 0x0030, "DS", "0.5\\0.75");
    td_str(t, 0x0028, 0x1052, "DS", inter);
    td_str(t, 0x0028, 0x1053, "DS", "1");
    uint16_t px[9];
    for (int i = 0; i < rows * 3; i++) {
        px[i] = (uint16_t)(base + i);
    }
    td_pixels16(t, px, (size_t)rows * 3);
}

static const char *
td_dir(const char *name)
{
    const char *d = t_tmp(name);
    mkdir(d, 0755);
    return d;
}

static const char *
td_in(const char *dir, const char *name)
{
    static char buf[8][600];
    static int k;
    char *p = buf[k++ % 8];
    snprintf(p, sizeof buf[0], "%s/%s", dir, name);
    return p;
}

/* ---- helpers for checks ---- */

static void
check_matrix(const Vol *v, const double want[3][4], double tol)
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 4; c++) {
            T_NEAR(v->ijk_to_ras.m[r][c], want[r][c], tol);
        }
    }
    T_NEAR(v->ijk_to_ras.m[3][0], 0, 0);
    T_NEAR(v->ijk_to_ras.m[3][3], 1, 0);
}

static int
read_err(const char *path, Err *e)
{
    Vol *v = NULL;
    err_clear(e);
    int rc = dcm_read_file(&v, path, e);
    T_CHECK(v == NULL);
    vol_unref(v);
    return rc;
}

/* ---- samples ---- */

static void
sample_ct_small(void)
{
    const char *p = t_sample("CT_small.dcm");
    if (!p) {
        return;
    }
    Vol *v = NULL;
    Err e;
    T_CHECK(dcm_probe(p));
    T_EQ(dcm_read_file(&v, p, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 128);
    T_EQ(v->dim[1], 128);
    T_EQ(v->dim[2], 1);
    T_EQ(v->type, VOL_I16);
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, -1024, 0);
    T_NEAR(v->spacing[0], 0.661468, 1e-9);
    T_NEAR(v->spacing[1], 0.661468, 1e-9);
    T_NEAR(v->spacing[2], 5, 1e-9);
    T_EQ(v->xform, VOL_XFORM_DICOM);
    const double m[3][4] = { { -0.661468, 0, 0, 158.135803 },
                             { 0, -0.661468, 0, 179.035797 },
                             { 0, 0, 5, -75.699997 } };
    check_matrix(v, m, 1e-9);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 0)), 175, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 0)), 180, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 1, 0)), 186, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 64, 64, 0)), 1928, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 10, 20, 0)), 334, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 127, 127, 0)), 909, 0);
    T_NEAR(vol_value_at(v, vol_index(v, 64, 64, 0)), 1928 - 1024, 0);
    T_STREQ(v->format, "DICOM");
    T_STREQ(v->descrip, "CT");
    vol_unref(v);
}

static void
sample_mr_small(void)
{
    const char *p = t_sample("MR_small.dcm");
    if (!p) {
        return;
    }
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, p, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 64);
    T_EQ(v->dim[1], 64);
    T_EQ(v->dim[2], 1);
    T_EQ(v->type, VOL_I16);
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, 0, 0);
    T_NEAR(v->spacing[0], 0.3125, 1e-12);
    T_NEAR(v->spacing[1], 0.3125, 1e-12);
    T_NEAR(v->spacing[2], 0.8, 1e-12);
    const double m[3][4] = { { -0.3125, 0, 0, 83.9063 },
                             { 0, -0.3125, 0, 91.2 },
                             { 0, 0, 0.8, 6.6406 } };
    check_matrix(v, m, 1e-9);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 0)), 905, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 0)), 1019, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 1, 0)), 628, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 10, 20, 0)), 228, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 63, 63, 0)), 862, 0);
    T_STREQ(v->descrip, "MR");
    vol_unref(v);
}

static void
sample_ankle_implicit(void)
{
    const char *p = t_sample("CT-MONO2-16-ankle.dcm");
    if (!p) {
        return;
    }
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, p, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 512);
    T_EQ(v->dim[1], 512);
    T_EQ(v->dim[2], 1);
    T_EQ(v->type, VOL_I16);
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, -1024, 0);
    T_EQ(v->xform, VOL_XFORM_NONE);
    /* No PixelSpacing, IPP or IOP: 1 mm, the default axial orientation. */
    const double m[3][4] = { { -1, 0, 0, 0 }, { 0, -1, 0, 0 }, { 0, 0, 1, 0 } };
    check_matrix(v, m, 0);
    T_NEAR(v->spacing[0], 1, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 0)), 4080, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 256, 256, 0)), 2432, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 255, 256, 0)), 2304, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 300, 200, 0)), 1664, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 200, 300, 0)), 2784, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 64, 64, 0)), 128, 0);
    vol_unref(v);
}

static void
sample_series_ct5n(void)
{
    const char *p = t_sample("dicom_series_CT5N");
    if (!p) {
        return;
    }
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_series(&v, p, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 16);
    T_EQ(v->dim[1], 16);
    T_EQ(v->dim[2], 5);
    T_EQ(v->type, VOL_I16);
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, -1024, 0);
    T_NEAR(v->spacing[0], 0.488281, 1e-9);
    T_NEAR(v->spacing[2], 2.5, 1e-9);
    T_EQ(v->xform, VOL_XFORM_DICOM);
    /* k = 0 is the lowest slice (file 3353, z = -1.2375); k grows superior. */
    const double m[3][4] = { { -0.488281, 0, 0, 72.199997 },
                             { 0, -0.488281, 0, 143 },
                             { 0, 0, 2.5, -1.2375 } };
    check_matrix(v, m, 1e-9);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 0)), 991, 0);   /* 3353 */
    T_NEAR(vol_raw_at(v, vol_index(v, 15, 15, 0)), 929, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 1)), 1029, 0);  /* 3023 */
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 2)), 962, 0);   /* 2693 */
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 1, 3)), 971, 0);   /* 2392 */
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 4)), 974, 0);   /* 2062 */
    T_NEAR(vol_raw_at(v, vol_index(v, 15, 15, 4)), 295, 0);
    T_STREQ(v->format, "DICOM series (5 files)");
    T_STREQ(v->descrip, "CT: SmartScore - Gated 0.5 sec");
    vol_unref(v);
}

/* One file of CT5N has an undefined-length private sequence before the pixels. */
static void
sample_one_ct5n_file(void)
{
    const char *p = t_sample("dicom_series_CT5N/2062");
    if (!p) {
        return;
    }
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, p, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[2], 1);
    T_NEAR(v->spacing[2], 2.5, 1e-12);
    T_NEAR(v->ijk_to_ras.m[2][3], 8.7625, 1e-9);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 0)), 974, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 15, 15, 0)), 295, 0);
    vol_unref(v);
}

static void
probe_rejects_other_files(void)
{
    const char *txt = t_write_file(t_tmp("notes.txt"), "hello, not dicom\n", 17);
    T_CHECK(!dcm_probe(txt));
    T_CHECK(!dcm_probe(t_tmp("does-not-exist.dcm")));
    Err e;
    T_EQ(read_err(txt, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "not a DICOM file");
    const char *nii = t_sample("ch2.nii.gz");
    if (nii) {
        T_CHECK(!dcm_probe(nii));
    }
    const char *png = t_sample("FatMRISlice.png");
    if (png) {
        T_CHECK(!dcm_probe(png));
    }
}

/* ---- synthetic files ---- */

static void
missing_pixel_data(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 2, 2, 16, 16, 0, "MONOCHROME2");
    Err e;
    T_EQ(read_err(td_save(&t, t_tmp("nopix.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "nopix.dcm: no Pixel Data element");
}

static void
pixel_data_truncated(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 4, 4, 16, 16, 0, "MONOCHROME2");
    uint16_t px[5] = { 0 };
    td_pixels16(&t, px, 5);
    Err e;
    T_EQ(read_err(td_save(&t, t_tmp("short.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "short.dcm: Pixel Data has 10 bytes");
    T_CONTAINS(e.msg, "need 32");
}

static void
length_past_end(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_head(&t, 0x0008, 0x103E, "LO", 1000);
    td_bytes(&t, "abcd", 4);
    Err e;
    T_EQ(read_err(td_save(&t, t_tmp("past.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "past.dcm: element (0008,103E)");
    T_CONTAINS(e.msg, "length 1000 but only 4 bytes remain");
    /* the same in implicit VR, and a header cut short */
    td_meta(&t, TS_IMPLICIT);
    td_head(&t, 0x0028, 0x0010, "", 0x10000);
    T_EQ(read_err(td_save(&t, t_tmp("past2.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "(0028,0010)");
    td_meta(&t, TS_EXPLICIT);
    td_bytes(&t, "\x28\0\x10\0US", 6);
    T_EQ(read_err(td_save(&t, t_tmp("past3.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "file ends inside an element header");
}

static void
refused_transfer_syntaxes(void)
{
    static const struct {
        const char *uid, *want;
    } cases[] = {
        { "1.2.840.10008.1.2.4.91", "transfer syntax JPEG 2000 (1.2.840.10008.1.2.4.91) is "
                                    "compressed; anamica reads uncompressed DICOM only "
                                    "(convert with e.g. gdcmconv --raw)" },
        { "1.2.840.10008.1.2.4.90", "JPEG 2000 Lossless (1.2.840.10008.1.2.4.90) is compressed" },
        { "1.2.840.10008.1.2.4.50", "JPEG Baseline (1.2.840.10008.1.2.4.50) is compressed" },
        { "1.2.840.10008.1.2.4.70", "JPEG Lossless SV1 (1.2.840.10008.1.2.4.70)" },
        { "1.2.840.10008.1.2.4.80", "JPEG-LS Lossless (1.2.840.10008.1.2.4.80)" },
        { "1.2.840.10008.1.2.5", "RLE Lossless (1.2.840.10008.1.2.5) is compressed" },
        { "1.2.840.10008.1.2.1.99", "Deflated Explicit VR Little Endian (1.2.840.10008.1.2.1.99)" },
        { "1.2.840.10008.1.2.2", "transfer syntax Explicit VR Big Endian (1.2.840.10008.1.2.2) "
                                 "is not supported" },
        { "1.2.840.10008.1.2.4.99", "1.2.840.10008.1.2.4.99 is compressed" },
        { "1.2.3.4", "unknown transfer syntax UID 1.2.3.4" },
    };
    static TDcm t;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        td_meta(&t, cases[i].uid);
        td_image(&t, 1, 1, 16, 16, 0, "MONOCHROME2");
        uint16_t px = 1;
        td_pixels16(&t, &px, 1);
        Err e;
        T_EQ(read_err(td_save(&t, t_tmp("ts.dcm")), &e), ERR_UNSUPPORTED);
        T_CONTAINS(e.msg, cases[i].want);
        T_CONTAINS(e.msg, "ts.dcm: ");
    }
}

static void
rgb_refused(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_us(&t, 0x0028, 0x0002, 3);
    td_str(&t, 0x0028, 0x0004, "CS", "RGB");
    td_us(&t, 0x0028, 0x0010, 1);
    td_us(&t, 0x0028, 0x0011, 2);
    td_us(&t, 0x0028, 0x0100, 8);
    td_us(&t, 0x0028, 0x0101, 8);
    td_elem(&t, 0x7FE0, 0x0010, "OB", "\1\2\3\4\5\6", 6);
    Err e;
    T_EQ(read_err(td_save(&t, t_tmp("rgb.dcm")), &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "rgb.dcm: Samples per Pixel is 3 (photometric RGB)");
}

static void
monochrome1_inverted(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 1, 4, 8, 8, 0, "MONOCHROME1");
    td_elem(&t, 0x7FE0, 0x0010, "OB", "\0\x0a\xc8\xff", 4);
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, td_save(&t, t_tmp("mono1.dcm")), &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_U8);
    T_NEAR(vol_raw_at(v, 1), 10, 0); /* raw kept; the scaling inverts */
    T_NEAR(v->slope, -1, 0);
    T_NEAR(v->inter, 255, 0);
    T_NEAR(vol_value_at(v, 0), 255, 0);
    T_NEAR(vol_value_at(v, 1), 245, 0);
    T_NEAR(vol_value_at(v, 2), 55, 0);
    T_NEAR(vol_value_at(v, 3), 0, 0);
    vol_unref(v);

    /* 12-bit with a rescale: raw 0 becomes the top value, 4095 the bottom. */
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 1, 2, 16, 12, 0, "MONOCHROME1");
    td_str(&t, 0x0028, 0x1052, "DS", "5");
    td_str(&t, 0x0028, 0x1053, "DS", "2");
    uint16_t px[2] = { 0, 4095 };
    td_pixels16(&t, px, 2);
    T_EQ(dcm_read_file(&v, td_save(&t, t_tmp("mono1b.dcm")), &e), ERR_OK);
    if (!v) {
        return;
    }
    T_NEAR(vol_value_at(v, 0), 2 * 4095 + 5, 0);
    T_NEAR(vol_value_at(v, 1), 5, 0);
    vol_unref(v);
}

static void
bits_stored_12(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 1, 4, 16, 12, 1, "MONOCHROME2");
    uint16_t px[4] = { 0x0FFF, 0x0800, 0x07FF, 0xF001 };
    td_pixels16(&t, px, 4);
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, td_save(&t, t_tmp("s12.dcm")), &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_I16);
    T_NEAR(vol_raw_at(v, 0), -1, 0);
    T_NEAR(vol_raw_at(v, 1), -2048, 0);
    T_NEAR(vol_raw_at(v, 2), 2047, 0);
    T_NEAR(vol_raw_at(v, 3), 1, 0); /* junk in the high bits is dropped */
    vol_unref(v);

    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 1, 2, 16, 12, 0, "MONOCHROME2");
    uint16_t pu[2] = { 0xF123, 0x0FFF };
    td_pixels16(&t, pu, 2);
    T_EQ(dcm_read_file(&v, td_save(&t, t_tmp("u12.dcm")), &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_U16);
    T_NEAR(vol_raw_at(v, 0), 0x123, 0);
    T_NEAR(vol_raw_at(v, 1), 4095, 0);
    vol_unref(v);
}

/* Explicit VR: an undefined-length SQ whose item holds a defined-length SQ
 * and an undefined-length UN (implicit VR inside), then a defined item. */
static void
undefined_sequence_skipped(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_str(&t, 0x0008, 0x0060, "CS", "MR");
    td_head(&t, 0x0008, 0x1140, "SQ", UNDEF);
    td_head(&t, 0xFFFE, 0xE000, "", UNDEF);
    td_str(&t, 0x0008, 0x1150, "UI", "1.2.3");
    td_head(&t, 0x0008, 0x1199, "SQ", 8 + 10);
    td_head(&t, 0xFFFE, 0xE000, "", 10);
    td_str(&t, 0x0008, 0x1155, "UI", "1");           /* 8 + 2 bytes */
    td_head(&t, 0x0009, 0x1001, "UN", UNDEF);
    td_head(&t, 0xFFFE, 0xE000, "", UNDEF);
    t.ex = 0;
    td_str(&t, 0x0009, 0x1010, "", "GE");              /* implicit inside the UN */
    t.ex = 1;
    td_head(&t, 0xFFFE, 0xE00D, "", 0);
    td_head(&t, 0xFFFE, 0xE0DD, "", 0);
    td_head(&t, 0xFFFE, 0xE00D, "", 0);
    td_head(&t, 0xFFFE, 0xE000, "", 4);
    td_bytes(&t, "\x28\0\x10\0", 4); /* looks like Rows: must not be read */
    td_head(&t, 0xFFFE, 0xE0DD, "", 0);
    td_str(&t, 0x0020, 0x0032, "DS", "1\\2\\3");
    td_image(&t, 2, 2, 16, 16, 0, "MONOCHROME2");
    uint16_t px[4] = { 11, 22, 33, 44 };
    td_pixels16(&t, px, 4);
    td_bytes(&t, "\xfc\xff\xfc\xff", 4); /* trailing junk after the pixels is ignored */
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, td_save(&t, t_tmp("seq.dcm")), &e), ERR_OK);
    if (!v) {
        printf("  %s\n", e.msg);
        return;
    }
    T_EQ(v->dim[0], 2);
    T_EQ(v->dim[1], 2);
    T_EQ(v->type, VOL_U16);
    T_NEAR(vol_raw_at(v, 3), 44, 0);
    T_STREQ(v->descrip, "MR");
    T_NEAR(v->ijk_to_ras.m[0][3], -1, 0);
    T_NEAR(v->ijk_to_ras.m[1][3], -2, 0);
    T_NEAR(v->ijk_to_ras.m[2][3], 3, 0);
    vol_unref(v);
}

/* Implicit VR LE with an undefined-length sequence; and a bare data set
 * without preamble or meta header (old ACR-NEMA style). */
static void
implicit_and_bare_files(void)
{
    static TDcm t;
    for (int bare = 0; bare < 2; bare++) {
        if (bare) {
            t.n = 0;
            t.ex = 0;
        } else {
            td_meta(&t, TS_IMPLICIT);
        }
        td_str(&t, 0x0008, 0x0060, "", "CT");
        td_head(&t, 0x0008, 0x1140, "", UNDEF);
        td_head(&t, 0xFFFE, 0xE000, "", UNDEF);
        td_str(&t, 0x0008, 0x1150, "", "1.2");
        td_head(&t, 0xFFFE, 0xE00D, "", 0);
        td_head(&t, 0xFFFE, 0xE0DD, "", 0);
        td_str(&t, 0x0028, 0x0030, "", "0.25\\0.5");
        td_image(&t, 1, 3, 16, 16, 1, "MONOCHROME2");
        uint16_t px[3] = { 0xFFFE, 7, 300 };
        td_pixels16(&t, px, 3);
        const char *p = td_save(&t, t_tmp(bare ? "bare.dcm" : "implicit.dcm"));
        T_CHECK(dcm_probe(p));
        Vol *v = NULL;
        Err e;
        T_EQ(dcm_read_file(&v, p, &e), ERR_OK);
        if (!v) {
            printf("  %s\n", e.msg);
            continue;
        }
        T_EQ(v->dim[0], 3);
        T_EQ(v->dim[1], 1);
        T_EQ(v->type, VOL_I16);
        T_NEAR(vol_raw_at(v, 0), -2, 0);
        T_NEAR(vol_raw_at(v, 2), 300, 0);
        T_NEAR(v->spacing[0], 0.5, 0);
        T_NEAR(v->spacing[1], 0.25, 0);
        T_STREQ(v->descrip, "CT");
        vol_unref(v);
    }
}

static void
sequence_errors(void)
{
    static TDcm t;
    Err e;
    /* deeper than the nesting limit */
    td_meta(&t, TS_EXPLICIT);
    for (int i = 0; i < 40; i++) {
        td_head(&t, 0x0008, 0x1140, "SQ", UNDEF);
        td_head(&t, 0xFFFE, 0xE000, "", UNDEF);
    }
    T_EQ(read_err(td_save(&t, t_tmp("deep.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "deep.dcm: sequences are nested more than 32 deep");
    /* no delimiter before the end of the file */
    td_meta(&t, TS_EXPLICIT);
    td_head(&t, 0x0008, 0x1140, "SQ", UNDEF);
    td_head(&t, 0xFFFE, 0xE000, "", 4);
    td_bytes(&t, "abcd", 4);
    T_EQ(read_err(td_save(&t, t_tmp("open.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "open.dcm: file ends inside a sequence");
    /* something other than an item inside a sequence */
    td_meta(&t, TS_EXPLICIT);
    td_head(&t, 0x0008, 0x1140, "SQ", UNDEF);
    td_str(&t, 0x0008, 0x0060, "CS", "CT");
    T_EQ(read_err(td_save(&t, t_tmp("noitem.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "sequence item expected");
    /* an item length past the end */
    td_meta(&t, TS_EXPLICIT);
    td_head(&t, 0x0008, 0x1140, "SQ", UNDEF);
    td_head(&t, 0xFFFE, 0xE000, "", 5000);
    T_EQ(read_err(td_save(&t, t_tmp("item.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "element (FFFE,E000)");
    /* encapsulated pixels in an uncompressed syntax */
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 1, 1, 16, 16, 0, "MONOCHROME2");
    td_head(&t, 0x7FE0, 0x0010, "OB", UNDEF);
    td_head(&t, 0xFFFE, 0xE0DD, "", 0);
    T_EQ(read_err(td_save(&t, t_tmp("encap.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "encapsulated");
}

static void
bad_values(void)
{
    static TDcm t;
    Err e;
    td_meta(&t, TS_EXPLICIT);
    td_str(&t, 0x0020, 0x0037, "DS", "1\\0\\0\\0\\1");
    T_EQ(read_err(td_save(&t, t_tmp("iop.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "iop.dcm: Image Orientation (Patient) (0020,0037) is not 6");
    td_meta(&t, TS_EXPLICIT);
    td_str(&t, 0x0028, 0x0030, "DS", "0\\0.5");
    T_EQ(read_err(td_save(&t, t_tmp("ps.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "Pixel Spacing (0028,0030) 0\\0.5 is not positive");
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 1, 1, 12, 12, 0, "MONOCHROME2");
    td_elem(&t, 0x7FE0, 0x0010, "OB", "\1\2", 2);
    T_EQ(read_err(td_save(&t, t_tmp("ba12.dcm")), &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "Bits Allocated (0028,0100) is 12");
    td_meta(&t, TS_EXPLICIT);
    td_image(&t, 0, 1, 16, 16, 0, "MONOCHROME2");
    td_elem(&t, 0x7FE0, 0x0010, "OB", "\1\2", 2);
    T_EQ(read_err(td_save(&t, t_tmp("rows0.dcm")), &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "Rows (0028,0010) and Columns (0028,0011) are 0 and 1");
}

static void
multi_frame_file(void)
{
    static TDcm t;
    td_meta(&t, TS_EXPLICIT);
    td_str(&t, 0x0018, 0x0050, "DS", "3");
    td_str(&t, 0x0018, 0x0088, "DS", "1.5");
    td_str(&t, 0x0020, 0x0032, "DS", "-10\\20.5\\-30");
    td_str(&t, 0x0020, 0x0037, "DS", "1\\0\\0\\0\\0\\-1"); /* coronal */
    td_str(&t, 0x0028, 0x0008, "IS", "3");
    td_image(&t, 2, 2, 16, 16, 0, "MONOCHROME2");
    uint16_t px[12];
    for (int i = 0; i < 12; i++) {
        px[i] = (uint16_t)(1000 + i);
    }
    td_pixels16(&t, px, 12);
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_file(&v, td_save(&t, t_tmp("mf.dcm")), &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[2], 3);
    T_EQ(v->n_frames, 1);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 2)), 1009, 0);
    /* r = (1,0,0), c = (0,0,-1), n = r x c = (0,1,0); LPS -> RAS flips x, y. */
    const double m[3][4] = { { -1, 0, 0, 10 }, { 0, 0, -1.5, -20.5 }, { 0, -1, 0, -30 } };
    check_matrix(v, m, 1e-12);
    T_EQ(v->xform, VOL_XFORM_DICOM);
    vol_unref(v);
}

/* ---- series ---- */

static void
series_oblique_shuffled(void)
{
    static TDcm t;
    const char *d = td_dir("oblique");
    /* r = (0.6,0.8,0), c = (0,0,-1), n = r x c = (-0.8,0.6,0); 2 mm apart. */
    const char *iop = "0.6\\0.8\\0\\0\\0\\-1";
    static const char *ipp[4] = { "10\\-20\\30", "8.4\\-18.8\\30", "6.8\\-17.6\\30",
                                  "5.2\\-16.4\\30" };
    static const char *names[4] = { "b", "d", "a", "c" }; /* file of slice k */
    for (int k = 0; k < 4; k++) {
        /* instance numbers run backwards: the positions must win */
        td_slice(&t, "1.2.3.4", 2, ipp[k], iop, 10 - k, 100 * k, "-1024");
        td_save(&t, td_in(d, names[k]));
    }
    /* a lone slice of another series, a DICOMDIR-like file, a text file */
    td_slice(&t, "1.2.3.5", 2, ipp[0], iop, 1, 0, "0");
    td_save(&t, td_in(d, "other"));
    td_meta(&t, TS_EXPLICIT);
    td_str(&t, 0x0004, 0x1130, "CS", "DIR");
    td_save(&t, td_in(d, "DICOMDIR"));
    t_write_file(td_in(d, "readme.txt"), "slices\n", 7);
    /* starts like a bare implicit data set, then breaks: not DICOM after all */
    t_write_file(td_in(d, "junk.bin"),
                 "\x08\0\x10\0\4\0\0\0abcd"
                 "\x28\0\x10\0\xff\xff\xff\x7f", 20);

    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_series(&v, d, &e), ERR_OK);
    if (!v) {
        printf("  %s\n", e.msg);
        return;
    }
    T_EQ(v->dim[0], 3);
    T_EQ(v->dim[1], 2);
    T_EQ(v->dim[2], 4);
    T_EQ(v->type, VOL_I16);
    T_NEAR(v->inter, -1024, 0);
    T_NEAR(v->spacing[0], 0.75, 1e-12);
    T_NEAR(v->spacing[1], 0.5, 1e-12);
    T_NEAR(v->spacing[2], 2, 1e-9);
    const double m[3][4] = { { -0.45, 0, 1.6, -10 },
                             { -0.6, 0, -1.2, 20 },
                             { 0, -0.5, 0, 30 } };
    check_matrix(v, m, 1e-9);
    for (size_t k = 0; k < 4; k++) {
        T_NEAR(vol_raw_at(v, vol_index(v, 2, 1, k)), 100 * k + 5, 0);
    }
    double ijk[3] = { 0, 0, 3 }, ras[3];
    vol_index_to_ras(v, ijk, ras);
    T_NEAR(ras[0], -5.2, 1e-9); /* slice 3's IPP, x and y negated */
    T_NEAR(ras[1], 16.4, 1e-9);
    T_NEAR(ras[2], 30, 1e-9);
    T_STREQ(v->format, "DICOM series (4 files)");
    vol_unref(v);
}

/* Uneven gaps (2, 2, 2.1) load with the median gap and a warning; different
 * rescale per slice makes a float volume of the rescaled values.  A gap of
 * 2.5 (25% off) is refused: slices would lie where they are not (issue 14). */
static void
series_uneven_and_rescaled(void)
{
    static TDcm t;
    const char *d = td_dir("rescaled");
    static const char *ipp[4] = { "0\\0\\0", "0\\0\\2", "0\\0\\4", "0\\0\\6.1" };
    static const char *inter[4] = { "-1024", "-1000", "0", "-1024" };
    for (int k = 0; k < 4; k++) {
        char name[16];
        snprintf(name, sizeof name, "%d", 3 - k);
        td_slice(&t, "9.9", 2, ipp[k], "1\\0\\0\\0\\1\\0", 1, 10 * k, inter[k]);
        td_save(&t, td_in(d, name));
    }
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_series(&v, d, &e), ERR_OK);
    if (!v) {
        printf("  %s\n", e.msg);
        return;
    }
    T_EQ(v->type, VOL_F32);
    T_NEAR(v->slope, 1, 0);
    T_NEAR(v->inter, 0, 0);
    T_NEAR(v->spacing[2], 2, 1e-12);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 0)), 1 - 1024, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 1)), 11 - 1000, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 2)), 21, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 3)), 31 - 1024, 0);
    T_CONTAINS(v->warn, "uneven slices:");
    T_CONTAINS(v->warn, "are 2.1 mm apart, loaded at the median 2 mm (slices up to 0.1 mm");
    vol_unref(v);
    td_slice(&t, "9.9", 2, "0\\0\\6.5", "1\\0\\0\\0\\1\\0", 1, 30, "-1024");
    td_save(&t, td_in(d, "0"));
    T_EQ(dcm_read_series(&v, d, &e), ERR_FORMAT);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "are 2.5 mm apart, but the series' slices are 2 mm apart");
    /* even gaps, to rounding: no warning */
    td_slice(&t, "9.9", 2, "0\\0\\6.01", "1\\0\\0\\0\\1\\0", 1, 30, "-1024");
    td_save(&t, td_in(d, "0"));
    T_EQ(dcm_read_series(&v, d, &e), ERR_OK);
    if (v) {
        T_STREQ(v->warn, "");
        vol_unref(v);
    }
}

/* Without positions: Instance Number order, Slice Thickness spacing. */
static void
series_by_instance(void)
{
    static TDcm t;
    const char *d = td_dir("noipp");
    static const int inst[3] = { 5, 2, 9 };
    for (int k = 0; k < 3; k++) {
        char name[16];
        snprintf(name, sizeof name, "f%d", k);
        td_slice(&t, "7.7", 2, NULL, NULL, inst[k], 100 * inst[k], "0");
        td_save(&t, td_in(d, name));
    }
    Vol *v = NULL;
    Err e;
    T_EQ(dcm_read_series(&v, d, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[2], 3);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 0)), 200, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 1)), 500, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 2)), 900, 0);
    T_NEAR(v->spacing[2], 3, 0);
    T_EQ(v->xform, VOL_XFORM_NONE);
    vol_unref(v);
}

static void
series_errors(void)
{
    static TDcm t;
    Vol *v = NULL;
    Err e;
    const char *iop = "1\\0\\0\\0\\1\\0";

    const char *d = td_dir("mixed");
    td_slice(&t, "1.1", 2, "0\\0\\0", iop, 1, 0, "0");
    td_save(&t, td_in(d, "s1"));
    td_slice(&t, "1.1", 3, "0\\0\\1", iop, 2, 0, "0");
    td_save(&t, td_in(d, "s2"));
    td_slice(&t, "1.1", 2, "0\\0\\2", iop, 3, 0, "0");
    td_save(&t, td_in(d, "s3"));
    T_EQ(dcm_read_series(&v, d, &e), ERR_FORMAT);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "mixed/s2: image is 3 rows x 3 columns but");
    T_CONTAINS(e.msg, "mixed/s1 is 2 x 3");

    d = td_dir("dup");
    td_slice(&t, "1.1", 2, "0\\0\\0", iop, 1, 0, "0");
    td_save(&t, td_in(d, "p1"));
    td_slice(&t, "1.1", 2, "0\\0\\5", iop, 2, 0, "0");
    td_save(&t, td_in(d, "p2"));
    td_slice(&t, "1.1", 2, "0\\0\\5", iop, 3, 0, "0");
    td_save(&t, td_in(d, "p3"));
    T_EQ(dcm_read_series(&v, d, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "dup/p2 and ");
    T_CONTAINS(e.msg, "dup/p3 have the same slice position (5 mm");

    d = td_dir("tilted");
    td_slice(&t, "1.1", 2, "0\\0\\0", iop, 1, 0, "0");
    td_save(&t, td_in(d, "o1"));
    td_slice(&t, "1.1", 2, "0\\0\\1", "1\\0\\0\\0\\0.8\\0.6", 2, 0, "0");
    td_save(&t, td_in(d, "o2"));
    T_EQ(dcm_read_series(&v, d, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "tilted/o2: Image Orientation (Patient) differs");

    d = td_dir("jpeg");
    td_slice(&t, "1.1", 2, "0\\0\\0", iop, 1, 0, "0");
    td_save(&t, td_in(d, "ok"));
    td_meta(&t, "1.2.840.10008.1.2.4.57");
    td_save(&t, td_in(d, "packed"));
    T_EQ(dcm_read_series(&v, d, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "jpeg/packed: transfer syntax JPEG Lossless (1.2.840.10008.1.2.4.57)");

    d = td_dir("empty");
    t_write_file(td_in(d, "a.txt"), "text", 4);
    t_write_file(td_in(d, "b.bin"), "\x08\x00\x00\x00\x01\x00\x00\x00", 8); /* odd length */
    T_EQ(dcm_read_series(&v, d, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "empty: no DICOM files in the folder");

    T_EQ(dcm_read_series(&v, t_tmp("no-such-folder"), &e), ERR_IO);
    T_CONTAINS(e.msg, "no-such-folder: not a folder");
}

void t_dcm(void);

void
t_dcm(void)
{
    T_RUN(sample_ct_small);
    T_RUN(sample_mr_small);
    T_RUN(sample_ankle_implicit);
    T_RUN(sample_series_ct5n);
    T_RUN(sample_one_ct5n_file);
    T_RUN(probe_rejects_other_files);
    T_RUN(missing_pixel_data);
    T_RUN(pixel_data_truncated);
    T_RUN(length_past_end);
    T_RUN(refused_transfer_syntaxes);
    T_RUN(rgb_refused);
    T_RUN(monochrome1_inverted);
    T_RUN(bits_stored_12);
    T_RUN(undefined_sequence_skipped);
    T_RUN(implicit_and_bare_files);
    T_RUN(sequence_errors);
    T_RUN(bad_values);
    T_RUN(multi_frame_file);
    T_RUN(series_oblique_shuffled);
    T_RUN(series_uneven_and_rescaled);
    T_RUN(series_by_instance);
    T_RUN(series_errors);
}
