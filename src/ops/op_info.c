/* op_info.c - `info`: dimensions, spacing, datatype, range and orientation of a scan. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/oslice.h"
#include "../core/orient.h"
#include "../core/text.h"
#include "op.h"

static const char *const xform_names[VOL_XFORM_COUNT] = {
    "none (spacing only)", "qform", "sform", "header", "dicom",
};

/* JSON has no inf or nan: such a number is written as null and named, with
 * its value, in "non_finite" ("range": null, "non_finite": {"range": "-inf
 * .. inf"}), so that a reader knows why. */
typedef struct {
    char why[512];
} InfoNulls;

static void
info_null(InfoNulls *nl, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void
info_null(InfoNulls *nl, const char *name, const char *fmt, ...)
{
    size_t n = strlen(nl->why);
    if (n + 8 + strlen(name) >= sizeof nl->why) {
        return;
    }
    n += (size_t)snprintf(nl->why + n, sizeof nl->why - n, "%s\"%s\": \"", n ? ", " : "",
                          name);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(nl->why + n, sizeof nl->why - n, fmt, ap);
    va_end(ap);
    n = strlen(nl->why);
    if (n + 1 < sizeof nl->why) {
        nl->why[n] = '"';
        nl->why[n + 1] = '\0';
    }
}

/* One number, or null (and why) when it is not finite. */
static void
info_num(FILE *fp, InfoNulls *nl, const char *name, const char *fmt, double x)
{
    if (isfinite(x)) {
        fprintf(fp, fmt, x);
    } else {
        fprintf(fp, "null");
        info_null(nl, name, "%g", x);
    }
}

static void
info_nums(FILE *fp, InfoNulls *nl, const char *name, const double *x, int n)
{
    fprintf(fp, "[");
    for (int i = 0; i < n; i++) {
        char nm[48];
        snprintf(nm, sizeof nm, "%s[%d]", name, i);
        fprintf(fp, "%s", i ? ", " : "");
        info_num(fp, nl, nm, "%.9g", x[i]);
    }
    fprintf(fp, "]");
}

static void
info_json(FILE *fp, const Vol *v, const char *path, double lo, double hi, const char *codes)
{
    InfoNulls nl = { "" };
    fprintf(fp, "\"file\": ");
    text_json_put(fp, path);
    fprintf(fp, ", \"format\": ");
    text_json_put(fp, v->format);
    fprintf(fp, ", \"dims\": [%zu, %zu, %zu], \"frames\": %d, \"frame\": %d", v->dim[0],
            v->dim[1], v->dim[2], v->n_frames, v->frame);
    if (vol_spacing_known(v)) {
        /* 7 digits: headers store geometry as float32, more digits are noise */
        fprintf(fp, ", \"spacing\": [%.7g, %.7g, %.7g]", v->spacing[0], v->spacing[1],
                v->spacing[2]);
    } else {
        /* no stand-in 1 mm where a reader takes numbers for lengths */
        fprintf(fp, ", \"spacing\": null, \"spacing_unknown\": ");
        text_json_put(fp, v->spacing_unknown);
        fprintf(fp, ", \"spacing_shown\": [%.7g, %.7g, %.7g]", v->spacing[0], v->spacing[1],
                v->spacing[2]);
    }
    fprintf(fp, ", \"datatype\": \"%s\", \"slope\": ", vol_type_name(v->type));
    info_num(fp, &nl, "slope", "%.9g", v->slope);
    fprintf(fp, ", \"inter\": ");
    info_num(fp, &nl, "inter", "%.9g", v->inter);
    if (isnan(lo)) {
        fprintf(fp, ", \"range\": null");
        info_null(&nl, "range", "no sample is a number (all NaN)");
    } else if (!isfinite(lo) || !isfinite(hi)) {
        fprintf(fp, ", \"range\": null");
        info_null(&nl, "range", "%g .. %g", lo, hi);
    } else {
        fprintf(fp, ", \"range\": [%.9g, %.9g]", lo, hi);
    }
    fprintf(fp, ", \"orientation\": \"%s\", \"xform\": \"%s\", \"obliquity_deg\": ", codes,
            xform_names[v->xform]);
    info_num(fp, &nl, "obliquity_deg", "%.3f", orient_obliquity_deg(&v->ijk_to_ras));
    double org[3] = { v->ijk_to_ras.m[0][3], v->ijk_to_ras.m[1][3], v->ijk_to_ras.m[2][3] };
    fprintf(fp, ", \"origin\": ");
    info_nums(fp, &nl, "origin", org, 3);
    fprintf(fp, ", \"ijk_to_ras\": [");
    for (int r = 0; r < 4; r++) {
        char nm[32];
        snprintf(nm, sizeof nm, "ijk_to_ras[%d]", r);
        fprintf(fp, "%s", r ? ", " : "");
        info_nums(fp, &nl, nm, v->ijk_to_ras.m[r], 4);
    }
    fprintf(fp, "], \"slices\": {");
    for (int a = 0; a < OSLICE_COUNT; a++) {
        fprintf(fp, "%s\"%s\": %ld", a ? ", " : "", oslice_axis_name((OsliceAxis)a),
                oslice_count(v, (OsliceAxis)a));
    }
    fprintf(fp, "}, \"description\": ");
    text_json_put(fp, v->descrip);
    if (v->warn[0]) {
        fprintf(fp, ", \"warning\": ");
        text_json_put(fp, v->warn);
    }
    if (nl.why[0]) {
        fprintf(fp, ", \"non_finite\": {%s}", nl.why);
    }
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
    if (vol_spacing_known(v)) {
        fprintf(fp, "\nspacing:     %.6g x %.6g x %.6g mm\n", v->spacing[0], v->spacing[1],
                v->spacing[2]);
    } else {
        fprintf(fp, "\nspacing:     unknown (%s); shown as %.6g x %.6g x %.6g mm, measures in "
                "mm refused\n", v->spacing_unknown, v->spacing[0], v->spacing[1],
                v->spacing[2]);
    }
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
    if (v->warn[0]) {
        fprintf(fp, "warning:     %s\n", v->warn);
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
