#define _POSIX_C_SOURCE 200809L
#include "img2d.h"

#include <ctype.h>
#include <dirent.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <zlib.h>

#include "../core/alloc.h"
#include "../core/bswap.h"
#include "rfile.h"

/* Header bytes read before libpng sees the file: signature + IHDR chunk. */
#define IMG2D_PNG_HEAD 33
/* Ancillary chunks (text, ICC profiles) larger than this are refused by libpng. */
#define IMG2D_PNG_CHUNK_MAX (8u << 20)
#define IMG2D_PGM_BUF 65536

static const unsigned char img2d_png_sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };

/* ---- PNG ------------------------------------------------------------------ */

/* Everything the guarded libpng calls touch lives here, so that a longjmp
 * out of libpng leaves nothing in registers or stack frames to clean up. */
typedef struct Img2dPng {
    RFile f;
    Err *e;
    bool err_done;          /* e already holds the real cause (e.g. truncation) */
    int code;               /* its code, kept also when e is NULL */
    char warn[160];         /* last libpng warning, added to a later error */
    unsigned char head[IMG2D_PNG_HEAD];
    size_t head_pos;        /* bytes of head already handed to libpng */
    png_structp png;
    png_infop info;
    Vol *vol;
    unsigned char *rows;    /* one row, or all rows for interlaced images */
    uint8_t lut[256];       /* palette index -> grey */
    uint32_t w, h;
} Img2dPng;

static void
img2d_png_error(png_structp png, png_const_charp msg)
{
    Img2dPng *c = png_get_error_ptr(png);
    if (!c->err_done) {
        if (c->warn[0]) {
            err_set(c->e, ERR_FORMAT, "%s: broken PNG: %s (after warning: %s)", c->f.path, msg,
                    c->warn);
        } else {
            err_set(c->e, ERR_FORMAT, "%s: broken PNG: %s", c->f.path, msg);
        }
        c->code = ERR_FORMAT;
        c->err_done = true;
    }
    png_longjmp(png, 1);
}

static void
img2d_png_warning(png_structp png, png_const_charp msg)
{
    Img2dPng *c = png_get_error_ptr(png);
    snprintf(c->warn, sizeof c->warn, "%s", msg);
}

static void
img2d_png_read(png_structp png, png_bytep buf, size_t n)
{
    Img2dPng *c = png_get_io_ptr(png);
    size_t done = 0;
    if (c->head_pos < IMG2D_PNG_HEAD) {
        size_t k = IMG2D_PNG_HEAD - c->head_pos;
        k = k < n ? k : n;
        memcpy(buf, c->head + c->head_pos, k);
        c->head_pos += k;
        done = k;
    }
    if (done < n) {
        int rc = rfile_read(&c->f, buf + done, n - done, "PNG data", c->e);
        if (rc) {
            c->code = rc;
            c->err_done = true;
            png_error(png, "truncated");
        }
    }
}

static double
img2d_luma(double r, double g, double b)
{
    return 0.299 * r + 0.587 * g + 0.114 * b;
}

/* One row in libpng's output layout (channels 1..4, 8 or 16 bit host order)
 * into slice row y of the volume. */
static void
img2d_png_row(Img2dPng *c, const unsigned char *row, uint32_t y, int channels, bool palette)
{
    size_t w = c->w;
    if (c->vol->type == VOL_U8) {
        uint8_t *d = (uint8_t *)c->vol->data + (size_t)y * w;
        for (size_t x = 0; x < w; x++) {
            const unsigned char *s = row + x * (size_t)channels;
            if (palette) {
                d[x] = c->lut[s[0]];
            } else if (channels <= 2) {
                d[x] = s[0];
            } else {
                double v = img2d_luma(s[0], s[1], s[2]) + 0.5;
                d[x] = (uint8_t)(v > 255.0 ? 255.0 : v);
            }
        }
    } else {
        uint16_t *d = (uint16_t *)c->vol->data + (size_t)y * w;
        for (size_t x = 0; x < w; x++) {
            uint16_t s[3];
            memcpy(s, row + x * (size_t)channels * 2, (size_t)(channels >= 3 ? 3 : 1) * 2);
            if (channels <= 2) {
                d[x] = s[0];
            } else {
                double v = img2d_luma(s[0], s[1], s[2]) + 0.5;
                d[x] = (uint16_t)(v > 65535.0 ? 65535.0 : v);
            }
        }
    }
}

