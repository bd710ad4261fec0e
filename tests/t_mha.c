/* Tests of the MetaImage reader and writer: round trips of every sample type
 * (.mha, .mhd + .raw, compressed), hand-written headers with known geometry,
 * HeaderSize, 4-D frames and malformed files.  Fixtures are made here. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "core/alloc.h"
#include "core/err.h"
#include "core/vol.h"
#include "io/mha.h"
#include "t.h"

/* Writes header text followed by n data bytes to the temp file `name`. */
static const char *
mk_file(const char *name, const char *hdr, const void *data, size_t n)
{
    size_t h = strlen(hdr);
    unsigned char *buf = malloc(h + n + 1);
    memcpy(buf, hdr, h);
    if (n) {
        memcpy(buf + h, data, n);
    }
    const char *p = t_write_file(t_tmp(name), buf, h + n);
    free(buf);
    return p;
}

/* Reads the whole of a small text file into buf. */
static void
slurp(const char *path, char *buf, size_t cap)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "rb");
    if (!f) {
        return;
    }
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    fclose(f);
}

static void
check_matrix(const Mat4 *got, const double want[3][4], double tol)
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 4; c++) {
            T_NEAR(got->m[r][c], want[r][c], tol);
        }
    }
}

/* A 5x4x3 volume of type t with values that use the sign and the high
 * byte, and an oblique geometry with an offset. */
static Vol *
mk_vol(VolType t)
{
    Err e;
    size_t d[3] = { 5, 4, 3 };
    Vol *v = vol_new(t, d, "test", &e);
    if (!v) {
        return NULL;
    }
    unsigned char *p = v->data;
    size_t n = vol_count(v);
    for (size_t i = 0; i < n; i++) {
        double x = (double)i * 37.0 - 900.0;
        switch (t) {
        case VOL_U8: p[i] = (unsigned char)(i * 17 + 3); break;
        case VOL_I8: ((signed char *)p)[i] = (signed char)((int)(i * 7) - 100); break;
        case VOL_I16: ((int16_t *)p)[i] = (int16_t)(x * 30); break;
        case VOL_U16: ((uint16_t *)p)[i] = (uint16_t)(i * 1021 + 7); break;
        case VOL_I32: ((int32_t *)p)[i] = (int32_t)(x * 100000); break;
        case VOL_U32: ((uint32_t *)p)[i] = (uint32_t)(i * 70000001u + 5); break;
        case VOL_F32: ((float *)p)[i] = (float)(x / 3.0); break;
        case VOL_F64: ((double *)p)[i] = x / 7.0 + 1e-13; break;
        default: break;
        }
    }
    /* A rotation of 30 degrees about z, anisotropic spacing, an offset. */
    Mat4 m;
    mat4_identity(&m);
    double c = cos(M_PI / 6), s = sin(M_PI / 6);
    m.m[0][0] = 0.7 * c; m.m[0][1] = -1.1 * s; m.m[0][3] = 12.25;
    m.m[1][0] = 0.7 * s; m.m[1][1] = 1.1 * c;  m.m[1][3] = -7.5;
    m.m[2][2] = 2.5;     m.m[2][3] = 101.125;
    vol_geometry_set(v, &m, VOL_XFORM_SFORM);
    return v;
}

static void
check_same(const Vol *a, const Vol *b)
{
    T_EQ(b->dim[0], a->dim[0]);
    T_EQ(b->dim[1], a->dim[1]);
    T_EQ(b->dim[2], a->dim[2]);
    T_EQ(b->type, a->type);
    T_CHECK(memcmp(a->data, b->data, vol_bytes(a)) == 0);
    for (int i = 0; i < 3; i++) {
        T_NEAR(b->spacing[i], a->spacing[i], 1e-9);
    }
    for (int r = 0; r < 4; r++) {
        for (int c = 0; c < 4; c++) {
            T_NEAR(b->ijk_to_ras.m[r][c], a->ijk_to_ras.m[r][c], 1e-9);
        }
    }
    T_EQ(b->xform, VOL_XFORM_HEADER);
    T_NEAR(b->slope, 1, 0);
    T_NEAR(b->inter, 0, 0);
}

