/* t_optable.c - the operation table itself (src/ops), every op and every
 * field: defaults that parse and lie in range, unique names once the shared
 * groups are added, journal lines (op_format) that parse back to the same
 * values, out-of-range values refused naming the option, and the viewer's
 * forms made from the table with the command line's defaults and ranges.
 * A new op is covered by these cases without a line added here. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../src/ops/op.h"
#include "../src/script/menu.h"
#include "../src/script/optable.h"
#include "t.h"

/* "op.field" for messages (one static buffer: one check at a time). */
static const char *
where(const Op *op, const OpField *f)
{
    static char buf[160];
    snprintf(buf, sizeof buf, "%s --%s", op->name, f ? f->name : "");
    return buf;
}

static bool
is_numeric(const OpField *f)
{
    return f->kind == OPF_NUMBER || f->kind == OPF_INTEGER;
}

/* A bound worth testing beyond: finite and not the "no bounds" 0 .. 0. */
static bool
bounded(const OpField *f, double x)
{
    return !(f->min == 0 && f->max == 0) && fabs(x) < 1e29;
}

/* Whether c is one of choices "a|b|c". */
static bool
choice_has(const char *choices, const char *c)
{
    size_t n = strlen(c);
    for (const char *p = choices; p && *p;) {
        const char *q = strchr(p, '|');
        size_t len = q ? (size_t)(q - p) : strlen(p);
        if (len == n && strncmp(p, c, n) == 0) {
            return true;
        }
        p = q ? q + 1 : NULL;
    }
    return false;
}

static void
fields_are_well_formed(void)
{
    int bad = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        OpArgs a;
        op_args_init(&a, op);
        for (int k = 0; k < a.n; k++) {
            const OpField *f = a.f[k];
            bool ok = f->name && f->name[0] && f->help && f->help[0]
                      && f->kind >= 0 && f->kind < OPF_KIND_COUNT && f->min <= f->max;
            if (f->kind == OPF_CHOICE) {
                ok = ok && f->choices && f->choices[0];
            }
            if (f->kind == OPF_POINT || f->kind == OPF_POINTS) {
                ok = ok && f->dims >= 2 && f->dims <= 6; /* x,y[,z]; 4 angles; a plane */
            }
            /* a `when` names a choice (or flag: yes|no) field of the op and some of its values */
            if (f->when) {
                const char *eq = strchr(f->when, '=');
                char name[64];
                int j = -1;
                if (eq && (size_t)(eq - f->when) < sizeof name) {
                    snprintf(name, sizeof name, "%.*s", (int)(eq - f->when), f->when);
                    j = op_args_find(&a, name);
                }
                ok = ok && j >= 0 && (a.f[j]->kind == OPF_CHOICE || a.f[j]->kind == OPF_FLAG);
                for (const char *p = eq ? eq + 1 : ""; ok && *p;) {
                    size_t len = strcspn(p, "|");
                    char v[64];
                    snprintf(v, sizeof v, "%.*s", (int)len, p);
                    ok = choice_has(a.f[j]->kind == OPF_FLAG ? "yes|no" : a.f[j]->choices, v);
                    p += len + (p[len] == '|');
                }
            }
            if (!ok) {
                printf("  malformed field %s\n", where(op, f));
                bad++;
            }
        }
        op_args_free(&a);
    }
    T_EQ(bad, 0);
}

static void
defaults_parse_and_lie_in_range(void)
{
    int bad = 0, n_def = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        OpArgs a;
        op_args_init(&a, op);
        for (int k = 0; k < a.n; k++) {
            const OpField *f = a.f[k];
            if (!f->def) {
                continue;
            }
            n_def++;
            Err e = { 0 };
            bool ok = op_field_check(f, f->def, &e) == ERR_OK;
            /* op_args_init stored it: has, not given */
            ok = ok && a.val[k].has && !a.val[k].set && strcmp(a.val[k].text, f->def) == 0;
            if (is_numeric(f)) {
                double x = strtod(f->def, NULL);
                ok = ok && ((f->min == 0 && f->max == 0) || (x >= f->min && x <= f->max));
            }
            if (f->kind == OPF_CHOICE) {
                ok = ok && choice_has(f->choices, f->def);
            }
            if (f->flags & OPF_REQUIRED) {
                ok = false; /* a required field with a default is never required */
            }
            if (!ok) {
                printf("  default '%s' of %s: %s\n", f->def, where(op, f), e.msg);
                bad++;
            }
        }
        op_args_free(&a);
    }
    T_EQ(bad, 0);
    T_CHECK(n_def > 50);
}

