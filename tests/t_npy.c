/* Tests of the NumPy .npy / .npz reader: the stent CT, synthetic files of
 * every data type and byte order, header variants, zip archives (stored,
 * deflated, ZIP64) and broken input. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "core/bswap.h"
#include "core/err.h"
#include "core/vol.h"
#include "io/npy.h"
#include "t.h"

#define T_STENT "/work/shared/data/stent.npz"
#define T_NPY_MAX 8192

typedef struct TBuf {
    uint8_t b[T_NPY_MAX];
    size_t n;
} TBuf;

static void
tb_put(TBuf *t, const void *p, size_t n)
{
    if (n == 0) {
        return;
    }
    if (t->n + n > sizeof t->b) {
        printf("test buffer overflow\n");
        return;
    }
    memcpy(t->b + t->n, p, n);
    t->n += n;
}

static void
tb_le(TBuf *t, uint64_t v, int bytes)
{
    for (int i = 0; i < bytes; i++) {
        uint8_t c = (uint8_t)(v >> (8 * i));
        tb_put(t, &c, 1);
    }
}

/* A .npy file: preamble of the version, dict text padded with spaces so the
 * data starts at a multiple of 64 (as NumPy does), then the data. */
static void
tb_npy(TBuf *t, int major, const char *dict, const void *data, size_t n)
{
    size_t pre = major == 1 ? 10 : 12, dl = strlen(dict);
    size_t hlen = ((pre + dl + 1 + 63) / 64) * 64 - pre;
    t->n = 0;
    tb_put(t, "\x93NUMPY", 6);
    uint8_t ver[2] = { (uint8_t)major, 0 };
    tb_put(t, ver, 2);
    tb_le(t, hlen, major == 1 ? 2 : 4);
    tb_put(t, dict, dl);
    for (size_t i = dl; i + 1 < hlen; i++) {
        tb_put(t, " ", 1);
    }
    tb_put(t, "\n", 1);
    tb_put(t, data, n);
}

/* Writes sample value x of a descr's kind and size into p in that byte order. */
static void
t_encode(uint8_t *p, char kind, int size, bool big, double x)
{
    uint8_t le[8];
    uint64_t u = 0;
    if (kind == 'f' && size == 4) {
        float f = (float)x;
        uint32_t w;
        memcpy(&w, &f, 4);
        u = w;
    } else if (kind == 'f') {
        memcpy(&u, &x, 8);
    } else if (kind == 'u' || kind == 'b') {
        u = (uint64_t)x;
    } else {
        u = (uint64_t)(int64_t)x;
    }
    for (int i = 0; i < size; i++) {
        le[i] = (uint8_t)(u >> (8 * i));
    }
    for (int i = 0; i < size; i++) {
        p[i] = big ? le[size - 1 - i] : le[i];
    }
}

static double
t_value(char kind, int size, int i)
{
    if (kind == 'b') {
        return i % 2;
    }
    if (kind == 'f') {
        return size == 4 ? i * 0.5 - 3.25 : i * 1e10 + 0.125;
    }
    if (kind == 'u') {
        return size == 1 ? i * 10 : size == 2 ? i * 2800 : i * 180000000.0;
    }
    return size == 1 ? i * 5 - 60 : size == 2 ? i * 1000 - 12000 : i * 100000 - 1000000;
}

static Vol *
t_read(const char *path, const char *member, Err *e)
{
    Vol *v = NULL;
    err_clear(e);
    int rc = npy_read(&v, path, member, e);
    T_EQ(rc, ERR_OK);
    if (rc) {
        printf("    %s\n", e->msg);
    }
    return v;
}

static int
t_read_fails(const char *path, const char *member, Err *e)
{
    Vol *v = NULL;
    err_clear(e);
    int rc = npy_read(&v, path, member, e);
    T_CHECK(v == NULL);
    vol_unref(v);
    return rc;
}

