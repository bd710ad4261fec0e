/* cmd_filter.c - `anamica filter IN --op OP [...] -o OUT`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/filt.h"
#include "../alg/pctl.h"
#include "cli.h"

static void
filter_help(void)
{
    printf("usage: anamica filter IN --op OP [--sigma S] [--size K] [--amount A]\n"
           "                      [--component mag|x|y] [--neighbours 4|8] [--window LO:HI]\n"
           "                      [--threads N] [--repeat N] [--json] -o OUT\n\n"
           "Filters a 2-D image.  Floats throughout; border rule: replicate (samples\n"
           "outside the image take the nearest edge pixel's value); NaN spreads.\n\n"
           "  --op gaussian   Gaussian smoothing, --sigma S pixels (default 1)\n"
           "  --op lowpass    box mean, --size K (odd, default 3)\n"
           "  --op invgauss   unsharp masking: in + A*(in - gaussian(in)), --sigma S\n"
           "                  (default 2) --amount A (default 1)\n"
           "  --op highpass   in - lowpass(in), --size K (default 3)\n"
           "  --op sobel      Sobel edges: --component mag (default), x or y\n"
           "  --op laplacian  Laplacian, --neighbours 4 (default, 5-point) or 8\n"
           "  --window LO:HI  display window for PNG/sixel output (default: the 0.5 and\n"
           "                  99.5 percentiles of the result)\n"
           "  --threads N     worker threads (default 1)\n"
           "  --repeat N      run the filter N times; --json reports the median seconds\n"
           "  --json          print the result's size, range, window and seconds (the\n"
           "                  filter alone, without reading or writing files)\n"
           "  -o OUT          OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii (floats)\n\n"
           "%s\n%s", cli_img_help, cli_input_help);
}

static double
filter_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static int
filter_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef enum { OP_GAUSS, OP_LOW, OP_INVG, OP_HIGH, OP_SOBEL, OP_LAP, OP_COUNT } FilterOp;
static const char *const filter_ops[OP_COUNT] = {
    "gaussian", "lowpass", "invgauss", "highpass", "sobel", "laplacian",
};

CLI_COMMAND(filter, "2-D filters: gaussian, lowpass, invgauss, highpass, sobel, laplacian")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *op_s = NULL, *sigma_s = NULL, *size_s = NULL, *amount_s = NULL, *comp_s = "mag";
    const char *nb_s = "4", *threads_s = "1", *v;
    CliOut oo;
    cli_out_init(&oo);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            filter_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--op", &v)) {
            op_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--sigma", &v)) {
            sigma_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            size_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--amount", &v)) {
            amount_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--component", &v)) {
            comp_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--neighbours", &v)
                   || cli_opt(argv, argc, &i, "--neighbors", &v)) {
            nb_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--threads", &v)) {
            threads_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "filter", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("filter", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *window_s = oo.window, *repeat_s = oo.repeat, *out = oo.out;
    bool json = oo.json, labels = oo.labels;
    if (in.in.n_paths == 0) {
        return cli_usage("filter", "no input image given");
    }
    if (!op_s) {
        return cli_usage("filter", "no --op given (gaussian, lowpass, invgauss, highpass, "
                         "sobel, laplacian)");
    }
    int op = 0;
    while (op < OP_COUNT && strcmp(op_s, filter_ops[op]) != 0) {
        op++;
    }
    if (op == OP_COUNT) {
        return cli_usage("filter", "--op '%s' is not gaussian, lowpass, invgauss, highpass, "
                         "sobel or laplacian", op_s);
    }
    if (!out && !json) {
        return cli_usage("filter", "no output given (-o OUT.png, -o - for the terminal, or "
                         "--json)");
    }
    double sigma = op == OP_INVG ? 2.0 : 1.0, amount = 1.0, lo = 0, hi = 0;
    long size = 3, nb = 4, threads = 1, repeat = 1;
    if (sigma_s && (!cli_parse_double(sigma_s, &sigma) || sigma < 0 || sigma > FILT_SIGMA_MAX)) {
        return cli_usage("filter", "--sigma '%s' is not a number of pixels, 0 .. %g", sigma_s,
                         FILT_SIGMA_MAX);
    }
    if (size_s && (!cli_parse_long(size_s, &size) || size < 1 || size % 2 == 0
                   || size > FILT_SIZE_MAX)) {
        return cli_usage("filter", "--size '%s' is not an odd number 1 .. %d", size_s,
                         FILT_SIZE_MAX);
    }
    if (amount_s && !cli_parse_double(amount_s, &amount)) {
        return cli_usage("filter", "--amount '%s' is not a number", amount_s);
    }
    FiltSobel comp = filt_sobel_from_name(comp_s);
    if (comp == FILT_SOBEL_COUNT) {
        return cli_usage("filter", "--component '%s' is not mag, x or y", comp_s);
    }
    if (!cli_parse_long(nb_s, &nb) || (nb != 4 && nb != 8)) {
        return cli_usage("filter", "--neighbours '%s' is not 4 or 8", nb_s);
    }
    if (!cli_parse_long(threads_s, &threads) || threads < 1 || threads > 16) {
        return cli_usage("filter", "--threads '%s' is not 1 .. 16", threads_s);
    }
    if (!cli_parse_long(repeat_s, &repeat) || repeat < 1 || repeat > 100000) {
        return cli_usage("filter", "--repeat '%s' is not 1 .. 100000", repeat_s);
    }
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("filter", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    Img *im, *res = NULL;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    filt_threads_set((int)threads);
    double *t = calloc((size_t)repeat, sizeof *t);
    if (!t) {
        img_free(im);
        fprintf(stderr, "anamica: out of memory\n");
        return CLI_ERROR;
    }
    for (long r = 0; r < repeat && rc == 0; r++) {
        img_free(res);
        res = NULL;
        double t0 = filter_now();
        switch (op) {
        case OP_GAUSS:
            rc = filt_gauss(&res, im, sigma, &e);
            break;
        case OP_LOW:
            rc = filt_lowpass(&res, im, (int)size, &e);
            break;
        case OP_INVG:
            rc = filt_invgauss(&res, im, sigma, amount, &e);
            break;
        case OP_HIGH:
            rc = filt_highpass(&res, im, (int)size, &e);
            break;
        case OP_SOBEL:
            rc = filt_sobel(&res, im, comp, &e);
            break;
        default:
            rc = filt_laplace(&res, im, (int)nb, &e);
            break;
        }
        t[r] = filter_now() - t0;
    }
    if (rc) {
        rc = cli_fail(&e);
        goto done;
    }
    qsort(t, (size_t)repeat, sizeof *t, filter_cmp);
    if (!window_s) {
        if (pctl_img(res, 0.5, 99.5, &lo, &hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (!(hi > lo)) {
            hi = (isfinite(lo) ? lo : (lo = 0)) + 1.0; /* a constant result */
        }
    }
    if (out) {
        rc = cli_img_write(out, res, lo, hi, labels);
    }
    if (rc == CLI_OK && json) {
        double mn, mx;
        img_range(res, &mn, &mx);
        FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
        fprintf(fp, "{\"op\": \"%s\", \"width\": %d, \"height\": %d, \"spacing\": [%.9g, %.9g], "
                "\"min\": %.9g, \"max\": %.9g, \"window\": [%.9g, %.9g], \"threads\": %ld, "
                "\"simd\": %s, \"repeat\": %ld, \"seconds\": %.9f}\n", filter_ops[op], res->w,
                res->h, res->spacing[0], res->spacing[1], isfinite(mn) ? mn : 0,
                isfinite(mx) ? mx : 0, lo, hi, threads, filt_simd_active() ? "true" : "false",
                repeat, t[repeat / 2]);
    }
done:
    free(t);
    img_free(im);
    img_free(res);
    return rc;
}
