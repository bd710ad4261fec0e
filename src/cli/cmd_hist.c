/* cmd_hist.c - `anamica hist IN [--bins N] [--range LO:HI] [--rect ...] [--json] [-o PLOT]`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/hist.h"
#include "../core/pix.h"
#include "../io/rfile.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "../show/plot.h"
#include "cli.h"

static void
hist_help(void)
{
    printf("usage: anamica hist IN [--bins N] [--range LO:HI] [--rect X0,Y0,X1,Y1] [--log]\n"
           "                    [--json] [-o PLOT.png] [--plot-size WxH]\n\n"
           "Histogram of a 2-D image, or of the pixels in a rectangle (corners included).\n"
           "Values equal to HI count in the last bin; NaN and Inf are counted apart.\n"
           "Without --json the bins are printed as text columns.\n\n"
           "  --bins N        number of bins (default 64)\n"
           "  --range LO:HI   the binned range (default: min .. max of the pixels)\n"
           "  --rect X0,Y0,X1,Y1  only the pixels of this rectangle\n"
           "  --log           logarithmic count axis on the plot\n"
           "  -o PLOT         the histogram as a plot: PLOT.png, PLOT.six or - (sixel)\n"
           "  --plot-size WxH plot size in pixels (default 480x320)\n\n%s\n%s",
           cli_img_help, cli_input_help);
}

CLI_COMMAND(hist, "histogram of a 2-D image or a rectangle of it, as numbers or a plot")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *bins_s = "64", *range_s = NULL, *rect_s = NULL, *size_s = "480x320", *v;
    bool ylog = false;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_JSON);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            hist_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--bins", &v)) {
            bins_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--range", &v)) {
            range_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--rect", &v)) {
            rect_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--plot-size", &v)) {
            size_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "hist", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_flag(argv, &i, "--log")) {
            ylog = true;
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("hist", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *out = oo.out;
    bool json = oo.json;
    long bins;
    double lo = NAN, hi = NAN;
    int r[4], pw, ph;
    char extra;
    if (in.in.n_paths == 0) {
        return cli_usage("hist", "no input image given");
    }
    if (!cli_parse_long(bins_s, &bins) || bins < 1 || bins > HIST_BINS_MAX) {
        return cli_usage("hist", "--bins '%s' is not 1 .. %d", bins_s, HIST_BINS_MAX);
    }
    if (range_s && !cli_parse_range(range_s, &lo, &hi)) {
        return cli_usage("hist", "--range '%s' is not LO:HI with LO < HI", range_s);
    }
    if (rect_s && sscanf(rect_s, "%d,%d,%d,%d%c", &r[0], &r[1], &r[2], &r[3], &extra) != 4) {
        return cli_usage("hist", "--rect '%s' is not X0,Y0,X1,Y1", rect_s);
    }
    if (sscanf(size_s, "%dx%d%c", &pw, &ph, &extra) != 2) {
        return cli_usage("hist", "--plot-size '%s' is not WxH", size_s);
    }
    Img *im;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    uint8_t *mask = NULL;
    Hist h;
    memset(&h, 0, sizeof h);
    Pix *pix = NULL;
    double *edges = NULL, *counts = NULL;
    if (rect_s) {
        int xa = r[0] < r[2] ? r[0] : r[2], xb = r[0] < r[2] ? r[2] : r[0];
        int ya = r[1] < r[3] ? r[1] : r[3], yb = r[1] < r[3] ? r[3] : r[1];
        if (xb < 0 || yb < 0 || xa >= im->w || ya >= im->h) {
            fprintf(stderr, "anamica: --rect %s lies outside the %dx%d image\n", rect_s, im->w,
                    im->h);
            rc = CLI_ERROR;
            goto done;
        }
        mask = calloc((size_t)im->w * (size_t)im->h, 1);
        if (!mask) {
            fprintf(stderr, "anamica: out of memory\n");
            rc = CLI_ERROR;
            goto done;
        }
        for (int y = ya < 0 ? 0 : ya; y <= yb && y < im->h; y++) {
            memset(mask + (size_t)y * im->w + (xa < 0 ? 0 : xa), 1,
                   (size_t)((xb < im->w ? xb : im->w - 1) - (xa < 0 ? 0 : xa) + 1));
        }
    }
    if (hist_img(&h, im, mask, (int)bins, lo, hi, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    if (out) {
        edges = calloc((size_t)bins + 1, sizeof *edges);
        counts = calloc((size_t)bins, sizeof *counts);
        if (!edges || !counts) {
            fprintf(stderr, "anamica: out of memory\n");
            rc = CLI_ERROR;
            goto done;
        }
        for (int i = 0; i <= bins; i++) {
            edges[i] = hist_bin_edge(&h, i);
        }
        for (int i = 0; i < bins; i++) {
            counts[i] = (double)h.count[i];
        }
        bool sixel = strcmp(out, "-") == 0 || rfile_has_suffix(out, ".six")
                  || rfile_has_suffix(out, ".sixel");
        if (!sixel && !rfile_has_suffix(out, ".png")) {
            fprintf(stderr, "anamica: %s: a plot is written as .png, .six or - (sixel)\n", out);
            rc = CLI_USAGE;
            goto done;
        }
        Plot p;
        char title[96];
        snprintf(title, sizeof title, "histogram, %llu pixels, mean %.4g", (unsigned long long)h.n,
                 h.mean);
        plot_init(&p);
        p.title = title;
        p.xlabel = "intensity";
        p.ylabel = ylog ? "pixels (log)" : "pixels";
        p.ylog = ylog;
        p.xmin = h.lo;
        p.xmax = h.hi;
        if (ylog) {
            p.ymin = 0.5; /* bins with one pixel stay visible */
        }
        if (plot_add(&p, NULL, edges, counts, (int)bins, bins <= 128 ? PLOT_BARS : PLOT_STEPS, &e)
            || plot_render(&pix, &p, pw, ph, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (sixel ? out_sixel_write_path(out, pix, 64, &e)
                  : out_png_write(out, pix, cli_cmdline, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
    }
    FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
    if (json) {
        fprintf(fp, "{\"bins\": %d, \"range\": [%.9g, %.9g], \"pixels\": %llu, \"in_range\": %llu, "
                "\"below\": %llu, \"above\": %llu, \"nan\": %llu, \"inf\": %llu", h.bins, h.lo,
                h.hi, (unsigned long long)h.n, (unsigned long long)h.n_in,
                (unsigned long long)h.n_below, (unsigned long long)h.n_above,
                (unsigned long long)h.n_nan, (unsigned long long)h.n_inf);
        if (h.n) {
            fprintf(fp, ", \"mean\": %.9g, \"sd\": %.9g, \"min\": %.9g, \"max\": %.9g", h.mean,
                    h.sd, h.min, h.max);
        }
        fprintf(fp, ", \"count\": [");
        for (int i = 0; i < h.bins; i++) {
            fprintf(fp, "%s%llu", i ? ", " : "", (unsigned long long)h.count[i]);
        }
        fprintf(fp, "]}\n");
    } else if (!out) {
        fprintf(fp, "# %llu pixels, mean %.6g, sd %.6g, min %.6g, max %.6g\n# bin_lo bin_hi "
                "count\n", (unsigned long long)h.n, h.mean, h.sd, h.min, h.max);
        for (int i = 0; i < h.bins; i++) {
            fprintf(fp, "%.6g %.6g %llu\n", hist_bin_edge(&h, i), hist_bin_edge(&h, i + 1),
                    (unsigned long long)h.count[i]);
        }
    }
done:
    free(edges);
    free(counts);
    free(mask);
    pix_free(pix);
    hist_free(&h);
    img_free(im);
    return rc;
}
