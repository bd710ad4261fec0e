/* cmd_demo.c - `anamica demo [FILE] [--out DIR]`: what `make run` starts
 * until the TUI exists.  Writes the three orthogonal mid-slices as PNG and
 * shows them in the terminal: sixel where the terminal draws it, character
 * cells where it does not, sized to the terminal's real pixel size. */
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/zoom.h"
#include "../core/draw.h"
#include "../core/orient.h"
#include "../core/pix.h"
#include "../show/out_sixel.h"
#include "../show/out_text.h"
#include "../show/term.h"
#include "cli.h"

/* Scales im so that it fits w x h pixels, keeping its aspect. */
static Img *
demo_fit(const Img *im, int w, int h, Err *e)
{
    double s = fmin((double)w / im->w, (double)h / im->h);
    int nw = (int)fmax(1, floor(im->w * s)), nh = (int)fmax(1, floor(im->h * s));
    Img *o = NULL;
    zoom_bilinear(&o, im, nw, nh, e);
    return o;
}

CLI_COMMAND(demo)
{
    const char *file = a->n_pos > 0 ? a->pos[0] : "samples/ch2.nii.gz";
    const char *dir = op_str(a, "out");
    bool force_text = op_flag(a, "text");
    CliInput in;
    memset(&in, 0, sizeof in);
    in.paths[0] = file;
    in.n_paths = 1;
    Vol *vol;
    int rc = cli_input_load(&in, &vol);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    mkdir(dir, 0755);
    double lo, hi;
    if (pctl_vol(vol, 0.5, 99.5, &lo, &hi, &e)) {
        vol_unref(vol);
        return cli_fail(&e);
    }
    char codes[4];
    orient_codes(&vol->ijk_to_ras, codes);
    TermCaps tc;
    term_probe(&tc, STDIN_FILENO, STDOUT_FILENO, 300);
    printf("anamica demo: %s  %zux%zux%zu %s, %.3gx%.3gx%.3g mm, orientation %s\n", file,
           vol->dim[0], vol->dim[1], vol->dim[2], vol_type_name(vol->type), vol->spacing[0],
           vol->spacing[1], vol->spacing[2], codes);
    printf("terminal: %dx%d cells, %dx%d pixels, %s\n", tc.cols, tc.rows, tc.px_w, tc.px_h,
           tc.sixel && !force_text ? "sixel" : "no sixel: character cells");
    for (int ax = 0; ax < OSLICE_COUNT && rc == CLI_OK; ax++) {
        Img *im = NULL, *sq = NULL, *fit = NULL;
        long idx = oslice_count(vol, (OsliceAxis)ax) / 2;
        if (oslice_extract(&im, vol, (OsliceAxis)ax, idx, OSLICE_RADIOLOGICAL, &e)
            || zoom_square_pixels(&sq, im, &e)) {
            rc = cli_fail(&e);
        } else {
            char path[1100];
            snprintf(path, sizeof path, "%s/%s.png", dir, oslice_axis_name((OsliceAxis)ax));
            rc = cli_img_write(path, sq, lo, hi, true);
            printf("\n%s slice %ld (left %s, right %s, top %s, bottom %s): %s\n",
                   oslice_axis_name((OsliceAxis)ax), idx, sq->edge[IMG_EDGE_LEFT],
                   sq->edge[IMG_EDGE_RIGHT], sq->edge[IMG_EDGE_TOP], sq->edge[IMG_EDGE_BOTTOM],
                   path);
            fflush(stdout);
            if (rc == CLI_OK && tc.is_tty) {
                /* a third of the screen height each, within xterm's 1000 px limit */
                int ph = tc.cell_h * (tc.rows / 3 > 3 ? tc.rows / 3 : 3);
                int pw = tc.cell_w * tc.cols;
                ph = ph > 1000 ? 1000 : ph;
                pw = pw > 1000 ? 1000 : pw;
                if (tc.sixel && !force_text) {
                    fit = demo_fit(sq, pw, ph, &e);
                    rc = fit ? cli_img_write("-", fit, lo, hi, true) : cli_fail(&e);
                    printf("\n");
                } else {
                    Pix *p = pix_from_img(sq, lo, hi, &e);
                    if (!p || out_text_write(stdout, p, tc.cols - 1, tc.rows / 3,
                                             tc.color256, &e)) {
                        rc = cli_fail(&e);
                    }
                    pix_free(p);
                }
            }
        }
        img_free(im);
        img_free(sq);
        img_free(fit);
    }
    vol_unref(vol);
    fflush(stdout);
    return rc;
}
