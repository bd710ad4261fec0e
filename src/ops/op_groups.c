/* op_groups.c - the shared fields: input reading, slice choice, output. */
#include <string.h>

#include "op_groups.h"

#define N(a) ((int)(sizeof a / sizeof a[0]))

static const OpField g_input[] = {
    { .name = "frame", .kind = OPF_INTEGER, .min = 0, .max = 1000000, .def = NULL,
      .rule = "0", .help = "frame of a 4-D file (0-based)", .flags = OPF_CLI },
    { .name = "raw", .kind = OPF_POINT, .dims = 3, .min = 1, .max = 1 << 30,
      .help = "headerless data with these dimensions NX,NY,NZ (with --type)",
      .flags = OPF_CLI },
    { .name = "type", .kind = OPF_CHOICE,
      .choices = "uint8|int8|int16|uint16|int32|uint32|float32|float64",
      .help = "--raw: the sample type", .flags = OPF_CLI },
    { .name = "endian", .kind = OPF_CHOICE, .choices = "little|big", .def = "little",
      .help = "--raw: byte order", .flags = OPF_CLI },
    /* the bounds vol_check puts on every volume read, said before reading */
    { .name = "spacing", .kind = OPF_POINT, .dims = 3, .min = VOL_SPACING_MIN,
      .max = VOL_SPACING_MAX, .unit = "mm",
      .rule = "1,1,1", .help = "--raw: voxel size SX,SY,SZ", .flags = OPF_CLI },
    { .name = "skip", .kind = OPF_INTEGER, .min = 0, .max = 1e15, .rule = "0",
      .help = "--raw: header bytes before the samples", .flags = OPF_CLI },
    { .name = "slice-spacing", .kind = OPF_NUMBER, .min = VOL_SPACING_MIN,
      .max = VOL_SPACING_MAX, .unit = "mm",
      .rule = "1", .help = "slice spacing of a stack of 2-D files", .flags = OPF_CLI },
};

static const OpField g_slice[] = {
    { .name = "axis", .kind = OPF_CHOICE, .choices = "axial|coronal|sagittal", .def = "axial",
      .help = "a volume input: the plane of the slice taken", .flags = OPF_CLI },
    { .name = "index", .kind = OPF_INTEGER, .min = 0, .max = 65535,
      .rule = "the middle slice", .help = "a volume input: the slice's voxel index",
      .flags = OPF_CLI },
    { .name = "neurological", .kind = OPF_FLAG,
      .help = "a volume input: the patient's right on the right (default radiological)",
      .flags = OPF_CLI },
};

static const OpField g_out = { .name = "output", .kind = OPF_PATH, .short_opt = 'o',
    .help = "OUT.png, OUT.six, - (the terminal), or a volume name (.mha .nii: values kept)",
    .flags = OPF_CLI };
static const OpField g_window = { .name = "window", .kind = OPF_RANGE, .min = -1e30,
    .max = 1e30, .rule = "the 0.5 and 99.5 percentiles of the result",
    .help = "display window of PNG and sixel output", .flags = OPF_CLI };
static const OpField g_json = { .name = "json", .kind = OPF_FLAG,
    .help = "print the result as JSON", .flags = OPF_CLI };
static const OpField g_repeat = { .name = "repeat", .kind = OPF_INTEGER, .min = 1,
    .max = 100000, .def = "1", .help = "run N times; --json reports the median seconds",
    .flags = OPF_CLI | OPF_NOFMT };
static const OpField g_threads = { .name = "threads", .kind = OPF_INTEGER, .min = 1,
    .max = 64, .rule = "the cores of this machine", .help = "worker threads",
    .flags = OPF_CLI | OPF_NOFMT };
static const OpField g_labels = { .name = "no-labels", .kind = OPF_FLAG,
    .help = "no orientation letters or scale on PNG output", .flags = OPF_CLI };

static void
add(OpArgs *a, const OpField *f)
{
    if (a->n < OP_MAX_FIELDS && op_args_find(a, f->name) < 0) {
        a->f[a->n++] = f;
    }
}

void
op_groups_add(OpArgs *a)
{
    const Op *op = a->op;
    if (op->flags & (OP_UI | OP_CMD)) {
        return;
    }
    if (op->flags & (OP_OUT | OP_OUT_REQ)) {
        add(a, &g_out);
    }
    if (op->flags & OP_WINDOW) {
        add(a, &g_window);
    }
    add(a, &g_json);
    if (op->flags & OP_REPEAT) {
        add(a, &g_repeat);
    }
    if (op->flags & OP_THREADS) {
        add(a, &g_threads);
    }
    if (op->flags & OP_LABELS) {
        add(a, &g_labels);
    }
    if (op->in == OPI_IMAGE || op->in == OPI_IMAGES) {
        for (int i = 0; i < N(g_slice); i++) {
            add(a, &g_slice[i]);
        }
    }
    if (op->in != OPI_NONE) {
        for (int i = 0; i < N(g_input); i++) {
            add(a, &g_input[i]);
        }
    }
}

static bool
within(const OpField *f, const OpField *v, int n)
{
    return f >= v && f < v + n;
}

const char *
op_field_group(const OpField *f)
{
    if (within(f, g_input, N(g_input))) {
        return "input";
    }
    if (within(f, g_slice, N(g_slice))) {
        return "slice of a volume input";
    }
    if (f == &g_out || f == &g_window || f == &g_json || f == &g_repeat || f == &g_threads
        || f == &g_labels) {
        return "output";
    }
    return NULL;
}

bool
op_field_shared(const OpField *f)
{
    return op_field_group(f) != NULL;
}
