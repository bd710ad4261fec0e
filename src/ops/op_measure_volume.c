/* op_measure_volume.c - `measure volume`: the volume of B-spline contours on
 * consecutive slices (the contours file: src/io/contour.h), optionally the
 * voxels inside them in a value range and the lofted closed surface. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/meas.h"
#include "../alg/meshm.h"
#include "../alg/roi.h"
#include "../core/alloc.h"
#include "../io/contour.h"
#include "../io/rfile.h"
#include "op_measure.h"

static const OpField fields[] = {
    { .name = "contours", .kind = OPF_PATH, .flags = OPF_REQUIRED | OPF_INFILE,
      .help = "the contours file (JSON: {\"axis\": \"z\", \"contours\": [{\"slice\": K, "
              "\"points\": [[x, y], ...]}, ...]})" },
    { .name = "gap", .kind = OPF_NUMBER, .unit = "mm", .min = 0, .max = 1000, .def = "0",
      .step = 0.1, .help = "the gap between slabs (less than the slice spacing): the slab "
                           "thickness is the spacing less the gap" },
    { .name = "threshold", .kind = OPF_RANGE, .min = -1e30, .max = 1e30,
      .help = "also count the voxels inside the contours with LO <= value <= HI" },
    { .name = "mesh", .kind = OPF_PATH, .short_opt = 'o', .alias = "output",
      .flags = OPF_CLI,
      .help = "write the lofted closed surface: OUT.ply or OUT.stl, patient mm" },
    { .name = "render", .kind = OPF_PATH, .flags = OPF_CLI,
      .help = "a shaded picture of the lofted surface: OUT.png or - (sixel; the numbers "
              "then go to stderr)" },
    { .name = "az", .kind = OPF_NUMBER, .unit = "degrees", .min = -360, .max = 360, .def = "0",
      .flags = OPF_CLI, .help = "--render: view azimuth (0: the eye anterior)" },
    { .name = "el", .kind = OPF_NUMBER, .unit = "degrees", .min = -90, .max = 90, .def = "0",
      .flags = OPF_CLI, .help = "--render: view elevation (90: from above)" },
    { .name = "size", .kind = OPF_TEXT, .def = "640x480", .flags = OPF_CLI,
      .help = "--render: picture size WxH, pixels" },
};

/* The in-plane index axes (a, b) of slices along axis, in order. */
static void
plane_axes(int axis, int *a, int *b)
{
    *a = axis == 0 ? 1 : 0;
    *b = axis == 2 ? 1 : 2;
}

typedef struct MapCtx {
    const Vol *v;
    int axis, a, b;
} MapCtx;

static void
map_ras(void *ctx, double x, double y, double z, float out[3])
{
    const MapCtx *m = ctx;
    double ijk[3], ras[3];
    ijk[m->a] = x;
    ijk[m->b] = y;
    ijk[m->axis] = z;
    vol_index_to_ras(m->v, ijk, ras);
    out[0] = (float)ras[0];
    out[1] = (float)ras[1];
    out[2] = (float)ras[2];
}

/* Voxels inside the contours (pixel centres inside each slice's spline),
 * and of those the ones with lo <= value <= hi. */
static int
contour_voxels(size_t *inside, size_t *in_range, Vol *vol, const MeasContour *c, int n,
               int axis, double lo, double hi, Err *e)
{
    int a, b;
    plane_axes(axis, &a, &b);
    const float *f = vol_values(vol, e);
    if (!f) {
        return e->code;
    }
    int w = (int)vol->dim[a], h = (int)vol->dim[b];
    *inside = *in_range = 0;
    for (int i = 0; i < n; i++) {
        Roi *r;
        uint8_t *mask;
        size_t cnt;
        if (roi_new(&r, ROI_BSPLINE, c[i].xy, c[i].n, e)) {
            return err_wrap(e, "slice %d", c[i].slice);
        }
        int rc = roi_mask(&mask, &cnt, r, w, h, e);
        roi_free(r);
        if (rc) {
            return rc;
        }
        for (int y = 0; y < h; y++) {
            for (int x = 0; x < w; x++) {
                if (!mask[(size_t)y * w + x]) {
                    continue;
                }
                size_t ijk[3];
                ijk[a] = (size_t)x;
                ijk[b] = (size_t)y;
                ijk[axis] = (size_t)c[i].slice;
                float val = f[vol_index(vol, ijk[0], ijk[1], ijk[2])];
                (*inside)++;
                *in_range += val >= lo && val <= hi;
            }
        }
        alloc_free(mask);
    }
    return ERR_OK;
}

