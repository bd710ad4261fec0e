/* Tests of the output backends: PNG (write, read back, text chunks) and sixel. */
#include <sixel.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/alloc.h"
#include "core/pix.h"
#include "core/vol.h"
#include "io/img2d.h"
#include "show/out_png.h"
#include "show/out_sixel.h"
#include "t.h"

#define T_SIXEL_CHECK "/work/shared/tools/sixel-check"

static Pix *
tpix_pattern(int w, int h, int nc)
{
    Err e;
    Pix *p = pix_new(w, h, nc, &e);
    T_CHECK(p != NULL);
    if (!p) {
        return NULL;
    }
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            uint8_t *d = p->data + ((size_t)y * (size_t)w + (size_t)x) * (size_t)nc;
            for (int c = 0; c < nc; c++) {
                d[c] = (uint8_t)(x * 5 + y * 3 + c * 80 + ((x ^ y) & 7));
            }
        }
    }
    return p;
}

static void
png_round_trip(int nc)
{
    Pix *p = tpix_pattern(37, 23, nc);
    if (!p) {
        return;
    }
    const char *path = t_tmp(nc == 1 ? "out_rt_grey.png" : "out_rt_rgb.png");
    const char *cmd = "anamica --view scan.nii.gz --png out.png --window 40,400";
    Err e;
    T_EQ(out_png_write(path, p, cmd, &e), ERR_OK);
    Pix *q = NULL;
    T_EQ(out_png_read_pix(&q, path, &e), ERR_OK);
    if (q) {
        T_EQ(q->w, 37);
        T_EQ(q->h, 23);
        T_EQ(q->nc, nc);
        T_EQ(memcmp(q->data, p->data, (size_t)37 * 23 * (size_t)nc), 0);
        pix_free(q);
    }
    char buf[256];
    T_EQ(out_png_text_get(path, "Comment", buf, sizeof buf, &e), ERR_OK);
    T_STREQ(buf, cmd);
    T_EQ(out_png_text_get(path, "Software", buf, sizeof buf, &e), ERR_OK);
    T_STREQ(buf, "anamica");
    char small[8];
    T_EQ(out_png_text_get(path, "Comment", small, sizeof small, &e), ERR_OK);
    T_STREQ(small, "anamica");   /* cut to 7 bytes */
    T_EQ(out_png_text_get(path, "Author", buf, sizeof buf, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "no text chunk \"Author\"");

    /* the 2-D reader takes our own output too (RGB becomes luminance) */
    Vol *v = NULL;
    T_EQ(img2d_read(&v, path, &e), ERR_OK);
    if (v) {
        T_EQ(v->dim[0], 37);
        T_EQ(v->type, VOL_U8);
        const uint8_t *s = p->data + (size_t)(5 * 37 + 9) * (size_t)nc;
        double want = nc == 1 ? s[0] : 0.299 * s[0] + 0.587 * s[1] + 0.114 * s[2];
        T_NEAR(((uint8_t *)v->data)[5 * 37 + 9], want, 0.5);
        vol_unref(v);
    }
    pix_free(p);
}

static void
png_round_trip_grey(void)
{
    png_round_trip(1);
}

static void
png_round_trip_rgb(void)
{
    png_round_trip(3);
}

static void
png_no_cmdline_no_comment(void)
{
    Pix *p = tpix_pattern(5, 4, 1);
    if (!p) {
        return;
    }
    const char *path = t_tmp("out_nocomment.png");
    Err e;
    T_EQ(out_png_write(path, p, NULL, &e), ERR_OK);
    char buf[64];
    T_EQ(out_png_text_get(path, "Comment", buf, sizeof buf, &e), ERR_FORMAT);
    T_EQ(out_png_text_get(path, "Software", buf, sizeof buf, &e), ERR_OK);
    T_STREQ(buf, "anamica");
    /* overwriting keeps one file, replaced as a whole */
    T_EQ(out_png_write(path, p, "second", &e), ERR_OK);
    T_EQ(out_png_text_get(path, "Comment", buf, sizeof buf, &e), ERR_OK);
    T_STREQ(buf, "second");
    pix_free(p);
}

static void
png_write_missing_folder_fails_clean(void)
{
    Pix *p = tpix_pattern(5, 4, 3);
    if (!p) {
        return;
    }
    const char *dir = t_tmp("out_no_such_folder");
    char path[600];
    snprintf(path, sizeof path, "%s/x.png", dir);
    Err e;
    T_EQ(out_png_write(path, p, "cmd", &e), ERR_IO);
    T_CONTAINS(e.msg, "x.png");
    T_CHECK(access(path, F_OK) != 0);
    T_CHECK(access(dir, F_OK) != 0);
    Pix *q = NULL;
    T_EQ(out_png_read_pix(&q, path, &e), ERR_IO);
    T_CHECK(q == NULL);
    const char *fake = t_write_file(t_tmp("out_fake_out.png"), "GIF89a......", 12);
    T_EQ(out_png_read_pix(&q, fake, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "fake_out.png: not a PNG file");
    pix_free(p);
}

static unsigned char *
tslurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    *n = 0;
    if (!f) {
        return NULL;
    }
    size_t cap = 1 << 16;
    unsigned char *b = malloc(cap);
    size_t got;
    while ((got = fread(b + *n, 1, cap - *n, f)) > 0) {
        *n += got;
        if (*n == cap) {
            cap *= 2;
            b = realloc(b, cap);
        }
    }
    fclose(f);
    return b;
}

/* Checks one sixel file: 7-bit DCS ... ST, decodes to w x h, sixel-check
 * (when installed) accepts it.  Returns the distinct colours decoded. */
static int
tsixel_check(const char *path, int w, int h)
{
    size_t n;
    unsigned char *b = tslurp(path, &n);
    T_CHECK(b != NULL && n > 4);
    if (!b || n <= 4) {
        free(b);
        return 0;
    }
    T_CHECK(b[0] == 0x1b && b[1] == 'P');
    T_CHECK(b[n - 2] == 0x1b && b[n - 1] == '\\');
    size_t high = 0;
    for (size_t i = 0; i < n; i++) {
        high += b[i] >= 0x80;
    }
    T_EQ(high, 0);
    Err e;
    int dw = 0, dh = 0;
    T_EQ(out_sixel_decode_size(b, n, &dw, &dh, &e), ERR_OK);
    T_EQ(dw, w);
    T_EQ(dh, h);
    /* count the colours the decoder found */
    unsigned char *px = NULL, *pal = NULL;
    int ncol = 0, ww = 0, hh = 0;
    sixel_allocator_t *al = NULL;
    sixel_allocator_new(&al, NULL, NULL, NULL, NULL);
    int distinct = 0;
    if (!SIXEL_FAILED(sixel_decode_raw(b, (int)n, &px, &ww, &hh, &pal, &ncol, al))) {
        /* distinct RGB (3 bytes per register) among the pixels */
        static unsigned char seen[1 << 24 >> 3];
        memset(seen, 0, sizeof seen);
        for (int i = 0; i < ww * hh; i++) {
            int k = px[i] < ncol ? px[i] : 0;
            unsigned rgb = (unsigned)pal[3 * k] << 16 | (unsigned)pal[3 * k + 1] << 8 |
                           pal[3 * k + 2];
            if (!(seen[rgb >> 3] & (1u << (rgb & 7)))) {
                seen[rgb >> 3] |= (unsigned char)(1u << (rgb & 7));
                distinct++;
            }
        }
    }
    sixel_allocator_free(al, px);
    sixel_allocator_free(al, pal);
    sixel_allocator_unref(al);
    free(b);
    return distinct;
}

static void
tsixel_tool(const char *path)
{
    if (access(T_SIXEL_CHECK, X_OK) != 0) {
        t_skip(T_SIXEL_CHECK " is not installed");
        return;
    }
    char cmd[800];
    snprintf(cmd, sizeof cmd, "%s -q '%s' >/dev/null 2>&1", T_SIXEL_CHECK, path);
    int st = system(cmd);
    T_EQ(st, 0);
}

static void
sixel_grey_97x61(void)
{
    Pix *p = tpix_pattern(97, 61, 1);
    if (!p) {
        return;
    }
    const char *path = t_tmp("out_grey.six");
    Err e;
    T_EQ(out_sixel_write_path(path, p, 0, &e), ERR_OK);
    tsixel_check(path, 97, 61);
    pix_free(p);
    tsixel_tool(path);
}

static void
sixel_rgb_97x61(void)
{
    Pix *p = tpix_pattern(97, 61, 3);
    if (!p) {
        return;
    }
    const char *path = t_tmp("out_rgb.six");
    Err e;
    T_EQ(out_sixel_write_path(path, p, 16, &e), ERR_OK);
    int ncol = tsixel_check(path, 97, 61);
    T_CHECK(ncol >= 2 && ncol <= 16);
    /* default palette size; the FILE * entry point */
    FILE *f = fopen(t_tmp("out_rgb256.six"), "wb");
    T_CHECK(f != NULL);
    if (f) {
        T_EQ(out_sixel_write(f, p, -1, &e), ERR_OK);
        fclose(f);
        ncol = tsixel_check(t_tmp("out_rgb256.six"), 97, 61);
        T_CHECK(ncol > 16 && ncol <= 256);
    }
    pix_free(p);
    tsixel_tool(path);
}

static void
sixel_grey_keeps_101_levels(void)
{
    Err e;
    Pix *p = pix_new(256, 6, 1, &e);
    T_CHECK(p != NULL);
    if (!p) {
        return;
    }
    for (int y = 0; y < 6; y++) {
        for (int x = 0; x < 256; x++) {
            p->data[y * 256 + x] = (uint8_t)x;
        }
    }
    const char *path = t_tmp("out_ramp.six");
    T_EQ(out_sixel_write_path(path, p, 0, &e), ERR_OK);
    /* sixel colours are percentages: 101 distinct greys at most */
    T_EQ(tsixel_check(path, 256, 6), 101);
    pix_free(p);
}

/* A grey image with yellow letters on it (what slice writes) keeps its
 * greys: the marks get registers of their own instead of median cut. */
static void
sixel_grey_with_marks_keeps_greys(void)
{
    Err e;
    Pix *p = pix_new(256, 8, 3, &e);
    T_CHECK(p != NULL);
    if (!p) {
        return;
    }
    for (int y = 0; y < 8; y++) {
        for (int x = 0; x < 256; x++) {
            uint8_t *d = p->data + 3 * (y * 256 + x);
            d[0] = d[1] = d[2] = (uint8_t)x;
            if (y == 0 && x < 10) {
                d[0] = 255;
                d[1] = 220;
                d[2] = 0;
            }
        }
    }
    const char *path = t_tmp("out_marks.six");
    T_EQ(out_sixel_write_path(path, p, 256, &e), ERR_OK);
    /* 101 greys (the most sixel holds) plus the yellow, give or take
     * the greys that the yellow pixels cover */
    int n = tsixel_check(path, 256, 8);
    T_CHECK(n >= 100 && n <= 102);
    pix_free(p);
}

static void
sixel_errors(void)
{
    Err e;
    int w, h;
    static const unsigned char junk[] = "hello";
    T_CHECK(out_sixel_decode_size(junk, 0, &w, &h, &e) != ERR_OK);
    Pix *p = tpix_pattern(4, 4, 1);
    if (!p) {
        return;
    }
    char path[600];
    snprintf(path, sizeof path, "%s/x.six", t_tmp("out_no_such_folder"));
    T_EQ(out_sixel_write_path(path, p, 0, &e), ERR_IO);
    T_CHECK(access(path, F_OK) != 0);
    pix_free(p);
}

void t_out(void);
void
t_out(void)
{
    T_RUN(png_round_trip_grey);
    T_RUN(png_round_trip_rgb);
    T_RUN(png_no_cmdline_no_comment);
    T_RUN(png_write_missing_folder_fails_clean);
    T_RUN(sixel_grey_97x61);
    T_RUN(sixel_rgb_97x61);
    T_RUN(sixel_grey_keeps_101_levels);
    T_RUN(sixel_grey_with_marks_keeps_greys);
    T_RUN(sixel_errors);
}
