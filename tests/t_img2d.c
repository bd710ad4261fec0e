/* Tests of 2-D image input: PNG (libpng), PGM, natural sort, slice stacks. */
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "core/alloc.h"
#include "core/vol.h"
#include "io/img2d.h"
#include "t.h"

typedef struct TPng {
    int w, h, depth, color;
    const unsigned char *rows;   /* packed rows exactly as in the file */
    const png_color *pal;
    int n_pal;
    bool interlace;
    unsigned ppm;                /* pHYs pixels per metre, 0 = none */
} TPng;

static void
tpng_error(png_structp png, png_const_charp msg)
{
    (void)msg;
    png_longjmp(png, 1);
}

static void
tpng_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* Writes a PNG with libpng; false on failure. */
static bool
tpng_write(const char *path, const TPng *t)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        return false;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, tpng_error,
                                              tpng_warning);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return false;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)t->w, (png_uint_32)t->h, t->depth, t->color,
                 t->interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (t->pal) {
        png_set_PLTE(png, info, t->pal, t->n_pal);
    }
    if (t->ppm) {
        png_set_pHYs(png, info, t->ppm, t->ppm, PNG_RESOLUTION_METER);
    }
    png_write_info(png, info);
    int passes = png_set_interlace_handling(png);
    size_t stride = png_get_rowbytes(png, info);
    for (int pass = 0; pass < passes; pass++) {
        for (int y = 0; y < t->h; y++) {
            png_write_row(png, t->rows + (size_t)y * stride);
        }
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return fclose(f) == 0;
}

/* An 8-bit grey PNG filled with one value. */
static const char *
tpng_flat(const char *path, int w, int h, unsigned char value)
{
    unsigned char *rows = malloc((size_t)w * (size_t)h);
    memset(rows, value, (size_t)w * (size_t)h);
    TPng t = { w, h, 8, PNG_COLOR_TYPE_GRAY, rows, NULL, 0, false, 0 };
    bool ok = tpng_write(path, &t);
    free(rows);
    T_CHECK(ok);
    return path;
}

static void
fat_mri_palette_is_grey_uint8(void)
{
    const char *path = t_sample("FatMRISlice.png");
    if (!path) {
        return;
    }
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 256);
    T_EQ(v->dim[1], 256);
    T_EQ(v->dim[2], 1);
    T_EQ(v->type, VOL_U8);
    T_STREQ(v->format, "PNG");
    T_EQ(v->xform, VOL_XFORM_NONE);
    /* Values found with an independent zlib decode of the file (palette is i -> i). */
    const uint8_t *d = v->data;
    T_EQ(d[vol_index(v, 0, 0, 0)], 3);
    T_EQ(d[vol_index(v, 128, 128, 0)], 177);
    T_EQ(d[vol_index(v, 100, 50, 0)], 6);
    T_EQ(d[vol_index(v, 200, 180, 0)], 131);
    T_EQ(d[vol_index(v, 255, 255, 0)], 2);
    T_EQ(d[vol_index(v, 60, 140, 0)], 163);
    long long sum = 0;
    for (size_t i = 0; i < vol_count(v); i++) {
        sum += d[i];
    }
    T_EQ(sum, 2269360);
    /* pHYs says 2835 pixels per metre: 72 dpi, an editor's default, not a spacing */
    T_NEAR(v->spacing[0], 1.0, 0);
    T_NEAR(v->ijk_to_ras.m[0][0], -1.0, 0);
    T_NEAR(v->ijk_to_ras.m[1][1], -1.0, 0);
    T_NEAR(v->ijk_to_ras.m[2][2], 1.0, 0);
    T_NEAR(v->ijk_to_ras.m[0][3], 0.0, 0);
    vol_unref(v);
}

static void
png_16bit_grey_exact(void)
{
    static const uint16_t want[6] = { 0, 255, 256, 1000, 40000, 65535 };
    unsigned char rows[12];
    for (int i = 0; i < 6; i++) {
        rows[2 * i] = (unsigned char)(want[i] >> 8);
        rows[2 * i + 1] = (unsigned char)(want[i] & 0xff);
    }
    TPng t = { 3, 2, 16, PNG_COLOR_TYPE_GRAY, rows, NULL, 0, false, 2000 };
    const char *path = t_tmp("img2d_g16.png");
    T_CHECK(tpng_write(path, &t));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_U16);
    T_EQ(v->dim[0], 3);
    T_EQ(v->dim[1], 2);
    const uint16_t *d = v->data;
    for (int i = 0; i < 6; i++) {
        T_EQ(d[i], want[i]);
    }
    T_NEAR(v->spacing[0], 0.5, 1e-12);   /* 2000 pixels per metre */
    T_NEAR(v->spacing[1], 0.5, 1e-12);
    T_NEAR(v->ijk_to_ras.m[1][1], -0.5, 1e-12);
    vol_unref(v);
}

