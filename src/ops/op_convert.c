/* op_convert.c - `convert IN OUT`: a scan written in another format. */
#include "../io/vio.h"
#include "op.h"

/* its own -o (the shared one is command-line only): the viewer's form asks for it */
static const OpField fields[] = {
    { .name = "output", .kind = OPF_PATH, .short_opt = 'o',
      .help = "the volume to write: .nii, .nii.gz, .hdr, .mha or .mhd" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    const char *out = op_str(a, "output");
    if (out && !vio_is_volume_name(out)) {
        return err_set(e, ERR_USAGE, "%s: the output must end in .nii, .nii.gz, .hdr, .mha or "
                       ".mhd", out);
    }
    res->kind = OPR_VOLUME;
    res->vol = vol_ref(in->vol);
    return ERR_OK;
}

OP_DECLARE(convert) = {
    .name = "convert",
    .summary = "convert between volume formats (NIfTI, MetaImage)",
    .usage = "IN OUT",
    .details = "Reads any scan anamica reads and writes it as NIfTI (.nii, .nii.gz, .hdr/.img)\n"
               "or MetaImage (.mha, .mhd + .raw), keeping the datatype, the samples bit for\n"
               "bit, the value scaling and the orientation.  MetaImage has no value scaling:\n"
               "scaled volumes are written as float there.",
    .fields = fields,
    .n_fields = 1,
    .in = OPI_VOLUME,
    .res = OPR_VOLUME,
    .flags = OP_OUT | OP_POS_OUT,
    .run = run,
    .min_pos = 1,
    .max_pos = 2,
};