/* The only function that calls setjmp: every libpng call that can fail
 * runs below it.  Results and allocations are kept in c. */

/* Image editors stamp 72 or 96 dpi (and printers 150, 300) into pHYs as a
 * default; such a value says nothing about the patient, and read as mm it
 * would shrink an abdomen to 9 cm.  Only other values are taken as spacing. */
static bool
img2d_screen_dpi(png_uint_32 ppm)
{
    static const double dpi[] = { 72, 96, 150, 300, 600 };
    for (size_t i = 0; i < sizeof dpi / sizeof dpi[0]; i++) {
        if (fabs(ppm - dpi[i] / 0.0254) < 1.0) {
            return true;
        }
    }
    return false;
}

static int
img2d_png_decode(Img2dPng *c)
{
    if (setjmp(png_jmpbuf(c->png))) {
        return c->code ? c->code : ERR_FORMAT;
    }
    png_set_read_fn(c->png, c, img2d_png_read);
    png_set_user_limits(c->png, VOL_DIM_MAX, VOL_DIM_MAX);
    png_set_chunk_malloc_max(c->png, IMG2D_PNG_CHUNK_MAX);
    png_read_info(c->png, c->info);

    int bit_depth = png_get_bit_depth(c->png, c->info);
    int color = png_get_color_type(c->png, c->info);
    c->w = png_get_image_width(c->png, c->info);
    c->h = png_get_image_height(c->png, c->info);
    bool palette = color == PNG_COLOR_TYPE_PALETTE;
    VolType type = (bit_depth == 16 && !palette) ? VOL_U16 : VOL_U8;

    if (palette) {
        png_colorp pal = NULL;
        int n_pal = 0;
        if (!png_get_PLTE(c->png, c->info, &pal, &n_pal) || n_pal < 1) {
            return err_set(c->e, ERR_FORMAT, "%s: palette PNG without a PLTE chunk", c->f.path);
        }
        bool grey = true;
        for (int i = 0; i < n_pal; i++) {
            grey = grey && pal[i].red == pal[i].green && pal[i].green == pal[i].blue;
        }
        memset(c->lut, 0, sizeof c->lut);
        for (int i = 0; i < n_pal && i < 256; i++) {
            double v = grey ? pal[i].red : img2d_luma(pal[i].red, pal[i].green, pal[i].blue);
            c->lut[i] = (uint8_t)(v + 0.5 > 255.0 ? 255.0 : v + 0.5);
        }
        if (bit_depth < 8) {
            png_set_packing(c->png);    /* one index per byte */
        }
    } else if (bit_depth < 8) {
        png_set_expand_gray_1_2_4_to_8(c->png);
    }
    if (bit_depth == 16 && bswap_host_is_little()) {
        png_set_swap(c->png);
    }
    int passes = png_set_interlace_handling(c->png);
    png_read_update_info(c->png, c->info);
    int channels = png_get_channels(c->png, c->info);
    size_t rowbytes = png_get_rowbytes(c->png, c->info);
    if (channels < 1 || channels > 4 || rowbytes < (size_t)c->w * (size_t)channels) {
        return err_set(c->e, ERR_UNSUPPORTED, "%s: unexpected PNG layout (%d channels)",
                       c->f.path, channels);
    }

    size_t dim[3] = { c->w, c->h, 1 };
    c->vol = vol_new(type, dim, c->f.path, c->e);
    if (!c->vol) {
        return c->e ? (int)c->e->code : ERR_NOMEM;
    }
    /* An interlaced image is assembled over 7 passes, so every row is kept. */
    size_t n_rows = passes > 1 ? c->h : 1;
    c->rows = alloc_array(n_rows, rowbytes, c->f.path, c->e);
    if (!c->rows) {
        return ERR_NOMEM;
    }
    if (passes > 1) {
        memset(c->rows, 0, n_rows * rowbytes);
    }
    for (int pass = 0; pass < passes; pass++) {
        for (uint32_t y = 0; y < c->h; y++) {
            unsigned char *row = c->rows + (passes > 1 ? (size_t)y * rowbytes : 0);
            png_read_row(c->png, row, NULL);
            if (pass == passes - 1) {
                img2d_png_row(c, row, y, channels, palette);
            }
        }
    }

    double sx = 1.0, sy = 1.0;
    png_uint_32 rx = 0, ry = 0;
    int unit = 0;
    if (png_get_pHYs(c->png, c->info, &rx, &ry, &unit) && unit == PNG_RESOLUTION_METER &&
        rx > 0 && ry > 0 && !img2d_screen_dpi(rx) && !img2d_screen_dpi(ry)) {
        sx = 1000.0 / rx;
        sy = 1000.0 / ry;
    }
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = -sx;
    m.m[1][1] = -sy;
    vol_geometry_set(c->vol, &m, VOL_XFORM_NONE);
    snprintf(c->vol->format, sizeof c->vol->format, "PNG");
    return ERR_OK;
}