static void
roundtrip_every_type(void)
{
    static const char *const names[4] = { "rt.mha", "rt.mhd", "rtz.mha", "rtz.mhd" };
    for (int t = VOL_U8; t < VOL_TYPE_COUNT; t++) {
        Vol *v = mk_vol((VolType)t);
        T_CHECK(v != NULL);
        if (!v) {
            return;
        }
        for (int k = 0; k < 4; k++) {
            Err e;
            err_clear(&e);
            const char *p = t_tmp(names[k]);
            bool z = k >= 2;
            T_EQ(mha_write(p, v, z, &e), ERR_OK);
            Vol *r = NULL;
            T_EQ(mha_read(&r, p, -1, &e), ERR_OK);
            if (!r) {
                printf("  %s %s: %s\n", names[k], vol_type_name((VolType)t), e.msg);
                continue;
            }
            check_same(v, r);
            T_STREQ(r->format, z ? "MetaImage (compressed)" : "MetaImage");
            T_EQ(r->n_frames, 1);
            vol_unref(r);
        }
        vol_unref(v);
    }
    /* The .mhd pair: data beside the header, named relative to it. */
    char hdr[4096];
    slurp(t_tmp("rt.mhd"), hdr, sizeof hdr);
    T_CONTAINS(hdr, "ElementDataFile = rt.raw\n");
    T_CONTAINS(hdr, "ElementType = MET_DOUBLE\n");
    T_CHECK(access(t_tmp("rt.raw"), R_OK) == 0);
    T_CHECK(access(t_tmp("rtz.zraw"), R_OK) == 0);
    slurp(t_tmp("rtz.mhd"), hdr, sizeof hdr);
    T_CONTAINS(hdr, "CompressedData = True\nCompressedDataSize = ");
    T_CONTAINS(hdr, "ElementDataFile = rtz.zraw\n");
}

/* Header written by hand, data big endian, an oblique TransformMatrix.
 *
 * TransformMatrix = 0 1 0  0 0 1  1 0 0 is column-major (ITK's convention):
 * the i axis points along LPS (0,1,0) = +P, the j axis along (0,0,1) = +S,
 * the k axis along (1,0,0) = +L.  With spacing 0.5 2 3 and Offset 10 20 30
 * (LPS), RAS = diag(-1,-1,1) * LPS gives the columns
 *   i: (0,-0.5,0)   j: (0,0,2)   k: (-3,0,0)   origin (-10,-20,30).
 * Reading the matrix row-major instead would put the i axis along +S, so
 * this test tells the two conventions apart. */
static void
hand_header_big_endian_oblique(void)
{
    const char *hdr =
        "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
        "BinaryDataByteOrderMSB = True\nCompressedData = False\n"
        "TransformMatrix = 0 1 0 0 0 1 1 0 0\nOffset = 10 20 30\n"
        "CenterOfRotation = 0 0 0\nAnatomicalOrientation = ASL\n"
        "ElementSpacing = 0.5 2 3\nDimSize = 3 2 2\nElementType = MET_SHORT\n"
        "ElementDataFile = LOCAL\n";
    unsigned char data[24];
    for (int i = 0; i < 12; i++) {
        int16_t x = (int16_t)(i * 300 - 1500); /* big endian: high byte first */
        data[2 * i] = (unsigned char)((uint16_t)x >> 8);
        data[2 * i + 1] = (unsigned char)((uint16_t)x & 0xff);
    }
    const char *p = mk_file("be.mha", hdr, data, sizeof data);
    Err e;
    Vol *v = NULL;
    T_EQ(mha_read(&v, p, 0, &e), ERR_OK);
    if (!v) {
        printf("  %s\n", e.msg);
        return;
    }
    static const double want[3][4] = {
        { 0, 0, -3, -10 },
        { -0.5, 0, 0, -20 },
        { 0, 2, 0, 30 },
    };
    check_matrix(&v->ijk_to_ras, want, 1e-12);
    T_EQ(v->type, VOL_I16);
    T_EQ(v->dim[0], 3);
    T_EQ(v->dim[2], 2);
    T_NEAR(v->spacing[0], 0.5, 1e-12);
    T_NEAR(v->spacing[1], 2, 1e-12);
    T_NEAR(v->spacing[2], 3, 1e-12);
    T_EQ(v->xform, VOL_XFORM_HEADER);
    T_NEAR(vol_raw_at(v, 0), -1500, 0);
    T_NEAR(vol_raw_at(v, 7), 600, 0);
    T_NEAR(vol_raw_at(v, 11), 1800, 0);
    vol_unref(v);
}

