/* t_opmeasure.c - the `measure` operations through the table, as the viewer
 * calls them: args set by name, run on a loaded volume or image, and the
 * journal line (op_format) parsed back to the same measure.  The distance
 * and angle points name their coordinate system, so a line of points in
 * patient mm replays to the same number on a volume whose voxels are not
 * 1 mm (issue 13). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../src/alg/phantom.h"
#include "../src/ops/op.h"
#include "t.h"

/* Runs args on vol (or im); the first measure's value, NAN on an error (e). */
static double
run1(const OpArgs *a, Vol *vol, const Img *im, Err *e)
{
    OpIn in;
    memset(&in, 0, sizeof in);
    in.vol = vol;
    in.img = im;
    in.threads = 1;
    OpResult r;
    op_result_init(&r);
    err_clear(e);
    double v = a->op->run(&r, a, &in, NULL, e) ? NAN : r.n_m > 0 ? r.m[0].value : NAN;
    op_result_free(&r);
    return v;
}

/* The journal line of a, parsed back (words split at spaces: no quoting in
 * these lines) into b. */
static int
replay(OpArgs *b, const OpArgs *a, Err *e)
{
    char *line = op_format(a, e);
    if (!line) {
        return ERR_NOMEM;
    }
    char *argv[64];
    int argc = 0, used = 0;
    for (char *t = strtok(line, " "); t && argc < 64; t = strtok(NULL, " ")) {
        argv[argc++] = t;
    }
    bool help;
    const Op *op = op_find_argv(argc - 1, argv + 1, &used);
    int rc = op ? op_parse(b, op, argc - used, argv + used, &help, e) : ERR_USAGE;
    free(line);
    return rc;
}

static void
to_distance(void)
{
    Err e;
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 16, 2.0, NULL, &e), ERR_OK); /* 2 mm voxels */
    const Op *op = op_find("measure_distance");
    T_CHECK(op && (op->flags & OP_SUBCMD));
    OpArgs a, b;
    op_args_init(&a, op);
    T_EQ(op_args_pos(&a, "s.nii", &e), ERR_OK);
    /* voxel indices: 2 mm each */
    T_EQ(op_args_set(&a, "from", "0,0,0", &e), ERR_OK);
    T_EQ(op_args_set(&a, "to", "3,4,12", &e), ERR_OK);
    T_NEAR(run1(&a, v, NULL, &e), 26, 1e-9);
    T_EQ(op_args_set(&a, "ras", "yes", &e), ERR_OK);
    T_NEAR(run1(&a, v, NULL, &e), 13, 1e-9);
    op_args_free(&a);
    /* the viewer's picks are patient mm, in fields that say so */
    op_args_init(&a, op);
    op_args_pos(&a, "s.nii", &e);
    int k = op_args_find(&a, "to-ras");
    T_CHECK(k >= 0 && a.f[k]->pick == OPP_PICK_LAST);
    T_EQ(op_args_set(&a, "from-ras", "0,0,0", &e), ERR_OK);
    T_EQ(op_args_set(&a, "to-ras", "3,4,12", &e), ERR_OK);
    T_NEAR(run1(&a, v, NULL, &e), 13, 1e-9);
    char *line = op_format(&a, &e);
    T_CONTAINS(line, "--from-ras 0,0,0 --to-ras 3,4,12");
    free(line);
    T_EQ(replay(&b, &a, &e), ERR_OK);
    T_NEAR(run1(&b, v, NULL, &e), 13, 1e-9);
    op_args_free(&b);
    /* both systems for one point, or neither: a usage error */
    T_EQ(op_args_set(&a, "from", "1,1,1", &e), ERR_OK);
    T_CHECK(isnan(run1(&a, v, NULL, &e)));
    T_EQ(e.code, ERR_USAGE);
    T_CONTAINS(e.msg, "not both");
    op_args_free(&a);
    op_args_init(&a, op);
    op_args_set(&a, "to-ras", "1,1,1", &e);
    T_CHECK(isnan(run1(&a, v, NULL, &e)));
    T_CONTAINS(e.msg, "--from");
    /* out of range */
    T_EQ(op_args_set(&a, "to-ras", "1,1,1e9", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--to-ras");
    op_args_free(&a);
    vol_unref(v);
}

static void
to_angle(void)
{
    Err e;
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 16, 0.5, NULL, &e), ERR_OK);
    const Op *op = op_find("measure_angle");
    OpArgs a, b;
    op_args_init(&a, op);
    op_args_pos(&a, "s.nii", &e);
    T_EQ(op_args_set(&a, "at-ras", "1,1,1", &e), ERR_OK);
    T_EQ(op_args_set(&a, "a-ras", "5,1,1", &e), ERR_OK);
    T_EQ(op_args_set(&a, "b-ras", "1,2,2", &e), ERR_OK);
    T_NEAR(run1(&a, v, NULL, &e), 90, 1e-9);
    T_EQ(replay(&b, &a, &e), ERR_OK);
    T_NEAR(run1(&b, v, NULL, &e), 90, 1e-9);
    op_args_free(&b);
    op_args_free(&a);
    /* voxel indices through the matrix: still 90 degrees, a ray 4 voxels = 2 mm */
    op_args_init(&a, op);
    op_args_set(&a, "at", "1,1,1", &e);
    op_args_set(&a, "a", "5,1,1", &e);
    op_args_set(&a, "b", "1,1,-7", &e);
    OpIn in = { .vol = v, .threads = 1 };
    OpResult r;
    op_result_init(&r);
    T_EQ(op->run(&r, &a, &in, NULL, &e), ERR_OK);
    T_NEAR(r.m[0].value, 90, 1e-9);
    T_STREQ(r.m[1].name, "a_mm");
    T_NEAR(r.m[1].value, 2, 1e-9);
    op_result_free(&r);
    op_args_free(&a);
    vol_unref(v);
}

