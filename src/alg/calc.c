#include "calc.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"
#include "filt.h"

/* ---- functions ---- */

typedef enum {
    CALC_F_SOBEL, CALC_F_SOBELX, CALC_F_SOBELY, CALC_F_GAUSS, CALC_F_LOWPASS, CALC_F_INVGAUSS,
    CALC_F_HIGHPASS, CALC_F_LAPLACE, CALC_F_ABS, CALC_F_SQRT, CALC_F_MIN, CALC_F_MAX,
    CALC_F_CLAMP, CALC_F_COUNT
} CalcFn;

typedef struct CalcFnInfo {
    const char *name;
    CalcFn fn;
    int amin, amax;
    bool filter;          /* argument 1 an image, the others numbers */
    const char *args;     /* for messages */
    const char *par[3];   /* parameter names for messages */
} CalcFnInfo;

static const CalcFnInfo calc_fns[] = {
    { "sobel", CALC_F_SOBEL, 1, 1, true, "image", { "image", "", "" } },
    { "sobelx", CALC_F_SOBELX, 1, 1, true, "image", { "image", "", "" } },
    { "sobely", CALC_F_SOBELY, 1, 1, true, "image", { "image", "", "" } },
    { "gauss", CALC_F_GAUSS, 2, 2, true, "image, sigma", { "image", "sigma", "" } },
    { "gaussian", CALC_F_GAUSS, 2, 2, true, "image, sigma", { "image", "sigma", "" } },
    { "lowpass", CALC_F_LOWPASS, 2, 2, true, "image, size", { "image", "size", "" } },
    { "invgauss", CALC_F_INVGAUSS, 3, 3, true, "image, sigma, amount",
      { "image", "sigma", "amount" } },
    { "highpass", CALC_F_HIGHPASS, 2, 2, true, "image, size", { "image", "size", "" } },
    { "laplace", CALC_F_LAPLACE, 1, 2, true, "image[, 4 or 8]", { "image", "neighbours", "" } },
    { "laplacian", CALC_F_LAPLACE, 1, 2, true, "image[, 4 or 8]",
      { "image", "neighbours", "" } },
    { "abs", CALC_F_ABS, 1, 1, false, "x", { "x", "", "" } },
    { "sqrt", CALC_F_SQRT, 1, 1, false, "x", { "x", "", "" } },
    { "min", CALC_F_MIN, 2, 2, false, "x, y", { "x", "y", "" } },
    { "max", CALC_F_MAX, 2, 2, false, "x, y", { "x", "y", "" } },
    { "clamp", CALC_F_CLAMP, 3, 3, false, "x, lo, hi", { "x", "lo", "hi" } },
};
#define CALC_N_FNS ((int)(sizeof calc_fns / sizeof calc_fns[0]))

static int
calc_fn_find(const char *s, size_t len)
{
    for (int i = 0; i < CALC_N_FNS; i++) {
        if (strlen(calc_fns[i].name) == len && memcmp(calc_fns[i].name, s, len) == 0) {
            return i;
        }
    }
    return -1;
}

bool
calc_is_function(const char *s)
{
    return calc_fn_find(s, strlen(s)) >= 0;
}

const char *
calc_function_list(void)
{
    return "sobel(a), sobelx(a), sobely(a), gauss(a, sigma), lowpass(a, size), "
           "invgauss(a, sigma, amount), highpass(a, size), laplace(a), laplace(a, 8), abs(x), "
           "sqrt(x), min(x, y), max(x, y), clamp(x, lo, hi)";
}

static bool
calc_is_alpha(int c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

static bool
calc_is_digit(int c)
{
    return c >= '0' && c <= '9';
}

bool
calc_name_ok(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > CALC_NAME_MAX || !calc_is_alpha((unsigned char)s[0])) {
        return false;
    }
    for (size_t i = 1; i < n; i++) {
        if (!calc_is_alpha((unsigned char)s[i]) && !calc_is_digit((unsigned char)s[i])) {
            return false;
        }
    }
    return !calc_is_function(s);
}

/* ---- tokens ---- */

typedef enum {
    CALC_T_END, CALC_T_NUM, CALC_T_NAME, CALC_T_PLUS, CALC_T_MINUS, CALC_T_STAR, CALC_T_SLASH,
    CALC_T_LP, CALC_T_RP, CALC_T_COMMA, CALC_T_EQ, CALC_T_SEMI, CALC_T_BAD
} CalcTokKind;

typedef struct CalcTok {
    CalcTokKind kind;
    size_t pos, len;
} CalcTok;

/* ---- tree ---- */

typedef enum {
    CALC_N_NUM, CALC_N_NAME, CALC_N_CALL, CALC_N_NEG, CALC_N_ADD, CALC_N_MUL, CALC_N_STMT
} CalcNodeKind;

typedef struct CalcNode {
    CalcNodeKind kind;
    int col;          /* 1-based column of the node's first character */
    char op;          /* child of a chain: the operator before it ('+' '-' '*' '/'), 0 first */
    int opcol;        /* column of that operator */
    int first, next;  /* children (a list), next sibling; -1 = none */
    int nkids;
    int fn;           /* CALC_N_CALL: index into calc_fns */
    double num;
    size_t name, name_len; /* CALC_N_NAME, CALC_N_STMT (len 0: no name): offset into src */
} CalcNode;

struct CalcProg {
    char *src;
    size_t len;
    CalcNode *nodes;
    int n_nodes, cap_nodes;
    int first_stmt, n_stmt;
    char out_name[CALC_NAME_MAX + 1];
};

typedef struct CalcParser {
    CalcProg *p;
    CalcTok tok, prev;
    bool have_prev;
    int depth;
    Err *e;
    int rc;
} CalcParser;

