/* op_frames.c - the command line's extra outputs of render and rehearse (see
 * op_frames.h). */
#include "op_frames.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../alg/zoom.h"
#include "../core/alloc.h"
#include "../core/pix.h"
#include "../io/rfile.h"
#include "../io/vio.h"
#include "../show/out_apng.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "../show/out_text.h"
#include "../show/term.h"

struct OpFrames {
    const char *out;
    const char *cmdline;
    bool apng, play;
    int n, delay_ms;
    OutApng *an;
    TermCaps tc;      /* --play: the terminal */
    char **buf;       /* --play: the frames, encoded */
    size_t *len;
    int n_buf, lines; /* lines: the most text lines one frame takes */
};

int
op_frames_open(OpFrames **out, const char *out_path, int n, int delay_ms, bool play,
               const char *cmdline, Err *e)
{
    *out = NULL;
    if (play && !isatty(STDOUT_FILENO)) {
        return err_set(e, ERR_USAGE, "--play needs standard output to be a terminal; leave it "
                       "out to write the frames only");
    }
    OpFrames *f = alloc_zero(1, sizeof *f, "frames", e);
    if (!f) {
        return e->code;
    }
    f->out = out_path;
    f->cmdline = cmdline;
    f->apng = out_path && rfile_has_suffix(out_path, ".apng");
    f->play = play;
    f->n = n;
    f->delay_ms = delay_ms;
    if (play) {
        term_probe(&f->tc, STDIN_FILENO, STDOUT_FILENO, 300);
        f->buf = alloc_zero((size_t)n, sizeof *f->buf, "--play frames", e);
        f->len = alloc_zero((size_t)n, sizeof *f->len, "--play frames", e);
        if (!f->buf || !f->len) {
            op_frames_close(f, false, e);
            return ERR_NOMEM;
        }
    }
    *out = f;
    return ERR_OK;
}

bool
op_frames_apng(const OpFrames *f)
{
    return f->apng;
}

/* Encodes one frame (a caption line, then sixel or character cells) sized to
 * two thirds of the terminal, so the frames can be redrawn in place. */
static int
play_add(OpFrames *f, const Img *im, int s, double depth, Err *e)
{
    TermCaps *tc = &f->tc;
    int rows = tc->rows * 2 / 3 > 3 ? tc->rows * 2 / 3 : 3;
    char *b = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&b, &n);
    if (!fp) {
        return err_set(e, ERR_NOMEM, "--play: no memory for frame %d", s);
    }
    fprintf(fp, "\033[2Kstep %d/%d  depth %.2f mm\n", s, f->n, depth);
    int rc = ERR_OK, lines = 1;
    if (tc->sixel) {
        /* within xterm's 1000 px sixel limit */
        int pw = tc->cell_w * tc->cols, ph = tc->cell_h * (rows - 1);
        pw = pw > 1000 ? 1000 : pw;
        ph = ph > 1000 ? 1000 : ph;
        double k = fmin((double)pw / im->w, (double)ph / im->h);
        int fw = (int)fmax(1, floor(im->w * k)), fh = (int)fmax(1, floor(im->h * k));
        Img *fit = NULL;
        Pix *p = NULL;
        rc = zoom_bilinear(&fit, im, fw, fh, e);
        if (!rc && !(p = pix_from_img(fit, 0, 255, e))) {
            rc = e->code ? (int)e->code : ERR_NOMEM;
        }
        rc = rc ? rc : out_sixel_write(fp, p, 256, e);
        lines += (fh + tc->cell_h - 1) / tc->cell_h;
        pix_free(p);
        img_free(fit);
    } else {
        Pix *p = pix_from_img(im, 0, 255, e);
        rc = p ? out_text_write(fp, p, tc->cols - 1, rows - 1, tc->color256, e)
               : (e->code ? (int)e->code : ERR_NOMEM);
        pix_free(p);
    }
    fclose(fp);
    if (!rc && !tc->sixel) {
        lines = 0;
        for (size_t i = 0; i < n; i++) {
            lines += b[i] == '\n';
        }
    }
    if (rc) {
        free(b);
        return rc;
    }
    f->buf[f->n_buf] = b;
    f->len[f->n_buf++] = n;
    f->lines = lines > f->lines ? lines : f->lines;
    return ERR_OK;
}

