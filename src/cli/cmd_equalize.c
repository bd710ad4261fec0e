/* cmd_equalize.c - `anamica equalize IN [--range LO:HI] -o OUT`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/histeq.h"
#include "cli.h"

static double
equalize_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static int
equalize_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void
equalize_help(void)
{
    printf("usage: anamica equalize IN [--range LO:HI] [--window LO:HI] [--repeat N] [--json]\n"
           "                        -o OUT\n\n"
           "Histogram equalisation: the pixels inside the range (default: the image's\n"
           "min .. max) are spread over that same range through their cumulative\n"
           "histogram (%d bins); pixels outside it, NaN and Inf are kept as they are.\n"
           "A constant image or a range holding no pixel comes back unchanged.\n\n"
           "  --range LO:HI   the intensities to equalise (LO <= HI)\n"
           "  --window LO:HI  display window for PNG/sixel (default: the range)\n"
           "  --repeat N      run N times; --json reports the median seconds\n"
           "  --json          size, range and seconds (the equalisation alone)\n"
           "  -o OUT          OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii (floats)\n\n"
           "%s\n%s", HISTEQ_BINS, cli_img_help, cli_input_help);
}

CLI_COMMAND(equalize, "histogram equalisation of a 2-D image or of an intensity range")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *range_s = NULL, *v;
    CliOut oo;
    cli_out_init(&oo);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            equalize_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--range", &v)) {
            range_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "equalize", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("equalize", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *window_s = oo.window, *repeat_s = oo.repeat, *out = oo.out;
    bool json = oo.json, labels = oo.labels;
    if (in.in.n_paths == 0) {
        return cli_usage("equalize", "no input image given");
    }
    if (!out && !json) {
        return cli_usage("equalize", "no output given (-o OUT.png, -o -, or --json)");
    }
    double lo = NAN, hi = NAN, wlo = 0, whi = 0;
    long repeat = 1;
    if (range_s) {
        /* LO == HI is allowed here (nothing to spread); LO > HI is not */
        const char *c = strchr(range_s + (range_s[0] ? 1 : 0), ':');
        char a[64];
        size_t n = c ? (size_t)(c - range_s) : 0;
        if (!c || n >= sizeof a) {
            return cli_usage("equalize", "--range '%s' is not LO:HI", range_s);
        }
        memcpy(a, range_s, n);
        a[n] = '\0';
        if (!cli_parse_double(a, &lo) || !cli_parse_double(c + 1, &hi)) {
            return cli_usage("equalize", "--range '%s' is not LO:HI", range_s);
        }
        if (lo > hi) {
            return cli_usage("equalize", "--range '%s' has LO > HI", range_s);
        }
    }
    if (window_s && !cli_parse_range(window_s, &wlo, &whi)) {
        return cli_usage("equalize", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    if (!cli_parse_long(repeat_s, &repeat) || repeat < 1 || repeat > 100000) {
        return cli_usage("equalize", "--repeat '%s' is not 1 .. 100000", repeat_s);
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
        double t0 = equalize_now();
        rc = range_s ? histeq_range(&res, im, lo, hi, &e) : histeq_img(&res, im, &e);
        t[r] = equalize_now() - t0;
    }
    if (rc) {
        rc = cli_fail(&e);
        goto done;
    }
    qsort(t, (size_t)repeat, sizeof *t, equalize_cmp);
    if (!range_s) {
        img_range(im, &lo, &hi);
    }
    if (!window_s) {
        wlo = isfinite(lo) ? lo : 0;
        whi = isfinite(hi) && hi > wlo ? hi : wlo + 1;
    }
    if (out) {
        rc = cli_img_write(out, res, wlo, whi, labels);
    }
    if (rc == CLI_OK && json) {
        FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
        fprintf(fp, "{\"width\": %d, \"height\": %d, \"range\": [%.9g, %.9g], \"bins\": %d, "
                "\"window\": [%.9g, %.9g], \"repeat\": %ld, \"seconds\": %.9f}\n", res->w,
                res->h, isfinite(lo) ? lo : 0, isfinite(hi) ? hi : 0, HISTEQ_BINS, wlo, whi,
                repeat, t[repeat / 2]);
    }
done:
    free(t);
    img_free(im);
    img_free(res);
    return rc;
}