static void
npy_stent_npz(void)
{
    if (access(T_STENT, R_OK) != 0) {
        t_skip(T_STENT " is missing");
        return;
    }
    Err e;
    T_CHECK(npy_probe(T_STENT));
    Vol *v = t_read(T_STENT, NULL, &e);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 128);
    T_EQ(v->dim[1], 128);
    T_EQ(v->dim[2], 256);
    T_EQ(v->type, VOL_I16);
    T_STREQ(v->format, "NumPy .npz (arr_0.npy)");
    T_EQ(v->xform, VOL_XFORM_NONE);
    T_NEAR(v->ijk_to_ras.m[0][0], -1, 0);
    T_NEAR(v->ijk_to_ras.m[1][1], -1, 0);
    T_NEAR(v->ijk_to_ras.m[2][2], 1, 0);
    T_NEAR(v->spacing[2], 1, 0);
    /* values from numpy: a[z, y, x] */
    T_NEAR(vol_raw_at(v, vol_index(v, 76, 67, 46)), 2000, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 80, 77, 53)), 375, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 102, 85, 22)), 562, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 70, 58, 174)), 437, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 79, 59, 141)), 62, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 80, 59, 141)), 125, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 46, 3, 0)), 62, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 64, 64, 128)), 0, 0);
    const int16_t *s = v->data;
    long long sum = 0, slice = 0;
    for (size_t i = 0; i < vol_count(v); i++) {
        sum += s[i];
    }
    for (size_t i = 0; i < 128 * 128; i++) {
        slice += s[128 * 128 * 128 + i];
    }
    T_EQ(sum, 148470906);
    T_EQ(slice, 707780);
    vol_unref(v);
}

/* Every supported descr in both byte orders, shape (2, 3, 4) in C order. */
static void
npy_every_descr(void)
{
    static const struct {
        const char *code;
        VolType type;
    } ty[] = {
        { "b1", VOL_U8 }, { "u1", VOL_U8 }, { "i1", VOL_I8 }, { "i2", VOL_I16 },
        { "u2", VOL_U16 }, { "i4", VOL_I32 }, { "u4", VOL_U32 }, { "f4", VOL_F32 },
        { "f8", VOL_F64 },
    };
    Err e;
    for (size_t k = 0; k < sizeof ty / sizeof ty[0]; k++) {
        char kind = ty[k].code[0];
        int size = ty[k].code[1] - '0';
        for (int order = 0; order < 3; order++) {
            if (size == 1 && order > 0) {
                continue;
            }
            /* order 0: '<' (or '|' for bytes), 1: '>', 2: '=' (host) */
            bool host_big = !bswap_host_is_little();
            bool big = order == 1 || (order == 2 && host_big);
            char mark = size == 1 ? '|' : order == 0 ? '<' : order == 1 ? '>' : '=';
            uint8_t data[24 * 8];
            for (int i = 0; i < 24; i++) {
                t_encode(data + i * size, kind, size, big, t_value(kind, size, i));
            }
            char dict[128];
            snprintf(dict, sizeof dict, "{'descr': '%c%s', 'fortran_order': False, "
                     "'shape': (2, 3, 4), }", mark, ty[k].code);
            TBuf t;
            tb_npy(&t, 1, dict, data, (size_t)(24 * size));
            const char *path = t_write_file(t_tmp("ty.npy"), t.b, t.n);
            T_CHECK(npy_probe(path));
            Vol *v = t_read(path, NULL, &e);
            if (!v) {
                printf("    descr %c%s\n", mark, ty[k].code);
                continue;
            }
            T_EQ(v->type, ty[k].type);
            T_EQ(v->dim[0], 4);
            T_EQ(v->dim[1], 3);
            T_EQ(v->dim[2], 2);
            T_STREQ(v->format, "NumPy .npy");
            int bad = 0;
            for (int i = 0; i < 24; i++) {
                double want = t_value(kind, size, i);
                if (kind == 'f' && size == 4) {
                    want = (float)want;
                }
                bad += vol_raw_at(v, (size_t)i) != want;
            }
            T_EQ(bad, 0);
            if (bad) {
                printf("    descr %c%s\n", mark, ty[k].code);
            }
            vol_unref(v);
        }
    }
}

static const char *
t_npy_file(const char *name, int major, const char *dict, const void *data, size_t n)
{
    TBuf t;
    tb_npy(&t, major, dict, data, n);
    return t_write_file(t_tmp(name), t.b, t.n);
}

