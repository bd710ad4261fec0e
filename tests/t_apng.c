/* Tests of the APNG writer: the file is taken apart with a parser of our own
 * (chunk order, sequence numbers, CRCs, inflated and unfiltered pixels) and
 * read by libpng as a plain PNG (frame 1). */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "core/alloc.h"
#include "core/pix.h"
#include "io/rfile.h"
#include "show/out_apng.h"
#include "show/out_png.h"
#include "t.h"

#define TA_MAXF 8

/* What the parser found. */
typedef struct TApng {
    bool sig_ok, crc_ok, order_ok, seq_ok;
    uint32_t w, h, num_frames, num_plays;
    int color_type, n_fctl, n_text, n_idat, n_fdat;
    uint32_t fc_w[TA_MAXF], fc_h[TA_MAXF], fc_x[TA_MAXF], fc_y[TA_MAXF];
    int fc_dnum[TA_MAXF], fc_dden[TA_MAXF], fc_disp[TA_MAXF], fc_blend[TA_MAXF];
    uint8_t *z[TA_MAXF];     /* each frame's concatenated zlib stream */
    size_t zn[TA_MAXF];
    char order[256];         /* chunk types in order, one letter each (see below) */
    char software[64], comment[256];
} TApng;

static uint32_t
ta_be32(const uint8_t *b)
{
    return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

static void
ta_append(TApng *t, int f, const uint8_t *d, size_t n)
{
    if (f < 0 || f >= TA_MAXF) {
        return;
    }
    uint8_t *z = realloc(t->z[f], t->zn[f] + n);
    if (z) {
        memcpy(z + t->zn[f], d, n);
        t->z[f] = z;
        t->zn[f] += n;
    }
}

/* order letters: H IHDR, A acTL, T tEXt, F fcTL, I IDAT, D fdAT, E IEND, ? other */
static bool
ta_parse(TApng *t, const char *path)
{
    memset(t, 0, sizeof *t);
    size_t n = 0;
    char *raw = NULL;
    Err e;
    err_clear(&e);
    if (rfile_slurp(path, (size_t)1 << 28, &raw, &n, &e)) {
        return false;
    }
    const uint8_t *b = (const uint8_t *)raw;
    static const uint8_t sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    t->sig_ok = n >= 8 && memcmp(b, sig, 8) == 0;
    t->crc_ok = t->seq_ok = true;
    long next_seq = 0;
    int frame = -1, no = 0;
    size_t pos = 8;
    while (pos + 12 <= n && no < (int)sizeof t->order - 1) {
        uint32_t len = ta_be32(b + pos);
        if (pos + 12 + len > n) {
            break;
        }
        const uint8_t *type = b + pos + 4, *d = b + pos + 8;
        uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), type, len + 4);
        t->crc_ok = t->crc_ok && crc == ta_be32(d + len);
        char c = '?';
        if (!memcmp(type, "IHDR", 4) && len == 13) {
            c = 'H';
            t->w = ta_be32(d);
            t->h = ta_be32(d + 4);
            t->color_type = d[9];
        } else if (!memcmp(type, "acTL", 4) && len == 8) {
            c = 'A';
            t->num_frames = ta_be32(d);
            t->num_plays = ta_be32(d + 4);
        } else if (!memcmp(type, "tEXt", 4)) {
            c = 'T';
            t->n_text++;
            size_t kl = strnlen((const char *)d, len);
            char *dst = !strcmp((const char *)d, "Software") ? t->software
                      : !strcmp((const char *)d, "Comment") ? t->comment : NULL;
            size_t cap = dst == t->software ? sizeof t->software : sizeof t->comment;
            if (dst && kl < len) {
                size_t vl = len - kl - 1 < cap - 1 ? len - kl - 1 : cap - 1;
                memcpy(dst, d + kl + 1, vl);
                dst[vl] = '\0';
            }
        } else if (!memcmp(type, "fcTL", 4) && len == 26) {
            c = 'F';
            t->seq_ok = t->seq_ok && ta_be32(d) == (uint32_t)next_seq;
            next_seq++;
            frame++;
            if (frame < TA_MAXF) {
                t->fc_w[frame] = ta_be32(d + 4);
                t->fc_h[frame] = ta_be32(d + 8);
                t->fc_x[frame] = ta_be32(d + 12);
                t->fc_y[frame] = ta_be32(d + 16);
                t->fc_dnum[frame] = d[20] << 8 | d[21];
                t->fc_dden[frame] = d[22] << 8 | d[23];
                t->fc_disp[frame] = d[24];
                t->fc_blend[frame] = d[25];
            }
            t->n_fctl++;
        } else if (!memcmp(type, "IDAT", 4)) {
            c = 'I';
            t->n_idat++;
            ta_append(t, frame, d, len);
        } else if (!memcmp(type, "fdAT", 4) && len >= 4) {
            c = 'D';
            t->n_fdat++;
            t->seq_ok = t->seq_ok && ta_be32(d) == (uint32_t)next_seq;
            next_seq++;
            ta_append(t, frame, d + 4, len - 4);
        } else if (!memcmp(type, "IEND", 4)) {
            c = 'E';
        }
        /* runs of IDAT/fdAT are kept as one letter */
        if (!(no > 0 && (c == 'I' || c == 'D') && t->order[no - 1] == c)) {
            t->order[no++] = c;
        }
        pos += 12 + len;
    }
    t->order[no] = '\0';
    t->order_ok = pos == n;   /* no trailing bytes, no cut chunk */
    alloc_free(raw);
    return true;
}

