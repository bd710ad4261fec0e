/* cmd_calc.c - `anamica calc 'b = a + sobel(a)' a=IN1 [c=IN2 ...] -o OUT`: image algebra. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/calc.h"
#include "../alg/pctl.h"
#include "cli.h"

static void
calc_help(void)
{
    printf("usage: anamica calc EXPR NAME=IN [NAME=IN ...] [--window LO:HI] [--json]\n"
           "                    [--repeat N] [--axis A --index N] -o OUT\n\n"
           "Image algebra over named 2-D images and numbers, e.g.\n"
           "  anamica calc 'b = a + sobel(a)' a=samples/CT_small.dcm -o b.png\n"
           "  anamica calc 'm = gauss(a, 2); b = clamp(a - m, -50, 50)' a=IN -o b.mha\n"
           "Operators + - * / (usual precedence, left to right), unary minus,\n"
           "parentheses, numbers (2, 0.5, 1e-3), statements separated by ';', each\n"
           "optionally naming its result (NAME = ...); the last one is the output.  An\n"
           "image with a number applies the number to every pixel; images must have the\n"
           "same size.  IEEE arithmetic: x/0 is +-Inf, 0/0 and NaN give NaN (no data).\n"
           "Functions: %s.\n"
           "The grammar and the rules: doc/calc.md.\n\n"
           "  NAME=IN        an input image and its name in EXPR (letters, digits, _);\n"
           "                 --axis/--index/--neurological apply to every volume input\n"
           "  --window LO:HI display window for PNG/sixel (default: 0.5 and 99.5\n"
           "                 percentiles of the result)\n"
           "  --json         print the output's name, size, range and the seconds the\n"
           "                 evaluation took (not reading or writing files)\n"
           "  --repeat N     evaluate N times in this process; seconds is the median\n"
           "  -o OUT         OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii (floats)\n\n%s",
           calc_function_list(), cli_img_help);
}

static double
calc_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int
calc_dcmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

enum { CALC_CLI_MAX_IN = 64, CALC_CLI_MAX_REPEAT = 10000 };

CLI_COMMAND(calc, "image algebra: 'b = a + sobel(a)' over named images")
{
    CliImgIn opt;
    memset(&opt, 0, sizeof opt);
    const char *expr = NULL;
    const char *paths[CALC_CLI_MAX_IN];
    char names[CALC_CLI_MAX_IN][CALC_NAME_MAX + 1];
    int n_in = 0, oc;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_WINDOW | CLI_OUT_REPEAT | CLI_OUT_JSON);
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            calc_help();
            return CLI_OK;
        } else if ((oc = cli_out_opt(&oo, "calc", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_img_opt(&opt, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1] && !expr) {
            /* an expression may start with '-' ("-a"); an option may not be unknown */
            if (argv[i][1] == '-') {
                return cli_usage("calc", "unknown option '%s'", argv[i]);
            }
            expr = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("calc", "unknown option '%s'", argv[i]);
        } else if (!expr) {
            expr = argv[i];
        } else {
            const char *eq = strchr(argv[i], '=');
            size_t nl = eq ? (size_t)(eq - argv[i]) : 0;
            if (!eq || nl == 0 || nl > CALC_NAME_MAX || !eq[1]) {
                return cli_usage("calc", "'%s' is not NAME=IN (e.g. a=scan.nii.gz)", argv[i]);
            }
            if (n_in == CALC_CLI_MAX_IN) {
                return cli_usage("calc", "more than %d inputs", CALC_CLI_MAX_IN);
            }
            memcpy(names[n_in], argv[i], nl);
            names[n_in][nl] = '\0';
            if (!calc_name_ok(names[n_in])) {
                return cli_usage("calc", "'%s' cannot name an image: use letters, digits and "
                                 "_, not starting with a digit, and not a function name",
                                 names[n_in]);
            }
            paths[n_in++] = eq + 1;
        }
    }
    const char *out = oo.out, *window_s = oo.window, *repeat_s = oo.repeat;
    bool json = oo.json;
    if (!expr) {
        return cli_usage("calc", "no expression given (e.g. 'b = a + sobel(a)' a=IN)");
    }
    if (!out) {
        return cli_usage("calc", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    if (opt.in.n_paths) {
        return cli_usage("calc", "inputs are given as NAME=IN (e.g. a=%s)", opt.in.paths[0]);
    }
    double lo = 0, hi = 0;
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("calc", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    long repeat = 1;
    if (!cli_parse_long(repeat_s, &repeat) || repeat < 1 || repeat > CALC_CLI_MAX_REPEAT) {
        return cli_usage("calc", "--repeat '%s' is not a count from 1 to %d", repeat_s,
                         CALC_CLI_MAX_REPEAT);
    }
    Err e;
    err_clear(&e);
    CalcProg *prog;
    if (calc_parse(&prog, expr, &e)) {
        return cli_fail(&e);
    }
    Img *imgs[CALC_CLI_MAX_IN];
    const char *nm[CALC_CLI_MAX_IN];
    int rc = CLI_OK, loaded = 0;
    Img *res = NULL;
    double *times = NULL;
    for (; loaded < n_in; loaded++) {
        CliImgIn one = opt;
        one.in.paths[0] = paths[loaded];
        one.in.n_paths = 1;
        nm[loaded] = names[loaded];
        if ((rc = cli_img_load(&one, &imgs[loaded])) != CLI_OK) {
            goto done;
        }
    }
    times = calloc((size_t)repeat, sizeof *times);
    if (!times) {
        err_set(&e, ERR_NOMEM, "calc: no memory for %ld timings", repeat);
        rc = cli_fail(&e);
        goto done;
    }
    for (long r = 0; r < repeat; r++) {
        img_free(res);
        res = NULL;
        double t0 = calc_now();
        if (calc_eval(&res, prog, nm, (const Img *const *)imgs, n_in, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        times[r] = calc_now() - t0;
    }
    qsort(times, (size_t)repeat, sizeof *times, calc_dcmp);
    double rlo, rhi;
    img_range(res, &rlo, &rhi);
    if (!window_s) {
        if (pctl_img(res, 0.5, 99.5, &lo, &hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (isnan(lo)) {
            lo = 0;
            hi = 1;
        } else if (!(hi > lo)) {
            hi = lo + 1.0;
        }
    }
    rc = cli_img_write(out, res, lo, hi, true);
    if (rc == CLI_OK && json) {
        FILE *fp = strcmp(out, "-") == 0 ? stderr : stdout;
        const char *on = calc_output_name(prog);
        fprintf(fp, "{\"output\": ");
        cli_json_str(fp, on ? on : "");
        fprintf(fp, ", \"expression\": ");
        cli_json_str(fp, expr);
        fprintf(fp, ", \"width\": %d, \"height\": %d", res->w, res->h);
        if (isnan(rlo)) {
            fprintf(fp, ", \"range\": null");
        } else {
            fprintf(fp, ", \"range\": [%.9g, %.9g]", rlo, rhi);
        }
        fprintf(fp, ", \"window\": [%.9g, %.9g], \"repeat\": %ld, \"seconds\": %.9g}\n", lo, hi,
                repeat, times[repeat / 2]);
    }
done:
    free(times);
    img_free(res);
    for (int i = 0; i < loaded; i++) {
        img_free(imgs[i]);
    }
    calc_free(prog);
    return rc;
}