static void
npy_fortran_2d_4d(void)
{
    Err e;
    int16_t d[24];
    for (int i = 0; i < 24; i++) {
        d[i] = (int16_t)(100 + i);
    }
    /* Fortran order: the first axis varies fastest in memory, but the volume
     * follows the logical array as numpy shows it: x is the last axis */
    const char *p = t_npy_file("f.npy", 1, "{'descr': '<i2', 'fortran_order': True, "
                               "'shape': (4, 3, 2), }", d, sizeof d);
    Vol *v = t_read(p, NULL, &e);
    if (v) {
        T_EQ(v->dim[0], 2);
        T_EQ(v->dim[1], 3);
        T_EQ(v->dim[2], 4);
        /* a[i0][i1][i2] sits at i0 + 4 (i1 + 3 i2); voxel (x, y, z) = a[z][y][x] */
        T_NEAR(vol_raw_at(v, vol_index(v, 1, 2, 1)), 100 + 1 + 4 * (2 + 3 * 1), 0);
        T_NEAR(vol_raw_at(v, vol_index(v, 0, 0, 3)), 100 + 3, 0);
        T_NEAR(vol_raw_at(v, vol_index(v, 1, 0, 0)), 100 + 4 * 3, 0);
        T_CONTAINS(v->descrip, "Fortran");
        vol_unref(v);
    }
    /* 2-D C order: rows are y, columns x, one slice */
    p = t_npy_file("2d.npy", 1, "{'descr': '<i2', 'fortran_order': False, 'shape': (3, 8), }",
                   d, sizeof d);
    v = t_read(p, NULL, &e);
    if (v) {
        T_EQ(v->dim[0], 8);
        T_EQ(v->dim[1], 3);
        T_EQ(v->dim[2], 1);
        T_NEAR(vol_raw_at(v, vol_index(v, 5, 2, 0)), 100 + 2 * 8 + 5, 0);
        T_NEAR(v->ijk_to_ras.m[0][0], -1, 0);
        T_NEAR(v->ijk_to_ras.m[1][1], -1, 0);
        vol_unref(v);
    }
    /* 2-D Fortran order */
    p = t_npy_file("2df.npy", 1, "{'descr': '<i2', 'fortran_order': True, 'shape': (3, 8), }",
                   d, sizeof d);
    v = t_read(p, NULL, &e);
    if (v) {
        T_EQ(v->dim[0], 8);
        T_EQ(v->dim[1], 3);
        T_EQ(v->dim[2], 1);
        /* a[r][c] at r + 3 c, shown as numpy shows it: row r, column c */
        T_NEAR(vol_raw_at(v, vol_index(v, 5, 2, 0)), 100 + 2 + 3 * 5, 0);
        vol_unref(v);
    }
    /* a leading axis of 1 is dropped */
    p = t_npy_file("4d1.npy", 1, "{'descr': '<i2', 'fortran_order': False, "
                   "'shape': (1, 2, 3, 4), }", d, sizeof d);
    v = t_read(p, NULL, &e);
    if (v) {
        T_EQ(v->dim[0], 4);
        T_EQ(v->dim[2], 2);
        vol_unref(v);
    }
    p = t_npy_file("4d.npy", 1, "{'descr': '<i2', 'fortran_order': False, "
                   "'shape': (2, 2, 3, 2), }", d, sizeof d);
    T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "4 dimensions (shape (2, 2, 3, 2))");
    p = t_npy_file("1d.npy", 1, "{'descr': '<i2', 'fortran_order': False, 'shape': (24,), }",
                   d, sizeof d);
    T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "shape (24,)");
    p = t_npy_file("0d.npy", 1, "{'descr': '<i2', 'fortran_order': False, 'shape': (), }",
                   d, 2);
    T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
}