int
op_frames_add(OpFrames *f, const Img *im, int s, double depth_mm, char *path, size_t len,
              Err *e)
{
    path[0] = '\0';
    int rc = ERR_OK;
    if (f->out) {
        Pix *p = pix_from_img(im, 0, 255, e);
        if (!p) {
            return e->code ? (int)e->code : ERR_NOMEM;
        }
        if (f->apng) {
            /* frames are RGB (a mip frame's grey is expanded), so all match */
            rc = (!f->an && out_apng_open(&f->an, f->out, p->w, p->h, 3, f->n, f->delay_ms,
                                          f->cmdline, e))
                 || out_apng_add(f->an, p, e) ? (e->code ? (int)e->code : ERR_IO) : ERR_OK;
            snprintf(path, len, "%s", f->out);
        } else {
            snprintf(path, len, "%s_%03d.png", f->out, s);
            rc = out_png_write(path, p, f->cmdline, e);
        }
        pix_free(p);
    }
    if (!rc && f->play) {
        rc = play_add(f, im, s, depth_mm, e);
    }
    return rc;
}

/* Shows the frames one after another in the same place: space is made
 * first (so nothing scrolls), the cursor saved there and restored for each
 * frame. */
static void
play_show(const OpFrames *f)
{
    int L = f->lines;
    for (int i = 0; i < L; i++) {
        fputc('\n', stdout);
    }
    printf("\033[%dA\0337", L);
    for (int i = 0; i < f->n_buf; i++) {
        printf("\0338");
        fwrite(f->buf[i], 1, f->len[i], stdout);
        fflush(stdout);
        if (i + 1 < f->n_buf) {
            struct timespec ts = { f->delay_ms / 1000, (long)(f->delay_ms % 1000) * 1000000L };
            nanosleep(&ts, NULL);
        }
    }
    printf("\0338\033[%dB", L); /* the line below the frames */
    fflush(stdout);
}

int
op_frames_close(OpFrames *f, bool ok, Err *e)
{
    if (!f) {
        return ERR_OK;
    }
    int rc = ERR_OK;
    if (f->an && !ok) {
        out_apng_abort(f->an); /* nothing is left at -o */
    } else if (f->an) {
        rc = out_apng_close(f->an, e);
    }
    if (ok && !rc && f->play) {
        play_show(f);
    }
    for (int i = 0; i < f->n_buf; i++) {
        free(f->buf[i]); /* open_memstream's buffers come from malloc */
    }
    alloc_free(f->buf);
    alloc_free(f->len);
    alloc_free(f);
    return rc;
}

int
op_frames_depth(const char *path, const Img *dp, const char *cmdline, Err *e)
{
    if (vio_is_volume_name(path)) {
        return vio_write_img(path, dp, e);
    }
    bool sixel = rfile_has_suffix(path, ".six") || rfile_has_suffix(path, ".sixel");
    if (!sixel && !rfile_has_suffix(path, ".png")) {
        return err_set(e, ERR_USAGE, "--depth %s: use .png, .six, or .mha/.nii for values",
                       path);
    }
    double c0 = INFINITY, c1 = -INFINITY;
    for (size_t i = 0; i < (size_t)dp->w * (size_t)dp->h; i++) {
        double z = dp->data[i];
        if (isfinite(z)) {
            c0 = z < c0 ? z : c0;
            c1 = z > c1 ? z : c1;
        }
    }
    /* near is bright; background (NaN) shows as the no-data colour */
    Pix *p = pix_from_img(dp, c0 < c1 ? c1 : 1, c0 < c1 ? c0 : 0, e);
    if (!p) {
        return e->code ? (int)e->code : ERR_NOMEM;
    }
    int rc = sixel ? out_sixel_write_path(path, p, 256, e) : out_png_write(path, p, cmdline, e);
    pix_free(p);
    return rc;
}