static uint32_t
img2d_be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int
img2d_png_read_file(Vol **out, const char *path, Err *e)
{
    Img2dPng *c = alloc_zero(1, sizeof *c, "PNG reader", e);
    if (!c) {
        return ERR_NOMEM;
    }
    c->e = e;
    int rc = rfile_open(&c->f, path, e);
    if (rc) {
        alloc_free(c);
        return rc;
    }
    size_t got = 0;
    rc = rfile_read_some(&c->f, c->head, IMG2D_PNG_HEAD, &got, e);
    if (!rc && (got < 8 || png_sig_cmp(c->head, 0, 8) != 0)) {
        rc = err_set(e, ERR_FORMAT, "%s: not a PNG file (bad signature)", path);
    }
    if (!rc && got < IMG2D_PNG_HEAD) {
        rc = err_set(e, ERR_FORMAT, "%s: file ends after %zu bytes, inside the PNG header",
                     path, got);
    }
    if (!rc && memcmp(c->head + 12, "IHDR", 4) != 0) {
        rc = err_set(e, ERR_FORMAT, "%s: PNG does not start with an IHDR chunk", path);
    }
    if (!rc) {
        /* Our own size check first, so a hostile IHDR gets a clear message
         * before libpng allocates anything for it. */
        int64_t d[3] = { img2d_be32(c->head + 16), img2d_be32(c->head + 20), 1 };
        int depth = c->head[24], color = c->head[25];
        VolType t = (depth == 16 && color != PNG_COLOR_TYPE_PALETTE) ? VOL_U16 : VOL_U8;
        rc = vol_dims_check(d, t, path, e);
    }
    if (!rc) {
        c->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, c, img2d_png_error,
                                        img2d_png_warning);
        c->info = c->png ? png_create_info_struct(c->png) : NULL;
        if (!c->info) {
            rc = err_set(e, ERR_NOMEM, "%s: cannot start the PNG decoder", path);
        }
    }
    if (!rc) {
        rc = img2d_png_decode(c);
    }
    if (c->png) {
        png_destroy_read_struct(&c->png, c->info ? &c->info : NULL, NULL);
    }
    rfile_close(&c->f);
    alloc_free(c->rows);
    if (rc) {
        vol_unref(c->vol);
    } else {
        *out = c->vol;
    }
    alloc_free(c);
    return rc;
}

/* ---- PGM ------------------------------------------------------------------ */

typedef struct Img2dBuf {
    RFile f;
    unsigned char buf[IMG2D_PGM_BUF];
    size_t pos, len;
    bool eof;
} Img2dBuf;

/* Next byte, or -1 at end of file (or error, then e is set and *rc too). */
static int
img2d_getc(Img2dBuf *b, int *rc, Err *e)
{
    if (b->pos == b->len) {
        if (b->eof) {
            return -1;
        }
        size_t got = 0;
        *rc = rfile_read_some(&b->f, b->buf, sizeof b->buf, &got, e);
        b->pos = 0;
        b->len = got;
        if (*rc || got == 0) {
            b->eof = true;
            return -1;
        }
    }
    return b->buf[b->pos++];
}

/* Skips white space and # comments, then reads an unsigned decimal number
 * (at most 9 digits).  `what` names the field for the message. */
