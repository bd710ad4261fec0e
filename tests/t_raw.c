/* Tests of headerless raw volumes: flag parsing, byte order, gzip, skip,
 * short data and the writer.  Fixtures are made here. */
#include <stdio.h>
#include <string.h>
#include <zlib.h>

#include "core/err.h"
#include "core/vol.h"
#include "io/raw.h"
#include "t.h"

static void
spec_defaults_and_forms(void)
{
    Err e;
    RawSpec s;
    T_EQ(raw_spec_parse(&s, "64,64,30", NULL, NULL, NULL, NULL, &e), ERR_OK);
    T_EQ(s.dim[0], 64);
    T_EQ(s.dim[2], 30);
    T_EQ(s.type, VOL_U8);
    T_CHECK(!s.big_endian);
    T_NEAR(s.spacing[1], 1, 0);
    T_EQ(s.skip, 0);
    T_EQ(raw_spec_parse(&s, "3x4x5", "i16", "big", "0.5,0.5,2", "352", &e), ERR_OK);
    T_EQ(s.dim[1], 4);
    T_EQ(s.type, VOL_I16);
    T_CHECK(s.big_endian);
    T_NEAR(s.spacing[0], 0.5, 0);
    T_NEAR(s.spacing[2], 2, 0);
    T_EQ(s.skip, 352);
    T_EQ(raw_spec_parse(&s, "256x256", "float32", "little", "0.7", NULL, &e), ERR_OK);
    T_EQ(s.dim[2], 1);
    T_EQ(s.type, VOL_F32);
    T_NEAR(s.spacing[2], 0.7, 0);
    static const struct {
        const char *name;
        VolType t;
    } types[] = {
        { "uint8", VOL_U8 }, { "u8", VOL_U8 }, { "int8", VOL_I8 }, { "i8", VOL_I8 },
        { "int16", VOL_I16 }, { "uint16", VOL_U16 }, { "u16", VOL_U16 },
        { "int32", VOL_I32 }, { "i32", VOL_I32 }, { "uint32", VOL_U32 }, { "u32", VOL_U32 },
        { "f32", VOL_F32 }, { "float64", VOL_F64 }, { "F64", VOL_F64 }, { "double", VOL_F64 },
    };
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        T_EQ(raw_spec_parse(&s, "2,2,2", types[i].name, NULL, NULL, NULL, &e), ERR_OK);
        T_EQ(s.type, types[i].t);
    }
}

