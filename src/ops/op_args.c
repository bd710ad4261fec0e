/* op_args.c - an operation's arguments: set from text, checked against the
 * table, read back by name. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "op.h"
#include "op_groups.h"

void
op_args_init(OpArgs *a, const Op *op)
{
    memset(a, 0, sizeof *a);
    a->op = op;
    for (int i = 0; i < op->n_fields && a->n < OP_MAX_FIELDS; i++) {
        a->f[a->n++] = &op->fields[i];
    }
    op_groups_add(a);
    for (int i = 0; i < a->n; i++) {
        if (a->f[i]->def) {
            Err e; /* a default that does not parse is caught by the table test */
            op_args_set(a, a->f[i]->name, a->f[i]->def, &e);
            a->val[i].set = false;
        }
    }
}

static void
val_clear(OpVal *v)
{
    free(v->text);
    free(v->v);
    memset(v, 0, sizeof *v);
}

void
op_args_free(OpArgs *a)
{
    if (!a) {
        return;
    }
    for (int i = 0; i < a->n; i++) {
        val_clear(&a->val[i]);
    }
    for (int i = 0; i < a->n_pos; i++) {
        free(a->pos[i]);
    }
    a->n = a->n_pos = 0;
}

int
op_args_copy(OpArgs *dst, const OpArgs *src, Err *e)
{
    *dst = *src;
    for (int i = 0; i < src->n; i++) {
        dst->val[i].text = NULL;
        dst->val[i].v = NULL;
    }
    for (int i = 0; i < src->n_pos; i++) {
        dst->pos[i] = NULL;
    }
    int bad = 0;
    for (int i = 0; i < src->n; i++) {
        const OpVal *s = &src->val[i];
        if (s->text && !(dst->val[i].text = strdup(s->text))) {
            bad = 1;
        }
        if (s->n_v > 0) {
            dst->val[i].v = malloc(sizeof(double) * (size_t)s->n_v);
            if (dst->val[i].v) {
                memcpy(dst->val[i].v, s->v, sizeof(double) * (size_t)s->n_v);
            } else {
                bad = 1;
            }
        }
    }
    for (int i = 0; i < src->n_pos; i++) {
        if (!(dst->pos[i] = strdup(src->pos[i]))) {
            bad = 1;
        }
    }
    if (bad) {
        op_args_free(dst);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    return ERR_OK;
}

int
op_args_find(const OpArgs *a, const char *name)
{
    for (int i = 0; i < a->n; i++) {
        if (strcmp(a->f[i]->name, name) == 0
            || (a->f[i]->alias && strcmp(a->f[i]->alias, name) == 0)) {
            return i;
        }
    }
    return -1;
}

/* ---- values ---- */

static bool
parse_num(const char *s, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    return end != s && *end == '\0' && errno != ERANGE && isfinite(*x);
}

/* "unit" for messages: " mm" or "". */
static const char *
unit_sp(const OpField *f, char *buf, size_t len)
{
    snprintf(buf, len, "%s%s", f->unit ? " " : "", f->unit ? f->unit : "");
    return buf;
}

static int
range_err(const OpField *f, const char *text, const char *what, Err *e)
{
    char u[40];
    return err_set(e, ERR_USAGE, "--%s '%s' %s: %g .. %g%s", f->name, text, what, f->min, f->max,
                   unit_sp(f, u, sizeof u));
}

static bool
in_range(const OpField *f, double x)
{
    if (f->min == 0 && f->max == 0) {
        return true; /* no bounds */
    }
    return (f->flags & OPF_POSITIVE ? x > f->min : x >= f->min) && x <= f->max;
}

/* The number in p[0 .. len) as v[*n] (*n < max), counted in *n; false when
 * it is not one or there is no room. */
static bool
take_num(const char *p, size_t len, double *v, int *n, int max)
{
    char tok[64];
    if (len == 0 || len >= sizeof tok || *n >= max) {
        return false;
    }
    memcpy(tok, p, len);
    tok[len] = '\0';
    return parse_num(tok, &v[(*n)++]);
}

/* Numbers separated by sep into v (at most max); returns the count, or -1. */
static int
parse_list(const char *s, char sep, double *v, int max)
{
    int n = 0;
    const char *p = s;
    for (;;) {
        const char *q = strchr(p, sep);
        if (!take_num(p, q ? (size_t)(q - p) : strlen(p), v, &n, max)) {
            return -1;
        }
        if (!q) {
            return n;
        }
        p = q + 1;
    }
}

/* A shape's numbers: ',' between the numbers of a point, ';' or spaces
 * between points (as POINTS takes them), or ',' throughout.  Returns the
 * count, or -1. */
static int
parse_roi_numbers(const char *s, double *v, int max)
{
    int n = 0;
    const char *p = s + strspn(s, " ");
    while (*p) {
        size_t len = strcspn(p, ",; ");
        if (!take_num(p, len, v, &n, max)) {
            return -1;
        }
        p += len;
        size_t sp = strspn(p, " ");
        if (p[sp] == ',') {
            p += sp + 1;
            p += strspn(p, " ");
            if (!*p) {
                return -1; /* a trailing ',' */
            }
        } else {
            p += strspn(p, "; ");
        }
    }
    return n;
}

static int
choice_index(const char *choices, const char *s)
{
    int k = 0;
    size_t n = strlen(s);
    for (const char *p = choices; p && *p; k++) {
        const char *q = strchr(p, '|');
        size_t len = q ? (size_t)(q - p) : strlen(p);
        if (len == n && strncmp(p, s, n) == 0) {
            return k;
        }
        p = q ? q + 1 : NULL;
    }
    return -1;
}

static const char *const roi_kinds[] = { "rect", "poly", "circle", "bspline" };

/* How a point of dims numbers is written, for messages. */
static const char *
point_form(int dims)
{
    static const char *const forms[] = { "", "X", "X,Y", "X,Y,Z", "A,B,C,D", "A,B,C,D,E",
                                         "X,Y,Z,NX,NY,NZ" };
    return dims >= 1 && dims <= 6 ? forms[dims] : "N,N,...";
}

/* Parses text for f into v (v->v allocated); ERR_USAGE with the message. */
static int
val_parse(const OpField *f, const char *text, OpVal *v, Err *e)
{
    double tmp[OP_MAX_POINTS * 3];
    int n = 0;
    memset(v, 0, sizeof *v);
    switch (f->kind) {
    case OPF_NUMBER:
    case OPF_INTEGER: {
        double x;
        if (!parse_num(text, &x)) {
            return err_set(e, ERR_USAGE, "--%s '%s' is not a number", f->name, text);
        }
        if (f->kind == OPF_INTEGER && x != floor(x)) {
            return err_set(e, ERR_USAGE, "--%s '%s' is not a whole number", f->name, text);
        }
        if (!in_range(f, x)) {
            return range_err(f, text, "is out of range", e);
        }
        if (f->kind == OPF_INTEGER && (f->flags & OPF_ODD) && fmod(fabs(x), 2) != 1) {
            return range_err(f, text, "is not odd", e);
        }
        v->num = x;
        break;
    }
    case OPF_CHOICE: {
        int k = choice_index(f->choices, text);
        if (k < 0) {
            return err_set(e, ERR_USAGE, "--%s '%s' is not one of %s", f->name, text,
                           f->choices);
        }
        v->num = k;
        break;
    }
    case OPF_FLAG:
        if (!strcmp(text, "yes") || !strcmp(text, "1") || !strcmp(text, "true")) {
            v->num = 1;
            text = "yes";
        } else if (!strcmp(text, "no") || !strcmp(text, "0") || !strcmp(text, "false")) {
            v->num = 0;
            text = "no";
        } else {
            return err_set(e, ERR_USAGE, "--%s takes no value ('%s')", f->name, text);
        }
        break;
    case OPF_POINT:
    case OPF_POINTS: {
        int dims = f->dims > 0 ? f->dims : 3;
        if (f->kind == OPF_POINT) {
            n = parse_list(text, ',', tmp, OP_MAX_POINTS);
            if (n != dims) {
                return err_set(e, ERR_USAGE, "--%s '%.60s' is not %s (%d numbers)", f->name,
                               text, point_form(dims), dims);
            }
        } else {
            /* points "x,y;x,y" (a ';' or a space between points) */
            const char *p = text;
            while (*p) {
                char tok[256];
                size_t len = strcspn(p, "; ");
                if (len == 0 || len >= sizeof tok || n + dims > (int)(sizeof tmp / sizeof *tmp)) {
                    return err_set(e, ERR_USAGE, "--%s '%.60s' is not a list of points "
                                   "X,Y%s;X,Y%s;... (at most %d)", f->name, text,
                                   dims == 3 ? ",Z" : "", dims == 3 ? ",Z" : "", OP_MAX_POINTS);
                }
                memcpy(tok, p, len);
                tok[len] = '\0';
                if (parse_list(tok, ',', tmp + n, dims) != dims) {
                    return err_set(e, ERR_USAGE, "--%s: point '%s' is not %s (%d numbers)",
                                   f->name, tok, point_form(dims), dims);
                }
                n += dims;
                p += len;
                p += strspn(p, "; ");
            }
            if (n == 0) {
                return err_set(e, ERR_USAGE, "--%s: no points given", f->name);
            }
        }
        for (int i = 0; i < n; i++) {
            if (!in_range(f, tmp[i])) {
                char u[40];
                return err_set(e, ERR_USAGE, "--%s '%.60s': %g is out of range %g .. %g%s",
                               f->name, text, tmp[i], f->min, f->max, unit_sp(f, u, sizeof u));
            }
        }
        break;
    }
    case OPF_RANGE: {
        const char *c = text[0] ? strchr(text + 1, ':') : NULL;
        char lo_s[64];
        size_t len = c ? (size_t)(c - text) : 0;
        if (!c || len >= sizeof lo_s) {
            return err_set(e, ERR_USAGE, "--%s '%s' is not LO:HI", f->name, text);
        }
        memcpy(lo_s, text, len);
        lo_s[len] = '\0';
        if (!parse_num(lo_s, &tmp[0]) || !parse_num(c + 1, &tmp[1])) {
            return err_set(e, ERR_USAGE, "--%s '%s' is not LO:HI", f->name, text);
        }
        if (!(tmp[0] < tmp[1])) {
            return err_set(e, ERR_USAGE, "--%s '%s' is not LO:HI with LO < HI", f->name, text);
        }
        if (!in_range(f, tmp[0]) || !in_range(f, tmp[1])) {
            return range_err(f, text, "is out of range", e);
        }
        n = 2;
        break;
    }
    case OPF_ROI: {
        const char *c = strchr(text, ':');
        int k = -1;
        for (int i = 0; c && i < 4; i++) {
            if ((size_t)(c - text) == strlen(roi_kinds[i])
                && strncmp(text, roi_kinds[i], (size_t)(c - text)) == 0) {
                k = i;
            }
        }
        if (k < 0) {
            return err_set(e, ERR_USAGE, "--%s '%.60s' is not SHAPE:NUMBERS (rect:X0,Y0,X1,Y1, "
                           "circle:CX,CY,R, poly:X,Y,..., bspline:X,Y,...)", f->name, text);
        }
        tmp[0] = k;
        int m = parse_roi_numbers(c + 1, tmp + 1, (int)(sizeof tmp / sizeof *tmp) - 1);
        if (m < 0) {
            return err_set(e, ERR_USAGE, "--%s '%.60s': the shape's numbers are malformed",
                           f->name, text);
        }
        /* rect and circle: so many numbers; poly and bspline: whole points */
        static const int want[] = { 4, -2, 3, -2 };
        static const char *const form[] = { "X0,Y0,X1,Y1", "points X,Y;X,Y;...", "X,Y,R",
                                            "points X,Y;X,Y;..." };
        if (want[k] > 0 ? m != want[k] : (m == 0 || m % 2)) {
            return err_set(e, ERR_USAGE, "--%s %s takes %s (%s), not %d numbers ('%.60s')",
                           f->name, roi_kinds[k], form[k],
                           want[k] > 0 ? (k == 0 ? "4 numbers" : "3 numbers") : "pairs", m,
                           text);
        }
        n = m + 1;
        break;
    }
    case OPF_TEXT:
    case OPF_PATH:
        if (strlen(text) > 4000) {
            return err_set(e, ERR_USAGE, "--%s: the value is too long", f->name);
        }
        break;
    default:
        return err_set(e, ERR_USAGE, "--%s: unknown field kind", f->name);
    }
    v->text = strdup(text);
    if (n > 0) {
        v->v = malloc(sizeof(double) * (size_t)n);
        if (v->v) {
            memcpy(v->v, tmp, sizeof(double) * (size_t)n);
        }
        v->n_v = n;
    }
    if (!v->text || (n > 0 && !v->v)) {
        val_clear(v);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    v->has = true;
    return ERR_OK;
}

int
op_field_check(const OpField *f, const char *text, Err *e)
{
    OpVal v;
    int rc = val_parse(f, text, &v, e);
    val_clear(&v);
    return rc;
}

int
op_args_set(OpArgs *a, const char *name, const char *text, Err *e)
{
    int i = op_args_find(a, name);
    if (i < 0) {
        return err_set(e, ERR_USAGE, "unknown option '--%s'", name);
    }
    const OpField *f = a->f[i];
    OpVal v;
    if (!text || !text[0]) {
        val_clear(&a->val[i]);
        if (f->def) {
            int rc = val_parse(f, f->def, &a->val[i], e);
            a->val[i].set = false;
            return rc;
        }
        return ERR_OK;
    }
    int rc = val_parse(f, text, &v, e);
    if (rc) {
        return rc;
    }
    val_clear(&a->val[i]);
    a->val[i] = v;
    a->val[i].set = true;
    return ERR_OK;
}

int
op_args_pos(OpArgs *a, const char *s, Err *e)
{
    if (a->n_pos >= OP_MAX_POS) {
        return err_set(e, ERR_USAGE, "too many arguments (at most %d)", OP_MAX_POS);
    }
    if (!(a->pos[a->n_pos] = strdup(s))) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    a->n_pos++;
    return ERR_OK;
}

int
op_args_complete(OpArgs *a, Err *e)
{
    const Op *op = a->op;
    /* `convert IN OUT`: the last argument is the output, written -o OUT */
    if ((op->flags & OP_POS_OUT) && a->n_pos == op->max_pos && a->n_pos > op->min_pos
        && !op_given(a, "output")) {
        int rc = op_args_set(a, "output", a->pos[a->n_pos - 1], e);
        if (rc) {
            return rc;
        }
        free(a->pos[--a->n_pos]);
    }
    for (int i = 0; i < a->n; i++) {
        if ((a->f[i]->flags & OPF_REQUIRED) && !a->val[i].has) {
            return err_set(e, ERR_USAGE, "no --%s given (%s)", a->f[i]->name, a->f[i]->help);
        }
    }
    if (a->n_pos < op->min_pos) {
        return err_set(e, ERR_USAGE, "%s given (usage: %s)",
                       a->n_pos == 0 ? "no input" : "too few arguments",
                       op->usage ? op->usage : "");
    }
    if (op->max_pos >= 0 && a->n_pos > op->max_pos) {
        return err_set(e, ERR_USAGE, "unexpected argument '%s'", a->pos[op->max_pos]);
    }
    return ERR_OK;
}

/* ---- accessors ---- */

static const OpVal *
get(const OpArgs *a, const char *name)
{
    int i = op_args_find(a, name);
    return i < 0 ? NULL : &a->val[i];
}

bool
op_has(const OpArgs *a, const char *name)
{
    const OpVal *v = get(a, name);
    return v && v->has;
}

bool
op_given(const OpArgs *a, const char *name)
{
    const OpVal *v = get(a, name);
    return v && v->set;
}

double
op_num(const OpArgs *a, const char *name)
{
    const OpVal *v = get(a, name);
    return v && v->has ? v->num : 0;
}

long
op_int(const OpArgs *a, const char *name)
{
    return (long)op_num(a, name);
}

bool
op_flag(const OpArgs *a, const char *name)
{
    return op_num(a, name) != 0;
}

int
op_choice(const OpArgs *a, const char *name)
{
    const OpVal *v = get(a, name);
    return v && v->has ? (int)v->num : -1;
}

const char *
op_str(const OpArgs *a, const char *name)
{
    const OpVal *v = get(a, name);
    return v && v->has ? v->text : NULL;
}

const double *
op_vec(const OpArgs *a, const char *name, int *n)
{
    const OpVal *v = get(a, name);
    *n = v && v->has ? v->n_v : 0;
    return v && v->has ? v->v : NULL;
}

const OpInFile *
op_in_file(const OpIn *in, const char *name)
{
    for (int i = 0; i < in->n_files; i++) {
        if (strcmp(in->files[i].field, name) == 0) {
            return &in->files[i];
        }
    }
    return NULL;
}

/* ---- results ---- */

void
op_result_init(OpResult *r)
{
    memset(r, 0, sizeof *r);
    mesh_init(&r->mesh);
}

void
op_result_free(OpResult *r)
{
    if (!r) {
        return;
    }
    img_free(r->img);
    img_free(r->depth);
    vol_unref(r->vol);
    mesh_done(&r->mesh);
    free(r->mesh_rgb);
    for (int i = 0; i < r->n_frames; i++) {
        img_free(r->frames[i].img);
        free(r->frames[i].json);
    }
    free(r->frames);
    free(r->x);
    free(r->y);
    free(r->y2);
    free(r->text);
    free(r->json);
    op_result_init(r);
}

void
op_measure(OpResult *r, const char *name, double value, const char *unit)
{
    if (r->n_m < OP_MAX_MEASURES) {
        r->m[r->n_m++] = (OpMeasure){ name, value, unit };
    }
}
