/* op_info.c - `info`: dimensions, spacing, datatype, range and orientation of a scan. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../alg/oslice.h"
#include "../core/orient.h"
#include "../core/text.h"
#include "op.h"

static const char *const xform_names[VOL_XFORM_COUNT] = {
    "none (spacing only)", "qform", "sform", "header", "dicom",
};

static void
info_json(FILE *fp, const Vol *v, const char *path, double lo, double hi, const char *codes)
{
    fprintf(fp, "\"file\": ");
    text_json_put(fp, path);
    fprintf(fp, ", \"format\": ");
    text_json_put(fp, v->format);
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
            xform_names[v->xform], orient_obliquity_deg(&v->ijk_to_ras));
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
    text_json_put(fp, v->descrip);
}

static void
info_text(FILE *fp, const Vol *v, const char *path, double lo, double hi, const char *codes)
{
    fprintf(fp, "file:        %s\n", path);
    fprintf(fp, "format:      %s\n", v->format);
    fprintf(fp, "dims:        %zu x %zu x %zu", v->dim[0], v->dim[1], v->dim[2]);
    if (v->n_frames > 1) {
        fprintf(fp, "  (frame %d of %d)", v->frame, v->n_frames);
    }
    fprintf(fp, "\nspacing:     %.6g x %.6g x %.6g mm\n", v->spacing[0], v->spacing[1],
            v->spacing[2]);
    fprintf(fp, "datatype:    %s", vol_type_name(v->type));
    if (v->slope != 1.0 || v->inter != 0.0) {
        fprintf(fp, "  (value = raw * %.6g + %.6g)", v->slope, v->inter);
    }
    fprintf(fp, "\nrange:       %.6g .. %.6g\n", lo, hi);
    fprintf(fp, "orientation: %s  (from %s", codes, xform_names[v->xform]);
    double obl = orient_obliquity_deg(&v->ijk_to_ras);
    if (obl > 0.01) {
        fprintf(fp, ", oblique by %.2f deg", obl);
    }
    fprintf(fp, ")\norigin:      %.6g, %.6g, %.6g mm (RAS)\n", v->ijk_to_ras.m[0][3],
            v->ijk_to_ras.m[1][3], v->ijk_to_ras.m[2][3]);
    fprintf(fp, "slices:      %ld axial, %ld coronal, %ld sagittal\n",
            oslice_count(v, OSLICE_AXIAL), oslice_count(v, OSLICE_CORONAL),
            oslice_count(v, OSLICE_SAGITTAL));
    if (v->descrip[0]) {
        fprintf(fp, "description: %s\n", v->descrip);
    }
}

/* What f writes, as a new string (NULL when memory runs out). */
static char *
capture(void (*f)(FILE *, const Vol *, const char *, double, double, const char *),
        const Vol *v, const char *path, double lo, double hi, const char *codes)
{
    char *s = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&s, &n);
    if (!fp) {
        return NULL;
    }
    f(fp, v, path, lo, hi, codes);
    if (fclose(fp) != 0) {
        free(s);
        return NULL;
    }
    return s;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    const Vol *v = in->vol;
    double lo, hi;
    vol_range(v, &lo, &hi);
    char codes[4];
    orient_codes(&v->ijk_to_ras, codes);
    const char *path = a->n_pos ? a->pos[0] : "";
    res->kind = OPR_TEXT;
    res->text = capture(info_text, v, path, lo, hi, codes);
    res->json = capture(info_json, v, path, lo, hi, codes);
    if (!res->text || !res->json) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    snprintf(res->title, sizeof res->title, "info");
    return ERR_OK;
}

OP_DECLARE(info) = {
    .name = "info",
    .summary = "dimensions, spacing, datatype, range and orientation of a scan",
    .usage = "FILE",
    .details = "Prints the dimensions, voxel spacing (mm), datatype, value scaling and range,\n"
               "orientation (axis codes such as RAS or LPS: the direction each voxel axis\n"
               "points toward), origin (patient position of voxel 0,0,0, mm, RAS+) and the\n"
               "number of axial, coronal and sagittal slices.",
    .in = OPI_VOLUME,
    .res = OPR_TEXT,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
