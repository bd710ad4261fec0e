/* Regression cases from mutation fuzzing of the NIfTI and MetaImage readers:
 * each hostile file must fail cleanly (an error code, a message naming the
 * file) or read with safe fallbacks.  All fixtures are built here. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/vol.h"
#include "io/vio.h"
#include "t.h"

#define FZ_NII_DATA 352

/* A valid little-endian 2x2x2 int16 NIfTI-1 (.nii) header + 8 samples. */
static void
fz_nii(uint8_t *b)
{
    memset(b, 0, FZ_NII_DATA + 16);
    int32_t sz = 348;
    int16_t dim[8] = { 3, 2, 2, 2, 1, 1, 1, 1 };
    int16_t dt = 4, bp = 16;
    float pix[8] = { 1, 1, 1, 1, 1, 1, 1, 1 };
    float vo = FZ_NII_DATA, slope = 1;
    memcpy(b, &sz, 4);
    memcpy(b + 40, dim, sizeof dim);
    memcpy(b + 70, &dt, 2);
    memcpy(b + 72, &bp, 2);
    memcpy(b + 76, pix, sizeof pix);
    memcpy(b + 108, &vo, 4);
    memcpy(b + 112, &slope, 4);
    memcpy(b + 344, "n+1", 4);
    for (int i = 0; i < 8; i++) {
        int16_t x = (int16_t)(100 * i - 300);
        memcpy(b + FZ_NII_DATA + 2 * i, &x, 2);
    }
}

static void
fz_putf(uint8_t *b, size_t off, float x)
{
    memcpy(b + off, &x, 4);
}

static void
fz_put16(uint8_t *b, size_t off, int16_t x)
{
    memcpy(b + off, &x, 2);
}

/* Reads path through vio_read and checks for a clean failure naming the file. */
static void
fz_fails(const char *path, const char *name, int code, const char *what)
{
    Vol *v = NULL;
    Err e;
    err_clear(&e);
    int rc = vio_read(&v, path, NULL, &e);
    T_EQ(rc, code);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, name);
    T_CONTAINS(e.msg, what);
    T_CHECK(strchr(e.msg, '\n') == NULL);
    vol_unref(v);
}

/* vox_offset NaN, and +inf: rejected before any seek. */
static void
nii_vox_offset_nan(void)
{
    uint8_t b[FZ_NII_DATA + 16];
    fz_nii(b);
    fz_putf(b, 108, NAN);
    fz_fails(t_write_file(t_tmp("vonan.nii"), b, sizeof b), "vonan.nii", ERR_FORMAT,
             "vox_offset");
    fz_putf(b, 108, INFINITY);
    fz_fails(t_write_file(t_tmp("voinf.nii"), b, sizeof b), "voinf.nii", ERR_FORMAT,
             "vox_offset");
}

/* dim = 32767^3 int16 (70 TB): refused by the memory check, never allocated;
 * dim[2] = -32768 is a format error. */
static void
nii_dims_extreme(void)
{
    uint8_t b[FZ_NII_DATA + 16];
    fz_nii(b);
    for (int i = 1; i <= 3; i++) {
        fz_put16(b, 40 + 2 * (size_t)i, INT16_MAX);
    }
    fz_fails(t_write_file(t_tmp("huge.nii"), b, sizeof b), "huge.nii", ERR_NOMEM, "would need");
    fz_nii(b);
    fz_put16(b, 44, INT16_MIN);
    fz_fails(t_write_file(t_tmp("negdim.nii"), b, sizeof b), "negdim.nii", ERR_FORMAT,
             "dim[2] = -32768");
}

/* NaN quaternion, NaN slope, inf srow and inf/NaN pixdim: the volume still
 * reads, with identity scaling; 1 mm stands in for the unusable pixdims, the
 * spacing is marked unknown, and pixdim -2 counts as 2 (issue 14). */