/* Versions 2.0/3.0 (4-byte length) and dict spellings NumPy's parser accepts. */
static void
npy_header_variants(void)
{
    Err e;
    uint8_t d[12] = { 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 };
    static const char *const dicts[] = {
        "{'descr': '|u1', 'fortran_order': False, 'shape': (3, 4), }",
        "{'shape':(3,4),'fortran_order':False,'descr':'|u1'}",
        "{ \"fortran_order\" : False , \"shape\" : ( 3 , 4 ) , \"descr\" : \"|u1\" , }",
        "{'descr': '|u1', 'fortran_order': False, 'shape': (3L, 4L)}",
        "{'descr': 'u1', 'fortran_order': False, 'shape': (3, 4), 'extra': [1, (2, 'x')], }",
    };
    for (int major = 1; major <= 3; major++) {
        for (size_t k = 0; k < sizeof dicts / sizeof dicts[0]; k++) {
            const char *p = t_npy_file("hv.npy", major, dicts[k], d, sizeof d);
            Vol *v = t_read(p, NULL, &e);
            if (!v) {
                printf("    version %d, dict %zu\n", major, k);
                continue;
            }
            T_EQ(v->dim[0], 4);
            T_EQ(v->dim[1], 3);
            T_NEAR(vol_raw_at(v, vol_index(v, 3, 2, 0)), 12, 0);
            vol_unref(v);
        }
    }
    /* versions after 3.0 are unknown */
    const char *p = t_npy_file("v4.npy", 4, dicts[0], d, sizeof d);
    T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "version 4.0");
}

static void
npy_bad_headers(void)
{
    Err e;
    uint8_t d[48] = { 0 };
    static const struct {
        const char *dict;
        const char *msg;
    } bad[] = {
        { "garbage here", "not a Python dict" },
        { "{'descr': '<i2', 'fortran_order': False}", "no 'shape' key" },
        { "{'descr': '<i2', 'fortran_order': Maybe, 'shape': (2, 3)}", "'fortran_order'" },
        { "{'descr': '<i2', 'fortran_order': False, 'shape': (2, -3)}", "'shape'" },
        { "{'descr': '<i2' 'fortran_order': False, 'shape': (2, 3)}", "lacks ','" },
        { "{'descr': '<i2', 'descr': '<i2', 'fortran_order': False, 'shape': (2, 3)}",
          "twice" },
        { "{'descr': '<i2', 'fortran_order': False, 'shape': (2, 3)} x", "after the dict" },
        { "{'descr': '<i2, 'fortran_order': False, 'shape': (2, 3)}", "bad" },
        { "{'descr': '<i2', 'fortran_order': False, 'shape': (99999999999999999999, 3)}",
          "'shape'" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const char *p = t_npy_file("bad.npy", 1, bad[k].dict, d, sizeof d);
        T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
        T_CONTAINS(e.msg, bad[k].msg);
        T_CONTAINS(e.msg, "bad.npy");
    }
    /* header length over 64 KiB, refused before reading it */
    uint8_t big[12] = { 0x93, 'N', 'U', 'M', 'P', 'Y', 2, 0, 0x01, 0x00, 0x01, 0x00 };
    const char *p = t_write_file(t_tmp("bighdr.npy"), big, sizeof big);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "header length is 65537 bytes");
    /* not npy at all */
    p = t_write_file(t_tmp("no.npy"), "hello world", 11);
    T_CHECK(!npy_probe(p));
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "magic");
    /* a .npy has no members */
    p = t_npy_file("m.npy", 1, "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)}",
                   d, 6);
    T_EQ(t_read_fails(p, "arr_0", &e), ERR_RANGE);
}