static void
png_rgb_to_luminance(void)
{
    static const unsigned char rgb[6 * 3] = {
        255, 0, 0, 0, 255, 0, 0, 0, 255,
        255, 255, 255, 10, 20, 30, 0, 0, 0,
    };
    TPng t = { 3, 2, 8, PNG_COLOR_TYPE_RGB, rgb, NULL, 0, false, 0 };
    const char *path = t_tmp("img2d_rgb.png");
    T_CHECK(tpng_write(path, &t));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_U8);
    const uint8_t *d = v->data;
    T_EQ(d[0], 76);    /* 0.299 * 255 = 76.2 */
    T_EQ(d[1], 150);   /* 0.587 * 255 = 149.7 */
    T_EQ(d[2], 29);    /* 0.114 * 255 = 29.1 */
    T_EQ(d[3], 255);
    T_EQ(d[4], 18);    /* 2.99 + 11.74 + 3.42 = 18.15 */
    T_EQ(d[5], 0);
    T_NEAR(v->spacing[0], 1.0, 0);   /* no pHYs */
    T_NEAR(v->ijk_to_ras.m[0][0], -1.0, 0);
    vol_unref(v);

    /* 16-bit RGBA, interlaced: luminance as uint16, alpha ignored */
    unsigned char rgba[2 * 2 * 8];
    static const uint16_t px[4][4] = {
        { 65535, 0, 0, 0 }, { 0, 65535, 0, 65535 }, { 1000, 2000, 3000, 7 }, { 300, 300, 300, 0 },
    };
    for (int i = 0; i < 4; i++) {
        for (int c = 0; c < 4; c++) {
            rgba[i * 8 + c * 2] = (unsigned char)(px[i][c] >> 8);
            rgba[i * 8 + c * 2 + 1] = (unsigned char)(px[i][c] & 0xff);
        }
    }
    TPng t2 = { 2, 2, 16, PNG_COLOR_TYPE_RGB_ALPHA, rgba, NULL, 0, true, 0 };
    path = t_tmp("img2d_rgba16.png");
    T_CHECK(tpng_write(path, &t2));
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_U16);
    const uint16_t *s = v->data;
    T_EQ(s[0], 19595);   /* 0.299 * 65535 = 19594.97 */
    T_EQ(s[1], 38469);   /* 0.587 * 65535 = 38469.05 */
    T_EQ(s[2], 1815);    /* 299 + 1174 + 342 */
    T_EQ(s[3], 300);
    vol_unref(v);
}

static void
png_low_bit_grey_and_alpha(void)
{
    /* 1-bit: 10 pixels per row, MSB first; expanded to 0 / 255 */
    static const unsigned char bits[2 * 2] = { 0xA5, 0xC0, 0x00, 0x40 };
    TPng t = { 10, 2, 1, PNG_COLOR_TYPE_GRAY, bits, NULL, 0, false, 0 };
    const char *path = t_tmp("img2d_g1.png");
    T_CHECK(tpng_write(path, &t));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->type, VOL_U8);
    static const uint8_t want[20] = {
        255, 0, 255, 0, 0, 255, 0, 255, 255, 255,
        0, 0, 0, 0, 0, 0, 0, 0, 0, 255,
    };
    for (int i = 0; i < 20; i++) {
        T_EQ(((uint8_t *)v->data)[i], want[i]);
    }
    vol_unref(v);

    /* 2-bit grey: 0..3 -> 0, 85, 170, 255 */
    static const unsigned char b2[1] = { 0x1B };   /* 00 01 10 11 */
    TPng t2 = { 4, 1, 2, PNG_COLOR_TYPE_GRAY, b2, NULL, 0, false, 0 };
    path = t_tmp("img2d_g2.png");
    T_CHECK(tpng_write(path, &t2));
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        const uint8_t *d = v->data;
        T_EQ(d[0], 0);
        T_EQ(d[1], 85);
        T_EQ(d[2], 170);
        T_EQ(d[3], 255);
        vol_unref(v);
    }

    /* grey + alpha: the grey value is kept whatever the alpha */
    static const unsigned char ga[3 * 2] = { 10, 255, 200, 0, 77, 128 };
    TPng t3 = { 3, 1, 8, PNG_COLOR_TYPE_GRAY_ALPHA, ga, NULL, 0, false, 0 };
    path = t_tmp("img2d_ga.png");
    T_CHECK(tpng_write(path, &t3));
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        const uint8_t *d = v->data;
        T_EQ(v->dim[0], 3);
        T_EQ(d[0], 10);
        T_EQ(d[1], 200);
        T_EQ(d[2], 77);
        vol_unref(v);
    }
}

