/* cmd_slice.c - `anamica slice FILE --axis A --index N [--window LO:HI] -o OUT`. */
#include <math.h>
#include <string.h>

#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/zoom.h"
#include "../core/alloc.h"
#include "cli.h"

static void
slice_help(void)
{
    printf("usage: anamica slice FILE [--axis axial|coronal|sagittal] [--index N]\n"
           "                     [--window LO:HI] [--neurological] [--zoom F]\n"
           "                     [--no-labels] [--native] [--json] -o OUT\n\n"
           "An orthogonal slice, shown in the radiological convention by default: axial\n"
           "and coronal slices have the patient's right on the left of the image (as if\n"
           "facing the patient); --neurological puts the patient's right on the right.\n"
           "Sagittal slices have anterior on the left.  Orientation letters are drawn at\n"
           "the edges (--no-labels to leave them out) and printed with --json.\n\n"
           "  --axis A       axial (default), coronal or sagittal (ax, cor, sag)\n"
           "  --index N      voxel index along the cut axis (default: the middle)\n"
           "  --window LO:HI display window in the scan's units (default: the 0.5 and\n"
           "                 99.5 percentiles of the volume)\n"
           "  --zoom F       magnify by F (bilinear), e.g. for small slices\n"
           "  --native       keep one pixel per voxel even when voxels are not square\n"
           "                 (by default the image is resampled to square pixels)\n"
           "  -o OUT         OUT.png, OUT.six, - (sixel to the terminal), or OUT.mha /\n"
           "                 OUT.nii (float values and spacing kept, no window)\n\n%s",
           cli_input_help);
}

static void
slice_json(FILE *fp, const Img *im, OsliceAxis ax, long index, long count, OsliceConv conv,
           double lo, double hi)
{
    fprintf(fp, "{\"axis\": \"%s\", \"index\": %ld, \"count\": %ld, \"convention\": \"%s\", "
            "\"width\": %d, \"height\": %d, \"spacing\": [%.9g, %.9g], \"window\": [%.9g, "
            "%.9g], \"labels\": {\"left\": \"%s\", \"right\": \"%s\", \"top\": \"%s\", "
            "\"bottom\": \"%s\"}, \"origin\": [%.9g, %.9g, %.9g], \"ux\": [%.9g, %.9g, %.9g], "
            "\"uy\": [%.9g, %.9g, %.9g]}\n", oslice_axis_name(ax), index, count,
            conv == OSLICE_RADIOLOGICAL ? "radiological" : "neurological", im->w, im->h,
            im->spacing[0], im->spacing[1], lo, hi, im->edge[IMG_EDGE_LEFT],
            im->edge[IMG_EDGE_RIGHT], im->edge[IMG_EDGE_TOP], im->edge[IMG_EDGE_BOTTOM],
            im->org[0], im->org[1], im->org[2], im->ux[0], im->ux[1], im->ux[2], im->uy[0],
            im->uy[1], im->uy[2]);
}

CLI_COMMAND(slice, "an orthogonal slice (axial, coronal, sagittal) as PNG or sixel")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *axis_s = "axial", *index_s = NULL, *zoom_s = NULL, *v;
    bool native = false;
    CliOut oo;
    cli_out_init_only(&oo, CLI_OUT_FILE | CLI_OUT_WINDOW | CLI_OUT_JSON | CLI_OUT_LABELS);
    int oc;
    OsliceConv conv = OSLICE_RADIOLOGICAL;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            slice_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--axis", &v)) {
            axis_s = v;
        } else if (cli_opt(argv, argc, &i, "--index", &v)) {
            index_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--zoom", &v)) {
            zoom_s = v ? v : "";
        } else if ((oc = cli_out_opt(&oo, "slice", argv, argc, &i)) != 0) {
            if (oc < 0) {
                return -oc;
            }
        } else if (cli_flag(argv, &i, "--native")) {
            native = true;
        } else if (cli_flag(argv, &i, "--neurological")) {
            conv = OSLICE_NEUROLOGICAL;
        } else if (cli_flag(argv, &i, "--radiological")) {
            conv = OSLICE_RADIOLOGICAL;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("slice", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    const char *out = oo.out, *window_s = oo.window;
    bool json = oo.json, labels = oo.labels;
    if (in.n_paths == 0) {
        return cli_usage("slice", "no FILE given");
    }
    if (!out) {
        return cli_usage("slice", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    OsliceAxis ax = oslice_axis_from_name(axis_s);
    if (ax == OSLICE_COUNT) {
        return cli_usage("slice", "--axis '%s' is not axial, coronal or sagittal",
                         axis_s ? axis_s : "");
    }
    double lo = 0, hi = 0, zoom = 1.0;
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("slice", "--window '%s' is not LO:HI with LO < HI (e.g. -160:240)",
                         window_s);
    }
    if (zoom_s && (!cli_parse_double(zoom_s, &zoom) || zoom <= 0 || zoom > 64)) {
        return cli_usage("slice", "--zoom '%s' is not a factor between 0 and 64", zoom_s);
    }
    long index = -1;
    if (index_s && !cli_parse_long(index_s, &index)) {
        return cli_usage("slice", "--index '%s' is not a whole number", index_s);
    }
    Vol *vol;
    int rc = cli_input_load(&in, &vol);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    Img *im = NULL, *tmp = NULL;
    long count = oslice_count(vol, ax);
    if (!index_s) {
        index = count / 2;
    }
    if (oslice_extract(&im, vol, ax, index, conv, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    if (!window_s) {
        if (pctl_vol(vol, 0.5, 99.5, &lo, &hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (!(hi > lo)) {
            hi = lo + 1.0; /* a constant volume: show it mid-grey-free, as black */
        }
    }
    if (!native) {
        if (zoom_square_pixels(&tmp, im, &e)) {
            err_wrap(&e, "%s", in.paths[0]);
            rc = cli_fail(&e);
            goto done;
        }
        img_free(im);
        im = tmp;
        tmp = NULL;
    }
    if (zoom != 1.0) {
        long w = lround(im->w * zoom), h = lround(im->h * zoom);
        if (w < 1 || h < 1 || w > IMG_DIM_MAX || h > IMG_DIM_MAX) {
            rc = cli_usage("slice", "--zoom %g makes a %ldx%ld image", zoom, w, h);
            goto done;
        }
        if (zoom_bilinear(&tmp, im, (int)w, (int)h, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        img_free(im);
        im = tmp;
        tmp = NULL;
    }
    rc = cli_img_write(out, im, lo, hi, labels);
    if (rc == CLI_OK && json) {
        slice_json(strcmp(out, "-") == 0 ? stderr : stdout, im, ax, index, count, conv, lo, hi);
    }
done:
    img_free(im);
    img_free(tmp);
    vol_unref(vol);
    return rc;
}
