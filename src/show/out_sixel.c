#include "out_sixel.h"

#include <errno.h>
#include <limits.h>
#include <sixel.h>
#include <stdbool.h>
#include <string.h>

#include "../core/alloc.h"
#include "../io/afile.h"

#define OUT_SIXEL_COLORS_DEFAULT 256

typedef struct OutSixelSink {
    FILE *fp;
    bool failed;
    int err;     /* errno of the first failed write */
} OutSixelSink;

static int
out_sixel_sink_write(char *data, int size, void *priv)
{
    OutSixelSink *s = priv;
    if (s->failed || size <= 0) {
        return s->failed ? -1 : 0;
    }
    if (fwrite(data, 1, (size_t)size, s->fp) != (size_t)size) {
        s->failed = true;
        s->err = errno;
        return -1;
    }
    return size;
}

static int
out_sixel_status(SIXELSTATUS st, const char *what, Err *e)
{
    ErrCode code = st == SIXEL_BAD_ALLOCATION ? ERR_NOMEM : ERR_FORMAT;
    return err_set(e, code, "sixel: %s: %s", what, sixel_helper_format_error(st));
}

/* A grey image with a few coloured marks (orientation letters, overlays) as
 * palette indices: the marks' colours first, then evenly spaced greys.
 * Why: median cut over such an image spends its registers on the marks and
 * leaves some 30 greys for the anatomy; this keeps up to 101 (all that
 * sixel's percent colours can hold).  Returns the palette size, or 0 when
 * the image has more than 16 non-grey colours (then median cut is right). */
static int
out_sixel_grey_marks(const Pix *p, int n_colors, unsigned char *idx, unsigned char pal[768])
{
    int n_marks = 0;
    size_t n = (size_t)p->w * (size_t)p->h;
    for (size_t i = 0; i < n; i++) {
        const unsigned char *c = p->data + 3 * i;
        if (c[0] == c[1] && c[1] == c[2]) {
            continue;
        }
        int k = 0;
        while (k < n_marks && memcmp(pal + 3 * k, c, 3) != 0) {
            k++;
        }
        if (k == n_marks) {
            if (n_marks == 16) {
                return 0;
            }
            memcpy(pal + 3 * n_marks++, c, 3);
        }
    }
    int n_grey = n_colors - n_marks;
    n_grey = n_grey > 101 ? 101 : n_grey;
    if (n_grey < 16) {
        return 0;
    }
    for (int g = 0; g < n_grey; g++) {
        memset(pal + 3 * (n_marks + g), (int)((g * 255 + (n_grey - 1) / 2) / (n_grey - 1)), 3);
    }
    for (size_t i = 0; i < n; i++) {
        const unsigned char *c = p->data + 3 * i;
        if (c[0] == c[1] && c[1] == c[2]) {
            idx[i] = (unsigned char)(n_marks + (c[0] * (n_grey - 1) + 127) / 255);
        } else {
            int k = 0;
            while (memcmp(pal + 3 * k, c, 3) != 0) {
                k++;
            }
            idx[i] = (unsigned char)k;
        }
    }
    return n_marks + n_grey;
}

