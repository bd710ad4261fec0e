/* cmd_window.c - `anamica window IN --range LO:HI [--outside] -o OUT`: intensity editing. */
#include <string.h>
#include <time.h>

#include "../alg/iwin.h"
#include "cli.h"

static void
window_help(void)
{
    printf("usage: anamica window IN --range LO:HI [--outside] [--json] -o OUT\n\n"
           "Intensity-domain editing: keeps the pixels whose values lie in [LO, HI] and\n"
           "stretches them to the display range 0..255 (255 * (v - LO) / (HI - LO)), so\n"
           "that range gets the whole contrast.  With --outside it keeps the pixels\n"
           "below LO or above HI instead, mapping their own range [min, max] to 0..255.\n"
           "Pixels not kept become 'no data' (NaN, drawn in the outside colour, dark\n"
           "blue), so they are not mistaken for black.  The output values are 0..255\n"
           "floats (kept in .mha/.nii outputs).  See doc/calc.md.\n\n"
           "  --range LO:HI  the intensity window, in the image's units (LO < HI)\n"
           "  --outside      keep the pixels outside the window\n"
           "  --json         print the number of pixels kept and the seconds it took\n"
           "  -o OUT         OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii\n\n%s",
           cli_img_help);
}

CLI_COMMAND(window, "keep the pixels inside (or outside) an intensity window, normalised")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *range_s = NULL, *v;
    bool outside = false;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_JSON);
    int oc;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            window_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--range", &v)) {
            range_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "window", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_flag(argv, &i, "--outside")) {
            outside = true;
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("window", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *out = oo.out;
    bool json = oo.json;
    if (in.in.n_paths == 0) {
        return cli_usage("window", "no IN given");
    }
    if (!range_s) {
        return cli_usage("window", "no --range LO:HI given (e.g. --range -160:240)");
    }
    if (!out) {
        return cli_usage("window", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    double lo, hi;
    if (!cli_parse_range(range_s, &lo, &hi)) {
        return cli_usage("window", "--range '%s' is not LO:HI with LO < HI (e.g. -160:240)",
                         range_s);
    }
    Img *im, *res = NULL;
    int rc = cli_img_load(&in, &im);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    size_t kept = 0;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (iwin_apply(&res, im, lo, hi, outside, &kept, &e)) {
        err_wrap(&e, "window");
        rc = cli_fail(&e);
        goto done;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    rc = cli_img_write(out, res, 0.0, 255.0, true);
    if (rc == CLI_OK && json) {
        double s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        fprintf(strcmp(out, "-") == 0 ? stderr : stdout, "{\"range\": [%.9g, %.9g], "
                "\"outside\": %s, \"width\": %d, \"height\": %d, \"kept\": %zu, \"seconds\": "
                "%.9g}\n", lo, hi, outside ? "true" : "false", res->w, res->h, kept, s);
    }
done:
    img_free(im);
    img_free(res);
    return rc;
}
