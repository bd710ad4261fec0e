/* cmd_zoom.c - `anamica zoom IN --size WxH -o OUT`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/pctl.h"
#include "../alg/zoom.h"
#include "cli.h"

static double
zoom_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static int
zoom_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void
zoom_help(void)
{
    printf("usage: anamica zoom IN --size WxH [--window LO:HI] [--repeat N] [--json] -o OUT\n\n"
           "Resizes a 2-D image to W x H pixels by bilinear interpolation (pixel centres\n"
           "aligned, edges clamped, NaN stays NaN); spacing and position follow.\n\n"
           "  --size WxH      output size, 1 .. %d each (e.g. 1024x1024)\n"
           "  --window LO:HI  display window (default: 0.5 .. 99.5 percentiles)\n"
           "  --repeat N      run N times; --json reports the median seconds\n"
           "  -o OUT          OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii (floats)\n\n"
           "%s\n%s", IMG_DIM_MAX, cli_img_help, cli_input_help);
}

CLI_COMMAND(zoom, "resize a 2-D image to any size (bilinear)")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *size_s = NULL, *v;
    CliOut oo;
    cli_out_init(&oo);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            zoom_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            size_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "zoom", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("zoom", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *window_s = oo.window, *repeat_s = oo.repeat, *out = oo.out;
    bool json = oo.json, labels = oo.labels;
    if (in.in.n_paths == 0) {
        return cli_usage("zoom", "no input image given");
    }
    int w = 0, h = 0;
    char extra;
    if (!size_s || sscanf(size_s, "%dx%d%c", &w, &h, &extra) != 2 || w < 1 || h < 1
        || w > IMG_DIM_MAX || h > IMG_DIM_MAX) {
        return cli_usage("zoom", "--size '%s' is not WxH with sides 1 .. %d",
                         size_s ? size_s : "", IMG_DIM_MAX);
    }
    if (!out && !json) {
        return cli_usage("zoom", "no output given (-o OUT.png, -o -, or --json)");
    }
    double lo = 0, hi = 0;
    long repeat = 1;
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("zoom", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    if (!cli_parse_long(repeat_s, &repeat) || repeat < 1 || repeat > 100000) {
        return cli_usage("zoom", "--repeat '%s' is not 1 .. 100000", repeat_s);
    }
    Img *im, *res = NULL;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    double *t = calloc((size_t)repeat, sizeof *t);
    if (!t) {
        img_free(im);
        fprintf(stderr, "anamica: out of memory\n");
        return CLI_ERROR;
    }
    for (long r = 0; r < repeat && rc == 0; r++) {
        img_free(res);
        res = NULL;
        double t0 = zoom_now();
        rc = zoom_bilinear(&res, im, w, h, &e);
        t[r] = zoom_now() - t0;
    }
    if (rc) {
        rc = cli_fail(&e);
        goto done;
    }
    qsort(t, (size_t)repeat, sizeof *t, zoom_cmp);
    if (!window_s) {
        if (pctl_img(im, 0.5, 99.5, &lo, &hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (!(hi > lo)) {
            hi = (isfinite(lo) ? lo : (lo = 0)) + 1.0;
        }
    }
    if (out) {
        rc = cli_img_write(out, res, lo, hi, labels);
    }
    if (rc == CLI_OK && json) {
        FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
        fprintf(fp, "{\"width\": %d, \"height\": %d, \"spacing\": [%.9g, %.9g], \"repeat\": %ld, "
                "\"seconds\": %.9f}\n", res->w, res->h, res->spacing[0], res->spacing[1],
                repeat, t[repeat / 2]);
    }
done:
    free(t);
    img_free(im);
    img_free(res);
    return rc;
}