static void
npy_bad_types_and_sizes(void)
{
    Err e;
    uint8_t d[64] = { 0 };
    static const struct {
        const char *dict;
        const char *msg;
    } bad[] = {
        { "{'descr': '<c8', 'fortran_order': False, 'shape': (2, 2)}", "'<c8' (complex)" },
        { "{'descr': '<i8', 'fortran_order': False, 'shape': (2, 2)}", "'<i8' (64-bit" },
        { "{'descr': '<u8', 'fortran_order': False, 'shape': (2, 2)}", "'<u8' (64-bit" },
        { "{'descr': '|O', 'fortran_order': False, 'shape': (2, 2)}", "'|O' (Python object)" },
        { "{'descr': '<U3', 'fortran_order': False, 'shape': (2, 2)}", "unicode string" },
        { "{'descr': '<f2', 'fortran_order': False, 'shape': (2, 2)}", "'<f2'" },
        { "{'descr': [('a', '<i4'), ('b', '<f4')], 'fortran_order': False, "
          "'shape': (2, 2)}", "structured" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const char *p = t_npy_file("bt.npy", 1, bad[k].dict, d, sizeof d);
        T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
        T_CONTAINS(e.msg, bad[k].msg);
    }
    /* huge shape: refused by the memory limit before any allocation */
    const char *p = t_npy_file("huge.npy", 1, "{'descr': '<f8', 'fortran_order': False, "
                               "'shape': (60000, 60000, 60000), }", d, sizeof d);
    T_EQ(t_read_fails(p, NULL, &e), ERR_NOMEM);
    T_CONTAINS(e.msg, "would need");
    p = t_npy_file("wide.npy", 1, "{'descr': '<f8', 'fortran_order': False, "
                   "'shape': (2, 70000), }", d, sizeof d);
    T_EQ(t_read_fails(p, NULL, &e), ERR_RANGE);
    p = t_npy_file("zero.npy", 1, "{'descr': '<f8', 'fortran_order': False, "
                   "'shape': (0, 3), }", d, sizeof d);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    /* data shorter than the shape needs: both sizes named */
    p = t_npy_file("short.npy", 1, "{'descr': '<i2', 'fortran_order': False, "
                   "'shape': (2, 3, 4), }", d, 40);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "array data is 40 bytes");
    T_CONTAINS(e.msg, "needs 48");
    /* file ending inside the header */
    TBuf t;
    tb_npy(&t, 1, "{'descr': '<i2', 'fortran_order': False, 'shape': (2, 3, 4), }", d, 0);
    p = t_write_file(t_tmp("cut.npy"), t.b, 30);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "inside the header");
    p = t_write_file(t_tmp("cut2.npy"), t.b, 7);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
}

/* ---- zip archives ------------------------------------------------------------ */

typedef struct TMember {
    const char *name;
    const uint8_t *data;   /* payload as stored (compressed when method 8) */
    size_t csize, usize;
    uint32_t crc;
    unsigned method;
} TMember;

/* A zip of the members; zip64 puts 0xFFFFFFFF in the central directory's
 * sizes and offset (with the ZIP64 extra field) and adds the ZIP64 end record. */
static void
tb_zip(TBuf *t, const TMember *m, int n, bool zip64)
{
    size_t off[8];
    t->n = 0;
    for (int i = 0; i < n; i++) {
        size_t nl = strlen(m[i].name);
        off[i] = t->n;
        tb_le(t, 0x04034b50u, 4);
        tb_le(t, 20, 2);
        tb_le(t, 0, 2);
        tb_le(t, m[i].method, 2);
        tb_le(t, 0, 4);
        tb_le(t, m[i].crc, 4);
        tb_le(t, m[i].csize, 4);
        tb_le(t, m[i].usize, 4);
        tb_le(t, nl, 2);
        tb_le(t, 0, 2);
        tb_put(t, m[i].name, nl);
        tb_put(t, m[i].data, m[i].csize);
    }
    size_t cd = t->n;
    for (int i = 0; i < n; i++) {
        size_t nl = strlen(m[i].name);
        tb_le(t, 0x02014b50u, 4);
        tb_le(t, 45, 2);
        tb_le(t, 45, 2);
        tb_le(t, 0, 2);
        tb_le(t, m[i].method, 2);
        tb_le(t, 0, 4);
        tb_le(t, m[i].crc, 4);
        tb_le(t, zip64 ? 0xFFFFFFFFu : m[i].csize, 4);
        tb_le(t, zip64 ? 0xFFFFFFFFu : m[i].usize, 4);
        tb_le(t, nl, 2);
        tb_le(t, zip64 ? 4 + 24 + 4 : 0, 2);   /* an unrelated field first */
        tb_le(t, 0, 2);
        tb_le(t, 0, 2);
        tb_le(t, 0, 2);
        tb_le(t, 0, 4);
        tb_le(t, zip64 ? 0xFFFFFFFFu : off[i], 4);
        tb_put(t, m[i].name, nl);
        if (zip64) {
            tb_le(t, 0x5455, 2);
            tb_le(t, 0, 2);
            tb_le(t, 0x0001, 2);
            tb_le(t, 24, 2);
            tb_le(t, m[i].usize, 8);
            tb_le(t, m[i].csize, 8);
            tb_le(t, off[i], 8);
        }
    }
    size_t cds = t->n - cd;
    if (zip64) {
        size_t e64 = t->n;
        tb_le(t, 0x06064b50u, 4);
        tb_le(t, 44, 8);
        tb_le(t, 45, 2);
        tb_le(t, 45, 2);
        tb_le(t, 0, 4);
        tb_le(t, 0, 4);
        tb_le(t, (uint64_t)n, 8);
        tb_le(t, (uint64_t)n, 8);
        tb_le(t, cds, 8);
        tb_le(t, cd, 8);
        tb_le(t, 0x07064b50u, 4);
        tb_le(t, 0, 4);
        tb_le(t, e64, 8);
        tb_le(t, 1, 4);
    }
    tb_le(t, 0x06054b50u, 4);
    tb_le(t, 0, 2);
    tb_le(t, 0, 2);
    tb_le(t, zip64 ? 0xFFFF : (unsigned)n, 2);
    tb_le(t, zip64 ? 0xFFFF : (unsigned)n, 2);
    tb_le(t, zip64 ? 0xFFFFFFFFu : cds, 4);
    tb_le(t, zip64 ? 0xFFFFFFFFu : cd, 4);
    tb_le(t, 0, 2);
}

