/* cmd_rotate.c - `anamica rotate IN --quarter-turns K -o OUT`. */
#include <math.h>
#include <string.h>

#include "../alg/pctl.h"
#include "../alg/rot.h"
#include "cli.h"

static void
rotate_help(void)
{
    printf("usage: anamica rotate IN --quarter-turns K [--window LO:HI] [--json] -o OUT\n\n"
           "Turns a 2-D image by K x 90 degrees, counterclockwise as displayed (K < 0:\n"
           "clockwise), without resampling; spacing, position and edge letters follow.\n\n"
           "  --quarter-turns K  any whole number (taken modulo 4)\n"
           "  --window LO:HI     display window (default: 0.5 .. 99.5 percentiles)\n"
           "  -o OUT             OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii\n\n"
           "%s\n%s", cli_img_help, cli_input_help);
}

CLI_COMMAND(rotate, "turn a 2-D image by multiples of 90 degrees")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *k_s = NULL, *v;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_WINDOW | CLI_OUT_JSON | CLI_OUT_LABELS);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            rotate_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--quarter-turns", &v)) {
            k_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "rotate", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1] && !(argv[i][1] >= '0' && argv[i][1] <= '9')) {
            return cli_usage("rotate", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *out = oo.out, *window_s = oo.window;
    bool json = oo.json, labels = oo.labels;
    long k = 0;
    if (in.in.n_paths == 0) {
        return cli_usage("rotate", "no input image given");
    }
    if (!k_s || !cli_parse_long(k_s, &k)) {
        return cli_usage("rotate", "--quarter-turns '%s' is not a whole number", k_s ? k_s : "");
    }
    if (!out) {
        return cli_usage("rotate", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    double lo = 0, hi = 0;
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("rotate", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    Img *im, *res = NULL;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    if (rot_quarter(&res, im, (int)(k % 4), &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    if (!window_s) {
        if (pctl_img(im, 0.5, 99.5, &lo, &hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (!(hi > lo)) {
            hi = (isfinite(lo) ? lo : (lo = 0)) + 1.0;
        }
    }
    rc = cli_img_write(out, res, lo, hi, labels);
    if (rc == CLI_OK && json) {
        FILE *fp = strcmp(out, "-") == 0 ? stderr : stdout;
        fprintf(fp, "{\"quarter_turns\": %ld, \"width\": %d, \"height\": %d, \"spacing\": [%.9g, "
                "%.9g], \"labels\": {\"left\": \"%s\", \"right\": \"%s\", \"top\": \"%s\", "
                "\"bottom\": \"%s\"}}\n", ((k % 4) + 4) % 4, res->w, res->h, res->spacing[0],
                res->spacing[1], res->edge[IMG_EDGE_LEFT], res->edge[IMG_EDGE_RIGHT],
                res->edge[IMG_EDGE_TOP], res->edge[IMG_EDGE_BOTTOM]);
    }
done:
    img_free(im);
    img_free(res);
    return rc;
}
