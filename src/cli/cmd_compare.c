/* cmd_compare.c - `anamica compare IN1 [IN2] --roi1 KIND:SPEC --roi2 KIND:SPEC ...`:
 * the turning-function metric between the histograms of two ROIs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/hist.h"
#include "../alg/roi.h"
#include "../alg/turn.h"
#include "../core/alloc.h"
#include "../io/rfile.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "../show/plot.h"
#include "../alg/cmproi.h"
#include "cli.h"

#define COMPARE_BINS_MAX 4096

static void
compare_help(void)
{
    printf("usage: anamica compare IN1 [IN2] --roi1 KIND:SPEC --roi2 KIND:SPEC [--bins N]\n"
           "                       [--index2 N] [--json] [-o PLOT.png] [IN options]\n\n"
           "Characterisation: compares the intensity histograms of two ROIs, in one image\n"
           "or in two, by the shapes of their histogram polygons: the turning-function\n"
           "metric of Arkin et al. 1991, normalised to [0, 1] (0 = the same shape).  Below\n"
           "0.5 the ROIs are called similar, as in the 1993 ANAMICA system.\n"
           "  --roi1, --roi2  rect:X0,Y0,X1,Y1 | circle:X,Y,R | poly:'X,Y;...' |\n"
           "                  bspline:'X,Y;...' (pixels as in `anamica roi`); also\n"
           "                  --rect1 X0,Y0,X1,Y1, --circle2 X,Y,R, --poly1, --bspline2 ...\n"
           "  --bins N        histogram bins over the common range of both ROIs (default:\n"
           "                  sqrt of the smaller ROI's pixel count, within 4..32; integer\n"
           "                  data get bins of a whole number of values)\n"
           "  --index2 N      the slice of IN2 (or of IN1 when no IN2 is given) for ROI 2\n"
           "  -o PLOT         both histograms (peak-normalised) as a plot: .png, .six, -\n"
           "  --json          print metric, similar, distance (radians) and the histograms\n"
           "How a histogram becomes a polygon: doc/volumetrics.md.\n\n%s", cli_img_help);
}

static int
compare_kind(const char *name, size_t len)
{
    for (int k = 0; k < ROI_KIND_COUNT; k++) {
        const char *kn = roi_kind_name((RoiKind)k);
        if (strlen(kn) == len && strncmp(kn, name, len) == 0) {
            return k;
        }
    }
    static const char *const alt[ROI_KIND_COUNT] = { "rect", "poly", "circle", "bspline" };
    for (int k = 0; k < ROI_KIND_COUNT; k++) {
        if (strlen(alt[k]) == len && strncmp(alt[k], name, len) == 0) {
            return k;
        }
    }
    return -1;
}

typedef struct Side {
    RoiKind kind;
    const char *spec;
    Img *im;
    uint8_t *mask;
    size_t pixels;
    Hist h;
    double *count;
    TurnFn tf;
} Side;

CLI_COMMAND(compare, "compare two ROIs' histogram shapes (turning-function metric, 0..1)")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *v, *bins_s = NULL, *out = NULL, *index2 = NULL;
    bool json = false, cmp_done = false;
    CmpRoi c;
    memset(&c, 0, sizeof c);
    Side sd[2];
    memset(sd, 0, sizeof sd);
    sd[0].kind = sd[1].kind = ROI_KIND_COUNT;
    static const char *const kopt[ROI_KIND_COUNT] = { "--rect", "--poly", "--circle",
                                                      "--bspline" };
    for (int i = 1; i < argc; i++) {
        bool got = false;
        if (cli_is_help(argv[i])) {
            compare_help();
            return CLI_OK;
        }
        for (int s = 0; s < 2 && !got; s++) {
            char name[16];
            snprintf(name, sizeof name, "--roi%d", s + 1);
            if (cli_opt(argv, argc, &i, name, &v)) {
                const char *colon = v ? strchr(v, ':') : NULL;
                int k = colon ? compare_kind(v, (size_t)(colon - v)) : -1;
                if (k < 0) {
                    return cli_usage("compare", "%s '%s' is not KIND:SPEC (rect:, circle:, "
                                     "poly:, bspline:)", name, v ? v : "");
                }
                sd[s].kind = (RoiKind)k;
                sd[s].spec = colon + 1;
                got = true;
            }
            for (int k = 0; k < ROI_KIND_COUNT && !got; k++) {
                snprintf(name, sizeof name, "%s%d", kopt[k], s + 1);
                if (cli_opt(argv, argc, &i, name, &v)) {
                    sd[s].kind = (RoiKind)k;
                    sd[s].spec = v ? v : "";
                    got = true;
                }
            }
        }
        if (got) {
            continue;
        } else if (cli_opt(argv, argc, &i, "--bins", &v)) {
            bins_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--index2", &v)) {
            index2 = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "-o", &v) || cli_opt(argv, argc, &i, "--output", &v)) {
            if (!v) {
                return cli_usage("compare", "-o needs a file name");
            }
            out = v;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("compare", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < 2) {
            in.in.paths[in.in.n_paths++] = argv[i];
        } else {
            return cli_usage("compare", "at most two inputs (IN1 IN2); '%s' is a third", argv[i]);
        }
    }
    if (in.in.n_paths == 0) {
        return cli_usage("compare", "no IN1 given");
    }
    if (sd[0].kind == ROI_KIND_COUNT || sd[1].kind == ROI_KIND_COUNT) {
        return cli_usage("compare", "give both ROIs (--roi1 KIND:SPEC and --roi2 KIND:SPEC)");
    }
    long bins = 0;   /* 0: the square-root rule, once the pixel counts are known */
    if (bins_s && (!cli_parse_long(bins_s, &bins) || bins < 1 || bins > COMPARE_BINS_MAX)) {
        return cli_usage("compare", "--bins '%s' is not 1..%d", bins_s, COMPARE_BINS_MAX);
    }
    bool sixel = out && (strcmp(out, "-") == 0 || rfile_has_suffix(out, ".six")
                         || rfile_has_suffix(out, ".sixel"));
    if (out && !sixel && !rfile_has_suffix(out, ".png")) {
        return cli_usage("compare", "%s: a plot is written as .png, .six or - (sixel)", out);
    }
    Err e;
    err_clear(&e);
    int rc = CLI_OK;
    Roi *roi[2] = { NULL, NULL };
    Pix *pix = NULL;
    double *edges = NULL, *ny[2] = { NULL, NULL };
    for (int s = 0; s < 2; s++) {
        int r = roi_parse(&roi[s], sd[s].kind, sd[s].spec, &e);
        if (r) {
            err_wrap(&e, "compare: roi %d", s + 1);
            rc = r == ERR_USAGE ? cli_usage("compare", "%s", e.msg) : cli_fail(&e);
            goto done;
        }
    }
    CliImgIn in1 = in, in2 = in;
    in1.in.n_paths = in2.in.n_paths = 1;
    if (in.in.n_paths == 2) {
        in2.in.paths[0] = in.in.paths[1];
    }
    if (index2) {
        in2.index = index2;
    }
    if ((rc = cli_img_load(&in1, &sd[0].im)) != CLI_OK
        || (rc = cli_img_load(&in2, &sd[1].im)) != CLI_OK) {
        goto done;
    }
    for (int s = 0; s < 2; s++) {
        if (roi_mask(&sd[s].mask, &sd[s].pixels, roi[s], sd[s].im->w, sd[s].im->h, &e)) {
            err_wrap(&e, "compare: roi %d", s + 1);
            rc = cli_fail(&e);
            goto done;
        }
    }
    if (cmproi_run(&c, sd[0].im, sd[0].mask, sd[1].im, sd[1].mask, (int)bins, &e)) {
        err_wrap(&e, "%s", in.in.paths[0]);
        rc = cli_fail(&e);
        goto done;
    }
    cmp_done = true;
    bins = c.bins;
    double lo = c.lo, hi = c.hi;
    for (int s = 0; s < 2; s++) {
        sd[s].h = c.h[s];
        sd[s].tf = c.tf[s];
        sd[s].count = alloc_array((size_t)bins, sizeof *sd[s].count, "histogram", &e);
        if (!sd[s].count) {
            rc = cli_fail(&e);
            goto done;
        }
        for (int i = 0; i < bins; i++) {
            sd[s].count[i] = (double)c.h[s].count[i];
        }
    }
    TurnMatch m = c.match;
    bool similar = m.metric < TURN_SIMILAR;
    if (out) {
        edges = alloc_array((size_t)bins + 1, sizeof *edges, "plot", &e);
        ny[0] = alloc_array((size_t)bins, sizeof(double), "plot", &e);
        ny[1] = alloc_array((size_t)bins, sizeof(double), "plot", &e);
        if (!edges || !ny[0] || !ny[1]) {
            rc = cli_fail(&e);
            goto done;
        }
        for (int i = 0; i <= bins; i++) {
            edges[i] = hist_bin_edge(&sd[0].h, i);
        }
        for (int s = 0; s < 2; s++) {
            double peak = 0;
            for (int i = 0; i < bins; i++) {
                peak = sd[s].count[i] > peak ? sd[s].count[i] : peak;
            }
            for (int i = 0; i < bins; i++) {
                ny[s][i] = sd[s].count[i] / peak;
            }
        }
        Plot p;
        char title[96], n1[64], n2[64];
        snprintf(title, sizeof title, "turning-function metric %.3f: %s", m.metric,
                 similar ? "similar" : "different");
        snprintf(n1, sizeof n1, "roi 1 (%zu px)", (size_t)sd[0].h.n);
        snprintf(n2, sizeof n2, "roi 2 (%zu px)", (size_t)sd[1].h.n);
        plot_init(&p);
        p.title = title;
        p.xlabel = "intensity";
        p.ylabel = "count / peak";
        p.xmin = lo;
        p.xmax = hi;
        p.ymin = 0;
        p.ymax = 1.05;
        if (plot_add(&p, n1, edges, ny[0], (int)bins, PLOT_STEPS, &e)
            || plot_add(&p, n2, edges, ny[1], (int)bins, PLOT_STEPS, &e)
            || plot_render(&pix, &p, 800, 500, &e)
            || (sixel ? out_sixel_write_path(out, pix, 64, &e)
                      : out_png_write(out, pix, cli_cmdline, &e))) {
            rc = cli_fail(&e);
            goto done;
        }
    }
    FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
    if (json) {
        fprintf(fp, "{\"metric\": %.9g, \"similar\": %s, \"threshold\": %g, "
                "\"distance_rad\": %.9g, \"shift\": %.9g, \"rotation_rad\": %.9g, \"bins\": %ld, "
                "\"range\": [%.9g, %.9g]", m.metric, similar ? "true" : "false", TURN_SIMILAR,
                m.dist, m.shift, m.rotation, bins, lo, hi);
        for (int s = 0; s < 2; s++) {
            fprintf(fp, ", \"roi%d\": {\"kind\": \"%s\", \"pixels\": %llu, \"mean\": %.9g, "
                    "\"sd\": %.9g, \"vertices\": %d, \"counts\": [", s + 1,
                    roi_kind_name(sd[s].kind), (unsigned long long)sd[s].h.n, sd[s].h.mean,
                    sd[s].h.sd, sd[s].tf.n);
            for (int i = 0; i < bins; i++) {
                fprintf(fp, "%s%llu", i ? ", " : "", (unsigned long long)sd[s].h.count[i]);
            }
            fprintf(fp, "]}");
        }
        fprintf(fp, "}\n");
    } else {
        fprintf(fp, "metric %.4f: %s (below %.1f is similar); distance %.4g rad, %llu and %llu "
                "pixels, %ld bins over %g..%g\n", m.metric, similar ? "similar" : "different",
                TURN_SIMILAR, m.dist, (unsigned long long)sd[0].h.n,
                (unsigned long long)sd[1].h.n, bins, lo, hi);
    }
done:
    if (cmp_done) {
        cmproi_free(&c);
    }
    for (int s = 0; s < 2; s++) {
        roi_free(roi[s]);
        img_free(sd[s].im);
        alloc_free(sd[s].mask);
        alloc_free(sd[s].count);
        alloc_free(ny[s]);
    }
    alloc_free(edges);
    pix_free(pix);
    return rc;
}
