/* cli_frames.c - the command line's outputs of a FRAMES result (a rehearsal):
 * numbered PNG frames OUT_001.png ..., one animated PNG when -o ends in .apng,
 * the frames played in place on the terminal (--play), the frames' captions
 * as text or --json; and an image result's depth map (render --depth OUT). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../alg/zoom.h"
#include "../core/pix.h"
#include "../io/rfile.h"
#include "../io/vio.h"
#include "../show/out_apng.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "../show/out_text.h"
#include "../show/term.h"
#include "cli.h"
#include "cli_op.h"

/* --play: the frames encoded for this terminal. */
typedef struct Play {
    TermCaps tc;
    int n, delay_ms;
    char **buf;
    size_t *len;
    int n_buf, lines; /* lines: the most text lines one frame takes */
} Play;

/* Encodes one frame (a caption line, then sixel or character cells) sized to
 * two thirds of the terminal, so the frames can be redrawn in place. */
static int
play_add(Play *f, const Img *im, int s, const char *caption, Err *e)
{
    TermCaps *tc = &f->tc;
    int rows = tc->rows * 2 / 3 > 3 ? tc->rows * 2 / 3 : 3;
    char *b = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&b, &n);
    if (!fp) {
        return err_set(e, ERR_NOMEM, "--play: no memory for frame %d", s);
    }
    fprintf(fp, "\033[2K%s  (%d/%d)\n", caption, s, f->n);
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

/* Shows the frames one after another in the same place: space is made
 * first (so nothing scrolls), the cursor saved there and restored for each
 * frame. */
static void
play_show(const Play *f)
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

/* The depth map (mm, NaN where the ray missed): near bright, to a PNG,
 * sixel or volume name. */
static int
write_depth(const char *path, const Img *dp, const char *cmdline, Err *e)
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

int
cli_frames_check(const OpArgs *a)
{
    if (op_args_find(a, "play") >= 0 && op_flag(a, "play") && !isatty(STDOUT_FILENO)) {
        char name[80];
        return cli_usage(op_cli_name(a->op, name, sizeof name), "--play needs standard output "
                         "to be a terminal; leave it out to write the frames only");
    }
    return CLI_OK;
}

/* Writes the frames to out (numbered PNGs, or one .apng: frames are RGB,
 * a mip frame's grey expanded, so all match), each file name into path[i]. */
static int
write_frames(const char *out, const OpResult *res, const char *cmd, char (*path)[4096],
             Err *e)
{
    bool apng = rfile_has_suffix(out, ".apng");
    OutApng *an = NULL;
    int rc = ERR_OK;
    for (int i = 0; i < res->n_frames && !rc; i++) {
        Pix *p = pix_from_img(res->frames[i].img, 0, 255, e);
        if (!p) {
            rc = e->code ? (int)e->code : ERR_NOMEM;
            break;
        }
        if (apng) {
            rc = (!an && out_apng_open(&an, out, p->w, p->h, 3, res->n_frames, res->delay_ms,
                                       cmd, e))
                 || out_apng_add(an, p, e) ? (e->code ? (int)e->code : ERR_IO) : ERR_OK;
            snprintf(path[i], sizeof path[i], "%s", out);
        } else {
            snprintf(path[i], sizeof path[i], "%s_%03d.png", out, i + 1);
            rc = out_png_write(path[i], p, cmd, e);
        }
        pix_free(p);
    }
    if (an && rc) {
        out_apng_abort(an); /* nothing is left at -o */
    } else if (an) {
        rc = out_apng_close(an, e);
    }
    return rc;
}

static int
play(const OpResult *res, Err *e)
{
    Play f;
    memset(&f, 0, sizeof f);
    term_probe(&f.tc, STDIN_FILENO, STDOUT_FILENO, 300);
    f.n = res->n_frames;
    f.delay_ms = res->delay_ms;
    f.buf = calloc((size_t)f.n + 1, sizeof *f.buf);
    f.len = calloc((size_t)f.n + 1, sizeof *f.len);
    int rc = f.buf && f.len ? ERR_OK : err_set(e, ERR_NOMEM, "--play: out of memory");
    for (int i = 0; i < f.n && !rc; i++) {
        rc = play_add(&f, res->frames[i].img, i + 1, res->frames[i].caption, e);
    }
    if (!rc) {
        play_show(&f);
    }
    for (int i = 0; i < f.n_buf; i++) {
        free(f.buf[i]); /* open_memstream's buffers come from malloc */
    }
    free(f.buf);
    free(f.len);
    return rc;
}

int
cli_emit_frames(const OpArgs *a, const OpResult *res)
{
    Err e;
    err_clear(&e);
    const char *out = op_str(a, "output");
    char (*path)[4096] = calloc((size_t)res->n_frames + 1, sizeof *path);
    char *cmd = op_format(a, &e);
    int rc = path ? ERR_OK : err_set(&e, ERR_NOMEM, "out of memory");
    if (!rc && out) {
        rc = write_frames(out, res, cmd, path, &e);
    }
    if (!rc && op_args_find(a, "play") >= 0 && op_flag(a, "play")) {
        rc = play(res, &e);
    }
    free(cmd);
    if (rc) {
        free(path);
        return cli_fail(&e);
    }
    bool apng = out && rfile_has_suffix(out, ".apng");
    if (op_flag(a, "json")) {
        printf("{\"op\": \"%s\"", a->op->name);
        for (int i = 0; i < res->n_m; i++) {
            double v = res->m[i].value;
            printf(isfinite(v) ? ", \"%s\": %.17g" : ", \"%s\": null", res->m[i].name, v);
        }
        printf(", \"seconds\": %.9f, \"steps\": [", res->seconds);
        for (int i = 0; i < res->n_frames; i++) {
            const OpFrame *f = &res->frames[i];
            printf("%s{%s%s\"frame\": ", i ? ", " : "", f->json ? f->json : "",
                   f->json ? ", " : "");
            text_json_put(stdout, path[i]);
            if (apng) {
                printf(", \"index\": %d", i + 1);
            }
            printf("}");
        }
        printf("]");
        if (apng) {
            printf(", \"delay_ms\": %d", res->delay_ms);
        }
        printf("%s%s}\n", res->json ? ", " : "", res->json ? res->json : "");
    } else {
        for (int i = 0; i < res->n_frames; i++) {
            printf("%s%s%s", res->frames[i].caption, path[i][0] ? " " : "", path[i]);
            if (apng) {
                printf(" frame %d", i + 1);
            }
            printf("\n");
        }
        if (res->text) {
            fputs(res->text, stdout);
        }
        for (int i = 0; i < res->n_m; i++) {
            printf("%s: %.6g%s%s\n", res->m[i].name, res->m[i].value, res->m[i].unit ? " " : "",
                   res->m[i].unit ? res->m[i].unit : "");
        }
    }
    free(path);
    return CLI_OK;
}

int
cli_emit_depth(const OpArgs *a, const OpResult *res)
{
    const char *path = op_args_find(a, "depth") >= 0 ? op_str(a, "depth") : NULL;
    if (!path || !res->depth) {
        return CLI_OK;
    }
    Err e;
    err_clear(&e);
    char *cmd = op_format(a, &e);
    int rc = write_depth(path, res->depth, cmd, &e);
    free(cmd);
    return rc ? cli_fail(&e) : CLI_OK;
}