static void
names_are_unique(void)
{
    int bad = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        T_CHECK(op_find(op->name) == op);
        for (int j = 0; j < i; j++) {
            if (strcmp(op_table[j]->name, op->name) == 0) {
                printf("  op %s declared twice\n", op->name);
                bad++;
            }
        }
        /* the own fields and the shared groups, as the command line sees them */
        OpArgs a;
        op_args_init(&a, op);
        if (a.n >= OP_MAX_FIELDS) {
            printf("  %s: %d fields fill OP_MAX_FIELDS (some may be lost)\n", op->name, a.n);
            bad++;
        }
        for (int k = 0; k < op->n_fields; k++) {
            if (op_args_find(&a, op->fields[k].name) < 0) {
                printf("  %s: own field lost\n", where(op, &op->fields[k]));
                bad++;
            }
        }
        for (int k = 0; k < a.n; k++) {
            for (int j = 0; j < k; j++) {
                const OpField *f = a.f[k], *g = a.f[j];
                bool clash = strcmp(f->name, g->name) == 0
                             || (f->alias && strcmp(f->alias, g->name) == 0)
                             || (g->alias && strcmp(g->alias, f->name) == 0)
                             || (f->alias && g->alias && strcmp(f->alias, g->alias) == 0)
                             || (f->short_opt && f->short_opt == g->short_opt);
                if (clash) {
                    printf("  %s: --%s and --%s clash\n", op->name, g->name, f->name);
                    bad++;
                }
            }
            if (a.f[k]->short_opt == 'h') {
                printf("  %s: -h is --help\n", where(op, a.f[k]));
                bad++;
            }
        }
        op_args_free(&a);
    }
    T_EQ(bad, 0);
}

static void
runnable_ops_are_described(void)
{
    int bad = 0, n_run = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        if (!op->summary || !op->summary[0]) {
            printf("  %s has no summary\n", op->name);
            bad++;
        }
        if (!op->run) {
            continue;
        }
        n_run++;
        bool ok = op->min_pos >= 0 && (op->max_pos < 0 || op->min_pos <= op->max_pos)
                  && op->max_pos <= OP_MAX_POS && op->n_fields <= OP_MAX_FIELDS
                  && (op->min_pos == 0 || op->usage);
        if (!ok) {
            printf("  %s: positional counts %d..%d, usage %s\n", op->name, op->min_pos,
                   op->max_pos, op->usage ? op->usage : "(none)");
            bad++;
        }
    }
    T_EQ(bad, 0);
    T_CHECK(n_run >= 20);
}

/* ---- the journal line parses back ---- */

/* Splits a line as sh would for op_quote's output: words between spaces,
 * '...' literal, \c the character c.  Returns the count (<= max), -1 on an
 * unterminated quote. */
static int
sh_split(const char *s, char **argv, int max, char *buf, size_t len)
{
    int n = 0;
    size_t o = 0;
    while (*s) {
        while (*s == ' ') {
            s++;
        }
        if (!*s || n >= max) {
            break;
        }
        argv[n++] = buf + o;
        while (*s && *s != ' ' && o + 1 < len) {
            if (*s == '\'') {
                const char *q = strchr(s + 1, '\'');
                if (!q) {
                    return -1;
                }
                for (s++; s < q && o + 1 < len; s++) {
                    buf[o++] = *s;
                }
                s = q + 1;
            } else if (*s == '\\' && s[1]) {
                buf[o++] = s[1];
                s += 2;
            } else {
                buf[o++] = *s++;
            }
        }
        buf[o++] = '\0';
    }
    return n;
}

