/* cli_img.c - 2-D inputs for the image commands: a file or a slice of a volume. */
#include <string.h>

#include "../alg/oslice.h"
#include "cli.h"

const char *const cli_img_help =
    "IN is a 2-D image (PNG, PGM, a one-slice DICOM or volume), or a volume with\n"
    "  --axis axial|coronal|sagittal  the slice to take (default axial)\n"
    "  --index N                      voxel index along that axis (default: middle)\n"
    "  --neurological                 patient's right on the right (default: left)\n";

bool
cli_img_opt(CliImgIn *in, char **argv, int argc, int *i)
{
    const char *v;
    if (cli_opt(argv, argc, i, "--axis", &v)) {
        in->axis = v ? v : "";
        return true;
    }
    if (cli_opt(argv, argc, i, "--index", &v)) {
        in->index = v ? v : "";
        return true;
    }
    if (cli_flag(argv, i, "--neurological")) {
        in->neurological = true;
        return true;
    }
    return cli_input_opt(&in->in, argv, argc, i);
}

int
cli_img_load(const CliImgIn *in, Img **out)
{
    *out = NULL;
    OsliceAxis ax = in->axis ? oslice_axis_from_name(in->axis) : OSLICE_AXIAL;
    if (ax == OSLICE_COUNT) {
        fprintf(stderr, "anamica: --axis '%s' is not axial, coronal or sagittal\n", in->axis);
        return CLI_USAGE;
    }
    long index = -1;
    if (in->index && (!cli_parse_long(in->index, &index) || index < 0)) {
        fprintf(stderr, "anamica: --index '%s' is not a slice number (0, 1, ...)\n", in->index);
        return CLI_USAGE;
    }
    Vol *v;
    int rc = cli_input_load(&in->in, &v);
    if (rc) {
        return rc;
    }
    if (index < 0) {
        index = oslice_count(v, ax) / 2;
    }
    Err e;
    err_clear(&e);
    rc = oslice_extract(out, v, ax, index,
                        in->neurological ? OSLICE_NEUROLOGICAL : OSLICE_RADIOLOGICAL, &e);
    vol_unref(v);
    return rc ? cli_fail(&e) : CLI_OK;
}
