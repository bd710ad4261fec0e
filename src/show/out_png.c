#include "out_png.h"

#include <png.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "../core/alloc.h"
#include "../io/afile.h"
#include "../io/rfile.h"

#define OUT_PNG_CHUNK_MAX (8u << 20)

/* State of one libpng run.  Everything a longjmp could strand (buffers,
 * files, the result) is kept here, and freed by the caller of the guard. */
typedef struct OutPng {
    png_structp png;
    png_infop info, end;
    Err *e;
    const char *path;
    int code;
    bool err_done;          /* e already holds the real cause */
    char warn[160];
    /* writing */
    AFile af;
    const Pix *src;
    const char *cmdline;
    /* reading */
    RFile f;
    Pix *dst;
    unsigned char *row;
    const char *key;
    char *buf;
    size_t len;
} OutPng;

static void
out_png_error(png_structp png, png_const_charp msg)
{
    OutPng *c = png_get_error_ptr(png);
    if (!c->err_done) {
        if (c->warn[0]) {
            err_set(c->e, ERR_FORMAT, "%s: PNG error: %s (after warning: %s)", c->path, msg,
                    c->warn);
        } else {
            err_set(c->e, ERR_FORMAT, "%s: PNG error: %s", c->path, msg);
        }
        c->code = ERR_FORMAT;
        c->err_done = true;
    }
    png_longjmp(png, 1);
}

static void
out_png_warning(png_structp png, png_const_charp msg)
{
    OutPng *c = png_get_error_ptr(png);
    snprintf(c->warn, sizeof c->warn, "%s", msg);
}

static void
out_png_write_cb(png_structp png, png_bytep data, size_t n)
{
    OutPng *c = png_get_io_ptr(png);
    int rc = afile_write(&c->af, data, n, c->e);
    if (rc) {
        c->code = rc;
        c->err_done = true;
        png_error(png, "write failed");
    }
}

static void
out_png_flush_cb(png_structp png)
{
    (void)png;   /* afile_commit flushes and syncs */
}

static void
out_png_read_cb(png_structp png, png_bytep data, size_t n)
{
    OutPng *c = png_get_io_ptr(png);
    int rc = rfile_read(&c->f, data, n, "PNG data", c->e);
    if (rc) {
        c->code = rc;
        c->err_done = true;
        png_error(png, "truncated");
    }
}

/* The only setjmp in this file: runs body with libpng errors caught. */
static int
out_png_guard(OutPng *c, int (*body)(OutPng *))
{
    if (setjmp(png_jmpbuf(c->png))) {
        return c->code ? c->code : ERR_FORMAT;
    }
    return body(c);
}

static int
out_png_write_body(OutPng *c)
{
    const Pix *p = c->src;
    png_set_write_fn(c->png, c, out_png_write_cb, out_png_flush_cb);
    png_set_IHDR(c->png, c->info, (png_uint_32)p->w, (png_uint_32)p->h, 8,
                 p->nc == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_text text[2];
    memset(text, 0, sizeof text);
    text[0].compression = PNG_TEXT_COMPRESSION_NONE;
    text[0].key = (png_charp)"Software";
    text[0].text = (png_charp)"anamica";
    text[1].compression = PNG_TEXT_COMPRESSION_NONE;
    text[1].key = (png_charp)"Comment";
    text[1].text = (png_charp)(c->cmdline ? c->cmdline : "");
    png_set_text(c->png, c->info, text, c->cmdline ? 2 : 1);
    png_write_info(c->png, c->info);
    size_t stride = (size_t)p->w * (size_t)p->nc;
    for (int y = 0; y < p->h; y++) {
        png_write_row(c->png, p->data + (size_t)y * stride);
    }
    png_write_end(c->png, NULL);
    return ERR_OK;
}

int
out_png_write(const char *path, const Pix *p, const char *cmdline, Err *e)
{
    if (!p || p->w < 1 || p->h < 1 || (p->nc != 1 && p->nc != 3)) {
        return err_set(e, ERR_RANGE, "%s: cannot write an empty or %d-channel raster as PNG",
                       path, p ? p->nc : 0);
    }
    OutPng *c = alloc_zero(1, sizeof *c, "PNG writer", e);
    if (!c) {
        return ERR_NOMEM;
    }
    c->e = e;
    c->path = path;
    c->src = p;
    c->cmdline = cmdline;
    int rc = afile_open(&c->af, path, false, e);
    if (!rc) {
        c->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, c, out_png_error,
                                         out_png_warning);
        c->info = c->png ? png_create_info_struct(c->png) : NULL;
        if (!c->info) {
            rc = err_set(e, ERR_NOMEM, "%s: cannot start the PNG encoder", path);
        }
    }
    if (!rc) {
        rc = out_png_guard(c, out_png_write_body);
    }
    if (c->png) {
        png_destroy_write_struct(&c->png, c->info ? &c->info : NULL);
    }
    if (!rc) {
        rc = afile_commit(&c->af, e);
    } else {
        afile_abort(&c->af);
    }
    alloc_free(c);
    return rc;
}

/* Opens path for reading and sets up the decoder (not under the guard:
 * nothing here calls png_error). */