static void
png_palettes(void)
{
    /* a grey palette keeps each entry's grey (not the index) */
    static const png_color grey[3] = { { 9, 9, 9 }, { 200, 200, 200 }, { 50, 50, 50 } };
    static const unsigned char idx[4] = { 0, 1, 2, 1 };
    TPng t = { 4, 1, 8, PNG_COLOR_TYPE_PALETTE, idx, grey, 3, false, 0 };
    const char *path = t_tmp("img2d_palgrey.png");
    T_CHECK(tpng_write(path, &t));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        const uint8_t *d = v->data;
        T_EQ(v->type, VOL_U8);
        T_EQ(d[0], 9);
        T_EQ(d[1], 200);
        T_EQ(d[2], 50);
        T_EQ(d[3], 200);
        vol_unref(v);
    }
    /* a colour palette at 4 bits per index: luminance of each entry */
    static const png_color col[3] = { { 255, 0, 0 }, { 0, 0, 255 }, { 100, 100, 100 } };
    static const unsigned char idx4[2] = { 0x01, 0x20 };   /* 0 1 2 0 */
    TPng t2 = { 4, 1, 4, PNG_COLOR_TYPE_PALETTE, idx4, col, 3, false, 0 };
    path = t_tmp("img2d_palcol.png");
    T_CHECK(tpng_write(path, &t2));
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        const uint8_t *d = v->data;
        T_EQ(d[0], 76);
        T_EQ(d[1], 29);
        T_EQ(d[2], 100);
        T_EQ(d[3], 76);
        vol_unref(v);
    }
}

static void
png_interlaced_grey_matches(void)
{
    enum { W = 13, H = 11 };
    unsigned char rows[W * H];
    for (int i = 0; i < W * H; i++) {
        rows[i] = (unsigned char)(i * 7 + 3);
    }
    TPng t = { W, H, 8, PNG_COLOR_TYPE_GRAY, rows, NULL, 0, true, 0 };
    const char *path = t_tmp("img2d_adam7.png");
    T_CHECK(tpng_write(path, &t));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        T_EQ(memcmp(v->data, rows, sizeof rows), 0);
        vol_unref(v);
    }
}

static void
png_truncated_is_an_error(void)
{
    enum { W = 64, H = 64 };
    unsigned char rows[W * H];
    unsigned s = 12345;
    for (int i = 0; i < W * H; i++) {
        s = s * 1103515245u + 12345u;
        rows[i] = (unsigned char)(s >> 16);   /* noise: the IDAT stays big */
    }
    TPng t = { W, H, 8, PNG_COLOR_TYPE_GRAY, rows, NULL, 0, false, 0 };
    const char *full = t_tmp("img2d_full.png");
    T_CHECK(tpng_write(full, &t));
    FILE *f = fopen(full, "rb");
    unsigned char buf[8192];
    size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
    if (f) {
        fclose(f);
    }
    T_CHECK(n > 2000);
    const char *cut = t_write_file(t_tmp("img2d_cut.png"), buf, n / 2);
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, cut, &e), ERR_FORMAT);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "cut.png");
    T_CONTAINS(e.msg, "file ends");
    /* cut inside the header */
    cut = t_write_file(t_tmp("img2d_cut2.png"), buf, 20);
    T_EQ(img2d_read(&v, cut, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "cut2.png");
    /* a flipped byte in the image data: CRC or zlib error, never a crash */
    buf[n / 2] ^= 0x5a;
    cut = t_write_file(t_tmp("img2d_flip.png"), buf, n);
    T_CHECK(img2d_read(&v, cut, &e) != ERR_OK);
    T_CONTAINS(e.msg, "flip.png");
}