static int
calc_fail(CalcParser *ps, size_t pos, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static int
calc_fail(CalcParser *ps, size_t pos, const char *fmt, ...)
{
    if (ps->rc) {
        return -1; /* keep the first error */
    }
    char msg[ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    ps->rc = err_set(ps->e, ERR_USAGE, "calc: column %zu: %s", pos + 1, msg);
    return -1;
}

static CalcTok
calc_lex_at(const char *s, size_t pos)
{
    while (s[pos] == ' ' || s[pos] == '\t' || s[pos] == '\n' || s[pos] == '\r') {
        pos++;
    }
    CalcTok t = { CALC_T_END, pos, 0 };
    unsigned char c = (unsigned char)s[pos];
    if (c == '\0') {
        return t;
    }
    if (calc_is_digit(c) || (c == '.' && calc_is_digit((unsigned char)s[pos + 1]))) {
        size_t i = pos;
        while (calc_is_digit((unsigned char)s[i])) {
            i++;
        }
        if (s[i] == '.') {
            i++;
            while (calc_is_digit((unsigned char)s[i])) {
                i++;
            }
        }
        if (s[i] == 'e' || s[i] == 'E') {
            size_t j = i + 1;
            if (s[j] == '+' || s[j] == '-') {
                j++;
            }
            if (calc_is_digit((unsigned char)s[j])) {
                while (calc_is_digit((unsigned char)s[j])) {
                    j++;
                }
                i = j;
            } else {
                i = j; /* "1e" or "1e+": reported as a bad number */
                t.kind = CALC_T_BAD;
                t.len = i - pos;
                return t;
            }
        }
        t.kind = CALC_T_NUM;
        t.len = i - pos;
        return t;
    }
    if (calc_is_alpha(c)) {
        size_t i = pos;
        while (calc_is_alpha((unsigned char)s[i]) || calc_is_digit((unsigned char)s[i])) {
            i++;
        }
        t.kind = CALC_T_NAME;
        t.len = i - pos;
        return t;
    }
    t.len = 1;
    switch (c) {
    case '+': t.kind = CALC_T_PLUS; break;
    case '-': t.kind = CALC_T_MINUS; break;
    case '*': t.kind = CALC_T_STAR; break;
    case '/': t.kind = CALC_T_SLASH; break;
    case '(': t.kind = CALC_T_LP; break;
    case ')': t.kind = CALC_T_RP; break;
    case ',': t.kind = CALC_T_COMMA; break;
    case '=': t.kind = CALC_T_EQ; break;
    case ';': t.kind = CALC_T_SEMI; break;
    default: t.kind = CALC_T_BAD; break;
    }
    return t;
}

/* "end of input", "number '2.5'", "name 'foo'", "'+'" */
static const char *
calc_tok_desc(const CalcProg *p, const CalcTok *t, char *buf, size_t cap)
{
    const char *s = p->src + t->pos;
    int n = (int)(t->len > 40 ? 40 : t->len);
    switch (t->kind) {
    case CALC_T_END:
        snprintf(buf, cap, "end of input");
        break;
    case CALC_T_NUM:
        snprintf(buf, cap, "number '%.*s'", n, s);
        break;
    case CALC_T_NAME:
        snprintf(buf, cap, "name '%.*s'", n, s);
        break;
    case CALC_T_BAD:
        if (calc_is_digit((unsigned char)s[0]) || s[0] == '.') {
            snprintf(buf, cap, "malformed number '%.*s'", n, s);
        } else if ((unsigned char)s[0] < 32 || (unsigned char)s[0] > 126) {
            snprintf(buf, cap, "character 0x%02x", (unsigned char)s[0]);
        } else {
            snprintf(buf, cap, "character '%c'", s[0]);
        }
        break;
    default:
        snprintf(buf, cap, "'%c'", s[0]);
        break;
    }
    return buf;
}

static void
calc_next(CalcParser *ps)
{
    ps->prev = ps->tok;
    ps->have_prev = true;
    ps->tok = calc_lex_at(ps->p->src, ps->tok.pos + ps->tok.len);
}

static int
calc_node_new(CalcParser *ps, CalcNodeKind kind, size_t pos)
{
    CalcProg *p = ps->p;
    if (p->n_nodes == p->cap_nodes) {
        int cap = p->cap_nodes ? 2 * p->cap_nodes : 64;
        CalcNode *nn = alloc_array((size_t)cap, sizeof *nn, "expression tree", ps->e);
        if (!nn) {
            ps->rc = ERR_NOMEM;
            return -1;
        }
        if (p->n_nodes) {
            memcpy(nn, p->nodes, (size_t)p->n_nodes * sizeof *nn);
        }
        alloc_free(p->nodes);
        p->nodes = nn;
        p->cap_nodes = cap;
    }
    CalcNode *n = &p->nodes[p->n_nodes];
    memset(n, 0, sizeof *n);
    n->kind = kind;
    n->col = (int)pos + 1;
    n->first = n->next = -1;
    return p->n_nodes++;
}

/* Appends child c to node k (keeps a last pointer walk short: chains are built in order). */
static void
calc_add_kid(CalcProg *p, int k, int c, int *last)
{
    if (*last < 0) {
        p->nodes[k].first = c;
    } else {
        p->nodes[*last].next = c;
    }
    *last = c;
    p->nodes[k].nkids++;
}

static int calc_parse_expr(CalcParser *ps);

/* where an operand was expected: "after '+'", "at the start" */
static const char *
calc_where(CalcParser *ps, char *buf, size_t cap)
{
    if (!ps->have_prev) {
        snprintf(buf, cap, "at the start");
    } else {
        char d[64];
        snprintf(buf, cap, "after %s", calc_tok_desc(ps->p, &ps->prev, d, sizeof d));
    }
    return buf;
}

static int
calc_parse_call(CalcParser *ps, int fi, size_t pos)
{
    const CalcFnInfo *f = &calc_fns[fi];
    int k = calc_node_new(ps, CALC_N_CALL, pos);
    if (k < 0) {
        return -1;
    }
    ps->p->nodes[k].fn = fi;
    calc_next(ps); /* the name */
    size_t lp = ps->tok.pos;
    calc_next(ps); /* '(' */
    int last = -1;
    char d[64];
    if (ps->tok.kind == CALC_T_RP) {
        calc_next(ps);
    } else {
        for (;;) {
            int a = calc_parse_expr(ps);
            if (a < 0) {
                return -1;
            }
            calc_add_kid(ps->p, k, a, &last);
            int na = ps->p->nodes[k].nkids;
            if (ps->tok.kind == CALC_T_COMMA) {
                calc_next(ps);
                continue;
            }
            if (ps->tok.kind == CALC_T_RP) {
                calc_next(ps);
                break;
            }
            calc_tok_desc(ps->p, &ps->tok, d, sizeof d);
            if (na >= f->amax) {
                return calc_fail(ps, ps->tok.pos, "expected ')' after the arguments of %s "
                                 "(the '(' at column %zu), found %s", f->name, lp + 1, d);
            }
            return calc_fail(ps, ps->tok.pos, "expected ',' or ')' after argument %d of %s, "
                             "found %s", na, f->name, d);
        }
    }
    int na = ps->p->nodes[k].nkids;
    if (na < f->amin || na > f->amax) {
        if (f->amin == f->amax) {
            return calc_fail(ps, pos, "%s takes %d argument%s (%s), got %d", f->name, f->amin,
                             f->amin == 1 ? "" : "s", f->args, na);
        }
        return calc_fail(ps, pos, "%s takes %d or %d arguments (%s), got %d", f->name, f->amin,
                         f->amax, f->args, na);
    }
    return k;
}

static int
calc_parse_primary(CalcParser *ps)
{
    CalcTok t = ps->tok;
    const char *s = ps->p->src + t.pos;
    char d[64], w[80];
    if (t.kind == CALC_T_NUM) {
        char buf[80];
        if (t.len >= sizeof buf) {
            return calc_fail(ps, t.pos, "number '%.20s...' is too long", s);
        }
        memcpy(buf, s, t.len);
        buf[t.len] = '\0';
        errno = 0;
        double v = strtod(buf, NULL);
        if (errno == ERANGE && fabs(v) > 1.0) {
            return calc_fail(ps, t.pos, "number '%s' is out of range (beyond +-1.8e308)", buf);
        }
        int k = calc_node_new(ps, CALC_N_NUM, t.pos);
        if (k >= 0) {
            ps->p->nodes[k].num = v;
            calc_next(ps);
        }
        return k;
    }
    if (t.kind == CALC_T_NAME) {
        if (t.len > CALC_NAME_MAX) {
            return calc_fail(ps, t.pos, "name '%.20s...' is longer than %d characters", s,
                             CALC_NAME_MAX);
        }
        CalcTok nx = calc_lex_at(ps->p->src, t.pos + t.len);
        int fi = calc_fn_find(s, t.len);
        if (nx.kind == CALC_T_LP) {
            if (fi < 0) {
                return calc_fail(ps, t.pos, "unknown function '%.*s' (the functions are %s)",
                                 (int)t.len, s, calc_function_list());
            }
            return calc_parse_call(ps, fi, t.pos);
        }
        if (fi >= 0) {
            return calc_fail(ps, t.pos, "'%s' is a function: write %s(%s)", calc_fns[fi].name,
                             calc_fns[fi].name, calc_fns[fi].args);
        }
        int k = calc_node_new(ps, CALC_N_NAME, t.pos);
        if (k >= 0) {
            ps->p->nodes[k].name = t.pos;
            ps->p->nodes[k].name_len = t.len;
            calc_next(ps);
        }
        return k;
    }
    if (t.kind == CALC_T_LP) {
        calc_next(ps);
        int k = calc_parse_expr(ps);
        if (k < 0) {
            return -1;
        }
        if (ps->tok.kind != CALC_T_RP) {
            return calc_fail(ps, ps->tok.pos, "expected ')' to close the '(' at column %zu, "
                             "found %s", t.pos + 1, calc_tok_desc(ps->p, &ps->tok, d, sizeof d));
        }
        calc_next(ps);
        return k;
    }
    if (t.kind == CALC_T_BAD) {
        return calc_fail(ps, t.pos, "unexpected %s", calc_tok_desc(ps->p, &t, d, sizeof d));
    }
    return calc_fail(ps, t.pos, "expected a number, a name or '(' %s, found %s",
                     calc_where(ps, w, sizeof w), calc_tok_desc(ps->p, &t, d, sizeof d));
}

static int
calc_parse_unary(CalcParser *ps)
{
    if (ps->tok.kind != CALC_T_MINUS && ps->tok.kind != CALC_T_PLUS) {
        return calc_parse_primary(ps);
    }
    CalcTok t = ps->tok;
    if (++ps->depth > CALC_DEPTH_MAX) {
        return calc_fail(ps, t.pos, "expression nested deeper than %d levels", CALC_DEPTH_MAX);
    }
    calc_next(ps);
    int c = calc_parse_unary(ps);
    ps->depth--;
    if (c < 0 || t.kind == CALC_T_PLUS) {
        return c;
    }
    int k = calc_node_new(ps, CALC_N_NEG, t.pos);
    if (k >= 0) {
        int last = -1;
        calc_add_kid(ps->p, k, c, &last);
    }
    return k;
}

/* A left-associative chain of `sub` operands joined by two operators. */
static int
calc_parse_chain(CalcParser *ps, CalcNodeKind kind, CalcTokKind o1, CalcTokKind o2,
                 int (*sub)(CalcParser *))
{
    size_t pos = ps->tok.pos;
    int a = sub(ps);
    if (a < 0 || (ps->tok.kind != o1 && ps->tok.kind != o2)) {
        return a;
    }
    int k = calc_node_new(ps, kind, pos);
    if (k < 0) {
        return -1;
    }
    int last = -1;
    calc_add_kid(ps->p, k, a, &last);
    while (ps->tok.kind == o1 || ps->tok.kind == o2) {
        char op = ps->p->src[ps->tok.pos];
        int opcol = (int)ps->tok.pos + 1;
        calc_next(ps);
        int b = sub(ps);
        if (b < 0) {
            return -1;
        }
        ps->p->nodes[b].op = op;
        ps->p->nodes[b].opcol = opcol;
        calc_add_kid(ps->p, k, b, &last);
    }
    return k;
}

static int
calc_parse_term(CalcParser *ps)
{
    return calc_parse_chain(ps, CALC_N_MUL, CALC_T_STAR, CALC_T_SLASH, calc_parse_unary);
}

static int
calc_parse_expr(CalcParser *ps)
{
    if (++ps->depth > CALC_DEPTH_MAX) {
        return calc_fail(ps, ps->tok.pos, "expression nested deeper than %d levels",
                         CALC_DEPTH_MAX);
    }
    int k = calc_parse_chain(ps, CALC_N_ADD, CALC_T_PLUS, CALC_T_MINUS, calc_parse_term);
    ps->depth--;
    return k;
}

static int
calc_parse_stmt(CalcParser *ps)
{
    size_t pos = ps->tok.pos, name = 0, name_len = 0;
    if (ps->tok.kind == CALC_T_NAME) {
        CalcTok nx = calc_lex_at(ps->p->src, ps->tok.pos + ps->tok.len);
        if (nx.kind == CALC_T_EQ) {
            const char *s = ps->p->src + ps->tok.pos;
            if (ps->tok.len > CALC_NAME_MAX) {
                return calc_fail(ps, pos, "name '%.20s...' is longer than %d characters", s,
                                 CALC_NAME_MAX);
            }
            if (calc_fn_find(s, ps->tok.len) >= 0) {
                return calc_fail(ps, pos, "cannot assign to '%.*s': it is a function",
                                 (int)ps->tok.len, s);
            }
            name = ps->tok.pos;
            name_len = ps->tok.len;
            calc_next(ps);
            calc_next(ps);
        }
    }
    int c = calc_parse_expr(ps);
    if (c < 0) {
        return -1;
    }
    if (ps->tok.kind == CALC_T_EQ) {
        return calc_fail(ps, ps->tok.pos, "'=' must follow a single name, the name of the "
                         "result (as in b = a + 1)");
    }
    int k = calc_node_new(ps, CALC_N_STMT, pos);
    if (k >= 0) {
        int last = -1;
        ps->p->nodes[k].name = name;
        ps->p->nodes[k].name_len = name_len;
        calc_add_kid(ps->p, k, c, &last);
    }
    return k;
}

void
calc_free(CalcProg *p)
{
    if (p) {
        alloc_free(p->src);
        alloc_free(p->nodes);
        alloc_free(p);
    }
}

int
calc_parse(CalcProg **out, const char *src, Err *e)
{
    *out = NULL;
    size_t len = strnlen(src, CALC_SRC_MAX + 1);
    if (len > CALC_SRC_MAX) {
        return err_set(e, ERR_USAGE, "calc: the expression is longer than %d bytes",
                       CALC_SRC_MAX);
    }
    CalcProg *p = alloc_zero(1, sizeof *p, "expression", e);
    if (!p) {
        return ERR_NOMEM;
    }
    p->src = alloc_array(len + 1, 1, "expression", e);
    if (!p->src) {
        calc_free(p);
        return ERR_NOMEM;
    }
    memcpy(p->src, src, len + 1);
    p->len = len;
    p->first_stmt = -1;
    CalcParser ps;
    memset(&ps, 0, sizeof ps);
    ps.p = p;
    ps.e = e;
    ps.tok = calc_lex_at(p->src, 0);
    int last = -1;
    char d[64];
    for (;;) {
        while (ps.tok.kind == CALC_T_SEMI) {
            calc_next(&ps);
        }
        if (ps.tok.kind == CALC_T_END) {
            break;
        }
        int s = calc_parse_stmt(&ps);
        if (s < 0) {
            break;
        }
        if (last < 0) {
            p->first_stmt = s;
        } else {
            p->nodes[last].next = s;
        }
        last = s;
        p->n_stmt++;
        if (ps.tok.kind != CALC_T_SEMI && ps.tok.kind != CALC_T_END) {
            if (ps.tok.kind == CALC_T_BAD) {
                calc_fail(&ps, ps.tok.pos, "unexpected %s",
                          calc_tok_desc(p, &ps.tok, d, sizeof d));
            } else {
                char d2[64];
                calc_fail(&ps, ps.tok.pos, "expected an operator, ';' or the end after %s, "
                          "found %s", calc_tok_desc(p, &ps.prev, d2, sizeof d2),
                          calc_tok_desc(p, &ps.tok, d, sizeof d));
            }
            break;
        }
    }
    if (!ps.rc && p->n_stmt == 0) {
        ps.rc = err_set(e, ERR_USAGE, "calc: the expression is empty (e.g. 'b = a + sobel(a)')");
    }
    if (ps.rc) {
        calc_free(p);
        return ps.rc;
    }
    const CalcNode *ls = &p->nodes[last];
    if (ls->name_len) {
        memcpy(p->out_name, p->src + ls->name, ls->name_len);
        p->out_name[ls->name_len] = '\0';
    }
    *out = p;
    return ERR_OK;
}

const char *
calc_output_name(const CalcProg *p)
{
    return p->out_name[0] ? p->out_name : NULL;
}

/* ---- dump ---- */

typedef struct CalcBuf {
    char *s;
    size_t cap, len;
} CalcBuf;

static void
calc_put(CalcBuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void
calc_put(CalcBuf *b, const char *fmt, ...)
{
    if (b->len + 1 >= b->cap) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
    va_end(ap);
    if (n > 0) {
        b->len += (size_t)n;
        if (b->len >= b->cap) {
            b->len = b->cap - 1;
        }
    }
}

static void
calc_dump_node(const CalcProg *p, int k, CalcBuf *b)
{
    const CalcNode *n = &p->nodes[k];
    switch (n->kind) {
    case CALC_N_NUM:
        calc_put(b, "%.17g", n->num);
        break;
    case CALC_N_NAME:
        calc_put(b, "%.*s", (int)n->name_len, p->src + n->name);
        break;
    case CALC_N_NEG:
        calc_put(b, "(neg ");
        calc_dump_node(p, n->first, b);
        calc_put(b, ")");
        break;
    case CALC_N_CALL:
        for (int i = 0; i < CALC_N_FNS; i++) {
            if (calc_fns[i].fn == calc_fns[n->fn].fn) {
                calc_put(b, "(%s", calc_fns[i].name); /* the first name, not an alias */
                break;
            }
        }
        for (int c = n->first; c >= 0; c = p->nodes[c].next) {
            calc_put(b, " ");
            calc_dump_node(p, c, b);
        }
        calc_put(b, ")");
        break;
    case CALC_N_ADD:
    case CALC_N_MUL:
        /* left-nested: the last operator opens first */
        for (int i = n->nkids - 1; i >= 1; i--) {
            int c = p->nodes[n->first].next;
            for (int j = 1; j < i; j++) {
                c = p->nodes[c].next;
            }
            calc_put(b, "(%c ", p->nodes[c].op);
        }
        calc_dump_node(p, n->first, b);
        for (int c = p->nodes[n->first].next; c >= 0; c = p->nodes[c].next) {
            calc_put(b, " ");
            calc_dump_node(p, c, b);
            calc_put(b, ")");
        }
        break;
    case CALC_N_STMT:
        if (n->name_len) {
            calc_put(b, "(= %.*s ", (int)n->name_len, p->src + n->name);
        }
        calc_dump_node(p, n->first, b);
        if (n->name_len) {
            calc_put(b, ")");
        }
        break;
    }
}

void
calc_dump(const CalcProg *p, char *buf, size_t cap)
{
    if (cap == 0) {
        return;
    }
    CalcBuf b = { buf, cap, 0 };
    buf[0] = '\0';
    for (int s = p->first_stmt; s >= 0; s = p->nodes[s].next) {
        if (s != p->first_stmt) {
            calc_put(&b, "; ");
        }
        calc_dump_node(p, s, &b);
    }
}

/* ---- checking and evaluation ---- */

/* A value: an image (owned or borrowed) or a number. */
typedef struct CalcVal {
    Img *im;
    bool own;
    double num;
} CalcVal;

/* What the checker knows about a value. */
typedef struct CalcKind {
    bool img;
    int w, h, nc;
} CalcKind;

typedef struct CalcBind {
    const char *name;
    size_t len;
    CalcKind kind;
    CalcVal val;
} CalcBind;

typedef struct CalcEnv {
    const CalcProg *p;
    CalcBind *b;
    int n, n_inputs;
    int threads;          /* for the filters an expression calls (filt.h) */
    Err *e;
} CalcEnv;

static void
calc_val_drop(CalcVal *v)
{
    if (v->own) {
        img_free(v->im);
    }
    v->im = NULL;
    v->own = false;
}

static int
calc_err(CalcEnv *env, int col, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static int
calc_err(CalcEnv *env, int col, const char *fmt, ...)
{
    char msg[ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return err_set(env->e, ERR_USAGE, "calc: column %d: %s", col, msg);
}

static CalcBind *
calc_lookup(CalcEnv *env, const char *s, size_t len)
{
    for (int i = env->n - 1; i >= 0; i--) {
        if (env->b[i].len == len && memcmp(env->b[i].name, s, len) == 0) {
            return &env->b[i];
        }
    }
    return NULL;
}

static const char *
calc_kind_str(const CalcKind *k, char *buf, size_t cap)
{
    if (!k->img) {
        snprintf(buf, cap, "a number");
    } else {
        snprintf(buf, cap, "a %dx%d%s image", k->w, k->h, k->nc == 3 ? " rgb" : "");
    }
    return buf;
}

/* Combines the kinds of two operands of `what` (e.g. "'+'"); error at col. */
static int
calc_kind_join(CalcEnv *env, CalcKind *acc, const CalcKind *b, int col, const char *what)
{
    if (!b->img) {
        return ERR_OK;
    }
    if (!acc->img) {
        *acc = *b;
        return ERR_OK;
    }
    if (acc->w != b->w || acc->h != b->h || acc->nc != b->nc) {
        char s1[48], s2[48];
        calc_err(env, col, "%s needs images of the same size, got %s and %s", what,
                 calc_kind_str(acc, s1, sizeof s1), calc_kind_str(b, s2, sizeof s2));
        if (env->e) {
            env->e->code = ERR_RANGE; /* a data problem, not a usage one */
        }
        return ERR_RANGE;
    }
    return ERR_OK;
}

static int
calc_check(CalcEnv *env, int k, CalcKind *out)
{
    const CalcProg *p = env->p;
    const CalcNode *n = &p->nodes[k];
    memset(out, 0, sizeof *out);
    int rc;
    char s1[48];
    switch (n->kind) {
    case CALC_N_NUM:
        return ERR_OK;
    case CALC_N_NAME: {
        CalcBind *b = calc_lookup(env, p->src + n->name, n->name_len);
        if (!b) {
            char known[256];
            size_t off = 0;
            known[0] = '\0';
            for (int i = 0; i < env->n && off + 4 < sizeof known; i++) {
                int m = snprintf(known + off, sizeof known - off, "%s%.*s", i ? ", " : "",
                                 (int)env->b[i].len, env->b[i].name);
                off += m > 0 ? (size_t)m : 0;
            }
            if (off >= sizeof known) {
                strcpy(known + sizeof known - 5, "...");
            }
            return calc_err(env, n->col, "unknown image '%.*s' (%s%s)", (int)n->name_len,
                            p->src + n->name, env->n ? "known: " : "no images were given",
                            known);
        }
        *out = b->kind;
        return ERR_OK;
    }
    case CALC_N_NEG:
        return calc_check(env, n->first, out);
    case CALC_N_ADD:
    case CALC_N_MUL:
        for (int c = n->first; c >= 0; c = p->nodes[c].next) {
            CalcKind ck;
            if ((rc = calc_check(env, c, &ck)) != ERR_OK) {
                return rc;
            }
            char what[8];
            snprintf(what, sizeof what, "'%c'", p->nodes[c].op ? p->nodes[c].op : '?');
            if ((rc = calc_kind_join(env, out, &ck, p->nodes[c].opcol, what)) != ERR_OK) {
                return rc;
            }
        }
        return ERR_OK;
    case CALC_N_CALL: {
        const CalcFnInfo *f = &calc_fns[n->fn];
        int i = 0;
        for (int c = n->first; c >= 0; c = p->nodes[c].next, i++) {
            CalcKind ck;
            if ((rc = calc_check(env, c, &ck)) != ERR_OK) {
                return rc;
            }
            const CalcNode *cn = &p->nodes[c];
            if (f->filter && i == 0) {
                if (!ck.img) {
                    return calc_err(env, cn->col, "%s needs an image as argument 1, got a "
                                    "number", f->name);
                }
                if (ck.nc != 1) {
                    return calc_err(env, cn->col, "%s works on grey images, got %s", f->name,
                                    calc_kind_str(&ck, s1, sizeof s1));
                }
                *out = ck;
            } else if ((f->filter || f->fn == CALC_F_CLAMP) && i > 0) {
                if (ck.img) {
                    return calc_err(env, cn->col, "the %s of %s (argument %d) must be a "
                                    "number, not an image", f->par[i], f->name, i + 1);
                }
            } else {
                char what[32];
                snprintf(what, sizeof what, "%s", f->name);
                if ((rc = calc_kind_join(env, out, &ck, cn->col, what)) != ERR_OK) {
                    return rc;
                }
            }
        }
        return ERR_OK;
    }
    case CALC_N_STMT:
        return calc_check(env, n->first, out);
    }
    return ERR_OK;
}

static size_t
calc_count(const Img *im)
{
    return (size_t)im->w * (size_t)im->h * (size_t)im->nc;
}

/* An image to write the result into: an owned operand, else a new image
 * with the metadata of `like`. */
static Img *
calc_target(CalcVal *a, CalcVal *b, const Img *like, Err *e)
{
    if (a && a->own && a->im) {
        return a->im;
    }
    if (b && b->own && b->im) {
        return b->im;
    }
    Img *o = img_new(like->w, like->h, like->nc, e);
    if (o) {
        float *d = o->data;
        *o = *like;
        o->data = d;
    }
    return o;
}

/* Makes r the result that lives in dst; frees the operands' other images. */
static void
calc_settle(CalcVal *r, Img *dst, CalcVal *a, CalcVal *b)
{
    if (a && a->im != dst) {
        calc_val_drop(a);
    }
    if (b && b->im != dst) {
        calc_val_drop(b);
    }
    r->im = dst;
    r->own = true;
    r->num = 0;
}

static inline double
calc_min(double x, double y)
{
    return (isnan(x) || isnan(y)) ? NAN : (x < y ? x : y);
}

static inline double
calc_max(double x, double y)
{
    return (isnan(x) || isnan(y)) ? NAN : (x > y ? x : y);
}

static double
calc_op_num(char op, double x, double y)
{
    switch (op) {
    case '+': return x + y;
    case '-': return x - y;
    case '*': return x * y;
    case '/': return x / y;
    case 'm': return calc_min(x, y);
    default: return calc_max(x, y);
    }
}

#define CALC_LOOP(EXPR)                                                                 \
    for (size_t i = 0; i < n; i++) {                                                    \
        double x = pa ? pa[i] : sa, y = pb ? pb[i] : sb;                                \
        d[i] = (float)(EXPR);                                                           \
    }

/* r = a op b; op is + - * / or 'm' (min), 'M' (max).  Consumes a and b. */
static int
calc_binop(CalcVal *r, CalcVal *a, CalcVal *b, char op, Err *e)
{
    if (!a->im && !b->im) {
        r->im = NULL;
        r->own = false;
        r->num = calc_op_num(op, a->num, b->num);
        return ERR_OK;
    }
    const Img *like = a->im ? a->im : b->im;
    Img *dst = calc_target(a, b, like, e);
    if (!dst) {
        calc_val_drop(a);
        calc_val_drop(b);
        return ERR_NOMEM;
    }
    size_t n = calc_count(like);
    const float *pa = a->im ? a->im->data : NULL, *pb = b->im ? b->im->data : NULL;
    double sa = a->num, sb = b->num;
    float *d = dst->data;
    switch (op) {
    case '+': CALC_LOOP(x + y); break;
    case '-': CALC_LOOP(x - y); break;
    case '*': CALC_LOOP(x * y); break;
    case '/': CALC_LOOP(x / y); break;
    case 'm': CALC_LOOP(calc_min(x, y)); break;
    default: CALC_LOOP(calc_max(x, y)); break;
    }
    calc_settle(r, dst, a, b);
    return ERR_OK;
}

static int calc_eval_node(CalcEnv *env, int k, CalcVal *out);

/* A number parameter that must be a whole number in range. */
static int
calc_whole(CalcEnv *env, const CalcNode *cn, const CalcFnInfo *f, int i, double v, int *out)
{
    if (!(v == floor(v)) || fabs(v) > 1e9) {
        return calc_err(env, cn->col, "the %s of %s must be a whole number, not %g", f->par[i],
                        f->name, v);
    }
    *out = (int)v;
    return ERR_OK;
}

static int
calc_call(CalcEnv *env, const CalcNode *n, CalcVal *out)
{
    const CalcProg *p = env->p;
    const CalcFnInfo *f = &calc_fns[n->fn];
    CalcVal a[3];
    const CalcNode *an[3] = { NULL, NULL, NULL };
    memset(a, 0, sizeof a);
    int na = 0, rc = ERR_OK;
    for (int c = n->first; c >= 0 && na < 3; c = p->nodes[c].next) {
        an[na] = &p->nodes[c];
        if ((rc = calc_eval_node(env, c, &a[na])) != ERR_OK) {
            for (int i = 0; i < na; i++) {
                calc_val_drop(&a[i]);
            }
            return rc;
        }
        na++;
    }
    Img *res = NULL;
    int iv = 0;
    switch (f->fn) {
    case CALC_F_SOBEL:
    case CALC_F_SOBELX:
    case CALC_F_SOBELY: {
        FiltSobel w = f->fn == CALC_F_SOBEL ? FILT_SOBEL_MAG
                    : f->fn == CALC_F_SOBELX ? FILT_SOBEL_X : FILT_SOBEL_Y;
        rc = filt_sobel(&res, a[0].im, w, env->threads, env->e);
        break;
    }
    case CALC_F_GAUSS:
        rc = filt_gauss(&res, a[0].im, a[1].num, env->threads, env->e);
        break;
    case CALC_F_INVGAUSS:
        rc = filt_invgauss(&res, a[0].im, a[1].num, a[2].num, env->threads, env->e);
        break;
    case CALC_F_LOWPASS:
    case CALC_F_HIGHPASS:
        rc = calc_whole(env, an[1], f, 1, a[1].num, &iv);
        if (!rc) {
            rc = f->fn == CALC_F_LOWPASS
                 ? filt_lowpass(&res, a[0].im, iv, env->threads, env->e)
                 : filt_highpass(&res, a[0].im, iv, env->threads, env->e);
        }
        break;
    case CALC_F_LAPLACE:
        iv = 4;
        if (na == 2) {
            rc = calc_whole(env, an[1], f, 1, a[1].num, &iv);
            if (!rc && iv != 4 && iv != 8) {
                rc = calc_err(env, an[1]->col, "laplace takes 4 or 8 neighbours, not %d", iv);
            }
        }
        if (!rc) {
            rc = filt_laplace(&res, a[0].im, iv, env->threads, env->e);
        }
        break;
    case CALC_F_ABS:
    case CALC_F_SQRT:
        if (!a[0].im) {
            out->num = f->fn == CALC_F_ABS ? fabs(a[0].num) : sqrt(a[0].num);
            return ERR_OK;
        } else {
            Img *dst = calc_target(&a[0], NULL, a[0].im, env->e);
            if (!dst) {
                calc_val_drop(&a[0]);
                return ERR_NOMEM;
            }
            size_t cnt = calc_count(dst);
            const float *s = a[0].im->data;
            for (size_t i = 0; i < cnt; i++) {
                dst->data[i] = f->fn == CALC_F_ABS ? fabsf(s[i]) : sqrtf(s[i]);
            }
            calc_settle(out, dst, &a[0], NULL);
            return ERR_OK;
        }
    case CALC_F_MIN:
    case CALC_F_MAX:
        return calc_binop(out, &a[0], &a[1], f->fn == CALC_F_MIN ? 'm' : 'M', env->e);
    case CALC_F_CLAMP: {
        double lo = a[1].num, hi = a[2].num;
        if (!(lo <= hi)) {
            calc_val_drop(&a[0]);
            return calc_err(env, an[1]->col, "clamp's lo (%g) must not be above its hi (%g)",
                            lo, hi);
        }
        if (!a[0].im) {
            out->num = isnan(a[0].num) ? a[0].num : fmin(fmax(a[0].num, lo), hi);
            return ERR_OK;
        }
        Img *dst = calc_target(&a[0], NULL, a[0].im, env->e);
        if (!dst) {
            calc_val_drop(&a[0]);
            return ERR_NOMEM;
        }
        size_t cnt = calc_count(dst);
        const float *s = a[0].im->data;
        float flo = (float)lo, fhi = (float)hi;
        for (size_t i = 0; i < cnt; i++) {
            float v = s[i];
            dst->data[i] = v < flo ? flo : (v > fhi ? fhi : v); /* NaN stays NaN */
        }
        calc_settle(out, dst, &a[0], NULL);
        return ERR_OK;
    }
    case CALC_F_COUNT:
        break;
    }
    for (int i = 0; i < na; i++) {
        calc_val_drop(&a[i]);
    }
    if (rc) {
        if (rc != ERR_USAGE || strncmp(env->e ? env->e->msg : "", "calc:", 5) != 0) {
            err_wrap(env->e, "calc: column %d", n->col); /* filt names itself */
        }
        return rc;
    }
    out->im = res;
    out->own = true;
    return ERR_OK;
}

static int
calc_eval_node(CalcEnv *env, int k, CalcVal *out)
{
    const CalcProg *p = env->p;
    const CalcNode *n = &p->nodes[k];
    memset(out, 0, sizeof *out);
    int rc;
    switch (n->kind) {
    case CALC_N_NUM:
        out->num = n->num;
        return ERR_OK;
    case CALC_N_NAME: {
        CalcBind *b = calc_lookup(env, p->src + n->name, n->name_len);
        if (!b) {
            return calc_err(env, n->col, "unknown image '%.*s'", (int)n->name_len,
                            p->src + n->name);
        }
        out->im = b->val.im;
        out->num = b->val.num;
        out->own = false;
        return ERR_OK;
    }
    case CALC_N_NEG: {
        CalcVal a;
        if ((rc = calc_eval_node(env, n->first, &a)) != ERR_OK) {
            return rc;
        }
        if (!a.im) {
            out->num = -a.num;
            return ERR_OK;
        }
        Img *dst = calc_target(&a, NULL, a.im, env->e);
        if (!dst) {
            calc_val_drop(&a);
            return ERR_NOMEM;
        }
        size_t cnt = calc_count(dst);
        for (size_t i = 0; i < cnt; i++) {
            dst->data[i] = -a.im->data[i];
        }
        calc_settle(out, dst, &a, NULL);
        return ERR_OK;
    }
    case CALC_N_ADD:
    case CALC_N_MUL: {
        CalcVal acc;
        if ((rc = calc_eval_node(env, n->first, &acc)) != ERR_OK) {
            return rc;
        }
        for (int c = p->nodes[n->first].next; c >= 0; c = p->nodes[c].next) {
            CalcVal b;
            if ((rc = calc_eval_node(env, c, &b)) != ERR_OK) {
                calc_val_drop(&acc);
                return rc;
            }
            CalcVal r;
            if ((rc = calc_binop(&r, &acc, &b, p->nodes[c].op, env->e)) != ERR_OK) {
                return rc;
            }
            acc = r;
        }
        *out = acc;
        return ERR_OK;
    }
    case CALC_N_CALL:
        return calc_call(env, n, out);
    case CALC_N_STMT:
        return calc_eval_node(env, n->first, out);
    }
    return ERR_OK;
}

static void
calc_env_done(CalcEnv *env)
{
    if (env->b) {
        for (int i = 0; i < env->n; i++) {
            calc_val_drop(&env->b[i].val);
        }
        alloc_free(env->b);
    }
}

int
calc_eval(Img **out, const CalcProg *p, const char *const *names, const Img *const *imgs,
          int n, int threads, Err *e)
{
    *out = NULL;
    if (n < 0 || n > CALC_INPUTS_MAX) {
        return err_set(e, ERR_USAGE, "calc: %d inputs given, at most %d", n, CALC_INPUTS_MAX);
    }
    CalcEnv env;
    memset(&env, 0, sizeof env);
    env.p = p;
    env.threads = threads;
    env.e = e;
    env.b = alloc_zero((size_t)(n + p->n_stmt + 1), sizeof *env.b, "expression names", e);
    if (!env.b) {
        return ERR_NOMEM;
    }
    for (int i = 0; i < n; i++) {
        if (!calc_name_ok(names[i])) {
            alloc_free(env.b);
            return err_set(e, ERR_USAGE, "calc: '%s' cannot name an image (letters, digits "
                           "and _, not starting with a digit, not a function name)", names[i]);
        }
        for (int j = 0; j < i; j++) {
            if (strcmp(names[i], names[j]) == 0) {
                alloc_free(env.b);
                return err_set(e, ERR_USAGE, "calc: the image name '%s' is given twice",
                               names[i]);
            }
        }
        CalcBind *b = &env.b[env.n++];
        b->name = names[i];
        b->len = strlen(names[i]);
        b->kind.img = true;
        b->kind.w = imgs[i]->w;
        b->kind.h = imgs[i]->h;
        b->kind.nc = imgs[i]->nc;
        b->val.im = (Img *)imgs[i]; /* borrowed: never written, never freed */
    }
    env.n_inputs = env.n;
    /* pass 1: names, kinds and sizes of the whole program */
    int rc = ERR_OK;
    CalcKind last = { false, 0, 0, 0 };
    int last_col = 1;
    for (int s = p->first_stmt; s >= 0 && !rc; s = p->nodes[s].next) {
        const CalcNode *sn = &p->nodes[s];
        rc = calc_check(&env, s, &last);
        last_col = p->nodes[sn->first].col;
        if (!rc && sn->name_len) {
            CalcBind *b = &env.b[env.n++];
            b->name = p->src + sn->name;
            b->len = sn->name_len;
            b->kind = last;
        }
    }
    if (!rc && !last.img) {
        rc = calc_err(&env, last_col, "the result is a number, not an image: the last "
                      "statement must use an image");
    }
    env.n = env.n_inputs;
    /* pass 2: compute */
    CalcVal v = { NULL, false, 0 };
    for (int s = p->first_stmt; s >= 0 && !rc; s = p->nodes[s].next) {
        const CalcNode *sn = &p->nodes[s];
        calc_val_drop(&v);
        rc = calc_eval_node(&env, s, &v);
        if (!rc && sn->name_len && p->nodes[s].next >= 0) {
            /* the name owns the value now; the last statement's value is the result */
            CalcBind *b = &env.b[env.n++];
            b->name = p->src + sn->name;
            b->len = sn->name_len;
            b->kind.img = v.im != NULL;
            b->val = v;
            v.own = false;
        }
    }
    if (!rc) {
        if (v.own) {
            *out = v.im;
            v.own = false;
        } else if (v.im) {
            *out = img_dup(v.im, e);
            rc = *out ? ERR_OK : ERR_NOMEM;
        }
    }
    calc_val_drop(&v);
    calc_env_done(&env);
    return rc;
}

int
calc_run(Img **out, const char *src, const char *const *names, const Img *const *imgs, int n,
         int threads, Err *e)
{
    *out = NULL;
    CalcProg *p;
    int rc = calc_parse(&p, src, e);
    if (rc) {
        return rc;
    }
    rc = calc_eval(out, p, names, imgs, n, threads, e);
    calc_free(p);
    return rc;
}