static void
nii_nan_geometry_reads(void)
{
    uint8_t b[FZ_NII_DATA + 16];
    fz_nii(b);
    fz_put16(b, 252, 1);
    fz_put16(b, 254, 1);
    fz_putf(b, 256, NAN);
    fz_putf(b, 280, INFINITY);
    fz_putf(b, 80, INFINITY);
    fz_putf(b, 84, NAN);
    fz_putf(b, 88, -2);
    fz_putf(b, 112, NAN);
    const char *p = t_write_file(t_tmp("nangeo.nii"), b, sizeof b);
    Vol *v = NULL;
    Err e;
    err_clear(&e);
    T_EQ(vio_read(&v, p, NULL, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 2);
    T_EQ(v->dim[2], 2);
    T_NEAR(v->slope, 1.0, 0);
    T_NEAR(v->inter, 0.0, 0);
    for (int i = 0; i < 3; i++) {
        T_NEAR(v->spacing[i], i == 2 ? 2.0 : 1.0, 1e-12);
    }
    T_CHECK(!vol_spacing_known(v));
    T_CONTAINS(v->spacing_unknown, "pixdim[1] = inf, pixdim[2] = nan");
    T_EQ(((const int16_t *)v->data)[7], 400);
    vol_unref(v);
}

/* The header cut at 200 bytes, and the samples cut after 3 of 8. */
static void
nii_truncated(void)
{
    uint8_t b[FZ_NII_DATA + 16];
    fz_nii(b);
    fz_fails(t_write_file(t_tmp("cut200.nii"), b, 200), "cut200.nii", ERR_FORMAT, "348");
    fz_fails(t_write_file(t_tmp("cut358.nii"), b, FZ_NII_DATA + 6), "cut358.nii", ERR_FORMAT,
             "voxel data");
}

/* ElementDataFile naming a device: once it blocked on a FIFO or read endless
 * zeros from /dev/zero; now refused before opening. */
static void
mha_datafile_device(void)
{
    const char *hdr = "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\n"
                      "ElementType = MET_SHORT\nElementDataFile = /dev/zero\n";
    const char *p = t_write_file(t_tmp("dev.mhd"), hdr, strlen(hdr));
    fz_fails(p, "dev.mhd", ERR_FORMAT, "/dev/zero is not a regular file");
}

/* A short external data file: the message names the header and the data file. */
static void
mha_short_raw_names_header(void)
{
    const char *hdr = "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\n"
                      "ElementType = MET_SHORT\nElementDataFile = short.raw\n";
    uint8_t raw[100] = { 0 };
    t_write_file(t_tmp("short.raw"), raw, sizeof raw);
    const char *p = t_write_file(t_tmp("short.mhd"), hdr, strlen(hdr));
    fz_fails(p, "short.mhd: ElementDataFile", ERR_FORMAT, "short.raw");
}

/* Header text edits: huge DimSize, HeaderSize beyond 2^63, NUL in a line,
 * a wrong CompressedDataSize. */
static void
mha_header_hostile(void)
{
    static const char *const cases[][3] = {
        { "dimhuge.mha", "DimSize = 3037000500 3037000500 1", "larger than 65535" },
        { "hsize.mha", "DimSize = 2 2 2\nHeaderSize = 18446744073709551616", "HeaderSize" },
        { "zsize.mha", "DimSize = 2 2 2\nCompressedData = True\nCompressedDataSize = 1",
          "compressed data end after 1 bytes" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[512];
        int n = snprintf(text, sizeof text, "ObjectType = Image\nNDims = 3\n%s\n"
                         "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", cases[i][1]);
        /* zlib stream of 8 zero bytes, longer than the 1 byte allowed */
        static const uint8_t z8[] = { 0x78, 0x9c, 0x63, 0x60, 0x80, 0x00, 0x00, 0x00,
                                      0x08, 0x00, 0x01 };
        memcpy(text + n, z8, sizeof z8);
        const char *p = t_write_file(t_tmp(cases[i][0]), text, (size_t)n + sizeof z8);
        fz_fails(p, cases[i][0], i == 0 ? ERR_RANGE : ERR_FORMAT, cases[i][2]);
    }
    static const char nul[] = "ObjectType = Image\nNDims = 3\nDim\0Size = 2 2 2\n";
    const char *p = t_write_file(t_tmp("nul.mha"), nul, sizeof nul - 1);
    fz_fails(p, "nul.mha", ERR_FORMAT, "binary bytes");
}

void t_fuzzreg(void);

void
t_fuzzreg(void)
{
    T_RUN(nii_vox_offset_nan);
    T_RUN(nii_dims_extreme);
    T_RUN(nii_nan_geometry_reads);
    T_RUN(nii_truncated);
    T_RUN(mha_datafile_device);
    T_RUN(mha_short_raw_names_header);
    T_RUN(mha_header_hostile);
}