/* The (2, 3, 4) int16 .npy used in the archives: values 7*i - 50. */
static void
t_member_npy(TBuf *t)
{
    int16_t d[24];
    for (int i = 0; i < 24; i++) {
        d[i] = (int16_t)(7 * i - 50);
    }
    tb_npy(t, 1, "{'descr': '<i2', 'fortran_order': False, 'shape': (2, 3, 4), }", d,
           sizeof d);
}

static size_t
t_deflate(const uint8_t *in, size_t n, uint8_t *out, size_t cap)
{
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    if (deflateInit2(&zs, 9, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
        return 0;
    }
    zs.next_in = (Bytef *)(uintptr_t)in;
    zs.avail_in = (uInt)n;
    zs.next_out = out;
    zs.avail_out = (uInt)cap;
    int zr = deflate(&zs, Z_FINISH);
    size_t got = cap - zs.avail_out;
    deflateEnd(&zs);
    return zr == Z_STREAM_END ? got : 0;
}

static void
t_check_member_vol(Vol *v, const char *fmt)
{
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 4);
    T_EQ(v->dim[1], 3);
    T_EQ(v->dim[2], 2);
    T_EQ(v->type, VOL_I16);
    T_STREQ(v->format, fmt);
    T_NEAR(vol_raw_at(v, 0), -50, 0);
    T_NEAR(vol_raw_at(v, vol_index(v, 3, 2, 1)), 7 * 23 - 50, 0);
    T_NEAR(v->ijk_to_ras.m[0][0], -1, 0);
    vol_unref(v);
}