static int
img2d_pgm_uint(Img2dBuf *b, const char *what, long *out, Err *e)
{
    int rc = ERR_OK;
    int ch = img2d_getc(b, &rc, e);
    for (;;) {
        if (ch == '#') {
            while (ch != '\n' && ch != '\r' && ch != -1) {
                ch = img2d_getc(b, &rc, e);
            }
        } else if (ch != -1 && isspace(ch)) {
            ch = img2d_getc(b, &rc, e);
        } else {
            break;
        }
    }
    if (rc) {
        return rc;
    }
    if (ch == -1) {
        return err_set(e, ERR_FORMAT, "%s: file ends before the %s", b->f.path, what);
    }
    if (!isdigit(ch)) {
        return err_set(e, ERR_FORMAT, "%s: %s is not a number (found '%c')", b->f.path, what,
                       isprint(ch) ? ch : '?');
    }
    long v = 0;
    int digits = 0;
    while (ch != -1 && isdigit(ch)) {
        if (++digits > 9) {
            return err_set(e, ERR_RANGE, "%s: %s has too many digits", b->f.path, what);
        }
        v = v * 10 + (ch - '0');
        ch = img2d_getc(b, &rc, e);
    }
    if (rc) {
        return rc;
    }
    if (ch != -1 && !isspace(ch) && ch != '#') {
        return err_set(e, ERR_FORMAT, "%s: %s is followed by '%c', not white space", b->f.path,
                       what, isprint(ch) ? ch : '?');
    }
    if (ch == '#') {
        b->pos--;  /* let the next field skip the comment */
    }
    *out = v;
    return ERR_OK;
}

static int
img2d_pgm_body(Img2dBuf *b, Vol *v, bool ascii, long maxval, Err *e)
{
    size_t n = vol_count(v);
    if (ascii) {
        for (size_t i = 0; i < n; i++) {
            long s;
            int rc = img2d_pgm_uint(b, "sample", &s, e);
            if (rc == ERR_FORMAT && b->eof) {
                return err_set(e, ERR_FORMAT, "%s: pixel data ends after %zu of %zu samples",
                               b->f.path, i, n);
            }
            if (rc) {
                return rc;
            }
            if (s > maxval) {
                return err_set(e, ERR_FORMAT, "%s: sample %zu is %ld, above maxval %ld",
                               b->f.path, i + 1, s, maxval);
            }
            if (v->type == VOL_U8) {
                ((uint8_t *)v->data)[i] = (uint8_t)s;
            } else {
                ((uint16_t *)v->data)[i] = (uint16_t)s;
            }
        }
        return ERR_OK;
    }
    size_t bytes = vol_bytes(v);
    size_t k = b->len - b->pos;
    k = k < bytes ? k : bytes;
    memcpy(v->data, b->buf + b->pos, k);
    b->pos += k;
    if (k < bytes) {
        size_t got = 0;
        int rc = rfile_read_some(&b->f, (unsigned char *)v->data + k, bytes - k, &got, e);
        if (rc) {
            return rc;
        }
        if (k + got < bytes) {
            return err_set(e, ERR_FORMAT, "%s: pixel data ends after %zu of %zu bytes",
                           b->f.path, k + got, bytes);
        }
    }
    if (v->type == VOL_U16 && bswap_host_is_little()) {
        bswap_array(v->data, n, 2);
    }
    return ERR_OK;
}

static int
img2d_pgm_read_file(Vol **out, const char *path, Err *e)
{
    Img2dBuf *b = alloc_zero(1, sizeof *b, "PGM reader", e);
    if (!b) {
        return ERR_NOMEM;
    }
    int rc = rfile_open(&b->f, path, e);
    if (rc) {
        alloc_free(b);
        return rc;
    }
    int c0 = img2d_getc(b, &rc, e), c1 = img2d_getc(b, &rc, e);
    long w = 0, h = 0, maxval = 0;
    Vol *v = NULL;
    if (!rc && (c0 != 'P' || (c1 != '5' && c1 != '2'))) {
        rc = err_set(e, ERR_FORMAT, "%s: not a PGM file (needs P5 or P2)", path);
    }
    if (!rc) {
        rc = img2d_pgm_uint(b, "width", &w, e);
    }
    if (!rc) {
        rc = img2d_pgm_uint(b, "height", &h, e);
    }
    if (!rc) {
        rc = img2d_pgm_uint(b, "maxval", &maxval, e);
    }
    if (!rc && (maxval < 1 || maxval > 65535)) {
        rc = err_set(e, ERR_FORMAT, "%s: maxval is %ld; it must be 1..65535", path, maxval);
    }
    if (!rc) {
        /* img2d_pgm_uint consumed the single white-space byte after maxval */
        VolType t = maxval < 256 ? VOL_U8 : VOL_U16;
        int64_t d[3] = { w, h, 1 };
        size_t dim[3] = { (size_t)w, (size_t)h, 1 };
        rc = vol_dims_check(d, t, path, e);
        if (!rc) {
            v = vol_new(t, dim, path, e);
            rc = v ? ERR_OK : ERR_NOMEM;
        }
    }
    if (!rc) {
        rc = img2d_pgm_body(b, v, c1 == '2', maxval, e);
    }
    rfile_close(&b->f);
    alloc_free(b);
    if (rc) {
        vol_unref(v);
        return rc;
    }
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = -1.0;
    m.m[1][1] = -1.0;
    vol_geometry_set(v, &m, VOL_XFORM_NONE);
    snprintf(v->format, sizeof v->format, "PGM");
    *out = v;
    return ERR_OK;
}

