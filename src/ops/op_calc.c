/* op_calc.c - `calc`: image algebra over named images ('b = a + sobel(a)').
 *
 * Arguments: the expression (the first positional argument, or --expr, which
 * the viewer's form fills), then NAME=IN for each input image.  The loader
 * reads each NAME=IN into in->imgs, in->names holding the whole argument;
 * a caller with images in hand (the viewer) may name them bare ("a"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/calc.h"
#include "../core/text.h"
#include "op.h"

#define N_IN ((int)(sizeof ((OpIn *)0)->imgs / sizeof ((OpIn *)0)->imgs[0]))

static const OpField fields[] = {
    { .name = "expr", .kind = OPF_TEXT, .rule = "the first argument",
      .help = "the expression, e.g. 'b = a - gauss(a, 2)' (one that starts with '-' goes here)" },
};

/* Checks a NAME=IN argument and copies NAME into name; ERR_USAGE. */
static int
input_name(const char *arg, char name[CALC_NAME_MAX + 1], Err *e)
{
    const char *eq = strchr(arg, '=');
    size_t nl = eq ? (size_t)(eq - arg) : 0;
    size_t word = strspn(arg, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_0123456789");
    if (!eq || nl == 0 || word != nl || nl > CALC_NAME_MAX || !eq[1]) {
        return err_set(e, ERR_USAGE, "calc: '%s' is not NAME=IN (e.g. a=scan.nii.gz)", arg);
    }
    memcpy(name, arg, nl);
    name[nl] = '\0';
    if (!calc_name_ok(name)) {
        return err_set(e, ERR_USAGE, "calc: '%s' cannot name an image: use letters, digits "
                       "and _, not starting with a digit, and not a function name", name);
    }
    return ERR_OK;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    bool by_opt = op_given(a, "expr");
    if (!by_opt && a->n_pos == 0) {
        return err_set(e, ERR_USAGE, "calc: no expression given (e.g. 'b = a + sobel(a)' a=IN)");
    }
    const char *expr = by_opt ? op_str(a, "expr") : a->pos[0];
    int first = by_opt ? 0 : 1, n_args = a->n_pos - first;
    char name[N_IN][CALC_NAME_MAX + 1];
    for (int i = first; i < a->n_pos; i++) {
        int rc = input_name(a->pos[i], name[0], e);
        if (rc) {
            return rc;
        }
    }
    if (n_args > N_IN) {
        return err_set(e, ERR_USAGE, "calc: %d inputs; at most %d", n_args, N_IN);
    }
    /* the inputs in the loader's order, named by their NAME= part; one read
     * from the expression argument itself is not an input */
    const char *names[N_IN];
    const Img *imgs[N_IN];
    int n = 0;
    for (int i = 0; i < in->n_imgs; i++) {
        if (!by_opt && in->names[i] == a->pos[0]) {
            continue;
        }
        /* "a=FILE" from the command line; the viewer may give a bare "a" */
        const char *nm = in->names[i] ? in->names[i] : "a";
        if (!strchr(nm, '=')) {
            snprintf(name[n], sizeof name[n], "%s", nm);
        } else if (input_name(nm, name[n], e)) {
            return e->code;
        }
        names[n] = name[n];
        imgs[n++] = in->imgs[i];
    }
    CalcProg *prog;
    int rc = calc_parse(&prog, expr, e);
    if (rc) {
        return rc;
    }
    Img *out = NULL;
    rc = calc_eval(&out, prog, names, imgs, n, in->threads, e);
    const char *on = calc_output_name(prog);
    char *jo = text_json(on ? on : ""), *je = text_json(expr);
    calc_free(prog);
    if (rc || !jo || !je) {
        free(jo);
        free(je);
        img_free(out);
        return rc ? rc : err_set(e, ERR_NOMEM, "calc: out of memory");
    }
    res->kind = OPR_IMAGE;
    res->img = out;
    snprintf(res->title, sizeof res->title, "calc");
    double lo, hi;
    img_range(out, &lo, &hi);
    char range[80];
    if (isnan(lo)) {
        snprintf(range, sizeof range, "null");
    } else {
        snprintf(range, sizeof range, "[%.9g, %.9g]", lo, hi);
    }
    rc = text_catf(&res->json, e, "\"output\": %s, \"expression\": %s, \"range\": %s", jo, je,
                   range);
    free(jo);
    free(je);
    return rc;
}

OP_DECLARE(calc) = {
    .name = "calc",
    .summary = "image algebra: 'b = a + sobel(a)' over named images",
    .usage = "EXPR NAME=IN [NAME=IN ...]",
    .details = "  anamica calc 'b = a + sobel(a)' a=samples/CT_small.dcm -o b.png\n"
               "  anamica calc 'm = gauss(a, 2); b = clamp(a - m, -50, 50)' a=IN -o b.mha\n"
               "Operators + - * / (usual precedence, left to right), unary minus,\n"
               "parentheses, numbers (2, 0.5, 1e-3), statements separated by ';', each\n"
               "optionally naming its result (NAME = ...); the last one is the output.  An\n"
               "image with a number applies the number to every pixel; images must have the\n"
               "same size.  IEEE arithmetic: x/0 is +-Inf, 0/0 and NaN give NaN (no data).\n"
               "NAME is letters, digits and _ (not a function name); --axis and --index\n"
               "apply to every volume input.  With --expr EXPR, every argument is NAME=IN.\n"
               "The functions, the grammar and the rules: doc/calc.md.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGES,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_THREADS | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = N_IN + 1,
};