/* The mesh's members of --json. */
static int
mesh_json(OpResult *res, const Mesh *m, const char *path, MeshMeasure *mm_out, Err *e)
{
    MeshMeasure mm;
    memset(&mm, 0, sizeof mm);
    int rc = meshm_measure(&mm, m, e);
    if (rc) {
        return rc;
    }
    *mm_out = mm;
    char *q = text_json(path);
    rc = !q ? err_set(e, ERR_NOMEM, "out of memory")
            : text_catf(&res->json, e, ", \"mesh\": {\"path\": %s, \"vertices\": %zu, "
                        "\"triangles\": %zu, \"volume_mm3\": %.10g, \"area_mm2\": %.10g, "
                        "\"closed\": %s, \"oriented\": %s, \"genus\": %ld}", q, m->n_vert,
                        m->n_tri, mm.volume_mm3, mm.area_mm2, mm.closed ? "true" : "false",
                        mm.oriented ? "true" : "false", mm.genus_total);
    free(q);
    return rc;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    Vol *vol = in->vol;
    if (vol_mm_check(vol, "measure volume", e)) {
        return e ? (int)e->code : ERR_UNSUPPORTED;
    }
    const char *cpath = op_str(a, "contours");
    const char *mesh_out = op_str(a, "mesh"), *rend = op_str(a, "render");
    double gap = op_num(a, "gap");
    if (mesh_out && !rfile_has_suffix(mesh_out, ".ply") && !rfile_has_suffix(mesh_out, ".stl")) {
        return err_set(e, ERR_USAGE, "--mesh '%s': give a .ply or .stl name", mesh_out);
    }
    int pw, ph;
    char tail;
    if (sscanf(op_str(a, "size"), "%dx%d%c", &pw, &ph, &tail) != 2 || pw < 16 || ph < 16
        || pw > 8192 || ph > 8192) {
        return err_set(e, ERR_USAGE, "--size '%s' is not WxH, each 16 .. 8192 pixels",
                       op_str(a, "size"));
    }
    /* the caller read the file (OPF_INFILE) */
    const OpInFile *cf = op_in_file(in, "contours");
    if (!cf) {
        return err_set(e, ERR_USAGE, "--contours %s: the file was not read", cpath);
    }
    Contours ct;
    int rc = contour_parse(&ct, cf->data, cf->len, cf->path, e);
    if (rc) {
        return rc;
    }
    int ax = ct.axis, pa, pb;
    plane_axes(ax, &pa, &pb);
    double d = vol->spacing[ax];
    MeasContour *mc = NULL;
    MeasVolume mv;
    memset(&mv, 0, sizeof mv);
    char *text = NULL; /* the lines `measure volume` printed before --json */
    Mesh m;
    mesh_init(&m);
    if (!(gap < d)) {
        rc = err_set(e, ERR_USAGE, "--gap %g mm must be less than the slice spacing %g mm", gap,
                     d);
        goto done;
    }
    if (!(mc = alloc_array((size_t)ct.n, sizeof *mc, "contours", e))) {
        rc = ERR_NOMEM;
        goto done;
    }
    for (int i = 0; i < ct.n; i++) {
        mc[i] = (MeasContour){ ct.c[i].slice, ct.c[i].xy, ct.c[i].n };
        if (mc[i].slice < 0 || (size_t)mc[i].slice >= vol->dim[ax]) {
            rc = err_set(e, ERR_RANGE, "%s: slice %d is outside the volume (0..%zu along %c)",
                         cpath, mc[i].slice, vol->dim[ax] - 1, 'x' + ax);
            goto done;
        }
    }
    MeasStack st = { mc, ct.n, vol->spacing[pa], vol->spacing[pb], d - gap, gap };
    if ((rc = meas_stack_volume(&mv, &st, e))) {
        err_wrap(e, "%s", cpath);
        goto done;
    }
    res->kind = OPR_MEASURES;
    snprintf(res->title, sizeof res->title, "volume");
    op_measure(res, "volume_mm3", mv.volume_mm3, "mm3");
    op_measure(res, "slices", mv.n_slices, NULL);
    op_measure(res, "first_slice", mv.first_slice, NULL);
    op_measure(res, "last_slice", mv.last_slice, NULL);
    op_measure(res, "spacing_mm", d, "mm");
    op_measure(res, "thickness_mm", d - gap, "mm");
    op_measure(res, "gap_mm", gap, "mm");
    if ((rc = text_catf(&text, e, "volume %.6g mm3 (%d slices %d..%d along %c, spacing %g mm, "
                        "thickness %g mm, gap %g mm)\n", mv.volume_mm3, mv.n_slices,
                        mv.first_slice, mv.last_slice, 'x' + ax, d, d - gap, gap))) {
        goto done;
    }
    if ((rc = text_catf(&res->json, e, "\"axis\": \"%c\", \"areas_mm2\": [", 'x' + ax))) {
        goto done;
    }
    for (int i = 0; i < mv.n_slices && !rc; i++) {
        rc = text_catf(&res->json, e, "%s%.8g", i ? ", " : "", mv.area_mm2[i]);
    }
    if (rc || (rc = text_catf(&res->json, e, "]"))) {
        goto done;
    }
    int nr;
    const double *thr = op_vec(a, "threshold", &nr);
    if (thr && nr == 2) {
        size_t inside = 0, in_range = 0;
        double vox_mm3 = vol->spacing[0] * vol->spacing[1] * vol->spacing[2];
        if ((rc = contour_voxels(&inside, &in_range, vol, mc, ct.n, ax, thr[0], thr[1], e))) {
            err_wrap(e, "%s", cpath);
            goto done;
        }
        op_measure(res, "voxels_inside", (double)inside, NULL);
        op_measure(res, "voxels_in_range", (double)in_range, NULL);
        op_measure(res, "voxel_volume_mm3", (double)in_range * vox_mm3, "mm3");
        if ((rc = text_catf(&res->json, e, ", \"threshold\": [%.10g, %.10g]", thr[0], thr[1]))
            || (rc = text_catf(&text, e, "voxels inside the contours: %zu, in %g..%g: %zu = %.6g "
                               "mm3\n", inside, thr[0], thr[1], in_range,
                               (double)in_range * vox_mm3))) {
            goto done;
        }
    }
    if (mesh_out || rend) {
        MapCtx ctx = { vol, ax, pa, pb };
        MeshMeasure mm;
        if ((rc = meas_loft(&m, &st, 0, map_ras, &ctx, e))
            || (rc = mesh_json(res, &m, mesh_out, &mm, e))) {
            err_wrap(e, "%s", cpath);
            goto done;
        }
        if ((rc = text_catf(&text, e, "mesh %s: %zu triangles, enclosed volume %.6g mm3, %s\n",
                            mesh_out ? mesh_out : "(not written)", m.n_tri, mm.volume_mm3,
                            mm.closed ? "closed" : "NOT closed"))) {
            goto done;
        }
        /* the driver writes --mesh and draws --render (cli_mesh.c); its text
         * output is res->text */
        res->kind = OPR_MESH;
        res->text = text;
        text = NULL;
        res->mesh = m;
        mesh_init(&m);
    }
done:
    free(text);
    mesh_done(&m);
    meas_volume_free(&mv);
    alloc_free(mc);
    contour_free(&ct);
    return rc;
}

OP_DECLARE(measure_volume) = {
    .name = "measure_volume",
    .summary = "volume in mm3 of B-spline contours on consecutive slices",
    .usage = "FILE",
    .details = "V = d sum (A_i + A_i+1)/2 + T/2 (A_first + A_last), with d the slice spacing\n"
               "of FILE along the contours' axis and T = d - gap the slab thickness.\n"
               "Contours file: \"axis\" x, y or z (default z) is the voxel axis the slices run\n"
               "along; points are voxel indices along the other two axes in order (z: i, j;\n"
               "y: i, k; x: j, k).  One contour per slice, no slice missing.\n"
               "doc/volumetrics.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_MEASURES,
    .flags = OP_SUBCMD | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