/* ---- public --------------------------------------------------------------- */

/* 0 = neither, 1 = PNG, 2 = PGM. */
static int
img2d_kind(const char *path)
{
    RFile f;
    unsigned char m[8];
    size_t got = 0;
    if (rfile_open(&f, path, NULL)) {
        return 0;
    }
    int rc = rfile_read_some(&f, m, sizeof m, &got, NULL);
    rfile_close(&f);
    if (rc) {
        return 0;
    }
    if (got >= 8 && memcmp(m, img2d_png_sig, 8) == 0) {
        return 1;
    }
    if (got >= 3 && m[0] == 'P' && (m[1] == '5' || m[1] == '2') && isspace(m[2])) {
        return 2;
    }
    return 0;
}

bool
img2d_probe(const char *path)
{
    return img2d_kind(path) != 0;
}

int
img2d_read(Vol **out, const char *path, Err *e)
{
    *out = NULL;
    int kind = img2d_kind(path);
    if (kind == 1 || (kind == 0 && rfile_has_suffix(path, ".png"))) {
        return img2d_png_read_file(out, path, e);
    }
    if (kind == 2 || rfile_has_suffix(path, ".pgm")) {
        return img2d_pgm_read_file(out, path, e);
    }
    if (!rfile_is_file(path)) {
        RFile f;
        int rc = rfile_open(&f, path, e);   /* for the open error message */
        if (!rc) {
            rfile_close(&f);
        }
        return rc ? rc : err_set(e, ERR_IO, "%s: not a regular file", path);
    }
    return err_set(e, ERR_FORMAT, "%s: neither a PNG nor a PGM file", path);
}

int
img2d_natural_cmp(const char *a, const char *b)
{
    const unsigned char *p = (const unsigned char *)a, *q = (const unsigned char *)b;
    while (*p && *q) {
        if (isdigit(*p) && isdigit(*q)) {
            while (*p == '0') {
                p++;
            }
            while (*q == '0') {
                q++;
            }
            size_t np = 0, nq = 0;
            while (isdigit(p[np])) {
                np++;
            }
            while (isdigit(q[nq])) {
                nq++;
            }
            if (np != nq) {
                return np < nq ? -1 : 1;
            }
            int c = memcmp(p, q, np);
            if (c) {
                return c < 0 ? -1 : 1;
            }
            p += np;
            q += nq;
            continue;
        }
        int cp = tolower(*p), cq = tolower(*q);
        if (cp != cq) {
            return cp < cq ? -1 : 1;
        }
        p++;
        q++;
    }
    if (*p || *q) {
        return *p ? 1 : -1;
    }
    /* Equal up to case and leading zeros: fall back to bytes for a total order. */
    int c = strcmp(a, b);
    return c < 0 ? -1 : c > 0;
}

static int
img2d_qsort_cmp(const void *x, const void *y)
{
    return img2d_natural_cmp(*(const char *const *)x, *(const char *const *)y);
}

typedef struct Img2dList {
    char **names;
    int n, cap;
} Img2dList;

static void
img2d_list_free(Img2dList *l)
{
    for (int i = 0; i < l->n; i++) {
        alloc_free(l->names[i]);
    }
    alloc_free(l->names);
    memset(l, 0, sizeof *l);
}

