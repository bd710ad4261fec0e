/* t_opfmt.c - the table's parsing and formatting rules: repeated options
 * (OPF_MULTI accumulates, any other is refused), an argument starting with
 * '-' written after "--", the ROI kind's separators and counts, a point's
 * count in its message, a `.when` in --help, and an OPF_INFILE field's file
 * handed to the run in OpIn (measure volume reads no file itself). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../src/alg/phantom.h"
#include "../src/ops/op.h"
#include "t.h"

/* Parses the words of line (split at spaces; no quoting) after its op. */
static int
parse_line(OpArgs *a, const char *op_name, const char *line, Err *e)
{
    static char buf[4096];
    char *argv[64];
    int argc = 0;
    snprintf(buf, sizeof buf, "%s", line);
    for (char *t = strtok(buf, " "); t && argc < 64; t = strtok(NULL, " ")) {
        argv[argc++] = t;
    }
    bool help;
    err_clear(e);
    return op_parse(a, op_find(op_name), argc, argv, &help, e);
}

static void
tf_multi(void)
{
    OpArgs a, b;
    Err e;
    T_EQ(parse_line(&a, "render", "render in.nii --mode mip --cut 0:1,0:1,0:1 --cut 2:3,2:3,2:3",
                    &e), ERR_OK);
    T_STREQ(op_str(&a, "cut"), "0:1,0:1,0:1;2:3,2:3,2:3");
    char *line = op_format(&a, &e);
    T_CONTAINS(line, "--cut 0:1,0:1,0:1 --cut 2:3,2:3,2:3");
    /* back to the same value */
    T_EQ(parse_line(&b, "render", line + strlen("anamica "), &e), ERR_OK);
    T_STREQ(op_str(&b, "cut"), "0:1,0:1,0:1;2:3,2:3,2:3");
    free(line);
    op_args_free(&a);
    op_args_free(&b);
    /* a single-valued option (or its alias) given twice is refused */
    T_EQ(parse_line(&a, "filter", "filter in.png --op gaussian --sigma 2 --sigma 3", &e),
         ERR_USAGE);
    T_CONTAINS(e.msg, "--sigma given twice");
    op_args_free(&a);
    T_EQ(parse_line(&a, "render", "render in.nii --mode mip --az 1 --azimuth 2", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--azimuth given twice");
    op_args_free(&a);
    /* a flag twice is still the flag */
    T_EQ(parse_line(&a, "render", "render in.nii --mode mip --json --json", &e), ERR_OK);
    op_args_free(&a);
}

static void
tf_dash(void)
{
    OpArgs a, b;
    Err e;
    T_EQ(parse_line(&a, "calc", "calc -o out.png -- -a a=in.png", &e), ERR_OK);
    char *line = op_format(&a, &e);
    T_STREQ(line, "anamica calc -o out.png -- -a a=in.png");
    T_EQ(parse_line(&b, "calc", line + strlen("anamica "), &e), ERR_OK);
    T_EQ(b.n_pos, 2);
    T_STREQ(b.pos[0], "-a");
    free(line);
    op_args_free(&a);
    op_args_free(&b);
    /* no such argument: the arguments first, as before */
    T_EQ(parse_line(&a, "calc", "calc a=in.png -o out.png", &e), ERR_OK);
    line = op_format(&a, &e);
    T_STREQ(line, "anamica calc a=in.png -o out.png");
    free(line);
    op_args_free(&a);
}

static void
tf_roi(void)
{
    OpArgs a;
    Err e;
    op_args_init(&a, op_find("roi"));
    int n;
    T_EQ(op_args_set(&a, "region", "poly:0,0;4,0; 4,4 0,4", &e), ERR_OK);
    const double *v = op_vec(&a, "region", &n);
    T_EQ(n, 9);
    T_NEAR(v[0], 1, 0);  /* poly */
    T_NEAR(v[5], 4, 0);
    T_NEAR(v[8], 4, 0);
    T_EQ(op_args_set(&a, "region", "rect:1,2,3", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--region rect takes X0,Y0,X1,Y1");
    T_EQ(op_args_set(&a, "region", "circle:1,2,3,4", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "X,Y,R");
    T_EQ(op_args_set(&a, "region", "bspline:1,2;3", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "not 3 numbers");
    T_EQ(op_args_set(&a, "region", "poly:1,2,", &e), ERR_USAGE);
    T_EQ(op_args_set(&a, "region", "circle:1,2,3", &e), ERR_OK);
    op_args_free(&a);
}

static void
tf_point(void)
{
    OpArgs a;
    Err e;
    op_args_init(&a, op_find("section"));
    T_EQ(op_args_set(&a, "angles", "1,2,3", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "4 numbers");
    T_EQ(op_args_set(&a, "point", "1,2,3,4", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "X,Y,Z (3 numbers)");
    op_args_free(&a);
}

static void
tf_when(void)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&buf, &n);
    op_help(fp, op_find("render"));
    fclose(fp);
    T_CONTAINS(buf, "with --rehearse)");
    T_CHECK(strstr(buf, "with -- ") == NULL);
    T_CHECK(strstr(buf, "--rehearse yes") == NULL);
    free(buf);
}

static void
tf_infile(void)
{
    Vol *v = NULL;
    Err e;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 16, 1.0, NULL, &e), ERR_OK);
    OpArgs a;
    T_EQ(parse_line(&a, "measure_volume", "volume sph.nii --contours /nonexistent.json", &e),
         ERR_OK);
    OpIn in;
    memset(&in, 0, sizeof in);
    in.vol = v;
    in.threads = 1;
    OpResult r;
    op_result_init(&r);
    /* not loaded: the run refuses rather than opening it */
    T_EQ(a.op->run(&r, &a, &in, NULL, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "not read");
    static char js[] = "{\"contours\": [{\"slice\": 7, \"points\": [[4, 4], [10, 4], "
                       "[10, 10], [4, 10]]}]}";
    in.files[0] = (OpInFile){ "contours", "/nonexistent.json", js, sizeof js - 1 };
    in.n_files = 1;
    T_EQ(a.op->run(&r, &a, &in, NULL, &e), ERR_OK);
    T_STREQ(r.m[0].name, "volume_mm3");
    T_CHECK(r.m[0].value > 0);
    op_result_free(&r);
    op_args_free(&a);
    vol_unref(v);
}

void t_opfmt(void);

void
t_opfmt(void)
{
    T_RUN(tf_multi);
    T_RUN(tf_dash);
    T_RUN(tf_roi);
    T_RUN(tf_point);
    T_RUN(tf_when);
    T_RUN(tf_infile);
}
