/* t_opimg.c - the 2-D image operations (calc, window, roi, equalize, zoom,
 * rotate) through the table as the viewer calls them: args set by name, run
 * on an image in hand, and the journal line (op_format) parsed back and run
 * again to the same pixels.  The old journal wrote `window --outside no` and
 * `roi --shape ... --region ...`, which did not replay (issue 13). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../src/ops/op.h"
#include "t.h"

/* A 40x30 ramp with a bright square: every op has something to change. */
static Img *
test_img(void)
{
    Err e;
    Img *im = img_new(40, 30, 1, &e);
    for (int y = 0; im && y < im->h; y++) {
        for (int x = 0; x < im->w; x++) {
            *img_px(im, x, y) = (float)(x + 2 * y + (x > 10 && x < 20 && y > 5 && y < 15) * 100);
        }
    }
    if (im) {
        im->spacing[0] = im->spacing[1] = 0.5;
        memcpy(im->edge, (char[4][4]){ "R", "L", "A", "P" }, sizeof im->edge);
    }
    return im;
}

/* Runs a on im (named "a" for calc); the result image, NULL on an error (e). */
static Img *
run_img(const OpArgs *a, const Img *im, Err *e)
{
    OpIn in;
    memset(&in, 0, sizeof in);
    in.img = im;
    in.imgs[0] = im;
    in.names[0] = "a";
    in.n_imgs = 1;
    in.threads = 2;
    OpResult r;
    op_result_init(&r);
    err_clear(e);
    Img *out = NULL;
    if (a->op->run(&r, a, &in, NULL, e) == ERR_OK && r.kind == OPR_IMAGE) {
        out = r.img;
        r.img = NULL;
    }
    op_result_free(&r);
    return out;
}

/* Splits a journal line into words as sh does for op_quote's output
 * ('...' with '\'' inside); the words point into line. */
static int
split(char *line, char **argv, int max)
{
    int argc = 0;
    char *r = line, *w = line;
    while (*r && argc < max) {
        while (*r == ' ') {
            r++;
        }
        if (!*r) {
            break;
        }
        argv[argc++] = w;
        while (*r && *r != ' ') {
            if (*r == '\'') {
                for (r++; *r && *r != '\''; ) {
                    *w++ = *r++;
                }
                r += *r == '\'';
            } else if (*r == '\\' && r[1]) {
                *w++ = r[1];
                r += 2;
            } else {
                *w++ = *r++;
            }
        }
        r += *r == ' ';
        *w++ = '\0';
    }
    return argc;
}

/* The journal line of a, parsed back into b; the line in *text (free()). */
static int
replay(OpArgs *b, const OpArgs *a, char **text, Err *e)
{
    char *line = op_format(a, e);
    if (!line) {
        return e->code;
    }
    *text = strdup(line);
    char *argv[64];
    int argc = split(line, argv, 64), used = 0;
    bool help;
    const Op *op = op_find_argv(argc - 1, argv + 1, &used);
    int rc = op ? op_parse(b, op, argc - used, argv + used, &help, e) : ERR_USAGE;
    free(line);
    return rc;
}

static bool
same_img(const Img *x, const Img *y)
{
    if (!x || !y || x->w != y->w || x->h != y->h || x->nc != y->nc) {
        return false;
    }
    for (size_t i = 0; i < (size_t)x->w * (size_t)x->h * (size_t)x->nc; i++) {
        if (!(x->data[i] == y->data[i] || (isnan(x->data[i]) && isnan(y->data[i])))) {
            return false;
        }
    }
    return true;
}

/* Sets name=value pairs (NULL-terminated) on op's args as a form would,
 * runs, replays the journal line and runs that; both images equal.  The
 * replayed line must contain want. */
static void
round_trip(const char *opname, const char *const *kv, const char *want)
{
    Err e;
    const Op *op = op_find(opname);
    T_CHECK(op != NULL);
    if (!op) {
        return;
    }
    OpArgs a, b;
    op_args_init(&a, op);
    for (int i = 0; kv[i]; i += 2) {
        T_EQ(op_args_set(&a, kv[i], kv[i + 1], &e), ERR_OK);
    }
    /* the input the journal names: a file for the image, NAME=FILE for calc */
    T_EQ(op_args_pos(&a, strcmp(opname, "calc") == 0 ? "a=result1.mha" : "result1.mha", &e),
         ERR_OK);
    Img *im = test_img();
    Img *r1 = run_img(&a, im, &e);
    T_CHECK(r1 != NULL);
    char *line = NULL;
    T_EQ(replay(&b, &a, &line, &e), ERR_OK);
    if (line) {
        T_CONTAINS(line, want);
    }
    Img *r2 = run_img(&b, im, &e);
    T_CHECK(same_img(r1, r2));
    free(line);
    img_free(r1);
    img_free(r2);
    img_free(im);
    op_args_free(&a);
    op_args_free(&b);
}

