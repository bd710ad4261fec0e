#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../core/draw.h"
#include "../core/pix.h"
#include "../io/rfile.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "cli.h"

const char *cli_cmdline = "anamica";

int
cli_fail(const Err *e)
{
    /* a hostile file can put ESC or CR into a message that quotes it: keep
     * the terminal safe by showing control bytes as '?' */
    char msg[ERR_MSG_MAX];
    snprintf(msg, sizeof msg, "%s", e->msg[0] ? e->msg : err_code_name(e->code));
    for (char *c = msg; *c; c++) {
        if ((unsigned char)*c < 0x20 || *c == 0x7f) {
            *c = '?';
        }
    }
    fprintf(stderr, "anamica: %s\n", msg);
    return e->code == ERR_USAGE ? CLI_USAGE : CLI_ERROR;
}

int
cli_usage(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "anamica %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\ntry 'anamica %s --help'\n", cmd);
    return CLI_USAGE;
}

bool
cli_is_help(const char *arg)
{
    return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0;
}

int
cli_input_load(const CliInput *in, Vol **out)
{
    Err e;
    err_clear(&e);
    VioOpts o = { -1, NULL, 0.0 };
    RawSpec spec;
    if (in->n_paths < 1) {
        fprintf(stderr, "anamica: no input file given\n");
        return CLI_USAGE;
    }
    if (in->frame) {
        long f;
        if (!cli_parse_long(in->frame, &f) || f < 0 || f > 1000000) {
            fprintf(stderr, "anamica: --frame '%s' is not a frame number (0, 1, ...)\n",
                    in->frame);
            return CLI_USAGE;
        }
        o.frame = (int)f;
    }
    if (in->slice_mm) {
        if (!cli_parse_double(in->slice_mm, &o.slice_mm) || !(o.slice_mm > 0)) {
            fprintf(stderr, "anamica: --slice-spacing '%s' is not a positive number of mm\n",
                    in->slice_mm);
            return CLI_USAGE;
        }
    }
    if (in->raw) {
        if (raw_spec_parse(&spec, in->raw, in->type, in->endian, in->spacing, in->skip, &e)) {
            return cli_fail(&e);
        }
        o.raw = &spec;
    } else if (in->type || in->endian || in->spacing || in->skip) {
        fprintf(stderr, "anamica: --type, --endian, --spacing and --skip need --raw DIMS\n");
        return CLI_USAGE;
    }
    if (vio_read_many(out, in->paths, in->n_paths, &o, &e)) {
        return cli_fail(&e);
    }
    if ((*out)->warn[0]) { /* the core never prints: what the reader noticed, said here */
        fprintf(stderr, "anamica: %s: %s\n", in->paths[0], (*out)->warn);
    }
    return CLI_OK;
}

bool
cli_parse_double(const char *s, double *out)
{
    if (!s || !*s) {
        return false;
    }
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v)) {
        return false;
    }
    *out = v;
    return true;
}

bool
cli_parse_long(const char *s, long *out)
{
    if (!s || !*s) {
        return false;
    }
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE) {
        return false;
    }
    *out = v;
    return true;
}

static void
cli_labels_draw(Pix *p, const Img *im)
{
    static const uint8_t yellow[3] = { 255, 220, 0 }, black[3] = { 0, 0, 0 };
    int scale = (p->w >= 384 && p->h >= 384) ? 2 : 1;
    int th = draw_text_height(scale), m = 2 * scale;
    const char *l = im->edge[IMG_EDGE_LEFT], *r = im->edge[IMG_EDGE_RIGHT];
    const char *t = im->edge[IMG_EDGE_TOP], *b = im->edge[IMG_EDGE_BOTTOM];
    int mid_y = (p->h - th) / 2;
    draw_text_halo(p, m, mid_y, l, scale, yellow, black);
    draw_text_halo(p, p->w - m - draw_text_width(r, scale), mid_y, r, scale, yellow, black);
    draw_text_halo(p, (p->w - draw_text_width(t, scale)) / 2, m, t, scale, yellow, black);
    draw_text_halo(p, (p->w - draw_text_width(b, scale)) / 2, p->h - m - th, b, scale, yellow,
                   black);
}

int
cli_img_write(const char *path, const Img *im, double lo, double hi, bool labels)
{
    Err e;
    err_clear(&e);
    if (vio_is_volume_name(path)) {
        return vio_write_img(path, im, &e) ? cli_fail(&e) : CLI_OK;
    }
    bool sixel = strcmp(path, "-") == 0 || rfile_has_suffix(path, ".six")
              || rfile_has_suffix(path, ".sixel");
    if (!sixel && !rfile_has_suffix(path, ".png")) {
        fprintf(stderr, "anamica: %s: cannot tell the output format from the name (use .png, "
                ".six, - for sixel on the terminal, or .mha/.nii for values)\n", path);
        return CLI_USAGE;
    }
    Pix *p = pix_from_img(im, lo, hi, &e);
    if (!p) {
        return cli_fail(&e);
    }
    bool has_letters = im->edge[0][0] && im->edge[1][0] && im->edge[2][0] && im->edge[3][0];
    if (labels && has_letters && p->w >= 96 && p->h >= 96) {
        if (p->nc == 1) {
            /* letters are drawn in colour, so they never read as anatomy */
            Pix *rgb = pix_new(p->w, p->h, 3, &e);
            if (!rgb) {
                pix_free(p);
                return cli_fail(&e);
            }
            for (size_t i = 0; i < (size_t)p->w * (size_t)p->h; i++) {
                memset(rgb->data + 3 * i, p->data[i], 3);
            }
            pix_free(p);
            p = rgb;
        }
        cli_labels_draw(p, im);
    }
    int rc = sixel ? out_sixel_write_path(path, p, 256, &e)
                   : out_png_write(path, p, cli_cmdline, &e);
    pix_free(p);
    return rc ? cli_fail(&e) : CLI_OK;
}