/* A value for f other than its default, in range, that exercises quoting. */
static const char *
other_value(const OpField *f, char *buf, size_t len)
{
    double hi = bounded(f, f->max) ? f->max : 7;
    /* the lower bound itself is out for OPF_POSITIVE: use the upper one */
    double lo = (f->flags & OPF_POSITIVE) ? hi : bounded(f, f->min) ? f->min : -3;
    size_t n = 0;
    switch (f->kind) {
    case OPF_NUMBER:
        snprintf(buf, len, "%.17g", hi);
        break;
    case OPF_INTEGER: {
        double x = hi;
        if ((f->flags & OPF_ODD) && fmod(fabs(x), 2) != 1) {
            x -= 1;
        }
        snprintf(buf, len, "%.0f", x);
        break;
    }
    case OPF_CHOICE: {
        const char *p = strrchr(f->choices, '|');
        snprintf(buf, len, "%s", p ? p + 1 : f->choices);
        break;
    }
    case OPF_FLAG:
        snprintf(buf, len, "yes");
        break;
    case OPF_POINT:
    case OPF_POINTS:
        /* one point (two for a list) of dims numbers, alternating hi and lo */
        for (int i = 0; i < f->dims * (f->kind == OPF_POINTS ? 2 : 1) && n < len; i++) {
            n += (size_t)snprintf(buf + n, len - n, "%s%.17g",
                                  i == 0 ? "" : i == f->dims ? ";" : ",", i % 2 ? lo : hi);
        }
        break;
    case OPF_RANGE:
        snprintf(buf, len, "%.17g:%.17g", lo, hi);
        break;
    case OPF_ROI:
        snprintf(buf, len, "rect:1,2,30,40");
        break;
    case OPF_PATH:
        snprintf(buf, len, "my dir/it's -x.png");
        break;
    default:
        snprintf(buf, len, "a b;'c' $d");
        break;
    }
    return buf;
}

/* Sets every field of a (all: defaults given explicitly, or other values),
 * formats, parses back and compares.  Returns the mismatches. */
static int
round_trip(const Op *op, bool others)
{
    OpArgs a, b;
    Err e;
    op_args_init(&a, op);
    int bad = 0;
    for (int k = 0; k < a.n; k++) {
        const OpField *f = a.f[k];
        char buf[256];
        /* a required field has no default: it gets a value either way */
        bool other = others || (!f->def && (f->flags & OPF_REQUIRED));
        const char *v = other ? other_value(f, buf, sizeof buf) : f->def;
        if (v && op_args_set(&a, f->name, v, &e) != ERR_OK) {
            printf("  %s '%s': %s\n", where(op, f), v, e.msg);
            bad++;
        }
    }
    /* positionals with a space and a quote; none that looks like an option */
    const char *pos[] = { "scan one.nii", "it's.nii", "x=y.png" };
    int n_pos = op->min_pos > 0 ? op->min_pos : (op->max_pos != 0 ? 1 : 0);
    for (int i = 0; i < n_pos && i < 3; i++) {
        op_args_pos(&a, pos[i], &e);
    }
    char *line = op_format(&a, &e);
    T_CHECK(line != NULL);
    if (!line) {
        op_args_free(&a);
        return bad + 1;
    }
    char *argv[OP_MAX_FIELDS * 2 + OP_MAX_POS + 4];
    static char words[1 << 16];
    int argc = sh_split(line, argv, (int)(sizeof argv / sizeof *argv), words, sizeof words);
    int used = 0;
    const Op *back = argc > 1 ? op_find_argv(argc - 1, argv + 1, &used) : NULL;
    bool help = true;
    if (argc < 2 || strcmp(argv[0], "anamica") != 0 || back != op) {
        printf("  %s: '%s' names another op\n", op->name, line);
        free(line);
        op_args_free(&a);
        return bad + 1;
    }
    if (op_parse(&b, op, argc - used, argv + used, &help, &e) != ERR_OK || help) {
        printf("  %s: '%s' does not parse back: %s\n", op->name, line, e.msg);
        bad++;
    } else {
        for (int k = 0; k < a.n; k++) {
            const OpVal *x = &a.val[k], *y = &b.val[k];
            bool nofmt = a.f[k]->flags & OPF_NOFMT;
            bool same = b.f[k] == a.f[k];
            if (same && nofmt) {
                same = !y->set; /* never written: back to its default */
            } else if (same) {
                same = x->has == y->has && x->set == y->set && x->n_v == y->n_v
                       && (x->num == y->num || (isnan(x->num) && isnan(y->num)))
                       && !x->text == !y->text && (!x->text || strcmp(x->text, y->text) == 0);
                for (int i = 0; same && i < x->n_v; i++) {
                    same = x->v[i] == y->v[i];
                }
            }
            if (!same) {
                printf("  %s: '%s' gives --%s '%s', not '%s'\n", op->name, line, a.f[k]->name,
                       y->text ? y->text : "", x->text ? x->text : "");
                bad++;
            }
        }
        bool pos_same = a.n_pos == b.n_pos;
        for (int i = 0; pos_same && i < a.n_pos; i++) {
            pos_same = strcmp(a.pos[i], b.pos[i]) == 0;
        }
        if (!pos_same) {
            printf("  %s: '%s' changes the positional arguments\n", op->name, line);
            bad++;
        }
        op_args_free(&b);
    }
    free(line);
    op_args_free(&a);
    return bad;
}

