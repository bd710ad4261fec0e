/* cmd_probe.c - `anamica probe IN --at X,Y [--json]`. */
#include <math.h>
#include <string.h>

#include "../alg/probe.h"
#include "cli.h"

static void
probe_help(void)
{
    printf("usage: anamica probe IN --at X,Y [--json]\n\n"
           "The value of pixel (X, Y) (0-based, x to the right, y down) and the gradient\n"
           "there (central differences, one-sided at the edges), per mm when the pixel\n"
           "spacing is known, else per pixel.  The direction is in degrees\n"
           "counterclockwise from the +x axis as displayed.\n\n%s\n%s",
           cli_img_help, cli_input_help);
}

CLI_COMMAND(probe, "value and gradient of a 2-D image at a pixel")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *at_s = NULL, *v;
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            probe_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--at", &v)) {
            at_s = v ? v : "";
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("probe", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    if (in.in.n_paths == 0) {
        return cli_usage("probe", "no input image given");
    }
    int x, y;
    char extra;
    if (!at_s || sscanf(at_s, "%d,%d%c", &x, &y, &extra) != 2) {
        return cli_usage("probe", "--at '%s' is not X,Y (whole pixel numbers)", at_s ? at_s : "");
    }
    Img *im;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    ProbePoint p;
    if (probe_point(&p, im, x, y, &e)) {
        img_free(im);
        return cli_fail(&e);
    }
    const char *unit = p.mm ? "mm" : "pixel";
    if (json) {
        printf("{\"x\": %d, \"y\": %d, \"value\": %.9g, \"gradient\": [%.9g, %.9g], "
               "\"magnitude\": %.9g, \"direction_deg\": %.6g, \"per\": \"%s\"", x, y, p.value,
               p.gx, p.gy, p.mag, p.angle_deg, unit);
        if (p.has_pos) {
            printf(", \"ras\": [%.6g, %.6g, %.6g]", p.ras[0], p.ras[1], p.ras[2]);
        }
        printf("}\n");
    } else {
        printf("pixel %d,%d: value %.6g\ngradient %.6g, %.6g per %s: magnitude %.6g, "
               "direction %.1f deg\n", x, y, p.value, p.gx, p.gy, unit, p.mag, p.angle_deg);
        if (p.has_pos) {
            printf("patient position (RAS mm): %.2f, %.2f, %.2f\n", p.ras[0], p.ras[1],
                   p.ras[2]);
        }
    }
    img_free(im);
    return CLI_OK;
}