/* The example in the ITK discourse thread "MetaIO image rotation
 * conventions": SimpleITK's direction (row-major) 0 0 -1, 0 1 0, 1 0 0 is
 * written as TransformMatrix = 0 0 1 0 1 0 -1 0 0.  So D = that direction,
 * and RAS = diag(-1,-1,1) * D: rows (0 0 1), (0 -1 0), (1 0 0). */
static void
sitk_direction_example(void)
{
    const char *hdr =
        "ObjectType = Image\nNDims = 3\nTransformMatrix = 0 0 1 0 1 0 -1 0 0\n"
        "DimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    unsigned char data[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
    Err e;
    Vol *v = NULL;
    T_EQ(mha_read(&v, mk_file("sitk.mha", hdr, data, 8), -1, &e), ERR_OK);
    if (!v) {
        return;
    }
    static const double want[3][4] = { { 0, 0, 1, 0 }, { 0, -1, 0, 0 }, { 1, 0, 0, 0 } };
    check_matrix(&v->ijk_to_ras, want, 0);
    T_EQ(v->xform, VOL_XFORM_HEADER);
    T_NEAR(vol_raw_at(v, 6), 6, 0);
    vol_unref(v);
}

/* Without TransformMatrix or Offset the LPS -> RAS flip still applies. */
static void
no_geometry_keys_still_lps(void)
{
    const char *hdr =
        "ndims = 3\r\ndimsize = 2 1 1\r\nelementtype = MET_UCHAR\r\n"
        "ElementSpacing = 0.25 0.5 4\r\nSomeVendorKey = whatever\r\n"
        "elementdatafile = LOCAL\r\n";
    unsigned char data[2] = { 9, 200 };
    Err e;
    Vol *v = NULL;
    T_EQ(mha_read(&v, mk_file("plain.mha", hdr, data, 2), 0, &e), ERR_OK);
    if (!v) {
        printf("  %s\n", e.msg);
        return;
    }
    static const double want[3][4] = { { -0.25, 0, 0, 0 }, { 0, -0.5, 0, 0 }, { 0, 0, 4, 0 } };
    check_matrix(&v->ijk_to_ras, want, 0);
    T_EQ(v->xform, VOL_XFORM_NONE);
    T_NEAR(vol_raw_at(v, 1), 200, 0);
    vol_unref(v);
}

