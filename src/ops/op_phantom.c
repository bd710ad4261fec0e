/* op_phantom.c - `phantom`: synthetic volumes with exact answers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/phantom.h"
#include "../core/text.h"
#include "op.h"

static const OpField fields[] = {
    { .name = "size", .kind = OPF_INTEGER, .min = 2, .max = 1024, .def = "64",
      .unit = "voxels", .help = "N: the volume has N^3 voxels" },
    { .name = "spacing", .kind = OPF_NUMBER, .min = 0, .max = 1000, .def = "1", .unit = "mm",
      .step = 0.5, .flags = OPF_POSITIVE, .help = "voxel size (the same on every axis)" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    const char *name = a->n_pos ? a->pos[0] : "";
    PhantomKind k = phantom_from_name(name);
    if (k == PHANTOM_COUNT) {
        return err_set(e, ERR_USAGE, "'%s' is not sphere, torus, shepp-logan or ramp", name);
    }
    int size = (int)op_int(a, "size");
    double spacing = op_num(a, "spacing");
    Vol *vol;
    PhantomInfo info;
    if (phantom_make(&vol, k, size, spacing, &info, e)) {
        return e->code;
    }
    char *file = op_has(a, "output") ? text_json(op_str(a, "output")) : NULL;
    int rc = op_has(a, "output") && !file ? err_set(e, ERR_NOMEM, "out of memory")
             : text_catf(&res->json, e, "\"phantom\": \"%s\", \"size\": %d, \"spacing\": %.9g, "
                         "\"file\": %s, \"radius_mm\": [%.9g, %.9g]", phantom_name(k), size,
                         spacing, file ? file : "null", info.radius_mm[0], info.radius_mm[1]);
    free(file);
    if (rc) {
        vol_unref(vol);
        return rc;
    }
    res->kind = OPR_VOLUME;
    res->vol = vol;
    op_measure(res, "level", info.level, NULL);
    op_measure(res, "area_mm2", info.area_mm2, "mm2");
    op_measure(res, "volume_mm3", info.volume_mm3, "mm3");
    snprintf(res->title, sizeof res->title, "%s phantom", phantom_name(k));
    return ERR_OK;
}

OP_DECLARE(phantom) = {
    .name = "phantom",
    .summary = "synthetic volumes with exact answers (sphere, torus, ...)",
    .usage = "sphere|torus|shepp-logan|ramp",
    .details = "Synthetic float32 volumes of N^3 voxels centred on the origin, with exact\n"
               "answers (--json prints them, with the level they refer to):\n"
               "  sphere       f = R - |p|, R = 0.35 N mm: surface f = 0 has area\n"
               "               4 pi R^2 and volume 4/3 pi R^3\n"
               "  torus        f = r - distance to a ring of radius R = 0.28 N around z,\n"
               "               r = 0.1 N: area 4 pi^2 R r, volume 2 pi^2 R r^2\n"
               "  shepp-logan  the 3-D Shepp-Logan head (nose anterior, top superior)\n"
               "  ramp         f = x + 2y + 3z in mm (orientation checks)\n"
               "-o FILE: .nii, .nii.gz, .hdr, .mha or .mhd.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_NONE,
    .res = OPR_VOLUME,
    .flags = OP_OUT | OP_OUT_REQ,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