/* Area from points placed on one image, pixels, and its journal line. */
static void
to_area(void)
{
    Err e;
    Img *im = img_new(40, 40, 1, &e);
    im->spacing[0] = 0.5;
    im->spacing[1] = 2;
    const Op *op = op_find("measure_area");
    OpArgs a;
    op_args_init(&a, op);
    int k = op_args_find(&a, "bspline");
    T_CHECK(k >= 0 && a.f[k]->pick == OPP_PICKS_PX);
    T_CHECK(op_args_find(&a, "axis") >= 0 && op_args_find(&a, "index") >= 0);
    op_args_pos(&a, "s.nii", &e);
    T_EQ(op_args_set(&a, "bspline", "10,10;30,10;30,30;10,30", &e), ERR_OK);
    T_EQ(op_args_set(&a, "index", "3", &e), ERR_OK);
    T_NEAR(run1(&a, NULL, im, &e), 4, 0); /* points */
    OpIn in = { .img = im, .threads = 1 };
    OpResult r;
    op_result_init(&r);
    T_EQ(op->run(&r, &a, &in, NULL, &e), ERR_OK);
    T_NEAR(r.m[1].value, 610, 1e-6);     /* px2 */
    T_NEAR(r.m[2].value, 610, 1e-6);     /* mm2 at 0.5 x 2 mm */
    op_result_free(&r);
    char *line = op_format(&a, &e);
    T_CONTAINS(line, "--index 3");
    T_CONTAINS(line, "--bspline '10,10;30,10;30,30;10,30'");
    free(line);
    /* a spline that crosses itself is an error of the run, not of the line */
    T_EQ(op_args_set(&a, "bspline", "0,0;10,10;20,0;10,-10;0,0;-10,10;-20,0;-10,-10", &e),
         ERR_OK);
    T_CHECK(isnan(run1(&a, NULL, im, &e)));
    T_CONTAINS(e.msg, "crosses itself");
    T_EQ(op_args_set(&a, "bspline", "1,1;2e6,1;3,3", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--bspline");
    op_args_free(&a);
    img_free(im);
}

void t_opmeasure(void);

void
t_opmeasure(void)
{
    T_RUN(to_distance);
    T_RUN(to_angle);
    T_RUN(to_area);
}
