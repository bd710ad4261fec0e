/* cmd_profile.c - `anamica profile IN --from X0,Y0 --to X1,Y1 [--json] [-o PLOT]`. */
#include <math.h>
#include <string.h>

#include "../alg/probe.h"
#include "../core/pix.h"
#include "../io/rfile.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "../show/plot.h"
#include "cli.h"

static void
profile_help(void)
{
    printf("usage: anamica profile IN --from X0,Y0 --to X1,Y1 [--samples N] [--json]\n"
           "                       [-o PLOT.png] [--plot-size WxH]\n\n"
           "Intensity profile along a line segment: bilinear samples from (X0, Y0) to\n"
           "(X1, Y1) (pixel coordinates, fractions allowed, ends included); distance in mm\n"
           "when the pixel spacing is known, else in pixels (the output says which).\n"
           "Samples outside the image are NaN (null in JSON).  Without --json the\n"
           "samples are printed as text columns.\n\n"
           "  --samples N     number of samples (default: one per pixel of length, +1)\n"
           "  -o PLOT         the profile as a plot: PLOT.png, PLOT.six or - (sixel)\n"
           "  --plot-size WxH plot size in pixels (default 480x320)\n\n%s\n%s",
           cli_img_help, cli_input_help);
}

static bool
profile_point(const char *s, double *x, double *y)
{
    char a[64];
    const char *c = s ? strchr(s, ',') : NULL;
    if (!c || (size_t)(c - s) >= sizeof a) {
        return false;
    }
    memcpy(a, s, (size_t)(c - s));
    a[c - s] = '\0';
    return cli_parse_double(a, x) && cli_parse_double(c + 1, y);
}

static int
profile_plot_write(const char *path, const Pix *p)
{
    Err e;
    err_clear(&e);
    bool sixel = strcmp(path, "-") == 0 || rfile_has_suffix(path, ".six")
              || rfile_has_suffix(path, ".sixel");
    if (!sixel && !rfile_has_suffix(path, ".png")) {
        fprintf(stderr, "anamica: %s: a plot is written as .png, .six or - (sixel)\n", path);
        return CLI_USAGE;
    }
    int rc = sixel ? out_sixel_write_path(path, p, 64, &e)
                   : out_png_write(path, p, cli_cmdline, &e);
    return rc ? cli_fail(&e) : CLI_OK;
}

CLI_COMMAND(profile, "intensity profile along a line on a 2-D image, as numbers or a plot")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *from_s = NULL, *to_s = NULL, *n_s = "0", *size_s = "480x320", *v;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_JSON);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            profile_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--from", &v)) {
            from_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--to", &v)) {
            to_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--samples", &v)) {
            n_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--plot-size", &v)) {
            size_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "profile", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("profile", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *out = oo.out;
    bool json = oo.json;
    double x0, y0, x1, y1;
    long n;
    int pw, ph;
    char extra;
    if (in.in.n_paths == 0) {
        return cli_usage("profile", "no input image given");
    }
    if (!profile_point(from_s, &x0, &y0) || !profile_point(to_s, &x1, &y1)) {
        return cli_usage("profile", "--from and --to need X,Y pixel coordinates");
    }
    if (!cli_parse_long(n_s, &n) || n < 0 || n > PROBE_SAMPLES_MAX) {
        return cli_usage("profile", "--samples '%s' is not 2 .. %d", n_s, PROBE_SAMPLES_MAX);
    }
    if (sscanf(size_s, "%dx%d%c", &pw, &ph, &extra) != 2) {
        return cli_usage("profile", "--plot-size '%s' is not WxH", size_s);
    }
    Img *im;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    ProbeProfile pr;
    Pix *pix = NULL;
    if (probe_profile(&pr, im, x0, y0, x1, y1, (int)n, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    const char *unit = pr.mm ? "mm" : "pixels";
    if (out) {
        Plot p;
        char title[128];
        snprintf(title, sizeof title, "profile %g,%g - %g,%g", x0, y0, x1, y1);
        plot_init(&p);
        p.title = title;
        p.xlabel = pr.mm ? "distance (mm)" : "distance (pixels)";
        p.ylabel = "intensity";
        if (plot_add(&p, NULL, pr.t, pr.v, pr.n, pr.n <= 40 ? PLOT_LINESPOINTS : PLOT_LINES, &e)
            || plot_render(&pix, &p, pw, ph, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        rc = profile_plot_write(out, pix);
        if (rc) {
            goto done;
        }
    }
    FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
    if (json) {
        fprintf(fp, "{\"from\": [%.9g, %.9g], \"to\": [%.9g, %.9g], \"unit\": \"%s\", "
                "\"length\": %.9g, \"samples\": %d, \"distance\": [", x0, y0, x1, y1, unit,
                pr.length, pr.n);
        for (int i = 0; i < pr.n; i++) {
            fprintf(fp, "%s%.9g", i ? ", " : "", pr.t[i]);
        }
        fprintf(fp, "], \"value\": [");
        for (int i = 0; i < pr.n; i++) {
            if (isfinite(pr.v[i])) {
                fprintf(fp, "%s%.9g", i ? ", " : "", pr.v[i]);
            } else {
                fprintf(fp, "%snull", i ? ", " : "");
            }
        }
        fprintf(fp, "]}\n");
    } else if (!out) {
        fprintf(fp, "# distance (%s) x y value\n", unit);
        for (int i = 0; i < pr.n; i++) {
            fprintf(fp, "%.6g %.6g %.6g %.9g\n", pr.t[i], pr.x[i], pr.y[i], pr.v[i]);
        }
    }
done:
    pix_free(pix);
    probe_profile_free(&pr);
    img_free(im);
    return rc;
}