static void
tpng_chunk(unsigned char **p, const char *type, const unsigned char *data, unsigned len)
{
    unsigned char *q = *p;
    q[0] = (unsigned char)(len >> 24);
    q[1] = (unsigned char)(len >> 16);
    q[2] = (unsigned char)(len >> 8);
    q[3] = (unsigned char)len;
    memcpy(q + 4, type, 4);
    if (len) {
        memcpy(q + 8, data, len);
    }
    uLong crc = crc32(0L, q + 4, len + 4);
    q[8 + len] = (unsigned char)(crc >> 24);
    q[9 + len] = (unsigned char)(crc >> 16);
    q[10 + len] = (unsigned char)(crc >> 8);
    q[11 + len] = (unsigned char)crc;
    *p = q + 12 + len;
}

/* A PNG whose IHDR claims w x h 8-bit grey, with a tiny IDAT. */
static const char *
tpng_claim(const char *name, unsigned w, unsigned h)
{
    unsigned char buf[256], *p = buf;
    static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    memcpy(p, sig, 8);
    p += 8;
    unsigned char ihdr[13] = {
        (unsigned char)(w >> 24), (unsigned char)(w >> 16), (unsigned char)(w >> 8),
        (unsigned char)w, (unsigned char)(h >> 24), (unsigned char)(h >> 16),
        (unsigned char)(h >> 8), (unsigned char)h, 8, 0, 0, 0, 0,
    };
    tpng_chunk(&p, "IHDR", ihdr, 13);
    unsigned char raw[2] = { 0, 0 }, z[64];
    uLongf zn = sizeof z;
    compress(z, &zn, raw, sizeof raw);
    tpng_chunk(&p, "IDAT", z, (unsigned)zn);
    tpng_chunk(&p, "IEND", NULL, 0);
    char nm[64];
    snprintf(nm, sizeof nm, "img2d_%s", name);
    return t_write_file(t_tmp(nm), buf, (size_t)(p - buf));
}

static void
png_huge_ihdr_refused_before_alloc(void)
{
    Err e;
    Vol *v = NULL;
    const char *path = tpng_claim("huge.png", 100000, 100000);
    T_CHECK(img2d_probe(path));
    T_EQ(img2d_read(&v, path, &e), ERR_RANGE);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "huge.png: x dimension 100000 is larger than 65535");
    /* within VOL_DIM_MAX but over the memory limit: refused with the size */
    size_t old = alloc_limit_get();
    alloc_limit_set(1u << 20);
    path = tpng_claim("big.png", 60000, 60000);
    T_EQ(img2d_read(&v, path, &e), ERR_NOMEM);
    T_CONTAINS(e.msg, "big.png");
    T_CONTAINS(e.msg, "would need");
    alloc_limit_set(old);
    /* a sane claim with too little data: libpng's own error, named */
    path = tpng_claim("short.png", 50, 50);
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "short.png");
    /* width 0 */
    path = tpng_claim("zero.png", 0, 5);
    T_CHECK(img2d_read(&v, path, &e) != ERR_OK);
    T_CONTAINS(e.msg, "zero.png");
}

static void
not_an_image(void)
{
    Err e;
    Vol *v = NULL;
    const char *txt = "this is not a picture at all\n";
    const char *path = t_write_file(t_tmp("img2d_fake.png"), txt, strlen(txt));
    T_CHECK(!img2d_probe(path));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "fake.png: not a PNG file");
    path = t_write_file(t_tmp("img2d_fake.bin"), txt, strlen(txt));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "fake.bin: neither a PNG nor a PGM");
    T_EQ(img2d_read(&v, t_tmp("img2d_missing.png"), &e), ERR_IO);
    T_CONTAINS(e.msg, "missing.png");
    path = t_write_file(t_tmp("img2d_empty.png"), "", 0);
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CHECK(v == NULL);
}