static int
img2d_list_add(Img2dList *l, const char *dir, const char *name, Err *e)
{
    if (l->n == l->cap) {
        if (l->cap >= VOL_DIM_MAX) {
            return err_set(e, ERR_RANGE, "%s: more than %d slices", dir ? dir : "stack",
                           VOL_DIM_MAX);
        }
        int ncap = l->cap ? l->cap * 2 : 16;
        char **nn = alloc_array((size_t)ncap, sizeof *nn, "file list", e);
        if (!nn) {
            return ERR_NOMEM;
        }
        if (l->n) {
            memcpy(nn, l->names, (size_t)l->n * sizeof *nn);
        }
        alloc_free(l->names);
        l->names = nn;
        l->cap = ncap;
    }
    size_t len = (dir ? strlen(dir) + 1 : 0) + strlen(name) + 1;
    char *s = alloc_array(len, 1, "file name", e);
    if (!s) {
        return ERR_NOMEM;
    }
    if (dir) {
        snprintf(s, len, "%s/%s", dir, name);
    } else {
        snprintf(s, len, "%s", name);
    }
    l->names[l->n++] = s;
    return ERR_OK;
}

static int
img2d_list_dir(Img2dList *l, const char *dir, Err *e)
{
    DIR *d = opendir(dir);
    if (!d) {
        return err_set(e, ERR_IO, "%s: cannot open folder", dir);
    }
    int rc = ERR_OK;
    struct dirent *de;
    while (!rc && (de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.') {
            continue;
        }
        if (rfile_has_suffix(de->d_name, ".png") || rfile_has_suffix(de->d_name, ".pgm")) {
            rc = img2d_list_add(l, dir, de->d_name, e);
        }
    }
    closedir(d);
    if (!rc && l->n == 0) {
        rc = err_set(e, ERR_FORMAT, "%s: folder holds no .png or .pgm files", dir);
    }
    return rc;
}

int
img2d_stack_read(Vol **out, const char *const *paths, int n, double slice_mm, Err *e)
{
    *out = NULL;
    if (n < 1) {
        return err_set(e, ERR_USAGE, "image stack: no files given");
    }
    Img2dList l = { 0 };
    int rc = ERR_OK;
    if (n == 1 && rfile_is_dir(paths[0])) {
        rc = img2d_list_dir(&l, paths[0], e);
    } else {
        for (int i = 0; i < n && !rc; i++) {
            rc = img2d_list_add(&l, NULL, paths[i], e);
        }
    }
    if (rc) {
        img2d_list_free(&l);
        return rc;
    }
    qsort(l.names, (size_t)l.n, sizeof *l.names, img2d_qsort_cmp);
    if (!(slice_mm > 0.0)) {
        slice_mm = 1.0;
    }

    Vol *v = NULL, *first = NULL;
    rc = img2d_read(&first, l.names[0], e);
    if (!rc) {
        int64_t d[3] = { (int64_t)first->dim[0], (int64_t)first->dim[1], l.n };
        size_t dim[3] = { first->dim[0], first->dim[1], (size_t)l.n };
        rc = vol_dims_check(d, first->type, l.names[0], e);
        if (!rc) {
            v = vol_new(first->type, dim, l.names[0], e);
            rc = v ? ERR_OK : ERR_NOMEM;
        }
    }
    size_t slice = first ? vol_bytes(first) : 0;
    if (!rc) {
        memcpy(v->data, first->data, slice);
    }
    for (int i = 1; i < l.n && !rc; i++) {
        Vol *s = NULL;
        rc = img2d_read(&s, l.names[i], e);
        if (rc) {
            break;
        }
        if (s->dim[0] != first->dim[0] || s->dim[1] != first->dim[1] || s->type != first->type) {
            rc = err_set(e, ERR_FORMAT, "%s: slice is %zux%zu %s, but %s is %zux%zu %s; "
                         "every file of a stack must match", l.names[i], s->dim[0], s->dim[1],
                         vol_type_name(s->type), l.names[0], first->dim[0], first->dim[1],
                         vol_type_name(first->type));
        } else {
            memcpy((unsigned char *)v->data + (size_t)i * slice, s->data, slice);
        }
        vol_unref(s);
    }
    if (!rc) {
        Mat4 m = first->ijk_to_ras;
        m.m[2][2] = slice_mm;   /* +k toward Superior */
        vol_geometry_set(v, &m, VOL_XFORM_NONE);
        snprintf(v->format, sizeof v->format, "%.40s stack (%d files)", first->format, l.n);
        *out = v;
    } else {
        vol_unref(v);
    }
    vol_unref(first);
    img2d_list_free(&l);
    return rc;
}
