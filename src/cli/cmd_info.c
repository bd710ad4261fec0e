/* cmd_info.c - `anamica info FILE [--json]`. */
#include <math.h>
#include <string.h>

#include "../alg/oslice.h"
#include "../core/orient.h"
#include "cli.h"

static const char *const info_xform_names[VOL_XFORM_COUNT] = {
    "none (spacing only)", "qform", "sform", "header", "dicom",
};

static void
info_help(void)
{
    printf("usage: anamica info FILE [--json] [input options]\n\n"
           "Prints the dimensions, voxel spacing (mm), datatype, value scaling and range,\n"
           "orientation (axis codes such as RAS or LPS: the direction each voxel axis\n"
           "points toward), origin (patient position of voxel 0,0,0, mm, RAS+) and the\n"
           "number of axial, coronal and sagittal slices.\n\n%s", cli_input_help);
}

static void
info_json(FILE *fp, const Vol *v, const char *path, double lo, double hi, const char *codes)
{
    fprintf(fp, "{\"file\": ");
    cli_json_str(fp, path);
    fprintf(fp, ", \"format\": ");
    cli_json_str(fp, v->format);
    fprintf(fp, ", \"dims\": [%zu, %zu, %zu], \"frames\": %d, \"frame\": %d", v->dim[0],
            v->dim[1], v->dim[2], v->n_frames, v->frame);
    /* 7 digits: headers store geometry as float32, more digits are noise */
    fprintf(fp, ", \"spacing\": [%.7g, %.7g, %.7g]", v->spacing[0], v->spacing[1],
            v->spacing[2]);
    fprintf(fp, ", \"datatype\": \"%s\", \"slope\": %.9g, \"inter\": %.9g",
            vol_type_name(v->type), v->slope, v->inter);
    if (isnan(lo)) {
        fprintf(fp, ", \"range\": null");
    } else {
        fprintf(fp, ", \"range\": [%.9g, %.9g]", lo, hi);
    }
    fprintf(fp, ", \"orientation\": \"%s\", \"xform\": \"%s\", \"obliquity_deg\": %.3f", codes,
            info_xform_names[v->xform], orient_obliquity_deg(&v->ijk_to_ras));
    fprintf(fp, ", \"origin\": [%.9g, %.9g, %.9g]", v->ijk_to_ras.m[0][3],
            v->ijk_to_ras.m[1][3], v->ijk_to_ras.m[2][3]);
    fprintf(fp, ", \"ijk_to_ras\": [");
    for (int r = 0; r < 4; r++) {
        fprintf(fp, "%s[%.9g, %.9g, %.9g, %.9g]", r ? ", " : "", v->ijk_to_ras.m[r][0],
                v->ijk_to_ras.m[r][1], v->ijk_to_ras.m[r][2], v->ijk_to_ras.m[r][3]);
    }
    fprintf(fp, "], \"slices\": {");
    for (int a = 0; a < OSLICE_COUNT; a++) {
        fprintf(fp, "%s\"%s\": %ld", a ? ", " : "", oslice_axis_name((OsliceAxis)a),
                oslice_count(v, (OsliceAxis)a));
    }
    fprintf(fp, "}, \"description\": ");
    cli_json_str(fp, v->descrip);
    fprintf(fp, "}\n");
}

CLI_COMMAND(info, "dimensions, spacing, datatype, range and orientation of a scan")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            info_help();
            return CLI_OK;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("info", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("info", "no FILE given");
    }
    Vol *v;
    int rc = cli_input_load(&in, &v);
    if (rc) {
        return rc;
    }
    double lo, hi;
    vol_range(v, &lo, &hi);
    char codes[4];
    orient_codes(&v->ijk_to_ras, codes);
    const char *path = in.paths[0];
    if (json) {
        info_json(stdout, v, path, lo, hi, codes);
    } else {
        printf("file:        %s\n", path);
        printf("format:      %s\n", v->format);
        printf("dims:        %zu x %zu x %zu", v->dim[0], v->dim[1], v->dim[2]);
        if (v->n_frames > 1) {
            printf("  (frame %d of %d)", v->frame, v->n_frames);
        }
        printf("\nspacing:     %.6g x %.6g x %.6g mm\n", v->spacing[0], v->spacing[1],
               v->spacing[2]);
        printf("datatype:    %s", vol_type_name(v->type));
        if (v->slope != 1.0 || v->inter != 0.0) {
            printf("  (value = raw * %.6g + %.6g)", v->slope, v->inter);
        }
        printf("\nrange:       %.6g .. %.6g\n", lo, hi);
        printf("orientation: %s  (from %s", codes, info_xform_names[v->xform]);
        double obl = orient_obliquity_deg(&v->ijk_to_ras);
        if (obl > 0.01) {
            printf(", oblique by %.2f deg", obl);
        }
        printf(")\norigin:      %.6g, %.6g, %.6g mm (RAS)\n", v->ijk_to_ras.m[0][3],
               v->ijk_to_ras.m[1][3], v->ijk_to_ras.m[2][3]);
        printf("slices:      %ld axial, %ld coronal, %ld sagittal\n",
               oslice_count(v, OSLICE_AXIAL), oslice_count(v, OSLICE_CORONAL),
               oslice_count(v, OSLICE_SAGITTAL));
        if (v->descrip[0]) {
            printf("description: %s\n", v->descrip);
        }
    }
    vol_unref(v);
    return CLI_OK;
}