static void
pgm_p5_8_and_16_bit(void)
{
    static const char hdr8[] = "P5\n# made by hand\n3 2 # size\n# max next\n255\n";
    unsigned char buf[128];
    size_t n = strlen(hdr8);
    memcpy(buf, hdr8, n);
    static const unsigned char px8[6] = { 0, 1, 127, 128, 254, 255 };
    memcpy(buf + n, px8, 6);
    const char *path = t_write_file(t_tmp("img2d_a.pgm"), buf, n + 6);
    T_CHECK(img2d_probe(path));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        T_EQ(v->type, VOL_U8);
        T_EQ(v->dim[0], 3);
        T_EQ(v->dim[1], 2);
        T_EQ(v->dim[2], 1);
        T_EQ(memcmp(v->data, px8, 6), 0);
        T_STREQ(v->format, "PGM");
        T_NEAR(v->ijk_to_ras.m[0][0], -1.0, 0);
        T_NEAR(v->ijk_to_ras.m[1][1], -1.0, 0);
        vol_unref(v);
    }
    /* 16-bit: maxval 1000, big-endian samples; the first sample starts
     * with a white-space byte value (0x20) right after the header */
    static const char hdr16[] = "P5 2 2 1000\n";
    n = strlen(hdr16);
    memcpy(buf, hdr16, n);
    static const uint16_t want[4] = { 0x2001, 300, 999, 1000 };
    for (int i = 0; i < 4; i++) {
        buf[n + 2 * (size_t)i] = (unsigned char)(want[i] >> 8);
        buf[n + 2 * (size_t)i + 1] = (unsigned char)(want[i] & 0xff);
    }
    path = t_write_file(t_tmp("img2d_b.pgm"), buf, n + 8);
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        T_EQ(v->type, VOL_U16);
        for (int i = 0; i < 4; i++) {
            T_EQ(((uint16_t *)v->data)[i], want[i]);
        }
        vol_unref(v);
    }
    /* truncated data */
    path = t_write_file(t_tmp("img2d_c.pgm"), buf, n + 5);
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "c.pgm: pixel data ends after 5 of 8 bytes");
    /* bad maxval */
    static const char bad[] = "P5 2 2 70000\n1234";
    path = t_write_file(t_tmp("img2d_d.pgm"), bad, strlen(bad));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "d.pgm: maxval is 70000");
    static const char nodim[] = "P5\n# only a comment";
    path = t_write_file(t_tmp("img2d_e.pgm"), nodim, strlen(nodim));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "e.pgm: file ends before the width");
    static const char huge[] = "P5 100000 3 255\n";
    path = t_write_file(t_tmp("img2d_f.pgm"), huge, strlen(huge));
    T_EQ(img2d_read(&v, path, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "f.pgm");
}

static void
pgm_p2_ascii(void)
{
    static const char txt[] = "P2\n# ascii\n3 2\n300\n0 50 300\n  7\n8 # c\n 9\n";
    const char *path = t_write_file(t_tmp("img2d_p2.pgm"), txt, strlen(txt));
    Err e;
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        static const uint16_t want[6] = { 0, 50, 300, 7, 8, 9 };
        T_EQ(v->type, VOL_U16);
        for (int i = 0; i < 6; i++) {
            T_EQ(((uint16_t *)v->data)[i], want[i]);
        }
        vol_unref(v);
    }
    static const char small[] = "P2 2 1 15 3 15";
    path = t_write_file(t_tmp("img2d_p2b.pgm"), small, strlen(small));
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        T_EQ(v->type, VOL_U8);
        T_EQ(((uint8_t *)v->data)[0], 3);
        T_EQ(((uint8_t *)v->data)[1], 15);
        vol_unref(v);
    }
    static const char cut[] = "P2 3 2 255\n1 2 3 4";
    path = t_write_file(t_tmp("img2d_p2c.pgm"), cut, strlen(cut));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "p2c.pgm: pixel data ends after 4 of 6 samples");
    static const char over[] = "P2 2 1 10 3 11\n";
    path = t_write_file(t_tmp("img2d_p2d.pgm"), over, strlen(over));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "p2d.pgm: sample 2 is 11, above maxval 10");
    static const char junk[] = "P2 2 1 10 3 x\n";
    path = t_write_file(t_tmp("img2d_p2e.pgm"), junk, strlen(junk));
    T_EQ(img2d_read(&v, path, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "p2e.pgm");
}

static void
natural_order(void)
{
    T_CHECK(img2d_natural_cmp("s2.png", "s10.png") < 0);
    T_CHECK(img2d_natural_cmp("s10.png", "s2.png") > 0);
    T_CHECK(img2d_natural_cmp("S2.png", "s10.png") < 0);
    T_CHECK(img2d_natural_cmp("IMG_9.png", "img_10.png") < 0);
    T_CHECK(img2d_natural_cmp("a.png", "B.png") < 0);
    T_CHECK(img2d_natural_cmp("x007", "x7") != 0);
    T_CHECK(img2d_natural_cmp("x007", "x8") < 0);
    T_CHECK(img2d_natural_cmp("s1", "s1a") < 0);
    T_CHECK(img2d_natural_cmp("slice99z", "slice100a") < 0);
    T_CHECK(img2d_natural_cmp("12345678901234567890", "9") > 0);
    T_EQ(img2d_natural_cmp("same.png", "same.png"), 0);
}

