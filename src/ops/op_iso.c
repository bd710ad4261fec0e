/* op_iso.c - `iso`: the isosurface by topologically correct marching cubes,
 * with its measures (area, enclosed volume, genus ...); the CLI writes the
 * mesh and renders it (cli_mesh.c). */
#include <string.h>
#include <strings.h>

#include "../alg/iso.h"
#include "../alg/meshm.h"
#include "op_vol.h"

static const OpField fields[] = {
    { .name = "level", .kind = OPF_NUMBER, .min = -1e30, .max = 1e30, .rule = ISO_LEVEL_RULE,
      .step = 10, .help = "the isovalue in the scan's units (samples >= it are inside)" },
    { .name = "box", .kind = OPF_TEXT, .rule = "the whole volume",
      .help = "voxel index box X0:X1,Y0:Y1,Z0:Z1 (inclusive)" },
    { .name = "step", .kind = OPF_INTEGER, .min = 1, .max = 16, .def = "1",
      .help = "use every K-th sample along each axis (a quick preview)" },
    { .name = "mesh", .kind = OPF_PATH, .short_opt = 'o', .alias = "output",
      .help = "write the mesh instead of showing it: .ply (binary, normals) or .stl, "
              "patient mm (RAS+)" },
    { .name = "render", .kind = OPF_PATH, .flags = OPF_CLI,
      .help = "a shaded picture of the surface: OUT.png or - (sixel)" },
    { .name = "az", .kind = OPF_NUMBER, .unit = "degrees", .min = -360, .max = 360, .def = "0",
      .flags = OPF_CLI, .help = "view azimuth (0: the eye anterior)" },
    { .name = "el", .kind = OPF_NUMBER, .unit = "degrees", .min = -90, .max = 90, .def = "0",
      .flags = OPF_CLI, .help = "view elevation (90: from above)" },
    { .name = "size", .kind = OPF_TEXT, .def = "800x600", .flags = OPF_CLI,
      .help = "picture size WxH, pixels" },
};

static bool
mesh_name_ok(const char *s)
{
    size_t n = strlen(s);
    return n >= 4 && (!strcasecmp(s + n - 4, ".ply") || !strcasecmp(s + n - 4, ".stl"));
}