static void
ta_free(TApng *t)
{
    for (int i = 0; i < TA_MAXF; i++) {
        free(t->z[i]);
    }
}

static int
ta_paeth(int a, int b, int c)
{
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

/* Inflates and unfilters one frame into out (w*h*nc); false on any error. */
static bool
ta_frame_pixels(const TApng *t, int f, int nc, uint8_t *out)
{
    size_t stride = (size_t)t->w * (size_t)nc, raw_n = (stride + 1) * t->h;
    uint8_t *raw = malloc(raw_n + 1);
    uLongf got = (uLongf)raw_n + 1;
    bool ok = raw && uncompress(raw, &got, t->z[f], (uLong)t->zn[f]) == Z_OK && got == raw_n;
    for (uint32_t y = 0; ok && y < t->h; y++) {
        const uint8_t *r = raw + y * (stride + 1);
        uint8_t *o = out + y * stride, *up = y ? o - stride : NULL;
        ok = r[0] <= 4;
        for (size_t i = 0; ok && i < stride; i++) {
            int a = i >= (size_t)nc ? o[i - (size_t)nc] : 0, b = up ? up[i] : 0;
            int c = (up && i >= (size_t)nc) ? up[i - (size_t)nc] : 0;
            int p = r[0] == 1 ? a : r[0] == 2 ? b : r[0] == 3 ? (a + b) / 2
                  : r[0] == 4 ? ta_paeth(a, b, c) : 0;
            o[i] = (uint8_t)(r[i + 1] + p);
        }
    }
    free(raw);
    return ok;
}

/* Frame k of a test animation: different content per frame, with edges
 * and gradients so every filter type has something to do. */
static Pix *
ta_frame(int w, int h, int nc, int k)
{
    Err e;
    Pix *p = pix_new(w, h, nc, &e);
    T_CHECK(p != NULL);
    for (int y = 0; p && y < h; y++) {
        for (int x = 0; x < w; x++) {
            for (int c = 0; c < nc; c++) {
                int v = (x * (7 + k) + y * 3 + c * 70 + k * 40) ^ ((x / 4 + y / 3 + k) & 1) * 90;
                p->data[((size_t)y * (size_t)w + (size_t)x) * (size_t)nc + (size_t)c] =
                    (uint8_t)v;
            }
        }
    }
    return p;
}

static void
apng_three_frames(int nc)
{
    const int w = 29, h = 17, nf = 3;
    Pix *f[3];
    for (int k = 0; k < nf; k++) {
        f[k] = ta_frame(w, h, nc, k);
        if (!f[k]) {
            return;
        }
    }
    const char *path = t_tmp(nc == 1 ? "a_grey.apng" : "a_rgb.apng");
    const char *cmd = "anamica rehearse scan.nii --entry 0,80,30 -o a.apng";
    Err e;
    OutApng *a = NULL;
    T_EQ(out_apng_open(&a, path, w, h, nc, nf, 250, cmd, &e), ERR_OK);
    for (int k = 0; a && k < nf; k++) {
        T_EQ(out_apng_add(a, f[k], &e), ERR_OK);
    }
    if (a) {
        T_EQ(out_apng_close(a, &e), ERR_OK);
    }
    TApng t;
    T_CHECK(ta_parse(&t, path));
    T_CHECK(t.sig_ok);
    T_CHECK(t.crc_ok);
    T_CHECK(t.order_ok);
    T_CHECK(t.seq_ok);
    T_STREQ(t.order, "HATTFIFDFDE");
    T_EQ(t.w, w);
    T_EQ(t.h, h);
    T_EQ(t.color_type, nc == 1 ? 0 : 2);
    T_EQ(t.num_frames, 3);
    T_EQ(t.num_plays, 0);
    T_EQ(t.n_fctl, 3);
    T_STREQ(t.software, "anamica");
    T_STREQ(t.comment, cmd);
    uint8_t *px = malloc((size_t)w * h * (size_t)nc);
    for (int k = 0; px && k < nf; k++) {
        T_EQ(t.fc_w[k], w);
        T_EQ(t.fc_h[k], h);
        T_EQ(t.fc_x[k] + t.fc_y[k], 0);
        T_NEAR((double)t.fc_dnum[k] / t.fc_dden[k], 0.25, 1e-12);
        T_EQ(t.fc_disp[k] + t.fc_blend[k], 0);
        memset(px, 0xAB, (size_t)w * h * (size_t)nc);
        T_CHECK(ta_frame_pixels(&t, k, nc, px));
        T_EQ(memcmp(px, f[k]->data, (size_t)w * h * (size_t)nc), 0);
    }
    free(px);
    ta_free(&t);

    /* backward compatible: libpng sees a plain PNG showing frame 1 */
    Pix *q = NULL;
    T_EQ(out_png_read_pix(&q, path, &e), ERR_OK);
    if (q) {
        T_EQ(q->w, w);
        T_EQ(q->h, h);
        T_EQ(q->nc, nc);
        T_EQ(memcmp(q->data, f[0]->data, (size_t)w * h * (size_t)nc), 0);
        pix_free(q);
    }
    char buf[128];
    T_EQ(out_png_text_get(path, "Software", buf, sizeof buf, &e), ERR_OK);
    T_STREQ(buf, "anamica");
    for (int k = 0; k < nf; k++) {
        pix_free(f[k]);
    }
}

static void
apng_grey(void)
{
    apng_three_frames(1);
}

static void
apng_rgb(void)
{
    apng_three_frames(3);
}

/* A grey frame into an RGB writer is expanded; one call writes it all. */
static void
apng_write_mixed(void)
{
    Pix *g = ta_frame(8, 6, 1, 0), *c = ta_frame(8, 6, 3, 1);
    if (!g || !c) {
        return;
    }
    const char *path = t_tmp("mixed.apng");
    const Pix *fr[2] = { g, c };
    Err e;
    T_EQ(out_apng_write(path, fr, 2, 1000, NULL, &e), ERR_OK);
    TApng t;
    T_CHECK(ta_parse(&t, path));
    T_STREQ(t.order, "HATFIFDE");    /* no Comment without a command line */
    T_EQ(t.color_type, 2);
    T_EQ(t.fc_dnum[1], 1000);
    T_EQ(t.fc_dden[1], 1000);
    uint8_t px[8 * 6 * 3];
    T_CHECK(ta_frame_pixels(&t, 0, 3, px));
    T_EQ(px[3 * 13 + 0], g->data[13]);
    T_EQ(px[3 * 13 + 2], g->data[13]);
    T_CHECK(ta_frame_pixels(&t, 1, 3, px));
    T_EQ(memcmp(px, c->data, sizeof px), 0);
    ta_free(&t);
    pix_free(g);
    pix_free(c);
}

/* Files in the temporary folder whose name starts with prefix. */
static int
ta_count_files(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *de;
    while (d && (de = readdir(d))) {
        n += strncmp(de->d_name, prefix, strlen(prefix)) == 0;
    }
    if (d) {
        closedir(d);
    }
    return n;
}

static void
apng_errors(void)
{
    Pix *a0 = ta_frame(12, 12, 3, 0), *b = ta_frame(10, 12, 3, 1), *g = ta_frame(12, 12, 1, 2);
    if (!a0 || !b || !g) {
        return;
    }
    const char *path = t_tmp("bad_size.apng");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    *strrchr(dir, '/') = '\0';
    Err e;
    OutApng *a = NULL;
    T_EQ(out_apng_open(&a, path, 12, 12, 3, 2, 500, NULL, &e), ERR_OK);
    if (a) {
        T_EQ(out_apng_add(a, a0, &e), ERR_OK);
        T_EQ(out_apng_add(a, b, &e), ERR_RANGE);
        T_CONTAINS(e.msg, "frame 2 is 10x12");
        T_CONTAINS(e.msg, "12x12");
        T_EQ(out_apng_close(a, &e), ERR_RANGE);   /* refuses to commit */
    }
    struct stat st;
    T_CHECK(stat(path, &st) != 0);
    T_EQ(ta_count_files(dir, "bad_size.apng"), 0);   /* no temporary file either */

    /* the one-call form: mismatch, nothing written */
    const char *p2 = t_tmp("bad_size2.apng");
    const Pix *fr[2] = { a0, b };
    T_EQ(out_apng_write(p2, fr, 2, 500, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "frame 2 is 10x12");
    T_CHECK(stat(p2, &st) != 0);
    T_EQ(ta_count_files(dir, "bad_size2.apng"), 0);

    /* too few frames; an RGB frame into a grey writer; bad arguments */
    const char *p3 = t_tmp("short.apng");
    T_EQ(out_apng_open(&a, p3, 12, 12, 3, 3, 500, NULL, &e), ERR_OK);
    if (a) {
        T_EQ(out_apng_add(a, a0, &e), ERR_OK);
        T_EQ(out_apng_close(a, &e), ERR_RANGE);
        T_CONTAINS(e.msg, "1 of 3 frames");
    }
    T_CHECK(stat(p3, &st) != 0);
    const char *p4 = t_tmp("grey.apng");
    T_EQ(out_apng_open(&a, p4, 12, 12, 1, 1, 500, NULL, &e), ERR_OK);
    if (a) {
        T_EQ(out_apng_add(a, a0, &e), ERR_RANGE);
        T_CONTAINS(e.msg, "3 channels");
        out_apng_abort(a);
    }
    T_CHECK(stat(p4, &st) != 0);
    T_EQ(ta_count_files(dir, "grey.apng"), 0);
    T_EQ(out_apng_open(&a, p4, 12, 12, 2, 1, 500, NULL, &e), ERR_RANGE);
    T_CHECK(a == NULL);
    T_EQ(out_apng_open(&a, p4, 12, 12, 3, 0, 500, NULL, &e), ERR_RANGE);
    T_EQ(out_apng_open(&a, p4, 12, 12, 3, 1, 70000, NULL, &e), ERR_RANGE);
    T_EQ(out_apng_open(&a, "/nonexistent-dir/x.apng", 12, 12, 3, 1, 500, NULL, &e), ERR_IO);
    pix_free(a0);
    pix_free(b);
    pix_free(g);
}

/* A frame larger than one deflate buffer spans several fdAT chunks, each
 * with its own sequence number. */
static void
apng_big_frames(void)
{
    const int w = 700, h = 500;
    Pix *f[2];
    Err e;
    for (int k = 0; k < 2; k++) {
        f[k] = pix_new(w, h, 3, &e);
        if (!f[k]) {
            T_CHECK(false);
            return;
        }
        uint32_t s = 12345u + (uint32_t)k;
        for (size_t i = 0; i < (size_t)w * h * 3; i++) {
            s = s * 1103515245u + 12345u;   /* noise: barely compressible */
            f[k]->data[i] = (uint8_t)(s >> 24);
        }
    }
    const char *path = t_tmp("big.apng");
    const Pix *fr[2] = { f[0], f[1] };
    T_EQ(out_apng_write(path, fr, 2, 40, NULL, &e), ERR_OK);
    TApng t;
    T_CHECK(ta_parse(&t, path));
    T_CHECK(t.crc_ok);
    T_CHECK(t.seq_ok);
    T_STREQ(t.order, "HATFIFDE");
    T_CHECK(t.zn[1] > (256u << 10));   /* so each frame needed several chunks */
    T_CHECK(t.n_idat >= 2);
    T_CHECK(t.n_fdat >= 2);
    uint8_t *px = malloc((size_t)w * h * 3);
    for (int k = 0; px && k < 2; k++) {
        T_CHECK(ta_frame_pixels(&t, k, 3, px));
        T_EQ(memcmp(px, f[k]->data, (size_t)w * h * 3), 0);
    }
    free(px);
    ta_free(&t);
    pix_free(f[0]);
    pix_free(f[1]);
}

void t_apng(void);
void
t_apng(void)
{
    T_RUN(apng_grey);
    T_RUN(apng_rgb);
    T_RUN(apng_write_mixed);
    T_RUN(apng_errors);
    T_RUN(apng_big_frames);
}