int
out_sixel_write(FILE *fp, const Pix *p, int n_colors, Err *e)
{
    if (!p || p->w < 1 || p->h < 1 || (p->nc != 1 && p->nc != 3)) {
        return err_set(e, ERR_RANGE, "sixel: cannot encode an empty or %d-channel raster",
                       p ? p->nc : 0);
    }
    if (n_colors <= 0) {
        n_colors = OUT_SIXEL_COLORS_DEFAULT;
    }
    n_colors = n_colors < 2 ? 2 : n_colors > 256 ? 256 : n_colors;

    /* libsixel's error diffusion writes into the pixels: give it a copy. */
    size_t bytes = (size_t)p->w * (size_t)p->h * (size_t)p->nc;
    unsigned char *px = alloc_array(bytes, 1, "sixel pixels", e);
    if (!px) {
        return ERR_NOMEM;
    }
    memcpy(px, p->data, bytes);

    OutSixelSink sink = { fp, false, 0 };
    unsigned char pal[768];
    int n_pal = 0;
    sixel_output_t *out = NULL;
    sixel_dither_t *dither = NULL;
    int rc = ERR_OK;
    SIXELSTATUS st = sixel_output_new(&out, out_sixel_sink_write, &sink, NULL);
    if (SIXEL_FAILED(st)) {
        rc = out_sixel_status(st, "cannot start the encoder", e);
    }
    if (!rc) {
        sixel_output_set_8bit_availability(out, 0);   /* ESC P ... ESC \ only */
        if (p->nc == 1) {
            dither = sixel_dither_get(SIXEL_BUILTIN_G8);
            if (!dither) {
                rc = err_set(e, ERR_NOMEM, "sixel: cannot make the grey palette");
            } else {
                sixel_dither_set_pixelformat(dither, SIXEL_PIXELFORMAT_G8);
            }
        } else if ((n_pal = out_sixel_grey_marks(p, n_colors, px, pal)) > 0) {
            st = sixel_dither_new(&dither, n_pal, NULL);
            if (SIXEL_FAILED(st)) {
                rc = out_sixel_status(st, "cannot make a palette", e);
            } else {
                sixel_dither_set_palette(dither, pal);
                sixel_dither_set_pixelformat(dither, SIXEL_PIXELFORMAT_PAL8);
                sixel_dither_set_diffusion_type(dither, SIXEL_DIFFUSE_NONE);
            }
        } else {
            st = sixel_dither_new(&dither, n_colors, NULL);
            if (SIXEL_FAILED(st)) {
                rc = out_sixel_status(st, "cannot make a palette", e);
            } else {
                st = sixel_dither_initialize(dither, px, p->w, p->h, SIXEL_PIXELFORMAT_RGB888,
                                             SIXEL_LARGE_AUTO, SIXEL_REP_AUTO,
                                             SIXEL_QUALITY_AUTO);
                if (SIXEL_FAILED(st)) {
                    rc = out_sixel_status(st, "cannot build the palette", e);
                }
            }
        }
    }
    if (!rc) {
        st = sixel_encode(px, p->w, p->h, 8, dither, out);
        if (sink.failed) {
            rc = err_set(e, ERR_IO, "sixel: write failed: %s", strerror(sink.err));
        } else if (SIXEL_FAILED(st)) {
            rc = out_sixel_status(st, "encoding failed", e);
        } else if (ferror(fp)) {
            rc = err_set(e, ERR_IO, "sixel: write failed");
        }
    }
    if (dither) {
        sixel_dither_unref(dither);
    }
    if (out) {
        sixel_output_unref(out);
    }
    alloc_free(px);
    return rc;
}

int
out_sixel_write_path(const char *path, const Pix *p, int n_colors, Err *e)
{
    AFile af;
    int rc = afile_open(&af, path, false, e);
    if (rc) {
        return rc;
    }
    rc = out_sixel_write(afile_stdio(&af), p, n_colors, e);
    if (rc) {
        afile_abort(&af);
        return err_wrap(e, "%s", path);
    }
    return afile_commit(&af, e);
}

int
out_sixel_decode_size(const unsigned char *buf, size_t n, int *w, int *h, Err *e)
{
    *w = *h = 0;
    if (n == 0 || n > (size_t)INT_MAX) {
        return err_set(e, ERR_RANGE, "sixel: cannot decode a stream of %zu bytes", n);
    }
    /* The decoder takes a non-const buffer. */
    unsigned char *copy = alloc_array(n, 1, "sixel stream", e);
    if (!copy) {
        return ERR_NOMEM;
    }
    memcpy(copy, buf, n);
    sixel_allocator_t *al = NULL;
    SIXELSTATUS st = sixel_allocator_new(&al, NULL, NULL, NULL, NULL);
    int rc = ERR_OK;
    if (SIXEL_FAILED(st)) {
        rc = out_sixel_status(st, "cannot start the decoder", e);
    } else {
        unsigned char *pixels = NULL, *palette = NULL;
        int ncolors = 0;
        st = sixel_decode_raw(copy, (int)n, &pixels, w, h, &palette, &ncolors, al);
        if (SIXEL_FAILED(st)) {
            rc = out_sixel_status(st, "cannot decode", e);
            *w = *h = 0;
        }
        sixel_allocator_free(al, pixels);
        sixel_allocator_free(al, palette);
        sixel_allocator_unref(al);
    }
    alloc_free(copy);
    return rc;
}
