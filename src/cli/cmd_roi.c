/* cmd_roi.c - `anamica roi IN --rect|--poly|--circle|--bspline ... [--outside] [--crop] -o OUT`. */
#include <math.h>
#include <string.h>

#include "../alg/pctl.h"
#include "../alg/roi.h"
#include "cli.h"

static void
roi_help(void)
{
    printf("usage: anamica roi IN (--rect X0,Y0,X1,Y1 | --poly 'X,Y;X,Y;...' |\n"
           "                  --circle X,Y,R | --bspline 'X,Y;X,Y;...')\n"
           "                  [--outside] [--crop] [--window LO:HI] [--json] -o OUT\n\n"
           "Spatial editing: keeps the pixels inside a region of interest (or, with\n"
           "--outside, those outside it); the others become 'no data' (NaN, drawn in\n"
           "the outside colour).  Coordinates are pixels of the image as displayed: x\n"
           "to the right, y down, integer values at pixel centres (0,0 is the centre of\n"
           "the top-left pixel).  A pixel is in the ROI when its centre is:\n"
           "  --rect     X0 <= x <= X1 and Y0 <= y <= Y1 (edges included)\n"
           "  --circle   within R of X,Y\n"
           "  --poly     inside the polygon by the even-odd rule (a self-intersecting\n"
           "             polygon is accepted; --json reports it)\n"
           "  --bspline  inside the closed cubic B-spline through the points (it must not\n"
           "             cross itself)\n"
           "Quote point lists: ';' separates commands in the shell.  See doc/calc.md.\n\n"
           "  --crop         crop to the bounding box of the ROI's pixels\n"
           "  --window LO:HI display window (default: the input's 0.5 and 99.5\n"
           "                 percentiles, so the ROI looks as in the whole image)\n"
           "  --json         print the kind, pixel count, bounding box and size\n"
           "  -o OUT         OUT.png, OUT.six, - (sixel), or OUT.mha / OUT.nii\n\n%s",
           cli_img_help);
}

CLI_COMMAND(roi, "keep the pixels inside (or outside) a rectangle, polygon, circle or B-spline")
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *spec = NULL, *v;
    RoiKind kind = ROI_KIND_COUNT;
    bool outside = false, crop = false;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_WINDOW | CLI_OUT_JSON);
    int oc;
    static const char *const opts[ROI_KIND_COUNT] = { "--rect", "--poly", "--circle",
                                                      "--bspline" };
    for (int i = 1; i < argc; i++) {
        bool got = false;
        if (cli_is_help(argv[i])) {
            roi_help();
            return CLI_OK;
        }
        for (int k = 0; k < ROI_KIND_COUNT && !got; k++) {
            if (cli_opt(argv, argc, &i, opts[k], &v)) {
                if (kind != ROI_KIND_COUNT) {
                    return cli_usage("roi", "give one ROI (%s and %s both given)", opts[kind],
                                     opts[k]);
                }
                kind = (RoiKind)k;
                spec = v ? v : "";
                got = true;
            }
        }
        if (got) {
            continue;
        } else if ((oc = cli_out_opt(&oo, "roi", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_flag(argv, &i, "--outside")) {
            outside = true;
        } else if (cli_flag(argv, &i, "--crop")) {
            crop = true;
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("roi", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < (int)(sizeof in.in.paths / sizeof in.in.paths[0])) {
            in.in.paths[in.in.n_paths++] = argv[i];
        }
    }
    const char *out = oo.out, *window_s = oo.window;
    bool json = oo.json;
    if (in.in.n_paths == 0) {
        return cli_usage("roi", "no IN given");
    }
    if (kind == ROI_KIND_COUNT) {
        return cli_usage("roi", "no ROI given (--rect, --poly, --circle or --bspline)");
    }
    if (!out) {
        return cli_usage("roi", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    double lo = 0, hi = 0;
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("roi", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    Err e;
    err_clear(&e);
    Roi *roi;
    int rc = roi_parse(&roi, kind, spec, &e);
    if (rc) {
        err_wrap(&e, "roi");
        return rc == ERR_USAGE ? cli_usage("roi", "%s", e.msg) : cli_fail(&e);
    }
    Img *im = NULL, *res = NULL;
    if ((rc = cli_img_load(&in, &im)) != CLI_OK) {
        goto done;
    }
    if (!window_s) {
        if (pctl_img(im, 0.5, 99.5, &lo, &hi, &e)) {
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
    int box[4];
    size_t count;
    if (roi_apply(&res, im, roi, outside, crop, box, &count, &e)) {
        err_wrap(&e, "roi");
        rc = cli_fail(&e);
        goto done;
    }
    rc = cli_img_write(out, res, lo, hi, !crop);
    if (rc == CLI_OK && json) {
        fprintf(strcmp(out, "-") == 0 ? stderr : stdout, "{\"kind\": \"%s\", \"outside\": %s, "
                "\"crop\": %s, \"pixels\": %zu, \"box\": [%d, %d, %d, %d], \"width\": %d, "
                "\"height\": %d, \"self_intersecting\": %s}\n", roi_kind_name(kind),
                outside ? "true" : "false", crop ? "true" : "false", count, box[0], box[1],
                box[2], box[3], res->w, res->h, roi_self_intersects(roi) ? "true" : "false");
    }
done:
    img_free(im);
    img_free(res);
    roi_free(roi);
    return rc;
}