static void
stack_of_three_in_natural_order(void)
{
    const char *dir = t_tmp("img2d_stack");
    T_EQ(mkdir(dir, 0755), 0);
    char p[600];
    /* written in an order that is neither natural nor alphabetical */
    snprintf(p, sizeof p, "%s/s10.png", dir);
    tpng_flat(p, 4, 3, 10);
    snprintf(p, sizeof p, "%s/s1.png", dir);
    tpng_flat(p, 4, 3, 1);
    snprintf(p, sizeof p, "%s/s2.png", dir);
    tpng_flat(p, 4, 3, 2);
    snprintf(p, sizeof p, "%s/notes.txt", dir);
    t_write_file(p, "x", 1);
    Err e;
    Vol *v = NULL;
    const char *paths[1] = { dir };
    T_EQ(img2d_stack_read(&v, paths, 1, 2.5, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 4);
    T_EQ(v->dim[1], 3);
    T_EQ(v->dim[2], 3);
    T_EQ(v->type, VOL_U8);
    const uint8_t *d = v->data;
    T_EQ(d[vol_index(v, 3, 2, 0)], 1);
    T_EQ(d[vol_index(v, 0, 0, 1)], 2);
    T_EQ(d[vol_index(v, 1, 1, 2)], 10);
    T_STREQ(v->format, "PNG stack (3 files)");
    T_NEAR(v->spacing[2], 2.5, 0);
    T_NEAR(v->ijk_to_ras.m[2][2], 2.5, 0);
    T_NEAR(v->ijk_to_ras.m[0][0], -1.0, 0);
    T_NEAR(v->ijk_to_ras.m[1][1], -1.0, 0);
    T_EQ(v->xform, VOL_XFORM_NONE);
    vol_unref(v);

    /* explicit file list, unsorted, default spacing */
    char a[600], b[600];
    snprintf(a, sizeof a, "%s/s10.png", dir);
    snprintf(b, sizeof b, "%s/s2.png", dir);
    const char *two[2] = { a, b };
    T_EQ(img2d_stack_read(&v, two, 2, 0, &e), ERR_OK);
    if (v) {
        T_EQ(v->dim[2], 2);
        T_EQ(((uint8_t *)v->data)[0], 2);
        T_EQ(((uint8_t *)v->data)[12], 10);
        T_NEAR(v->spacing[2], 1.0, 0);
        vol_unref(v);
    }
}

static void
stack_mixed_sizes_names_the_file(void)
{
    const char *dir = t_tmp("img2d_mixed");
    T_EQ(mkdir(dir, 0755), 0);
    char p[600];
    snprintf(p, sizeof p, "%s/s1.png", dir);
    tpng_flat(p, 4, 3, 1);
    snprintf(p, sizeof p, "%s/s2.png", dir);
    tpng_flat(p, 5, 3, 2);
    snprintf(p, sizeof p, "%s/s3.png", dir);
    tpng_flat(p, 4, 3, 3);
    Err e;
    Vol *v = NULL;
    const char *paths[1] = { dir };
    T_EQ(img2d_stack_read(&v, paths, 1, 1, &e), ERR_FORMAT);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "s2.png: slice is 5x3 uint8");
    T_CONTAINS(e.msg, "s1.png is 4x3 uint8");

    const char *empty = t_tmp("img2d_emptydir");
    T_EQ(mkdir(empty, 0755), 0);
    paths[0] = empty;
    T_EQ(img2d_stack_read(&v, paths, 1, 1, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "emptydir: folder holds no .png or .pgm files");
    T_EQ(img2d_stack_read(&v, paths, 0, 1, &e), ERR_USAGE);
}

void t_img2d(void);
void
t_img2d(void)
{
    T_RUN(fat_mri_palette_is_grey_uint8);
    T_RUN(png_16bit_grey_exact);
    T_RUN(png_rgb_to_luminance);
    T_RUN(png_low_bit_grey_and_alpha);
    T_RUN(png_palettes);
    T_RUN(png_interlaced_grey_matches);
    T_RUN(png_truncated_is_an_error);
    T_RUN(png_huge_ihdr_refused_before_alloc);
    T_RUN(not_an_image);
    T_RUN(pgm_p5_8_and_16_bit);
    T_RUN(pgm_p2_ascii);
    T_RUN(natural_order);
    T_RUN(stack_of_three_in_natural_order);
    T_RUN(stack_mixed_sizes_names_the_file);
}