static int
check(const OpArgs *a, IsoOpts *o, Err *e)
{
    const char *mesh = op_str(a, "mesh");
    if (mesh && !mesh_name_ok(mesh)) {
        return err_set(e, ERR_USAGE, "--mesh '%s': the name must end in .ply or .stl", mesh);
    }
    if ((op_given(a, "az") || op_given(a, "el") || op_given(a, "size")) && !op_has(a, "render")) {
        return err_set(e, ERR_USAGE, "--az, --el and --size need --render OUT");
    }
    int w, h;
    if (op_vol_size(a, "size", &w, &h, e)) {
        return ERR_USAGE;
    }
    if (op_has(a, "box")) {
        double lo[3], hi[3];
        if (op_vol_box(a, "box", lo, hi, e)) {
            return ERR_USAGE;
        }
        for (int k = 0; k < 3; k++) {
            if (lo[k] < 0 || hi[k] > VOL_DIM_MAX || lo[k] != floor(lo[k])
                || hi[k] != floor(hi[k])) {
                return err_set(e, ERR_USAGE, "--box '%s': voxel indices are whole numbers "
                               "from 0", op_str(a, "box"));
            }
            o->box0[k] = (size_t)lo[k];
            o->box1[k] = (size_t)hi[k];
        }
    }
    return ERR_OK;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    IsoOpts o;
    iso_opts_default(&o);
    /* its area and enclosed volume are in mm */
    int rc = vol_mm_check(in->vol, "iso (area in mm2, volume in mm3)", e);
    rc = rc ? rc : check(a, &o, e);
    if (rc) {
        return rc;
    }
    o.step = (int)op_int(a, "step");
    o.threads = in->threads;
    if (!vol_values(in->vol, e)) {
        return e->code;
    }
    if (op_has(a, "level")) {
        o.level = op_num(a, "level");
    } else if ((rc = iso_level_auto(in->vol, &o.level, e)) != ERR_OK) {
        return rc;
    }
    res->kind = OPR_MESH;
    if ((rc = iso_extract(&res->mesh, in->vol, &o, pg, e)) != ERR_OK) {
        return rc;
    }
    MeshMeasure mm;
    if ((rc = meshm_measure(&mm, &res->mesh, e)) != ERR_OK) {
        return rc;
    }
    const Mesh *m = &res->mesh;
    op_measure(res, "level", o.level, NULL);
    op_measure(res, "step", o.step, NULL);
    op_measure(res, "triangles", (double)m->n_tri, NULL);
    op_measure(res, "vertices", (double)m->n_vert, NULL);
    op_measure(res, "area_mm2", mm.area_mm2, "mm2");
    op_measure(res, "volume_mm3", mm.volume_mm3, "mm3");
    op_measure(res, "components", (double)mm.components, NULL);
    op_measure(res, "closed_components", (double)mm.closed_components, NULL);
    op_measure(res, "euler", (double)mm.euler, NULL);
    op_measure(res, "genus", (double)mm.genus_total, NULL);
    op_measure(res, "boundary_edges", (double)mm.boundary_edges, NULL);
    op_measure(res, "degenerate", (double)mm.degenerate, NULL);
    op_measure(res, "duplicate", (double)mm.duplicate, NULL);
    res->json = text_printf("\"closed\": %s, \"manifold\": %s, \"oriented\": %s, "
                            "\"bbox_min\": [%.6g, %.6g, %.6g], \"bbox_max\": [%.6g, %.6g, %.6g]",
                            mm.closed ? "true" : "false", mm.manifold ? "true" : "false",
                            mm.oriented ? "true" : "false", mm.bbox_min[0], mm.bbox_min[1],
                            mm.bbox_min[2], mm.bbox_max[0], mm.bbox_max[1], mm.bbox_max[2]);
    char box[160] = "";
    if (m->n_tri) {
        snprintf(box, sizeof box, "box %.2f..%.2f, %.2f..%.2f, %.2f..%.2f mm (RAS)\n",
                 mm.bbox_min[0], mm.bbox_max[0], mm.bbox_min[1], mm.bbox_max[1],
                 mm.bbox_min[2], mm.bbox_max[2]);
    }
    res->text = text_printf("isosurface at %g: %zu triangles, %zu vertices\n"
                            "area %.2f mm2, enclosed volume %.2f mm3 (%ld of %ld components "
                            "closed)\neuler %ld, genus %ld, %s, %s, %s\n%s",
                            o.level, m->n_tri, m->n_vert, mm.area_mm2, mm.volume_mm3,
                            mm.closed_components, mm.components, mm.euler, mm.genus_total,
                            mm.closed ? "closed" : "open (leaves the box)",
                            mm.manifold ? "manifold" : "not manifold",
                            mm.oriented ? "consistently oriented" : "not consistently oriented",
                            box);
    if (!res->json || !res->text) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    snprintf(res->title, sizeof res->title, "isosurface at %g%s", o.level,
             o.step > 1 ? " (preview)" : "");
    return ERR_OK;
}

OP_DECLARE(iso) = {
    .name = "iso",
    .summary = "isosurface by topologically correct marching cubes: measures, PLY/STL, render",
    .usage = "IN",
    .details = "The surface {value = level} by marching cubes with the trilinear interpolant's\n"
               "topology in every cell: a closed, oriented manifold wherever it does not leave\n"
               "the box.  Prints the triangles, vertices, area (mm2), the enclosed volume of\n"
               "the closed components (mm3), components, Euler characteristic, genus, closed\n"
               "and manifold; --json: seconds = the extraction alone.  doc/iso.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_MESH,
    .flags = OP_REPEAT | OP_THREADS,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