static void
npz_stored_and_deflated(void)
{
    Err e;
    TBuf npy, z;
    t_member_npy(&npy);
    uint32_t crc = (uint32_t)crc32(0L, npy.b, (uInt)npy.n);
    TMember m = { "arr_0.npy", npy.b, npy.n, npy.n, crc, 0 };
    tb_zip(&z, &m, 1, false);
    const char *p = t_write_file(t_tmp("st.npz"), z.b, z.n);
    T_CHECK(npy_probe(p));
    t_check_member_vol(t_read(p, NULL, &e), "NumPy .npz (arr_0.npy)");
    t_check_member_vol(t_read(p, "arr_0", &e), "NumPy .npz (arr_0.npy)");
    t_check_member_vol(t_read(p, "arr_0.npy", &e), "NumPy .npz (arr_0.npy)");
    T_EQ(t_read_fails(p, "arr_1", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "no member 'arr_1' (members: arr_0.npy)");

    uint8_t comp[T_NPY_MAX];
    size_t cn = t_deflate(npy.b, npy.n, comp, sizeof comp);
    T_CHECK(cn > 0 && cn < npy.n);
    TMember md[2] = {
        { "notes.txt", (const uint8_t *)"hi", 2, 2, (uint32_t)crc32(0L, (const Bytef *)"hi", 2),
          0 },
        { "vol.npy", comp, cn, npy.n, crc, 8 },
    };
    tb_zip(&z, md, 2, false);
    p = t_write_file(t_tmp("df.npz"), z.b, z.n);
    T_CHECK(!npy_probe(p));   /* first member is not .npy */
    t_check_member_vol(t_read(p, NULL, &e), "NumPy .npz (vol.npy)");

    /* ZIP64 end record and extra fields, as NumPy writes for big arrays */
    tb_zip(&z, &md[1], 1, true);
    p = t_write_file(t_tmp("z64.npz"), z.b, z.n);
    T_CHECK(npy_probe(p));
    t_check_member_vol(t_read(p, NULL, &e), "NumPy .npz (vol.npy)");
}

static void
npz_broken(void)
{
    Err e;
    TBuf npy, z;
    t_member_npy(&npy);
    uint32_t crc = (uint32_t)crc32(0L, npy.b, (uInt)npy.n);
    uint8_t comp[T_NPY_MAX];
    size_t cn = t_deflate(npy.b, npy.n, comp, sizeof comp);

    /* bad CRC, stored and deflated */
    TMember m = { "arr_0.npy", npy.b, npy.n, npy.n, crc ^ 1u, 0 };
    tb_zip(&z, &m, 1, false);
    const char *p = t_write_file(t_tmp("crc.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "crc.npz: arr_0.npy: CRC-32");
    m = (TMember){ "arr_0.npy", comp, cn, npy.n, crc ^ 0x100u, 8 };
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("crc8.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "CRC-32");

    /* truncated archive: no end record, or the data cut */
    m = (TMember){ "arr_0.npy", comp, cn, npy.n, crc, 8 };
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("cut.npz"), z.b, z.n / 2);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "end-of-central-directory");
    p = t_write_file(t_tmp("tiny.npz"), z.b, 10);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);

    /* the directory promises more or fewer bytes than the stream gives */
    m.usize = npy.n + 16;
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("more.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "promises");
    m.usize = npy.n - 1;
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("less.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "needs 48");
    m.usize = npy.n;
    m.csize = cn - 3;   /* deflate stream cut short */
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("short8.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    /* corrupt deflate data */
    uint8_t junk[64];
    memset(junk, 0xFF, sizeof junk);
    m = (TMember){ "arr_0.npy", junk, sizeof junk, npy.n, crc, 8 };
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("junk.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "deflate");

    /* no .npy member */
    m = (TMember){ "readme.txt", npy.b, npy.n, npy.n, crc, 0 };
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("none.npz"), z.b, z.n);
    T_CHECK(!npy_probe(p));
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "no .npy member (members: readme.txt)");

    /* unsupported methods */
    m = (TMember){ "arr_0.npy", comp, cn, npy.n, crc, 12 };
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("bz.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "method 12 (bzip2)");
    m.method = 14;
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("lz.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_UNSUPPORTED);
    T_CONTAINS(e.msg, "lzma");

    /* central directory offset pointing outside the file */
    m = (TMember){ "arr_0.npy", npy.b, npy.n, npy.n, crc, 0 };
    tb_zip(&z, &m, 1, false);
    z.b[z.n - 6] = 0xF0;
    p = t_write_file(t_tmp("cdoff.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "outside the file");
    /* member's local header offset pointing at garbage */
    tb_zip(&z, &m, 1, false);
    size_t cd = z.n - 22 - (46 + 9);
    z.b[cd + 42] = 5;
    p = t_write_file(t_tmp("loc.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "no local file header");
    /* huge shape inside an archive: memory limit before allocation */
    TBuf hn;
    tb_npy(&hn, 1, "{'descr': '<f8', 'fortran_order': False, 'shape': (60000, 60000, 60000)}",
           NULL, 0);
    m = (TMember){ "arr_0.npy", hn.b, hn.n, hn.n, (uint32_t)crc32(0L, hn.b, (uInt)hn.n), 0 };
    tb_zip(&z, &m, 1, false);
    p = t_write_file(t_tmp("hugez.npz"), z.b, z.n);
    T_EQ(t_read_fails(p, NULL, &e), ERR_NOMEM);
}

void t_npy(void);

void
t_npy(void)
{
    T_RUN(npy_stent_npz);
    T_RUN(npy_every_descr);
    T_RUN(npy_fortran_2d_4d);
    T_RUN(npy_header_variants);
    T_RUN(npy_bad_headers);
    T_RUN(npy_bad_types_and_sizes);
    T_RUN(npz_stored_and_deflated);
    T_RUN(npz_broken);
}