static void
toi_window(void)
{
    round_trip("window", (const char *[]){ "range", "10:60", NULL }, " --range 10:60");
    round_trip("window", (const char *[]){ "range", "10:60", "outside", "yes", NULL },
               " --outside");
    /* a flag set to no (a form's choice) is left out of the line, not written "no" */
    Err e;
    OpArgs a;
    op_args_init(&a, op_find("window"));
    T_EQ(op_args_set(&a, "range", "0:1", &e), ERR_OK);
    T_EQ(op_args_set(&a, "outside", "no", &e), ERR_OK);
    char *line = op_format(&a, &e);
    T_CHECK(line && !strstr(line, "outside"));
    free(line);
    T_EQ(op_args_set(&a, "range", "5:5", &e), ERR_USAGE);
    T_EQ(op_args_set(&a, "range", "0:1e31", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--range");
    op_args_free(&a);
}

static void
toi_roi(void)
{
    round_trip("roi", (const char *[]){ "region", "rect:3,4,20,12", "crop", "yes", NULL },
               " --region rect:3,4,20,12 --crop");
    round_trip("roi", (const char *[]){ "shape", "circle", "region", "circle:20,15,6",
                                        "outside", "yes", NULL }, " --shape circle");
    round_trip("roi", (const char *[]){ "region", "poly:2,2,30,3,15,25", NULL }, "poly:");
    round_trip("roi", (const char *[]){ "region", "bspline:5,5,30,6,28,25,6,22", NULL },
               "bspline:");
    /* the viewer's picks as a region equal today's command-line spelling */
    Err e;
    OpArgs a, b;
    op_args_init(&a, op_find("roi"));
    op_args_init(&b, op_find("roi"));
    T_EQ(op_args_set(&a, "region", "poly:2,2,30,3,15,25", &e), ERR_OK);
    T_EQ(op_args_set(&b, "poly", "2,2;30,3;15,25", &e), ERR_OK);
    Img *im = test_img();
    Img *ra = run_img(&a, im, &e), *rb = run_img(&b, im, &e);
    T_CHECK(same_img(ra, rb));
    img_free(ra);
    img_free(rb);
    /* a shape the region does not have, or two regions: refused by the run */
    T_EQ(op_args_set(&a, "shape", "circle", &e), ERR_OK);
    T_CHECK(run_img(&a, im, &e) == NULL);
    T_EQ(e.code, ERR_USAGE);
    T_CONTAINS(e.msg, "--shape circle but --region is a poly");
    T_EQ(op_args_set(&a, "shape", NULL, &e), ERR_OK);
    T_EQ(op_args_set(&a, "rect", "1,1,3,3", &e), ERR_OK);
    T_CHECK(run_img(&a, im, &e) == NULL);
    T_CONTAINS(e.msg, "give one ROI");
    img_free(im);
    op_args_free(&a);
    op_args_free(&b);
}

static void
toi_others(void)
{
    round_trip("equalize", (const char *[]){ NULL }, "anamica equalize result1.mha");
    round_trip("equalize", (const char *[]){ "range", "20:90", NULL }, " --range 20:90");
    round_trip("zoom", (const char *[]){ "size", "64x48", NULL }, " --size 64x48");
    round_trip("rotate", (const char *[]){ "quarter-turns", "-1", NULL },
               " --quarter-turns -1");
    round_trip("calc", (const char *[]){ "expr", "b = a - gauss(a, 2)", NULL },
               " --expr 'b = a - gauss(a, 2)'");
    /* a rotation of -1 is one of 3; equalize of LO == HI is a copy */
    Err e;
    OpArgs a, b;
    op_args_init(&a, op_find("rotate"));
    op_args_init(&b, op_find("rotate"));
    T_EQ(op_args_set(&a, "quarter-turns", "-1", &e), ERR_OK);
    T_EQ(op_args_set(&b, "quarter-turns", "3", &e), ERR_OK);
    Img *im = test_img();
    Img *ra = run_img(&a, im, &e), *rb = run_img(&b, im, &e);
    T_CHECK(same_img(ra, rb));
    T_CHECK(ra && ra->w == 30 && ra->h == 40);
    img_free(ra);
    img_free(rb);
    op_args_free(&a);
    op_args_free(&b);
    op_args_init(&a, op_find("equalize"));
    T_EQ(op_args_set(&a, "range", "40:40", &e), ERR_OK);
    ra = run_img(&a, im, &e);
    T_CHECK(same_img(ra, im));
    img_free(ra);
    T_EQ(op_args_set(&a, "range", "9:2", &e), ERR_OK); /* TEXT: the run checks it */
    T_CHECK(run_img(&a, im, &e) == NULL);
    T_EQ(e.code, ERR_USAGE);
    T_CONTAINS(e.msg, "LO > HI");
    op_args_free(&a);
    img_free(im);
}

void t_opimg(void);

void
t_opimg(void)
{
    T_RUN(toi_window);
    T_RUN(toi_roi);
    T_RUN(toi_others);
}