static void
journal_lines_parse_back(void)
{
    int bad = 0, n = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        if (!op->run || (op->flags & OP_UI)) {
            continue;
        }
        bad += round_trip(op, false) + round_trip(op, true);
        n++;
    }
    T_EQ(bad, 0);
    T_CHECK(n >= 20);
}

/* ---- out of range ---- */

/* op_args_set(text) must fail with ERR_USAGE naming --NAME and leave the value. */
static int
refused(OpArgs *a, int k, const char *text)
{
    const OpField *f = a->f[k];
    char *before = a->val[k].text ? strdup(a->val[k].text) : NULL;
    Err e = { 0 };
    char opt[80];
    snprintf(opt, sizeof opt, "--%s", f->name);
    int rc = op_args_set(a, f->name, text, &e);
    bool ok = rc == ERR_USAGE && e.code == ERR_USAGE && strstr(e.msg, opt)
              && !before == !a->val[k].text && (!before || !strcmp(before, a->val[k].text));
    if (!ok) {
        printf("  %s '%s': rc %d, '%s'\n", where(a->op, f), text, rc, e.msg);
    }
    free(before);
    return !ok;
}

static void
out_of_range_is_refused(void)
{
    int bad = 0, n = 0;
    for (int i = 0; i < op_table_n; i++) {
        OpArgs a;
        op_args_init(&a, op_table[i]);
        for (int k = 0; k < a.n; k++) {
            const OpField *f = a.f[k];
            bool vec = f->kind == OPF_POINT || f->kind == OPF_POINTS;
            if (!is_numeric(f) && !vec && f->kind != OPF_RANGE) {
                continue;
            }
            char buf[128];
            if (bounded(f, f->max)) {
                double x = f->max + fmax(1, fabs(f->max) * 1e-9);
                if (vec) {
                    snprintf(buf, sizeof buf, f->dims == 2 ? "0,%.17g" : "0,0,%.17g", x);
                } else if (f->kind == OPF_RANGE) {
                    snprintf(buf, sizeof buf, "%.17g:%.17g", f->max, x);
                } else {
                    snprintf(buf, sizeof buf, "%.17g", x);
                }
                bad += refused(&a, k, buf);
                n++;
            }
            if (bounded(f, f->min) && is_numeric(f)) {
                snprintf(buf, sizeof buf, "%.17g", f->min - fmax(1, fabs(f->min) * 1e-9));
                bad += refused(&a, k, buf);
                n++;
            }
            if (is_numeric(f)) {
                bad += refused(&a, k, "1x");
                n++;
            }
        }
        op_args_free(&a);
    }
    T_EQ(bad, 0);
    T_CHECK(n > 100);
}

/* ---- the viewer's forms ---- */