static int
out_png_open_read(OutPng *c, const char *path, Err *e)
{
    c->e = e;
    c->path = path;
    int rc = rfile_open(&c->f, path, e);
    if (rc) {
        return rc;
    }
    unsigned char sig[8];
    size_t got = 0;
    rc = rfile_read_some(&c->f, sig, sizeof sig, &got, e);
    if (rc) {
        return rc;
    }
    if (got < 8 || png_sig_cmp(sig, 0, 8) != 0) {
        return err_set(e, ERR_FORMAT, "%s: not a PNG file (bad signature)", path);
    }
    c->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, c, out_png_error, out_png_warning);
    c->info = c->png ? png_create_info_struct(c->png) : NULL;
    c->end = c->info ? png_create_info_struct(c->png) : NULL;
    if (!c->end) {
        return err_set(e, ERR_NOMEM, "%s: cannot start the PNG decoder", path);
    }
    png_set_read_fn(c->png, c, out_png_read_cb);
    png_set_sig_bytes(c->png, 8);
    png_set_user_limits(c->png, IMG_DIM_MAX, IMG_DIM_MAX);
    png_set_chunk_malloc_max(c->png, OUT_PNG_CHUNK_MAX);
    return ERR_OK;
}

static void
out_png_close_read(OutPng *c)
{
    if (c->png) {
        png_destroy_read_struct(&c->png, c->info ? &c->info : NULL, c->end ? &c->end : NULL);
    }
    rfile_close(&c->f);
    alloc_free(c->row);
    c->row = NULL;
}

static int
out_png_read_body(OutPng *c)
{
    png_read_info(c->png, c->info);
    png_set_expand(c->png);
    png_set_strip_16(c->png);
    png_set_strip_alpha(c->png);
    int passes = png_set_interlace_handling(c->png);
    png_read_update_info(c->png, c->info);
    int nc = png_get_channels(c->png, c->info);
    int w = (int)png_get_image_width(c->png, c->info);
    int h = (int)png_get_image_height(c->png, c->info);
    if ((nc != 1 && nc != 3) || png_get_rowbytes(c->png, c->info) != (size_t)w * (size_t)nc) {
        return err_set(c->e, ERR_UNSUPPORTED, "%s: unexpected PNG layout (%d channels)",
                       c->path, nc);
    }
    c->dst = pix_new(w, h, nc, c->e);
    if (!c->dst) {
        return c->e ? (int)c->e->code : ERR_NOMEM;
    }
    for (int pass = 0; pass < passes; pass++) {
        for (int y = 0; y < h; y++) {
            png_read_row(c->png, c->dst->data + (size_t)y * (size_t)w * (size_t)nc, NULL);
        }
    }
    return ERR_OK;
}

int
out_png_read_pix(Pix **out, const char *path, Err *e)
{
    *out = NULL;
    OutPng *c = alloc_zero(1, sizeof *c, "PNG reader", e);
    if (!c) {
        return ERR_NOMEM;
    }
    int rc = out_png_open_read(c, path, e);
    if (!rc) {
        rc = out_png_guard(c, out_png_read_body);
    }
    out_png_close_read(c);
    if (rc) {
        pix_free(c->dst);
    } else {
        *out = c->dst;
    }
    alloc_free(c);
    return rc;
}

/* True (and buf filled) when info holds a text chunk named c->key. */
static bool
out_png_text_find(OutPng *c, png_infop info)
{
    png_textp text = NULL;
    int n = 0;
    png_get_text(c->png, info, &text, &n);
    for (int i = 0; i < n; i++) {
        if (text[i].key && strcmp(text[i].key, c->key) == 0) {
            snprintf(c->buf, c->len, "%s", text[i].text ? text[i].text : "");
            return true;
        }
    }
    return false;
}

static int
out_png_text_body(OutPng *c)
{
    png_read_info(c->png, c->info);
    if (out_png_text_find(c, c->info)) {
        return ERR_OK;
    }
    /* Text may also follow the image data: decode it (rows are dropped). */
    int passes = png_set_interlace_handling(c->png);
    png_read_update_info(c->png, c->info);
    size_t rowbytes = png_get_rowbytes(c->png, c->info);
    png_uint_32 h = png_get_image_height(c->png, c->info);
    c->row = alloc_array(rowbytes, 1, c->path, c->e);
    if (!c->row) {
        return ERR_NOMEM;
    }
    for (int pass = 0; pass < passes; pass++) {
        for (png_uint_32 y = 0; y < h; y++) {
            png_read_row(c->png, c->row, NULL);
        }
    }
    png_read_end(c->png, c->end);
    if (out_png_text_find(c, c->end)) {
        return ERR_OK;
    }
    return err_set(c->e, ERR_FORMAT, "%s: no text chunk \"%s\"", c->path, c->key);
}

int
out_png_text_get(const char *path, const char *key, char *buf, size_t len, Err *e)
{
    if (!buf || len == 0) {
        return err_set(e, ERR_RANGE, "%s: no room for the text of \"%s\"", path, key);
    }
    buf[0] = '\0';
    OutPng *c = alloc_zero(1, sizeof *c, "PNG reader", e);
    if (!c) {
        return ERR_NOMEM;
    }
    c->key = key;
    c->buf = buf;
    c->len = len;
    int rc = out_png_open_read(c, path, e);
    if (!rc) {
        rc = out_png_guard(c, out_png_text_body);
    }
    out_png_close_read(c);
    alloc_free(c);
    return rc;
}
