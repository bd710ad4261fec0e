/* cli_img.c - 2-D inputs for the image commands: a file or a slice of a volume. */
#include <string.h>

#include "../alg/oslice.h"
#include "cli.h"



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