static bool
streq0(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

static void
menu_table_is_the_viewer_part(void)
{
    const OpTable *t = optable_get();
    T_EQ(t->n, op_table_n);
    int bad = 0;
    for (int i = 0; i < op_table_n && i < t->n; i++) {
        const Op *op = op_table[i];
        const MenuOp *m = &t->ops[i];
        if (strcmp(m->name, op->name) != 0) {
            printf("  menu op %d is %s, not %s\n", i, m->name, op->name);
            bad++;
            continue;
        }
        int j = 0;
        for (int k = 0; k < op->n_fields; k++) {
            const OpField *f = &op->fields[k];
            if (f->flags & OPF_CLI) {
                continue;
            }
            if (j >= m->n_fields) {
                printf("  %s: not in the menu table\n", where(op, f));
                bad++;
                continue;
            }
            const MenuOpField *g = &m->fields[j++];
            bool flag = f->kind == OPF_FLAG;
            bool ok = strcmp(g->name, f->name) == 0 && g->min == f->min && g->max == f->max
                      && g->step == f->step && g->integer == (f->kind == OPF_INTEGER)
                      && streq0(g->def, flag ? "no" : f->def)
                      && streq0(g->choices, flag ? "no|yes" : f->choices)
                      && streq0(g->help, f->help);
            if (is_numeric(f)) {
                ok = ok && g->kind == MENU_FIELD_NUMBER;
            }
            if (f->kind == OPF_CHOICE || flag) {
                ok = ok && g->kind == MENU_FIELD_CHOICE;
            }
            if (!ok) {
                printf("  %s: the menu field %s differs\n", where(op, f), g->name);
                bad++;
            }
        }
        if (j != m->n_fields) {
            printf("  %s: %d menu fields, %d viewer fields\n", op->name, m->n_fields, j);
            bad++;
        }
    }
    T_EQ(bad, 0);
}

/* The shipped scripts' forms: each field's default, range and step are the
 * table's, so a form shows what the command line does. */
static void
forms_have_the_command_line_defaults(void)
{
    const char *files[] = { "keymaps/anamica.menu", "keymaps/vi.menu" };
    FILE *fp = fopen(files[0], "r");
    if (!fp) {
        t_skip("shipped keymaps not found (run from the source tree)");
        return;
    }
    fclose(fp);
    const OpTable *t = optable_get();
    for (int s = 0; s < 2; s++) {
        Menu *m = NULL;
        Err e;
        T_EQ(menu_load(&m, files[s], t->ops, t->n, NULL, &e), ERR_OK);
        int bad = 0, n = 0;
        for (int i = 0; m && i < m->n_forms; i++) {
            const Op *op = op_table[m->forms[i].op];
            OpArgs a;
            op_args_init(&a, op);
            for (int k = 0; k < m->forms[i].n_fields; k++) {
                const MenuField *fd = &m->forms[i].fields[k];
                int j = op_args_find(&a, fd->name);
                const OpField *f = j >= 0 ? a.f[j] : NULL;
                bool ok = f && !(f->flags & OPF_CLI);
                if (ok && is_numeric(f)) {
                    /* step 0 in the table: the form picks one (menu_step) */
                    ok = fd->min == f->min && fd->max == f->max
                         && (f->step == 0 || fd->step == f->step)
                         && !fd->def == !f->def
                         && (!f->def || strtod(fd->def, NULL) == strtod(f->def, NULL));
                } else if (ok) {
                    ok = streq0(fd->def, f->kind == OPF_FLAG ? "no" : f->def);
                }
                if (!ok) {
                    printf("  %s: form %s field %s: default '%s' %g..%g step %g, the "
                           "table's '%s' %g..%g step %g\n", files[s], m->forms[i].name,
                           fd->name, fd->def ? fd->def : "", fd->min, fd->max, fd->step,
                           f && f->def ? f->def : "", f ? f->min : 0, f ? f->max : 0,
                           f ? f->step : 0);
                    bad++;
                }
                n++;
            }
            op_args_free(&a);
        }
        T_EQ(bad, 0);
        T_CHECK(n > 30);
        menu_free(m);
    }
}

void t_optable(void);

void
t_optable(void)
{
    T_RUN(fields_are_well_formed);
    T_RUN(defaults_parse_and_lie_in_range);
    T_RUN(names_are_unique);
    T_RUN(runnable_ops_are_described);
    T_RUN(journal_lines_parse_back);
    T_RUN(out_of_range_is_refused);
    T_RUN(menu_table_is_the_viewer_part);
    T_RUN(forms_have_the_command_line_defaults);
}