static void
spec_errors_name_flag_and_value(void)
{
    Err e;
    RawSpec s;
    T_EQ(raw_spec_parse(&s, NULL, NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--raw");
    T_EQ(raw_spec_parse(&s, "64,0,30", NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "'64,0,30'");
    T_EQ(raw_spec_parse(&s, "64,64,30,2", NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_EQ(raw_spec_parse(&s, "64,64.5,30", NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_EQ(raw_spec_parse(&s, "64,70000,3", NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "65535");
    T_EQ(raw_spec_parse(&s, "64,,3", NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_EQ(raw_spec_parse(&s, "abc", NULL, NULL, NULL, NULL, &e), ERR_USAGE);
    T_EQ(raw_spec_parse(&s, "4,4,4", "int12", NULL, NULL, NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--type");
    T_CONTAINS(e.msg, "'int12'");
    T_EQ(raw_spec_parse(&s, "4,4,4", NULL, "middle", NULL, NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--endian: 'middle'");
    T_EQ(raw_spec_parse(&s, "4,4,4", NULL, NULL, "1,0,1", NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--spacing");
    T_EQ(raw_spec_parse(&s, "4,4,4", NULL, NULL, "1,1", NULL, &e), ERR_USAGE);
    T_EQ(raw_spec_parse(&s, "4,4,4", NULL, NULL, "-1", NULL, &e), ERR_USAGE);
    T_EQ(raw_spec_parse(&s, "4,4,4", NULL, NULL, NULL, "-5", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--skip: bad value '-5'");
    T_EQ(raw_spec_parse(&s, "4,4,4", NULL, NULL, NULL, "12k", &e), ERR_USAGE);
}

static void
big_endian_int16_with_skip(void)
{
    unsigned char buf[5 + 12];
    memset(buf, 0xab, 5);
    for (int i = 0; i < 6; i++) {
        int16_t x = (int16_t)(i * 1000 - 2500);
        buf[5 + 2 * i] = (unsigned char)((uint16_t)x >> 8);
        buf[5 + 2 * i + 1] = (unsigned char)((uint16_t)x & 0xff);
    }
    const char *p = t_write_file(t_tmp("be.raw"), buf, sizeof buf);
    Err e;
    RawSpec s;
    T_EQ(raw_spec_parse(&s, "3,2,1", "int16", "big", "0.5,0.25,3", "5", &e), ERR_OK);
    Vol *v = NULL;
    T_EQ(raw_read(&v, p, &s, &e), ERR_OK);
    if (!v) {
        printf("  %s\n", e.msg);
        return;
    }
    T_NEAR(vol_raw_at(v, 0), -2500, 0);
    T_NEAR(vol_raw_at(v, 3), 500, 0);
    T_NEAR(vol_raw_at(v, 5), 2500, 0);
    T_NEAR(v->ijk_to_ras.m[0][0], 0.5, 0);
    T_NEAR(v->ijk_to_ras.m[1][1], 0.25, 0);
    T_NEAR(v->ijk_to_ras.m[2][2], 3, 0);
    T_NEAR(v->ijk_to_ras.m[0][3], 0, 0);
    T_NEAR(v->ijk_to_ras.m[0][1], 0, 0);
    T_NEAR(v->spacing[1], 0.25, 0);
    T_EQ(v->xform, VOL_XFORM_NONE);
    T_STREQ(v->format, "raw");
    vol_unref(v);
}

static void
gzip_raw_read(void)
{
    float px[8];
    for (int i = 0; i < 8; i++) {
        px[i] = (float)i * 1.5f - 3.0f;
    }
    const char *p = t_tmp("f.raw.gz");
    gzFile gz = gzopen(p, "wb");
    T_CHECK(gz != NULL);
    if (!gz) {
        return;
    }
    gzwrite(gz, "HDR", 3);
    gzwrite(gz, px, sizeof px);
    gzclose(gz);
    Err e;
    RawSpec s;
    T_EQ(raw_spec_parse(&s, "2x2x2", "f32", "little", NULL, "3", &e), ERR_OK);
    Vol *v = NULL;
    T_EQ(raw_read(&v, p, &s, &e), ERR_OK);
    if (v) {
        T_NEAR(vol_raw_at(v, 0), -3, 0);
        T_NEAR(vol_raw_at(v, 7), 7.5, 0);
        vol_unref(v);
    }
}

static void
short_data_names_both_sizes(void)
{
    unsigned char buf[100] = { 0 };
    const char *p = t_write_file(t_tmp("short.raw"), buf, sizeof buf);
    Err e;
    RawSpec s;
    Vol *v = NULL;
    T_EQ(raw_spec_parse(&s, "8,8,1", "int16", NULL, NULL, "10", &e), ERR_OK);
    T_EQ(raw_read(&v, p, &s, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "only 100 bytes");
    T_CONTAINS(e.msg, "need 138");
    T_CHECK(v == NULL);
    /* Shorter than the skip alone. */
    T_EQ(raw_spec_parse(&s, "1,1,1", NULL, NULL, NULL, "500", &e), ERR_OK);
    T_EQ(raw_read(&v, p, &s, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "need 501");
    /* Exactly enough is fine; more is fine too. */
    T_EQ(raw_spec_parse(&s, "10,9,1", "u8", NULL, NULL, "10", &e), ERR_OK);
    T_EQ(raw_read(&v, p, &s, &e), ERR_OK);
    vol_unref(v);
    T_EQ(raw_read(&v, t_tmp("absent.raw"), &s, &e), ERR_IO);
    /* Too big for memory: refused before the file is read. */
    T_EQ(raw_spec_parse(&s, "65535,65535,65535", "f64", NULL, NULL, NULL, &e), ERR_OK);
    T_EQ(raw_read(&v, p, &s, &e), ERR_NOMEM);
}

static void
write_then_read_both_orders(void)
{
    Err e;
    size_t d[3] = { 3, 2, 2 };
    Vol *v = vol_new(VOL_U32, d, "t", &e);
    if (!v) {
        return;
    }
    uint32_t *s = v->data;
    for (int i = 0; i < 12; i++) {
        s[i] = 0x01020304u * (uint32_t)(i + 1);
    }
    for (int big = 0; big < 2; big++) {
        const char *p = t_tmp(big ? "w_be.raw" : "w_le.raw");
        T_EQ(raw_write(p, v, big != 0, &e), ERR_OK);
        FILE *f = fopen(p, "rb");
        unsigned char b[64];
        size_t n = f ? fread(b, 1, sizeof b, f) : 0;
        if (f) {
            fclose(f);
        }
        T_EQ(n, 48);
        T_EQ(b[0], big ? 0x01 : 0x04);
        T_EQ(b[3], big ? 0x04 : 0x01);
        RawSpec spec;
        T_EQ(raw_spec_parse(&spec, "3,2,2", "uint32", big ? "big" : "little", NULL, NULL, &e),
             ERR_OK);
        Vol *r = NULL;
        T_EQ(raw_read(&r, p, &spec, &e), ERR_OK);
        if (r) {
            T_CHECK(memcmp(r->data, v->data, 48) == 0);
            vol_unref(r);
        }
    }
    T_EQ(raw_write(t_tmp("no/dir/x.raw"), v, false, &e), ERR_IO);
    vol_unref(v);
}

void t_raw(void);
void
t_raw(void)
{
    T_RUN(spec_defaults_and_forms);
    T_RUN(spec_errors_name_flag_and_value);
    T_RUN(big_endian_int16_with_skip);
    T_RUN(gzip_raw_read);
    T_RUN(short_data_names_both_sizes);
    T_RUN(write_then_read_both_orders);
}