static void
header_size_skip_and_end(void)
{
    const char *hdr7 = "NDims = 2\nDimSize = 2 2\nElementType = MET_USHORT\n"
                       "HeaderSize = 7\nElementDataFile = d7.raw\n";
    const char *hdrm = "NDims = 2\nDimSize = 2 2\nElementType = MET_USHORT\n"
                       "HeaderSize = -1\nElementDataFile = dm.raw\n";
    uint16_t px[4] = { 1000, 2000, 3000, 65535 };
    unsigned char file[64];
    memset(file, 0xee, sizeof file);
    memcpy(file + 7, px, 8);
    t_write_file(t_tmp("d7.raw"), file, 15);
    memcpy(file + 20, px, 8);
    t_write_file(t_tmp("dm.raw"), file, 28);
    Err e;
    Vol *v = NULL;
    T_EQ(mha_read(&v, mk_file("h7.mhd", hdr7, NULL, 0), 0, &e), ERR_OK);
    if (v) {
        T_EQ(v->dim[2], 1);
        T_NEAR(vol_raw_at(v, 0), 1000, 0);
        T_NEAR(vol_raw_at(v, 3), 65535, 0);
        vol_unref(v);
    }
    T_EQ(mha_read(&v, mk_file("hm.mhd", hdrm, NULL, 0), 0, &e), ERR_OK);
    if (v) {
        T_NEAR(vol_raw_at(v, 0), 1000, 0);
        T_NEAR(vol_raw_at(v, 2), 3000, 0);
        vol_unref(v);
    }
    /* LOCAL with HeaderSize -1: padding between the text and the data. */
    const char *hdrl = "NDims = 2\nDimSize = 2 2\nElementType = MET_USHORT\n"
                       "HeaderSize = -1\nElementDataFile = LOCAL\n";
    T_EQ(mha_read(&v, mk_file("hl.mha", hdrl, file, 28), 0, &e), ERR_OK);
    if (v) {
        T_NEAR(vol_raw_at(v, 1), 2000, 0);
        vol_unref(v);
    }
    /* A data file shorter than the data at the end. */
    t_write_file(t_tmp("dm.raw"), file, 6);
    T_EQ(mha_read(&v, t_tmp("hm.mhd"), 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "holds 6 bytes");
}

static void
frames_4d(void)
{
    const char *hdr = "ObjectType = Image\nNDims = 4\nDimSize = 2 2 1 3\n"
                      "ElementSpacing = 1 1 1 1\nOffset = 0 0 0 0\n"
                      "TransformMatrix = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
                      "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    unsigned char data[12];
    for (int i = 0; i < 12; i++) {
        data[i] = (unsigned char)((i / 4) * 10 + i % 4);
    }
    const char *p = mk_file("f4.mha", hdr, data, 12);
    Err e;
    Vol *v = NULL;
    T_EQ(mha_read(&v, p, 2, &e), ERR_OK);
    if (v) {
        T_EQ(v->n_frames, 3);
        T_EQ(v->frame, 2);
        T_NEAR(vol_raw_at(v, 0), 20, 0);
        T_NEAR(vol_raw_at(v, 3), 23, 0);
        vol_unref(v);
    }
    T_EQ(mha_read(&v, p, -1, &e), ERR_OK);
    if (v) {
        T_EQ(v->frame, 0);
        T_NEAR(vol_raw_at(v, 1), 1, 0);
        vol_unref(v);
    }
    T_EQ(mha_read(&v, p, 3, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "3 frames");
    T_CHECK(v == NULL);
    /* Compressed: earlier frames are inflated and dropped. */
    unsigned char z[256];
    uLongf zn = sizeof z;
    T_EQ(compress2(z, &zn, data, 12, 9), Z_OK);
    char hz[512];
    snprintf(hz, sizeof hz, "NDims = 4\nDimSize = 2 2 1 3\nCompressedData = True\n"
             "CompressedDataSize = %lu\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             (unsigned long)zn);
    T_EQ(mha_read(&v, mk_file("f4z.mha", hz, z, zn), 1, &e), ERR_OK);
    if (v) {
        T_NEAR(vol_raw_at(v, 2), 12, 0);
        vol_unref(v);
    }
    T_EQ(mha_read(&v, t_tmp("f4z.mha"), 5, &e), ERR_RANGE);
}

/* Reads a LOCAL file made of hdr + n zero bytes; returns the code. */
static int
read_hdr(const char *hdr, size_t n, Err *e)
{
    unsigned char *zero = calloc(1, n + 1);
    Vol *v = NULL;
    int rc = mha_read(&v, mk_file("bad.mha", hdr, zero, n), 0, e);
    free(zero);
    vol_unref(v);
    return rc;
}

static void
malformed_headers(void)
{
    Err e;
    T_EQ(read_hdr("NDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 8, &e),
         ERR_FORMAT);
    T_CONTAINS(e.msg, "no DimSize");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "no ElementType");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n", 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "no ElementDataFile");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "binary bytes before any ElementDataFile");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 0 2\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "y dimension is 0");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 -4\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "z dimension is -4");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "DimSize has 2 values but NDims = 3");
    /* Refused by the size check before anything is allocated. */
    T_EQ(read_hdr("NDims = 3\nDimSize = 65535 65535 65535\nElementType = MET_DOUBLE\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_NOMEM);
    T_CONTAINS(e.msg, "would need");
    T_EQ(read_hdr("NDims = 3\nDimSize = 1e300 2 2\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_RANGE);
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT_ARRAY\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "MET_FLOAT_ARRAY");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementNumberOfChannels = 3\n"
                  "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 24, &e),
         ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "ElementNumberOfChannels = 3");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LIST\nslice1.raw\nslice2.raw\n", 0, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "LIST");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
                  "ElementDataFile = slice%03d.raw 1 2 1\n", 0, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "pattern");
    T_EQ(read_hdr("NDims = 5\nDimSize = 2 2 2 2 2\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n", 32, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "NDims = 5");
    T_EQ(read_hdr("ObjectType = Mesh\nNDims = 3\n", 0, &e), ERR_UNSUPPORTED);
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nTransformMatrix = 1 0 0 0 1 0\n"
                  "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "TransformMatrix has 6 values");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nTransformMatrix = 0 0 0 0 0 0 0 0 0\n"
                  "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "singular");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 x\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 0 1\n"
                  "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "ElementSpacing");
    T_EQ(read_hdr("this is not a header\n", 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "not 'Key = Value'");
    /* A header that never ends within 64 KiB. */
    char *big = malloc(70000);
    memset(big, 'a', 69999);
    big[69999] = '\0';
    memcpy(big, "Comment = ", 10);
    T_EQ(read_hdr(big, 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "64 KiB");
    free(big);
}

static void
data_missing_or_short(void)
{
    Err e;
    Vol *v = NULL;
    const char *hdr = "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\n"
                      "ElementDataFile = nowhere.raw\n";
    T_EQ(mha_read(&v, mk_file("miss.mhd", hdr, NULL, 0), 0, &e), ERR_IO);
    T_CONTAINS(e.msg, "nowhere.raw");
    T_EQ(read_hdr("NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\n"
                  "ElementDataFile = LOCAL\n", 100, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "needs");
    T_EQ(read_hdr("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nHeaderSize = 5\n"
                  "ElementDataFile = LOCAL\n", 8, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "HeaderSize 5");
    T_EQ(mha_read(&v, t_tmp("no-such.mha"), 0, &e), ERR_IO);
}

static void
compressed_corrupt_or_short(void)
{
    unsigned char raw[4000], z[8000];
    for (int i = 0; i < 4000; i++) {
        raw[i] = (unsigned char)(i * 7 % 251);
    }
    uLongf zn = sizeof z;
    T_EQ(compress2(z, &zn, raw, sizeof raw, 6), Z_OK);
    const char *hdr = "NDims = 3\nDimSize = 20 20 10\nElementType = MET_UCHAR\n"
                      "CompressedData = True\nElementDataFile = LOCAL\n";
    Err e;
    Vol *v = NULL;
    T_EQ(mha_read(&v, mk_file("z.mha", hdr, z, zn), 0, &e), ERR_OK);
    if (v) {
        T_CHECK(memcmp(v->data, raw, sizeof raw) == 0);
        vol_unref(v);
    }
    /* Cut in the middle of the stream. */
    T_EQ(mha_read(&v, mk_file("zs.mha", hdr, z, zn / 2), 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "compressed data end");
    /* CompressedDataSize limits what is read even when more follows. */
    char hs[512];
    snprintf(hs, sizeof hs, "NDims = 3\nDimSize = 20 20 10\nElementType = MET_UCHAR\n"
             "CompressedData = True\nCompressedDataSize = %lu\nElementDataFile = LOCAL\n",
             (unsigned long)(zn / 2));
    T_EQ(mha_read(&v, mk_file("zl.mha", hs, z, zn), 0, &e), ERR_FORMAT);
    /* Flipped bytes. */
    unsigned char bad[8000];
    memcpy(bad, z, zn);
    for (size_t i = 2; i < zn; i += 3) {
        bad[i] ^= 0x5a;
    }
    T_EQ(mha_read(&v, mk_file("zc.mha", hdr, bad, zn), 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "compressed");
    /* A complete stream that holds fewer bytes than the header promises. */
    zn = sizeof z;
    T_EQ(compress2(z, &zn, raw, 3000, 6), Z_OK);
    T_EQ(mha_read(&v, mk_file("ze.mha", hdr, z, zn), 0, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "3000 of the 4000");
    T_CHECK(v == NULL);
}

static void
written_header_text(void)
{
    Err e;
    size_t d[3] = { 3, 2, 4 };
    Vol *v = vol_new(VOL_I16, d, "t", &e);
    if (!v) {
        return;
    }
    memset(v->data, 0, vol_bytes(v));
    /* LPS identity with spacing 0.5: RAS diag(-0.5, -0.5, 0.5). */
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = -0.5; m.m[1][1] = -0.5; m.m[2][2] = 0.5;
    m.m[0][3] = -1; m.m[1][3] = -2; m.m[2][3] = 3;
    vol_geometry_set(v, &m, VOL_XFORM_QFORM);
    T_EQ(mha_write(t_tmp("hdr.mha"), v, false, &e), ERR_OK);
    char buf[8192];
    slurp(t_tmp("hdr.mha"), buf, sizeof buf);
    T_CHECK(strncmp(buf, "ObjectType = Image\nNDims = 3\n", 29) == 0);
    T_CONTAINS(buf, "BinaryDataByteOrderMSB = False\nCompressedData = False\n");
    T_CONTAINS(buf, "TransformMatrix = 1 0 0 0 1 0 0 0 1\n");
    T_CONTAINS(buf, "Offset = 1 2 3\n");
    T_CONTAINS(buf, "CenterOfRotation = 0 0 0\n");
    T_CONTAINS(buf, "AnatomicalOrientation = RAI\n");
    T_CONTAINS(buf, "ElementSpacing = 0.5 0.5 0.5\n");
    T_CONTAINS(buf, "DimSize = 3 2 4\nElementType = MET_SHORT\nElementDataFile = LOCAL\n");
    /* An anamica RAS-aligned volume reads as LPI in ITK's naming. */
    vol_spacing_set(v, 1, 1, 1);
    T_EQ(mha_write(t_tmp("hdr.mha"), v, false, &e), ERR_OK);
    slurp(t_tmp("hdr.mha"), buf, sizeof buf);
    T_CONTAINS(buf, "AnatomicalOrientation = LPI\n");
    T_CONTAINS(buf, "TransformMatrix = -1 0 0 0 -1 0 0 0 1\n");
    T_EQ(mha_write(t_tmp("hdr.nii"), v, false, &e), ERR_USAGE);
    T_EQ(mha_write(t_tmp("no/such/dir/x.mha"), v, false, &e), ERR_IO);
    T_EQ(mha_write(t_tmp("no/such/dir/x.mhd"), v, false, &e), ERR_IO);
    /* The header cannot replace a folder: an error, and no temporary file stays. */
    T_EQ(mkdir(t_tmp("isdir.mhd"), 0755), 0);
    T_EQ(mha_write(t_tmp("isdir.mhd"), v, false, &e), ERR_IO);
    char dir[600];
    snprintf(dir, sizeof dir, "%s", t_tmp("x"));
    dir[strlen(dir) - 2] = '\0';
    DIR *dp = opendir(dir);
    T_CHECK(dp != NULL);
    for (struct dirent *de; dp && (de = readdir(dp)) != NULL;) {
        T_CHECK(strstr(de->d_name, ".tmp") == NULL);
    }
    if (dp) {
        closedir(dp);
    }
    vol_unref(v);
}

static void
scaled_written_as_float(void)
{
    Err e;
    size_t d[3] = { 4, 1, 1 };
    Vol *v = vol_new(VOL_I16, d, "t", &e);
    if (!v) {
        return;
    }
    int16_t *s = v->data;
    s[0] = 0; s[1] = 1; s[2] = -2; s[3] = 1000;
    v->slope = 0.5;
    v->inter = -1024;
    T_EQ(mha_write(t_tmp("sc.mhd"), v, true, &e), ERR_OK);
    Vol *r = NULL;
    T_EQ(mha_read(&r, t_tmp("sc.mhd"), 0, &e), ERR_OK);
    if (r) {
        T_EQ(r->type, VOL_F32);
        T_NEAR(vol_value_at(r, 0), -1024, 0);
        T_NEAR(vol_value_at(r, 1), -1023.5, 0);
        T_NEAR(vol_value_at(r, 2), -1025, 0);
        T_NEAR(vol_value_at(r, 3), -524, 0);
        vol_unref(r);
    }
    vol_unref(v);
}

static void
single_slice_2d(void)
{
    Err e;
    size_t d[3] = { 3, 2, 1 };
    Vol *v = vol_new(VOL_U8, d, "t", &e);
    if (!v) {
        return;
    }
    for (int i = 0; i < 6; i++) {
        ((unsigned char *)v->data)[i] = (unsigned char)(i + 40);
    }
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = -0.8; m.m[1][1] = -0.6; m.m[0][3] = 5; m.m[1][3] = 6;
    vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    T_EQ(mha_write(t_tmp("s2.mha"), v, false, &e), ERR_OK);
    char buf[4096];
    slurp(t_tmp("s2.mha"), buf, sizeof buf);
    T_CONTAINS(buf, "NDims = 2\n");
    T_CONTAINS(buf, "DimSize = 3 2\n");
    Vol *r = NULL;
    T_EQ(mha_read(&r, t_tmp("s2.mha"), 0, &e), ERR_OK);
    if (r) {
        check_same(v, r);
        vol_unref(r);
    }
    /* A coronal slice keeps its geometry in 3-D. */
    mat4_identity(&m);
    m.m[0][0] = 0.8; m.m[1][2] = 2; m.m[2][1] = 0.6; m.m[2][2] = 0; m.m[1][1] = 0;
    m.m[1][3] = 40;
    vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    T_EQ(mha_write(t_tmp("s3.mha"), v, true, &e), ERR_OK);
    slurp(t_tmp("s3.mha"), buf, sizeof buf);
    T_CONTAINS(buf, "NDims = 3\n");
    T_EQ(mha_read(&r, t_tmp("s3.mha"), 0, &e), ERR_OK);
    if (r) {
        check_same(v, r);
        vol_unref(r);
    }
    vol_unref(v);
}

static void
probe_by_name_and_content(void)
{
    T_CHECK(mha_probe("whatever.MHA"));
    T_CHECK(mha_probe("x/y.mhd"));
    const char *a = t_write_file(t_tmp("meta.txt"), "ObjectType = Image\n", 19);
    T_CHECK(mha_probe(a));
    const char *b = t_write_file(t_tmp("other.txt"), "\x5c\x01\0\0 not meta", 14);
    T_CHECK(!mha_probe(b));
    T_CHECK(!mha_probe(t_tmp("absent.bin")));
}

void t_mha(void);
void
t_mha(void)
{
    T_RUN(roundtrip_every_type);
    T_RUN(hand_header_big_endian_oblique);
    T_RUN(sitk_direction_example);
    T_RUN(no_geometry_keys_still_lps);
    T_RUN(header_size_skip_and_end);
    T_RUN(frames_4d);
    T_RUN(malformed_headers);
    T_RUN(data_missing_or_short);
    T_RUN(compressed_corrupt_or_short);
    T_RUN(written_header_text);
    T_RUN(scaled_written_as_float);
    T_RUN(single_slice_2d);
    T_RUN(probe_by_name_and_content);
}
