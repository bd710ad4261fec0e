/* menu.c - the menu script parser, validator and dumper.
 *
 * Split in NeoMutt's way: the line tokenizer and the statement handlers say
 * what is wrong at which column; menu_err() adds FILE:LINE: from the file
 * loop, where the line number is counted as the line is read.  Checks that
 * need the whole file (form references, empty menus) run after the loop with
 * the line and column remembered at the statement.  `include` reads the
 * other script's lines into the same Parser (the file index goes with every
 * line number, so a message names the right file); the Menu never knows.
 */
#include "menu.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/alloc.h"
#include "../io/rfile.h"

#define MENU_MAX_TOKS 256
#define MENU_MAX_PER_MENU 64    /* entries in one menu: more cannot be shown anyway */
#define MENU_KEY_SLOTS ((KEYC_BASE_END) * 8)
#define MENU_BROKEN (-3)        /* open[] marker: the line at this level was unreadable */

static const char *const menu_ctx_names[MENU_CTX_COUNT] = {
    "global", "image", "surface", "render", "joblist",
};

static const char *const menu_kind_names[MENU_FIELD_KIND_COUNT] = {
    "number", "choice", "text", "file", "point", "roi",
};

static const char *const menu_statements[] = {
    "anamica-menu", "menu", "item", "sep", "form", "field", "bind", "include",
};

typedef enum { TOK_WORD, TOK_STR, TOK_ASSIGN } TokKind;

typedef struct Tok {
    TokKind kind;
    int col;
    char *text;      /* WORD, STR (unescaped); ASSIGN: the name */
    char *val;       /* ASSIGN: the value (unescaped) */
    int val_col;
} Tok;

/* A place in the scripts read: file index and line in one int (a script has
 * at most MENU_MAX_BYTES + 1 lines), for "already ... on line N" messages. */
#define LOC_SHIFT 21
#define LOC(file, line) (((file) << LOC_SHIFT) | (line))
#define LOC_FILE(l) ((l) >> LOC_SHIFT)
#define LOC_LINE(l) ((l) & ((1 << LOC_SHIFT) - 1))

typedef struct FormRef {  /* an item's or binding's `form NAME`, resolved at the end */
    char *name;
    int file, line, col;
    bool bind;
    int idx;
} FormRef;

typedef struct Parser {
    char *files[MENU_MAX_FILES];    /* the scripts read, [0] the one parsed */
    int n_files;
    int file;                       /* the one being read */
    bool can_include;
    dev_t dev[MENU_MAX_INCLUDE + 1];/* the include chain being read, for cycles */
    ino_t ino[MENU_MAX_INCLUDE + 1];
    bool has_id[MENU_MAX_INCLUDE + 1];
    int depth;                      /* 0: the script parsed */
    const MenuOp *ops;
    int n_ops;
    MenuErrors *errs;
    int n_err;
    bool stop, nomem;
    char first[sizeof ((MenuDiag *)0)->text];
    Menu *m;
    int line;
    int eol_col;
    bool seen_statement;
    int open[MENU_MAX_DEPTH + 2];   /* the MENU_SUB open at each indent level, or -1 */
    int open_form;                  /* form taking fields, or -1 */
    /* mnemonics used in the open menu of each level (level 0 = the bar) */
    KeyCode used[MENU_MAX_DEPTH + 2][MENU_MAX_PER_MENU];
    int used_line[MENU_MAX_DEPTH + 2][MENU_MAX_PER_MENU];   /* LOC */
    int n_used[MENU_MAX_DEPTH + 2];
    int n_in_menu[MENU_MAX_DEPTH + 2];
    int *bound;                     /* [ctx * MENU_KEY_SLOTS + slot]: LOC + 1, 0 = free */
    FormRef *refs;
    int n_refs, cap_refs;
    int cap_entries, cap_forms, cap_binds;
    int *cap_fields;                /* per form */
    int *field_lines;               /* per form: field lines seen, good or bad */
    int *sub_col;                   /* per entry: the statement column (empty-menu check) */
    int *entry_file;                /* per entry: its file */
    int *form_file;                 /* per form: its file */
    Tok toks[MENU_MAX_TOKS];
    int n_toks;
    char arena[MENU_MAX_LINE * 2 + MENU_MAX_TOKS * 2];
    size_t arena_used;
} Parser;

/* ---- small helpers ---- */

const char *
menu_context_name(MenuContext c)
{
    return (unsigned)c < MENU_CTX_COUNT ? menu_ctx_names[c] : "?";
}

const char *
menu_field_kind_name(MenuFieldKind k)
{
    return (unsigned)k < MENU_FIELD_KIND_COUNT ? menu_kind_names[k] : "?";
}

int
menu_op_find(const MenuOp *ops, int n_ops, const char *name)
{
    for (int i = 0; i < n_ops; i++) {
        if (strcmp(ops[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

int
menu_op_field(const MenuOp *op, const char *name)
{
    for (int i = 0; i < op->n_fields; i++) {
        if (strcmp(op->fields[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

void
menu_errors_free(MenuErrors *errs)
{
    if (errs) {
        free(errs->v);
        errs->v = NULL;
        errs->n = errs->cap = 0;
        errs->truncated = false;
    }
}

static const char *
menu_path(const Parser *p, int file)
{
    return file >= 0 && file < p->n_files && p->files[file] ? p->files[file] : "(menu)";
}

static void
menu_diag_add(Parser *p, int file, int line, int col, const char *msg)
{
    char text[sizeof ((MenuDiag *)0)->text];
    if (col > 0) {
        snprintf(text, sizeof text, "%s:%d:%d: %s", menu_path(p, file), line, col, msg);
    } else {
        snprintf(text, sizeof text, "%s: %s", menu_path(p, file), msg);
    }
    if (p->n_err == 0) {
        snprintf(p->first, sizeof p->first, "%s", text);
    }
    p->n_err++;
    MenuErrors *v = p->errs;
    if (!v) {
        return;
    }
    if (v->n == v->cap) {
        int nc = v->cap ? v->cap * 2 : 16;
        MenuDiag *nv = realloc(v->v, (size_t)nc * sizeof *nv);
        if (!nv) {
            p->nomem = p->stop = true;
            return;
        }
        v->v = nv;
        v->cap = nc;
    }
    MenuDiag *d = &v->v[v->n++];
    d->file = file;
    d->line = line;
    d->col = col;
    memcpy(d->text, text, sizeof d->text);
}

static void menu_err_at(Parser *p, int file, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

static void
menu_err_at(Parser *p, int file, int line, int col, const char *fmt, ...)
{
    if (p->stop) {
        return;
    }
    char msg[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    menu_diag_add(p, file, line, col, msg);
    if (p->n_err >= MENU_MAX_ERRORS && !p->stop) {
        char cap[80];
        snprintf(cap, sizeof cap, "too many errors (%d); the rest of the script was not "
                 "checked", MENU_MAX_ERRORS);
        menu_diag_add(p, file, line, 0, cap);
        p->n_err--;   /* why: the note is not an error of its own */
        if (p->errs) {
            p->errs->truncated = true;
        }
        p->stop = true;
    }
}

#define menu_err(p, col, ...) menu_err_at((p), (p)->file, (p)->line, (col), __VA_ARGS__)

/* "line 12", or "line 12 of forms.menu" when loc is in another file than the
 * one being read. */
static const char *
menu_where(const Parser *p, int loc, char *buf, size_t len)
{
    if (LOC_FILE(loc) == p->file) {
        snprintf(buf, len, "line %d", LOC_LINE(loc));
    } else {
        snprintf(buf, len, "line %d of %.200s", LOC_LINE(loc), menu_path(p, LOC_FILE(loc)));
    }
    return buf;
}

static char *
menu_dup(Parser *p, const char *s)
{
    if (!s) {
        return NULL;
    }
    char *d = strdup(s);
    if (!d) {
        p->nomem = p->stop = true;
    }
    return d;
}

/* Grows *v (n used of *cap, elements of sz) to hold one more. */
static bool
menu_grow(Parser *p, void **v, int *cap, int n, size_t sz)
{
    if (n < *cap) {
        return true;
    }
    int nc = *cap ? *cap * 2 : 8;
    void *nv = realloc(*v, (size_t)nc * sz);
    if (!nv) {
        p->nomem = p->stop = true;
        return false;
    }
    *v = nv;
    *cap = nc;
    return true;
}

/* Edit distance (bounded small strings) for "did you mean". */
static int
menu_dist(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 40 || lb > 40) {
        return 99;
    }
    int row[41];
    for (size_t j = 0; j <= lb; j++) {
        row[j] = (int)j;
    }
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) {
                best = up + 1;
            }
            if (row[j - 1] + 1 < best) {
                best = row[j - 1] + 1;
            }
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* " (did you mean 'x'?)" when a candidate is close, else "". */
static const char *
menu_suggest(char *buf, size_t len, const char *word, const char *(*name)(const void *, int),
             const void *set, int n)
{
    int best = 3, bi = -1;
    for (int i = 0; i < n; i++) {
        int d = menu_dist(word, name(set, i));
        if (d < best) {
            best = d;
            bi = i;
        }
    }
    if (bi < 0 || (size_t)best >= strlen(word)) {
        buf[0] = 0;
    } else {
        snprintf(buf, len, " (did you mean '%s'?)", name(set, bi));
    }
    return buf;
}

static const char *
menu_name_op(const void *set, int i)
{
    return ((const MenuOp *)set)[i].name;
}

static const char *
menu_name_field(const void *set, int i)
{
    return ((const MenuOpField *)set)[i].name;
}

static const char *
menu_name_str(const void *set, int i)
{
    return ((const char *const *)set)[i];
}

/* Shortest %g text that reads back as the same double. */
static void
menu_fmt_num(char *buf, size_t len, double v)
{
    if (v == floor(v) && fabs(v) < 1e15) {
        snprintf(buf, len, "%.0f", v == 0 ? 0.0 : v);   /* why: 4000, not 4e+03 */
        return;
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) {
            return;
        }
    }
}

static bool
menu_parse_num(const char *s, double *out)
{
    char *end;
    if (!*s) {
        return false;
    }
    double v = strtod(s, &end);
    if (*end || !isfinite(v)) {
        return false;
    }
    *out = v;
    return true;
}

/* ---- the tokenizer ---- */

static char *
menu_arena(Parser *p, size_t n)
{
    if (p->arena_used + n > sizeof p->arena) {
        return NULL;   /* callers report it; strings give back what they do not use */
    }
    char *r = p->arena + p->arena_used;
    p->arena_used += n;
    return r;
}

/* Reads a quoted string starting at s[*i] == '"' into a new arena string. */
static char *
menu_tok_string(Parser *p, const char *s, size_t n, size_t *i)
{
    size_t start = *i;
    char *out = menu_arena(p, n - start + 1);
    if (!out) {
        menu_err(p, (int)start + 1, "line has too many words and strings");
        return NULL;
    }
    size_t k = 0;
    for (size_t j = start + 1; j < n; j++) {
        unsigned char c = (unsigned char)s[j];
        if (c == '"') {
            out[k] = 0;
            *i = j + 1;
            /* reserved the rest of the line; keep only what the string used,
             * so several strings on one line never exhaust the arena
             * (found by fuzz_menu) */
            p->arena_used = (size_t)(out - p->arena) + k + 1;
            return out;
        }
        if (c == '\\') {
            if (j + 1 < n && (s[j + 1] == '"' || s[j + 1] == '\\')) {
                out[k++] = s[++j];
                continue;
            }
            menu_err(p, (int)j + 1, "unknown escape '\\%c' in a string (only \\\" and \\\\)",
                     j + 1 < n && s[j + 1] > 0x20 ? s[j + 1] : '?');
            return NULL;
        }
        if (c < 0x20 || c == 0x7f) {
            menu_err(p, (int)j + 1, "control character 0x%02x in a string", c);
            return NULL;
        }
        out[k++] = (char)c;
    }
    menu_err(p, (int)start + 1, "string is not closed (a '\"' is missing)");
    return NULL;
}

static bool
menu_is_space(char c)
{
    return c == ' ' || c == '\t';
}

/* Splits s[from..n) into tokens; false (with an error) on a bad token. */
static bool
menu_tokenize(Parser *p, const char *s, size_t n, size_t from)
{
    p->n_toks = 0;
    p->arena_used = 0;
    size_t i = from;
    for (;;) {
        while (i < n && menu_is_space(s[i])) {
            i++;
        }
        if (i >= n || s[i] == '#') {
            break;
        }
        if (p->n_toks == MENU_MAX_TOKS) {
            menu_err(p, (int)i + 1, "more than %d words on one line", MENU_MAX_TOKS);
            return false;
        }
        Tok *t = &p->toks[p->n_toks];
        memset(t, 0, sizeof *t);
        t->col = (int)i + 1;
        if (s[i] == '"') {
            t->kind = TOK_STR;
            t->text = menu_tok_string(p, s, n, &i);
            if (!t->text) {
                return false;
            }
        } else {
            size_t st = i, eq = 0;
            while (i < n && !menu_is_space(s[i])) {
                unsigned char c = (unsigned char)s[i];
                if (c < 0x20 || c == 0x7f) {
                    menu_err(p, (int)i + 1, "control character 0x%02x", c);
                    return false;
                }
                if (c == '=' && !eq && i > st) {
                    eq = i;
                    if (i + 1 < n && s[i + 1] == '"') {
                        break;
                    }
                } else if (c == '"') {
                    menu_err(p, (int)i + 1, "a '\"' inside a word; quote the whole value");
                    return false;
                }
                i++;
            }
            size_t wend = eq ? eq : i;
            t->text = menu_arena(p, wend - st + 1);
            if (!t->text) {
                menu_err(p, (int)st + 1, "line has too many words and strings");
                return false;
            }
            memcpy(t->text, s + st, wend - st);
            t->text[wend - st] = 0;
            if (eq) {
                t->kind = TOK_ASSIGN;
                t->val_col = (int)eq + 2;
                if (eq + 1 < n && s[eq + 1] == '"') {
                    i = eq + 1;
                    t->val = menu_tok_string(p, s, n, &i);
                    if (!t->val) {
                        return false;
                    }
                } else {
                    t->val = menu_arena(p, i - eq);
                    if (!t->val) {
                        menu_err(p, (int)eq + 2, "line has too many words and strings");
                        return false;
                    }
                    memcpy(t->val, s + eq + 1, i - eq - 1);
                    t->val[i - eq - 1] = 0;
                }
            } else {
                t->kind = TOK_WORD;
            }
        }
        if (i < n && !menu_is_space(s[i]) && s[i] != '#') {
            menu_err(p, (int)i + 1, "expected a space after the string");
            return false;
        }
        p->n_toks++;
    }
    p->eol_col = (int)n + 1;
    while (p->eol_col > 1 && menu_is_space(s[p->eol_col - 2])) {
        p->eol_col--;
    }
    return true;
}

/* ---- token accessors ---- */

static int
menu_col(Parser *p, int i)
{
    return i < p->n_toks ? p->toks[i].col : p->eol_col;
}

static const char *
menu_kind_str(TokKind k)
{
    return k == TOK_WORD ? "a word" : k == TOK_STR ? "a string" : "name=value";
}

static const char *
menu_need(Parser *p, int i, TokKind kind, const char *what)
{
    if (i >= p->n_toks) {
        menu_err(p, p->eol_col, "%s expected at the end of the line", what);
        return NULL;
    }
    if (p->toks[i].kind != kind) {
        menu_err(p, p->toks[i].col, "%s expected, found %s", what,
                 menu_kind_str(p->toks[i].kind));
        return NULL;
    }
    return p->toks[i].text;
}

static bool
menu_need_key(Parser *p, int i, const char *what, KeyCode *k)
{
    const char *w = menu_need(p, i, TOK_WORD, what);
    if (!w) {
        return false;
    }
    Err ke;
    if (key_parse(w, strlen(w), k, &ke)) {
        menu_err(p, p->toks[i].col, "%s", ke.msg);
        return false;
    }
    return true;
}

static int
menu_need_op(Parser *p, int i)
{
    const char *w = menu_need(p, i, TOK_WORD, "an operation name");
    if (!w) {
        return -1;
    }
    int op = menu_op_find(p->ops, p->n_ops, w);
    if (op < 0) {
        char sug[80];
        menu_err(p, p->toks[i].col, "unknown operation '%.60s'%s", w,
                 menu_suggest(sug, sizeof sug, w, menu_name_op, p->ops, p->n_ops));
    }
    return op;
}

static int
menu_key_slot(KeyCode k)
{
    return (int)(k & KEYC_BASE_MASK) * 8 + (int)(((unsigned)k >> 16) & 7);
}

/* Claims key k in context c; reports a duplicate at col. */
static void
menu_bind_key(Parser *p, MenuContext c, KeyCode k, int col)
{
    int *slot = &p->bound[(int)c * MENU_KEY_SLOTS + menu_key_slot(k)];
    if (*slot) {
        char kn[KEY_NAME_MAX], wh[256];
        menu_err(p, col, "key '%s' is already bound in context %s on %s",
                 key_to_name(k, kn, sizeof kn), menu_ctx_names[c],
                 menu_where(p, *slot - 1, wh, sizeof wh));
    } else {
        *slot = LOC(p->file, p->line) + 1;   /* why + 1: 0 marks a free slot */
    }
}

/* ---- value checks against the op table ---- */

static bool
menu_nums(const char *s, int want)
{
    int n = 0;
    const char *q = s;
    char buf[64];
    for (;;) {
        const char *c = strchr(q, ',');
        size_t l = c ? (size_t)(c - q) : strlen(q);
        if (l == 0 || l >= sizeof buf) {
            return false;
        }
        memcpy(buf, q, l);
        buf[l] = 0;
        double v;
        if (!menu_parse_num(buf, &v)) {
            return false;
        }
        n++;
        if (!c) {
            break;
        }
        q = c + 1;
    }
    return n == want;
}

static bool
menu_choice_has(const char *choices, const char *w)
{
    size_t wl = strlen(w);
    const char *q = choices ? choices : "";
    while (*q) {
        const char *bar = strchr(q, '|');
        size_t l = bar ? (size_t)(bar - q) : strlen(q);
        if (l == wl && memcmp(q, w, l) == 0) {
            return true;
        }
        if (!bar) {
            break;
        }
        q = bar + 1;
    }
    return false;
}

/* Checks a value for field f of op; on success stores its canonical text in
 * out (size outlen).  lo/hi narrow a number's range (a form's min/max). */
static bool
menu_check_value(Parser *p, const MenuOp *op, const MenuOpField *f, const char *v, int col,
                 double lo, double hi, char *out, size_t outlen)
{
    double x;
    switch (f->kind) {
    case MENU_FIELD_NUMBER:
        if (!menu_parse_num(v, &x)) {
            menu_err(p, col, "'%.40s' is not a number (field '%s' of '%s')", v, f->name,
                     op->name);
            return false;
        }
        if (x < lo || x > hi) {
            char a[32], b[32];
            menu_fmt_num(a, sizeof a, lo);
            menu_fmt_num(b, sizeof b, hi);
            menu_err(p, col, "%.40s is outside %s..%s (field '%s' of '%s')", v, a, b, f->name,
                     op->name);
            return false;
        }
        if (f->integer && x != floor(x)) {
            menu_err(p, col, "field '%s' of '%s' takes whole numbers, not %.40s", f->name,
                     op->name, v);
            return false;
        }
        menu_fmt_num(out, outlen, x);
        return true;
    case MENU_FIELD_CHOICE:
        if (!menu_choice_has(f->choices, v)) {
            menu_err(p, col, "'%.40s' is not a choice of field '%s' of '%s' (%s)", v, f->name,
                     op->name, f->choices ? f->choices : "none");
            return false;
        }
        break;
    case MENU_FIELD_POINT:
    case MENU_FIELD_ROI:
        if (!menu_nums(v, f->kind == MENU_FIELD_POINT ? 2 : 4)) {
            menu_err(p, col, "field '%s' of '%s' takes %s, not '%.40s'", f->name, op->name,
                     f->kind == MENU_FIELD_POINT ? "x,y" : "x0,y0,x1,y1", v);
            return false;
        }
        break;
    default:
        break;
    }
    snprintf(out, outlen, "%s", v);
    return true;
}

/* Tokens from `from` on: field=value presets, then `key K` and `form NAME`
 * in any order.  Fills args; returns false on any error. */
static bool
menu_args(Parser *p, int from, int op, MenuArg **args, int *n_args, KeyCode *accel,
          bool allow_key, int *form_tok)
{
    bool ok = true;
    int cap = 0;
    *args = NULL;
    *n_args = 0;
    *form_tok = -1;
    if (accel) {
        *accel = KEYC_NONE;
    }
    bool seen_key = false;
    for (int i = from; i < p->n_toks && !p->stop; i++) {
        Tok *t = &p->toks[i];
        if (t->kind == TOK_WORD && (strcmp(t->text, "key") == 0 && allow_key)) {
            KeyCode k;
            if (seen_key) {
                menu_err(p, t->col, "'key' given twice");
                ok = false;
            }
            seen_key = true;
            if (!menu_need_key(p, i + 1, "an accelerator key after 'key'", &k)) {
                ok = false;
            } else {
                *accel = k;
                menu_bind_key(p, MENU_CTX_GLOBAL, k, p->toks[i + 1].col);
            }
            i++;
            continue;
        }
        if (t->kind == TOK_WORD && strcmp(t->text, "form") == 0) {
            if (*form_tok >= 0) {
                menu_err(p, t->col, "'form' given twice");
                ok = false;
            }
            if (!menu_need(p, i + 1, TOK_WORD, "a form name after 'form'")) {
                ok = false;
            } else {
                *form_tok = i + 1;
            }
            i++;
            continue;
        }
        if (t->kind != TOK_ASSIGN) {
            menu_err(p, t->col, "expected field=value%s, found %s '%.40s'",
                     allow_key ? ", 'key K' or 'form NAME'" : " or 'form NAME'",
                     menu_kind_str(t->kind), t->text);
            ok = false;
            continue;
        }
        if (op < 0) {
            continue;   /* the operation was already reported */
        }
        const MenuOp *o = &p->ops[op];
        int fi = menu_op_field(o, t->text);
        if (fi < 0) {
            char sug[80];
            menu_err(p, t->col, "operation '%s' has no field '%.40s'%s", o->name, t->text,
                     menu_suggest(sug, sizeof sug, t->text, menu_name_field, o->fields,
                                  o->n_fields));
            ok = false;
            continue;
        }
        bool dup = false;
        for (int a = 0; a < *n_args; a++) {
            dup = dup || strcmp((*args)[a].name, t->text) == 0;
        }
        if (dup) {
            menu_err(p, t->col, "field '%s' given twice", t->text);
            ok = false;
            continue;
        }
        const MenuOpField *f = &o->fields[fi];
        char canon[MENU_MAX_LINE + 1];
        if (!menu_check_value(p, o, f, t->val, t->val_col, f->min, f->max, canon,
                              sizeof canon)) {
            ok = false;
            continue;
        }
        if (!menu_grow(p, (void **)args, &cap, *n_args, sizeof **args)) {
            return false;
        }
        MenuArg *a = &(*args)[(*n_args)++];
        a->name = menu_dup(p, t->text);
        a->value = menu_dup(p, canon);
    }
    return ok;
}

static void
menu_args_free(MenuArg *args, int n)
{
    for (int i = 0; i < n; i++) {
        free(args[i].name);
        free(args[i].value);
    }
    free(args);
}

static void
menu_add_ref(Parser *p, int tok, bool bind, int idx)
{
    if (tok < 0) {
        return;
    }
    if (!menu_grow(p, (void **)&p->refs, &p->cap_refs, p->n_refs, sizeof *p->refs)) {
        return;
    }
    FormRef *r = &p->refs[p->n_refs++];
    r->name = menu_dup(p, p->toks[tok].text);
    r->file = p->file;
    r->line = p->line;
    r->col = p->toks[tok].col;
    r->bind = bind;
    r->idx = idx;
}

/* ---- statements ---- */

static void
menu_close_levels(Parser *p, int level)
{
    for (int l = level; l < MENU_MAX_DEPTH + 2; l++) {
        p->open[l] = -1;
        p->n_used[l] = 0;
        p->n_in_menu[l] = 0;
    }
}

/* A statement at indent 0 that is not a menu ends the open menus; the bar's
 * mnemonics stay claimed (why: the bar spans the whole script). */
static void
menu_close_top(Parser *p)
{
    menu_close_levels(p, 1);
    p->open[0] = -1;
    p->open_form = -1;
}

/* Checks that a menu/item/sep at indent level fits under an open menu and
 * claims its mnemonic; returns the parent entry index (-1 = the bar), or -2. */
static int
menu_place(Parser *p, int level, const char *what, KeyCode key, int key_col)
{
    int parent = -1;
    if (level > 0) {
        if (level <= MENU_MAX_DEPTH + 1 && p->open[level - 1] == MENU_BROKEN) {
            p->open[level] = MENU_BROKEN;   /* reported on the parent's line */
            return -2;
        }
        if (level > MENU_MAX_DEPTH + 1 || p->open[level - 1] < 0) {
            menu_err(p, level * 2 + 1, "'%s' is indented %d levels but no menu is open at "
                     "level %d", what, level, level);
            return -2;
        }
        parent = p->open[level - 1];
    } else if (strcmp(what, "menu") != 0) {
        menu_err(p, 1, "'%s' outside a menu; indent it two spaces under a 'menu' line", what);
        return -2;
    }
    menu_close_levels(p, level + 1);
    if (p->n_in_menu[level]++ == MENU_MAX_PER_MENU) {
        menu_err(p, level * 2 + 1, "more than %d entries in one menu", MENU_MAX_PER_MENU);
    }
    if (key != KEYC_NONE) {
        for (int i = 0; i < p->n_used[level]; i++) {
            if (p->used[level][i] == key) {
                char kn[KEY_NAME_MAX], wh[256];
                menu_err(p, key_col, "hot key '%s' is already used in this menu on %s",
                         key_to_name(key, kn, sizeof kn),
                         menu_where(p, p->used_line[level][i], wh, sizeof wh));
                return parent;
            }
        }
        if (p->n_used[level] < MENU_MAX_PER_MENU) {
            p->used[level][p->n_used[level]] = key;
            p->used_line[level][p->n_used[level]++] = LOC(p->file, p->line);
        }
    }
    return parent;
}

static MenuEntry *
menu_new_entry(Parser *p, MenuEntryKind kind, int level, int parent)
{
    Menu *m = p->m;
    if (!menu_grow(p, (void **)&m->entries, &p->cap_entries, m->n_entries, sizeof *m->entries)) {
        return NULL;
    }
    int cap = p->cap_entries;
    int *nc = realloc(p->sub_col, (size_t)cap * sizeof *nc);
    if (nc) {
        p->sub_col = nc;
        nc = realloc(p->entry_file, (size_t)cap * sizeof *nc);
    }
    if (!nc) {
        p->nomem = p->stop = true;
        return NULL;
    }
    p->entry_file = nc;
    p->sub_col[m->n_entries] = level * 2 + 1;
    p->entry_file[m->n_entries] = p->file;
    MenuEntry *en = &m->entries[m->n_entries++];
    memset(en, 0, sizeof *en);
    en->kind = kind;
    en->depth = level + 1;
    en->parent = parent;
    en->first_child = en->next = -1;
    en->op = -1;
    en->form = -1;
    en->line = p->line;
    return en;
}

static void
menu_st_menu(Parser *p, int level)
{
    p->open_form = -1;
    KeyCode key = KEYC_NONE;
    bool ok = menu_need_key(p, 1, "a hot key after 'menu'", &key);
    const char *label = menu_need(p, 2, TOK_STR, "a quoted label");
    if (p->n_toks > 3) {
        menu_err(p, p->toks[3].col, "unexpected '%.40s' after the menu's label",
                 p->toks[3].text);
    }
    if (level + 1 > MENU_MAX_DEPTH) {
        menu_err(p, level * 2 + 1, "menus nest at most %d levels deep; this one would be "
                 "level %d", MENU_MAX_DEPTH, level + 1);
    }
    int parent = menu_place(p, level, "menu", ok ? key : KEYC_NONE, menu_col(p, 1));
    if (parent == -2) {
        if (level <= MENU_MAX_DEPTH + 1) {
            p->open[level] = MENU_BROKEN;
        }
        return;
    }
    MenuEntry *en = menu_new_entry(p, MENU_SUB, level, parent);
    if (!en) {
        return;
    }
    en->key = key;
    en->label = menu_dup(p, label ? label : "");
    if (label && !*label) {
        menu_err(p, p->toks[2].col, "empty label");
    }
    p->open[level] = p->m->n_entries - 1;
}

static void
menu_st_item(Parser *p, int level)
{
    p->open_form = -1;
    KeyCode key = KEYC_NONE;
    bool ok = menu_need_key(p, 1, "a hot key after 'item'", &key);
    const char *label = menu_need(p, 2, TOK_STR, "a quoted label");
    int op = label ? menu_need_op(p, 3) : -1;
    int parent = menu_place(p, level, "item", ok ? key : KEYC_NONE, menu_col(p, 1));
    if (parent == -2) {
        return;
    }
    if (label && !*label) {
        menu_err(p, p->toks[2].col, "empty label");
    }
    MenuArg *args = NULL;
    int n_args = 0, form_tok = -1;
    KeyCode accel = KEYC_NONE;
    if (label && p->n_toks > 3) {
        menu_args(p, 4, op, &args, &n_args, &accel, true, &form_tok);
    }
    MenuEntry *en = menu_new_entry(p, MENU_ITEM, level, parent);
    if (!en) {
        menu_args_free(args, n_args);
        return;
    }
    en->key = key;
    en->label = menu_dup(p, label ? label : "");
    en->op = op;
    en->args = args;
    en->n_args = n_args;
    en->accel = accel;
    menu_add_ref(p, form_tok, false, p->m->n_entries - 1);
}

static void
menu_st_sep(Parser *p, int level)
{
    p->open_form = -1;
    if (p->n_toks > 1) {
        menu_err(p, p->toks[1].col, "'sep' takes nothing");
    }
    int parent = menu_place(p, level, "sep", KEYC_NONE, 0);
    if (parent != -2) {
        MenuEntry *en = menu_new_entry(p, MENU_SEP, level, parent);
        if (en) {
            en->label = menu_dup(p, "");
        }
    }
}

static void
menu_st_bind(Parser *p, int level)
{
    if (level != 0) {
        menu_err(p, 1, "'bind' lines are not indented");
        return;
    }
    const char *cw = menu_need(p, 1, TOK_WORD, "a context after 'bind'");
    int ctx = -1;
    if (cw) {
        for (int c = 0; c < MENU_CTX_COUNT; c++) {
            if (strcmp(cw, menu_ctx_names[c]) == 0) {
                ctx = c;
            }
        }
        if (ctx < 0) {
            char sug[80];
            menu_err(p, p->toks[1].col, "unknown context '%.40s'%s; contexts are global, image, "
                     "surface, render, joblist", cw,
                     menu_suggest(sug, sizeof sug, cw, menu_name_str, menu_ctx_names,
                                  MENU_CTX_COUNT));
        }
    }
    KeyCode key = KEYC_NONE;
    bool kok = cw && menu_need_key(p, 2, "a key", &key);
    int op = kok ? menu_need_op(p, 3) : -1;
    if (kok && ctx >= 0) {
        menu_bind_key(p, (MenuContext)ctx, key, p->toks[2].col);
    }
    MenuArg *args = NULL;
    int n_args = 0, form_tok = -1;
    if (kok && p->n_toks > 3) {
        menu_args(p, 4, op, &args, &n_args, NULL, false, &form_tok);
    }
    Menu *m = p->m;
    if (!menu_grow(p, (void **)&m->binds, &p->cap_binds, m->n_binds, sizeof *m->binds)) {
        menu_args_free(args, n_args);
        return;
    }
    MenuBind *b = &m->binds[m->n_binds++];
    b->ctx = ctx < 0 ? MENU_CTX_GLOBAL : (MenuContext)ctx;
    b->key = key;
    b->op = op;
    b->args = args;
    b->n_args = n_args;
    b->form = -1;
    b->line = p->line;
    menu_add_ref(p, form_tok, true, m->n_binds - 1);
}

static void
menu_st_form(Parser *p, int level)
{
    menu_close_top(p);
    if (level != 0) {
        menu_err(p, 1, "'form' lines are not indented");
        return;
    }
    const char *name = menu_need(p, 1, TOK_WORD, "a form name after 'form'");
    int op = name ? menu_need_op(p, 2) : -1;
    const char *title = name && op >= 0 ? menu_need(p, 3, TOK_STR, "a quoted title") : NULL;
    if (title && p->n_toks > 4) {
        menu_err(p, p->toks[4].col, "unexpected '%.40s' after the form's title",
                 p->toks[4].text);
    }
    Menu *m = p->m;
    if (name) {
        for (int i = 0; i < m->n_forms; i++) {
            if (strcmp(m->forms[i].name, name) == 0) {
                char wh[256];
                menu_err(p, p->toks[1].col, "form '%.40s' is already defined on %s", name,
                         menu_where(p, LOC(p->form_file[i], m->forms[i].line), wh,
                                    sizeof wh));
                return;
            }
        }
    }
    if (!name) {
        return;
    }
    int old_cap = p->cap_forms;
    if (!menu_grow(p, (void **)&m->forms, &p->cap_forms, m->n_forms, sizeof *m->forms)) {
        return;
    }
    if (p->cap_forms != old_cap) {
        int *nc = realloc(p->cap_fields, (size_t)p->cap_forms * sizeof *nc);
        if (!nc) {
            p->nomem = p->stop = true;
            return;
        }
        p->cap_fields = nc;
        nc = realloc(p->field_lines, (size_t)p->cap_forms * sizeof *nc);
        if (!nc) {
            p->nomem = p->stop = true;
            return;
        }
        p->field_lines = nc;
        nc = realloc(p->form_file, (size_t)p->cap_forms * sizeof *nc);
        if (!nc) {
            p->nomem = p->stop = true;
            return;
        }
        p->form_file = nc;
    }
    p->cap_fields[m->n_forms] = 0;
    p->field_lines[m->n_forms] = 0;
    p->form_file[m->n_forms] = p->file;
    MenuForm *f = &m->forms[m->n_forms++];
    memset(f, 0, sizeof *f);
    f->name = menu_dup(p, name);
    f->op = op;
    f->title = menu_dup(p, title ? title : "");
    f->line = p->line;
    p->open_form = m->n_forms - 1;
}

static void
menu_field_free(MenuField *fd)
{
    free(fd->name);
    free(fd->label);
    free(fd->help);
    free(fd->def);
    for (int i = 0; i < fd->n_choices; i++) {
        free(fd->choices[i]);
    }
    free(fd->choices);
}

/* The step of a number field: the table's, else 1 for whole numbers and a
 * round 1, 2 or 5 times a power of ten near a tenth of the range. */
static double
menu_step(const MenuOpField *of)
{
    if (of->step > 0) {
        return of->step;
    }
    double span = of->max - of->min;
    if (of->integer || !(span > 0) || !isfinite(span)) {
        return 1;
    }
    double t = span / 10, p10 = pow(10, floor(log10(t)));
    double m = t / p10;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p10;
}

/* Fills fd from the table's field of: everything but name and label. */
static bool
menu_field_from_table(Parser *p, MenuField *fd, const MenuOpField *of, const MenuOp *op)
{
    fd->kind = of->kind;
    if (of->kind == MENU_FIELD_NUMBER) {
        fd->min = of->min;
        fd->max = of->max;
        fd->step = menu_step(of);
    }
    if (of->kind == MENU_FIELD_CHOICE) {
        const char *q = of->choices ? of->choices : "";
        while (*q) {
            const char *bar = strchr(q, '|');
            size_t l = bar ? (size_t)(bar - q) : strlen(q);
            char **nv = realloc(fd->choices, (size_t)(fd->n_choices + 1) * sizeof *nv);
            char *w = malloc(l + 1);
            if (!nv || !w) {
                free(w);
                if (nv) {
                    fd->choices = nv;
                }
                p->nomem = p->stop = true;
                return false;
            }
            memcpy(w, q, l);
            w[l] = 0;
            fd->choices = nv;
            fd->choices[fd->n_choices++] = w;
            q = bar ? bar + 1 : q + l;
        }
        if (fd->n_choices == 0) {
            menu_err(p, p->toks[1].col, "field '%s' of '%s' has no choices in the operation "
                     "table", of->name, op->name);
            return false;
        }
    }
    double v;
    char canon[64];
    if (of->def && of->kind == MENU_FIELD_NUMBER && menu_parse_num(of->def, &v)) {
        menu_fmt_num(canon, sizeof canon, v);   /* why: "2.50" and "2.5" compare equal */
        fd->def = menu_dup(p, canon);
    } else {
        fd->def = menu_dup(p, of->def);
    }
    fd->help = menu_dup(p, of->help ? of->help : "");
    return !p->nomem;
}

/* `  field NAME "LABEL"`: which of the form's op's fields the dialog shows. */
static void
menu_st_field(Parser *p, int level)
{
    if (p->open_form < 0 || level != 1) {
        if (p->open_form < 0) {
            menu_err(p, level * 2 + 1, "'field' outside a form; put it two spaces under a "
                     "'form' line");
        } else {
            menu_err(p, level * 2 + 1, "form fields are indented exactly two spaces");
        }
        return;
    }
    MenuForm *form = &p->m->forms[p->open_form];
    p->field_lines[p->open_form]++;
    const char *name = menu_need(p, 1, TOK_WORD, "a field name");
    const char *label = name ? menu_need(p, 2, TOK_STR, "a quoted label") : NULL;
    if (!name || !label || form->op < 0) {
        return;
    }
    const MenuOp *op = &p->ops[form->op];
    int fi = menu_op_field(op, name);
    if (fi < 0) {
        char sug[80];
        menu_err(p, p->toks[1].col, "operation '%s' has no field '%.40s'%s", op->name, name,
                 menu_suggest(sug, sizeof sug, name, menu_name_field, op->fields,
                              op->n_fields));
        return;
    }
    const MenuOpField *of = &op->fields[fi];
    bool ok = true;
    for (int i = 3; i < p->n_toks; i++) {
        const Tok *t = &p->toks[i];
        static const char *const table_attrs[] = {
            "min", "max", "step", "default", "values", "help",
        };
        bool known = false;
        for (size_t k = 0; k < sizeof table_attrs / sizeof table_attrs[0]; k++) {
            known = known || (t->kind == TOK_ASSIGN && strcmp(t->text, table_attrs[k]) == 0);
        }
        if (known) {
            menu_err(p, t->col, "'%s=' cannot be set here: ranges and defaults come from the "
                     "operation table (see `anamica %s --help`)", t->text, op->name);
        } else {
            menu_err(p, t->col, "unexpected %s '%.40s' after the field's label (a field "
                     "line is: field NAME \"LABEL\")", menu_kind_str(t->kind), t->text);
        }
        ok = false;
    }
    for (int i = 0; i < form->n_fields; i++) {
        if (strcmp(form->fields[i].name, name) == 0) {
            menu_err(p, p->toks[1].col, "field '%s' is already in this form on line %d", name,
                     form->fields[i].line);
            return;
        }
    }
    if (!*label) {
        menu_err(p, p->toks[2].col, "empty label");
        ok = false;
    }
    MenuField fd;
    memset(&fd, 0, sizeof fd);
    fd.line = p->line;
    fd.name = menu_dup(p, name);
    fd.label = menu_dup(p, label);
    ok = menu_field_from_table(p, &fd, of, op) && ok;
    if (!ok || p->nomem) {
        menu_field_free(&fd);
        return;
    }
    if (!menu_grow(p, (void **)&form->fields, &p->cap_fields[p->open_form], form->n_fields,
                   sizeof *form->fields)) {
        menu_field_free(&fd);
        return;
    }
    form->fields[form->n_fields++] = fd;
}

static void
menu_st_header(Parser *p, int level)
{
    if (p->seen_statement || level != 0) {
        menu_err(p, level * 2 + 1, "'anamica-menu' must be the first line of the script");
        return;
    }
    const char *v = menu_need(p, 1, TOK_WORD, "a version number after 'anamica-menu'");
    if (!v) {
        return;
    }
    double ver;
    if (!menu_parse_num(v, &ver) || ver != floor(ver) || ver < 1 || ver > 1e6) {
        menu_err(p, p->toks[1].col, "version '%.40s' is not a whole number >= 1", v);
        return;
    }
    if (ver > MENU_VERSION) {
        menu_err(p, p->toks[1].col, "version %.0f is newer than this anamica reads (%d)", ver,
                 MENU_VERSION);
        p->stop = true;   /* why: a newer format may mean anything; more errors are noise */
        return;
    }
    if (p->n_toks > 2) {
        menu_err(p, p->toks[2].col, "unexpected '%.40s' after the version", p->toks[2].text);
    }
}

/* A line that could not be read: its children are not reported again as
 * "no menu is open", nor its menu as empty (why: one mistake, one error). */
static void
menu_line_failed(Parser *p, int level)
{
    if (level < 0) {
        for (level = MENU_MAX_DEPTH + 1; level > 0 && p->open[level - 1] < 0; level--) {
        }
    }
    if (level > MENU_MAX_DEPTH + 1) {
        level = MENU_MAX_DEPTH + 1;
    }
    if (level > 0 && p->open[level - 1] >= 0) {
        int *c = &p->sub_col[p->open[level - 1]];
        *c = -abs(*c);
    }
    menu_close_levels(p, level);
    p->open[level] = MENU_BROKEN;
}

static void menu_parse_text(Parser *p, const char *text, size_t len);

/* Where `include name` in the file being read points: next to that file. */
static bool
menu_include_path(const Parser *p, const char *name, char *buf, size_t len)
{
    const char *cur = p->files[p->file];
    const char *slash = cur ? strrchr(cur, '/') : NULL;
    int k;
    if (name[0] == '/' || !slash) {
        k = snprintf(buf, len, "%s", name);
    } else {
        k = snprintf(buf, len, "%.*s/%s", (int)(slash - cur), cur, name);
    }
    return k >= 0 && (size_t)k < len;
}

/* `include NAME`: the statements of another script, read here. */
static void
menu_st_include(Parser *p, int level)
{
    menu_close_top(p);
    if (level != 0) {
        menu_err(p, 1, "'include' lines are not indented");
        return;
    }
    if (p->n_toks < 2 || p->toks[1].kind == TOK_ASSIGN) {
        menu_need(p, 1, TOK_WORD, "a script's file name after 'include'");
        return;
    }
    if (p->n_toks > 2) {
        menu_err(p, p->toks[2].col, "unexpected '%.40s' after the file name", p->toks[2].text);
        return;
    }
    int col = p->toks[1].col;
    char name[MENU_MAX_LINE + 1], path[4096];
    snprintf(name, sizeof name, "%s", p->toks[1].text);
    if (!p->can_include) {
        menu_err(p, col, "'include' needs the script's own file name (none was given)");
        return;
    }
    if (!*name || !menu_include_path(p, name, path, sizeof path)) {
        menu_err(p, col, "file name '%.60s' is empty or too long", name);
        return;
    }
    if (p->depth >= MENU_MAX_INCLUDE) {
        menu_err(p, col, "includes nest at most %d deep; '%.60s' would be level %d",
                 MENU_MAX_INCLUDE, name, p->depth + 1);
        return;
    }
    if (p->n_files >= MENU_MAX_FILES) {
        menu_err(p, col, "more than %d scripts in all; '%.60s' is not read", MENU_MAX_FILES,
                 name);
        return;
    }
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) {
        menu_err(p, col, "cannot include '%.200s': no such file", path);
        return;
    }
    for (int d = 0; d <= p->depth; d++) {
        if (p->has_id[d] && p->dev[d] == st.st_dev && p->ino[d] == st.st_ino) {
            menu_err(p, col, "'%.200s' includes itself (it is %s)", name,
                     d == p->depth ? "this script" : "being read already");
            return;
        }
    }
    if (st.st_size > MENU_MAX_BYTES) {
        menu_err(p, col, "'%.200s' is %lld bytes; the limit is %d", path,
                 (long long)st.st_size, MENU_MAX_BYTES);
        return;
    }
    char *buf;
    size_t len;
    Err e;
    if (rfile_slurp(path, MENU_MAX_BYTES, &buf, &len, &e)) {
        menu_err(p, col, "cannot include '%.200s': %.200s", path, e.msg);
        return;
    }
    char *dup = menu_dup(p, path);
    if (!dup) {
        alloc_free(buf);
        return;
    }
    int saved_file = p->file, saved_line = p->line;
    p->files[p->n_files] = dup;
    p->file = p->n_files++;
    p->depth++;
    p->dev[p->depth] = st.st_dev;
    p->ino[p->depth] = st.st_ino;
    p->has_id[p->depth] = true;
    p->seen_statement = false;
    menu_parse_text(p, buf, len);
    alloc_free(buf);
    p->depth--;
    p->file = saved_file;
    p->line = saved_line;
    menu_close_top(p);
}

static void
menu_line(Parser *p, const char *s, size_t n)
{
    size_t ind = 0;
    while (ind < n && (s[ind] == ' ' || s[ind] == '\t')) {
        if (s[ind] == '\t') {
            menu_err(p, (int)ind + 1, "tab in indentation; indent with two spaces per level");
            menu_line_failed(p, -1);
            return;
        }
        ind++;
    }
    if (ind == n || s[ind] == '#') {
        return;   /* blank or comment */
    }
    if (!menu_tokenize(p, s, n, ind)) {
        menu_line_failed(p, (int)(ind / 2));
        return;
    }
    if (ind % 2) {
        menu_err(p, (int)ind + 1, "indented by %zu spaces; indent by two spaces per level",
                 ind);
        menu_line_failed(p, (int)(ind / 2));
        return;
    }
    int level = (int)(ind / 2);
    const Tok *t = &p->toks[0];
    if (t->kind != TOK_WORD) {
        menu_err(p, t->col, "a statement (menu, item, sep, form, bind, ...) expected, found %s",
                 menu_kind_str(t->kind));
        p->seen_statement = true;
        return;
    }
    const char *w = t->text;
    if (!p->seen_statement && strcmp(w, "anamica-menu") != 0) {
        menu_err(p, t->col, "the script must start with 'anamica-menu %d'", MENU_VERSION);
    }
    if (strcmp(w, "anamica-menu") == 0) {
        menu_st_header(p, level);
    } else if (strcmp(w, "menu") == 0) {
        menu_st_menu(p, level);
    } else if (strcmp(w, "item") == 0) {
        menu_st_item(p, level);
    } else if (strcmp(w, "sep") == 0) {
        menu_st_sep(p, level);
    } else if (strcmp(w, "bind") == 0) {
        menu_close_top(p);
        menu_st_bind(p, level);
    } else if (strcmp(w, "form") == 0) {
        menu_st_form(p, level);
    } else if (strcmp(w, "field") == 0) {
        menu_st_field(p, level);
    } else if (strcmp(w, "include") == 0) {
        menu_st_include(p, level);
    } else {
        int k = -1;
        for (int i = 0; i < MENU_FIELD_KIND_COUNT; i++) {
            if (strcmp(w, menu_kind_names[i]) == 0) {
                k = i;
            }
        }
        if (k >= 0) {
            /* why a message of its own: the form of scripts before the table */
            if (p->open_form >= 0) {
                p->field_lines[p->open_form]++;   /* one mistake, one error */
            }
            menu_err(p, t->col, "'%s' field lines are gone: write 'field NAME \"LABEL\"' "
                     "(the kind, range and default come from the operation table)", w);
        } else {
            char sug[80];
            int n_st = (int)(sizeof menu_statements / sizeof menu_statements[0]);
            menu_err(p, t->col, "unknown statement '%.40s'%s", w,
                     menu_suggest(sug, sizeof sug, w, menu_name_str, menu_statements, n_st));
        }
    }
    p->seen_statement = true;
}

/* ---- whole-file checks ---- */

static void
menu_link(Menu *m)
{
    int last_top = -1;
    int *last = malloc((size_t)(m->n_entries ? m->n_entries : 1) * sizeof *last);
    if (!last) {
        return;
    }
    for (int i = 0; i < m->n_entries; i++) {
        last[i] = -1;
        MenuEntry *en = &m->entries[i];
        int *prev = en->parent < 0 ? &last_top : &last[en->parent];
        if (*prev >= 0) {
            m->entries[*prev].next = i;
        } else if (en->parent >= 0) {
            m->entries[en->parent].first_child = i;
        }
        *prev = i;
    }
    free(last);
}

static void
menu_finish(Parser *p)
{
    Menu *m = p->m;
    menu_link(m);
    for (int i = 0; i < p->n_refs && !p->stop; i++) {
        FormRef *r = &p->refs[i];
        int fi = -1;
        for (int k = 0; k < m->n_forms; k++) {
            if (strcmp(m->forms[k].name, r->name) == 0) {
                fi = k;
            }
        }
        int op = r->bind ? m->binds[r->idx].op : m->entries[r->idx].op;
        const MenuArg *args = r->bind ? m->binds[r->idx].args : m->entries[r->idx].args;
        int n_args = r->bind ? m->binds[r->idx].n_args : m->entries[r->idx].n_args;
        if (fi < 0) {
            menu_err_at(p, r->file, r->line, r->col, "no form named '%.40s'", r->name);
            continue;
        }
        const MenuForm *f = &m->forms[fi];
        if (op >= 0 && f->op >= 0 && f->op != op) {
            menu_err_at(p, r->file, r->line, r->col, "form '%s' is for '%s', not '%s'",
                        f->name, p->ops[f->op].name, p->ops[op].name);
            continue;
        }
        p->file = r->file;   /* why: menu_where names the other file, if any */
        for (int a = 0; a < n_args; a++) {
            for (int k = 0; k < f->n_fields; k++) {
                if (strcmp(args[a].name, f->fields[k].name) == 0) {
                    char wh[256];
                    menu_err_at(p, r->file, r->line, r->col, "field '%s' is both preset here "
                                "and in form '%s' (%s)", args[a].name, f->name,
                                menu_where(p, LOC(p->form_file[fi], f->fields[k].line), wh,
                                           sizeof wh));
                }
            }
        }
        if (r->bind) {
            m->binds[r->idx].form = fi;
        } else {
            m->entries[r->idx].form = fi;
        }
    }
    p->file = 0;
    bool any_bar = false;
    for (int i = 0; i < m->n_entries && !p->stop; i++) {
        const MenuEntry *en = &m->entries[i];
        any_bar = any_bar || en->parent < 0;
        if (en->kind == MENU_SUB && en->first_child < 0 && p->sub_col[i] > 0) {
            menu_err_at(p, p->entry_file[i], en->line, p->sub_col[i], "menu '%s' is empty",
                        en->label);
        }
    }
    for (int i = 0; i < m->n_forms && !p->stop; i++) {
        if (p->field_lines[i] == 0 && m->forms[i].op >= 0) {
            menu_err_at(p, p->form_file[i], m->forms[i].line, 1, "form '%s' has no fields",
                        m->forms[i].name);
        }
    }
    /* why forms count: a script of forms only is there to be included */
    if (!any_bar && m->n_forms == 0 && !p->stop && p->n_err == 0) {
        menu_err_at(p, 0, p->line > 0 ? p->line : 1, 0, "the script defines no menu");
    }
}

static bool
menu_diag_after(const MenuDiag *a, const MenuDiag *b)
{
    if (a->file != b->file) {
        return a->file > b->file;
    }
    return a->line > b->line || (a->line == b->line && a->col > b->col);
}

/* Errors in order of file, then line (the whole-file checks come last
 * otherwise); stable, and the "too many errors" note stays at the end.  Also
 * the first error named in e is the first in the file. */
static void
menu_sort_errors(Parser *p, MenuErrors *errs)
{
    if (!errs || errs->n < 2) {
        return;
    }
    int n = errs->truncated ? errs->n - 1 : errs->n;
    for (int i = 1; i < n; i++) {
        MenuDiag d = errs->v[i];
        int k = i - 1;
        while (k >= 0 && menu_diag_after(&errs->v[k], &d)) {
            errs->v[k + 1] = errs->v[k];
            k--;
        }
        errs->v[k + 1] = d;
    }
    snprintf(p->first, sizeof p->first, "%s", errs->v[0].text);
}

void
menu_free(Menu *m)
{
    if (!m) {
        return;
    }
    for (int i = 0; i < m->n_entries; i++) {
        free(m->entries[i].label);
        menu_args_free(m->entries[i].args, m->entries[i].n_args);
    }
    free(m->entries);
    for (int i = 0; i < m->n_forms; i++) {
        free(m->forms[i].name);
        free(m->forms[i].title);
        for (int k = 0; k < m->forms[i].n_fields; k++) {
            menu_field_free(&m->forms[i].fields[k]);
        }
        free(m->forms[i].fields);
    }
    free(m->forms);
    for (int i = 0; i < m->n_binds; i++) {
        menu_args_free(m->binds[i].args, m->binds[i].n_args);
    }
    free(m->binds);
    free(m);
}

/* The lines of one script (the one parsed, or an included one). */
static void
menu_parse_text(Parser *p, const char *text, size_t len)
{
    p->line = 0;
    if (len > MENU_MAX_BYTES) {
        menu_err(p, 0, "script is %zu bytes; the limit is %d", len, MENU_MAX_BYTES);
        return;
    }
    if (len == 0) {
        p->line = 1;
        menu_err(p, 1, "empty script; it must start with 'anamica-menu %d'", MENU_VERSION);
        return;
    }
    size_t pos = 0;
    while (pos < len && !p->stop) {
        const char *nl = memchr(text + pos, '\n', len - pos);
        size_t n = nl ? (size_t)(nl - (text + pos)) : len - pos;
        p->line++;
        size_t body = n;
        if (body > 0 && text[pos + body - 1] == '\r') {
            body--;   /* CRLF files read like LF ones */
        }
        if (body > MENU_MAX_LINE) {
            menu_err(p, MENU_MAX_LINE + 1, "line is %zu bytes long; the limit is %d", body,
                     MENU_MAX_LINE);
        } else {
            menu_line(p, text + pos, body);
        }
        pos += n + (nl ? 1 : 0);
    }
}

int
menu_parse(Menu **out, const char *text, size_t len, const char *path, const MenuOp *ops,
           int n_ops, MenuErrors *errs, Err *e)
{
    *out = NULL;
    Parser *p = calloc(1, sizeof *p);
    Menu *m = calloc(1, sizeof *m);
    int *bound = calloc((size_t)MENU_CTX_COUNT * MENU_KEY_SLOTS, sizeof *bound);
    if (!p || !m || !bound) {
        free(p);
        free(m);
        free(bound);
        return err_set(e, ERR_NOMEM, "%s: out of memory while reading the menu script", path);
    }
    p->files[0] = strdup(path ? path : "(menu)");
    p->n_files = 1;
    p->can_include = path != NULL;
    struct stat st;
    if (path && stat(path, &st) == 0) {
        p->dev[0] = st.st_dev;   /* why: a script that includes itself is a cycle */
        p->ino[0] = st.st_ino;
        p->has_id[0] = true;
    }
    p->nomem = p->stop = !p->files[0];
    p->ops = ops;
    p->n_ops = n_ops;
    p->errs = errs;
    p->m = m;
    p->bound = bound;
    p->open_form = -1;
    menu_close_levels(p, 0);
    m->ops = ops;
    m->n_ops = n_ops;
    if (!p->stop) {
        menu_parse_text(p, text, len);
        bool whole = len > 0 && len <= MENU_MAX_BYTES;
        if (whole && !p->stop) {
            menu_finish(p);
        }
    }
    menu_sort_errors(p, errs);
    int rc = ERR_OK;
    if (p->nomem) {
        rc = err_set(e, ERR_NOMEM, "%s: out of memory while reading the menu script",
                     path ? path : "(menu)");
    } else if (p->n_err) {
        rc = err_set(e, ERR_FORMAT, "%s (%d error%s in all)", p->first, p->n_err,
                     p->n_err == 1 ? "" : "s");
    }
    for (int i = 0; i < p->n_refs; i++) {
        free(p->refs[i].name);
    }
    free(p->refs);
    free(p->cap_fields);
    free(p->field_lines);
    free(p->form_file);
    free(p->sub_col);
    free(p->entry_file);
    free(p->bound);
    for (int i = 0; i < p->n_files; i++) {
        free(p->files[i]);
    }
    free(p);
    if (rc) {
        menu_free(m);
        return rc;
    }
    *out = m;
    return ERR_OK;
}

int
menu_load(Menu **out, const char *path, const MenuOp *ops, int n_ops, MenuErrors *errs,
          Err *e)
{
    *out = NULL;
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) {
        return err_set(e, ERR_IO, "%s: cannot read the menu script (no such file)", path);
    }
    if (st.st_size > MENU_MAX_BYTES) {
        /* why not slurp it: a huge file is refused before it is read */
        return menu_parse(out, "", (size_t)st.st_size, path, ops, n_ops, errs, e);
    }
    char *buf;
    size_t len;
    int rc = rfile_slurp(path, MENU_MAX_BYTES, &buf, &len, e);
    if (rc) {
        return rc;
    }
    rc = menu_parse(out, buf, len, path, ops, n_ops, errs, e);
    alloc_free(buf);
    return rc;
}

/* ---- the dumper ---- */

typedef struct Buf {
    char *s;
    size_t n, cap;
    bool fail;
} Buf;

static void buf_printf(Buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void
buf_printf(Buf *b, const char *fmt, ...)
{
    if (b->fail) {
        return;
    }
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->fail = true;
            return;
        }
        if ((size_t)k < b->cap - b->n) {
            b->n += (size_t)k;
            return;
        }
        size_t nc = b->cap * 2 + (size_t)k + 64;
        char *ns = realloc(b->s, nc);
        if (!ns) {
            b->fail = true;
            return;
        }
        b->s = ns;
        b->cap = nc;
    }
}

static void
buf_quoted(Buf *b, const char *s)
{
    buf_printf(b, "\"");
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') {
            buf_printf(b, "\\%c", *s);
        } else {
            buf_printf(b, "%c", *s);
        }
    }
    buf_printf(b, "\"");
}

/* A value bare when it reads back as one word, else quoted. */
static void
buf_value(Buf *b, const char *s)
{
    bool bare = *s != 0;
    for (const char *q = s; *q && bare; q++) {
        bare = *q != ' ' && *q != '\t' && *q != '"' && *q != '#' && *q != '\\';
    }
    if (bare) {
        buf_printf(b, "%s", s);
    } else {
        buf_quoted(b, s);
    }
}

static void
buf_key(Buf *b, KeyCode k)
{
    char kn[KEY_NAME_MAX];
    buf_printf(b, "%s", key_to_name(k, kn, sizeof kn));
}

static void
buf_args(Buf *b, const MenuArg *args, int n)
{
    for (int i = 0; i < n; i++) {
        buf_printf(b, " %s=", args[i].name);
        buf_value(b, args[i].value);
    }
}

char *
menu_dump(const Menu *m, size_t *len, Err *e)
{
    Buf b = { malloc(4096), 0, 4096, false };
    if (!b.s) {
        err_set(e, ERR_NOMEM, "menu dump: out of memory");
        return NULL;
    }
    b.s[0] = 0;
    buf_printf(&b, "anamica-menu %d\n", MENU_VERSION);
    for (int i = 0; i < m->n_forms; i++) {
        const MenuForm *f = &m->forms[i];
        buf_printf(&b, "\nform %s %s ", f->name, m->ops[f->op].name);
        buf_quoted(&b, f->title);
        buf_printf(&b, "\n");
        for (int k = 0; k < f->n_fields; k++) {
            /* why name and label only: the rest is the table's, not the script's */
            buf_printf(&b, "  field %s ", f->fields[k].name);
            buf_quoted(&b, f->fields[k].label);
            buf_printf(&b, "\n");
        }
    }
    for (int i = 0; i < m->n_entries; i++) {
        const MenuEntry *en = &m->entries[i];
        if (en->parent < 0) {
            buf_printf(&b, "\n");
        }
        buf_printf(&b, "%*s", (en->depth - 1) * 2, "");
        if (en->kind == MENU_SEP) {
            buf_printf(&b, "sep\n");
            continue;
        }
        buf_printf(&b, "%s ", en->kind == MENU_SUB ? "menu" : "item");
        buf_key(&b, en->key);
        buf_printf(&b, " ");
        buf_quoted(&b, en->label);
        if (en->kind == MENU_ITEM) {
            buf_printf(&b, " %s", m->ops[en->op].name);
            buf_args(&b, en->args, en->n_args);
            if (en->accel != KEYC_NONE) {
                buf_printf(&b, " key ");
                buf_key(&b, en->accel);
            }
            if (en->form >= 0) {
                buf_printf(&b, " form %s", m->forms[en->form].name);
            }
        }
        buf_printf(&b, "\n");
    }
    for (int i = 0; i < m->n_binds; i++) {
        const MenuBind *bd = &m->binds[i];
        if (i == 0 || m->binds[i - 1].ctx != bd->ctx) {
            buf_printf(&b, "\n");
        }
        buf_printf(&b, "bind %s ", menu_ctx_names[bd->ctx]);
        buf_key(&b, bd->key);
        buf_printf(&b, " %s", m->ops[bd->op].name);
        buf_args(&b, bd->args, bd->n_args);
        if (bd->form >= 0) {
            buf_printf(&b, " form %s", m->forms[bd->form].name);
        }
        buf_printf(&b, "\n");
    }
    if (b.fail) {
        free(b.s);
        err_set(e, ERR_NOMEM, "menu dump: out of memory");
        return NULL;
    }
    if (len) {
        *len = b.n;
    }
    return b.s;
}

/* ---- equality ---- */

static bool
menu_streq(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

static bool
menu_args_equal(const MenuArg *a, int na, const MenuArg *b, int nb)
{
    if (na != nb) {
        return false;
    }
    for (int i = 0; i < na; i++) {
        if (!menu_streq(a[i].name, b[i].name) || !menu_streq(a[i].value, b[i].value)) {
            return false;
        }
    }
    return true;
}

static bool
menu_field_equal(const MenuField *a, const MenuField *b)
{
    if (a->kind != b->kind || !menu_streq(a->name, b->name) || !menu_streq(a->label, b->label) ||
        !menu_streq(a->help, b->help) || !menu_streq(a->def, b->def) || a->min != b->min ||
        a->max != b->max || a->step != b->step || a->n_choices != b->n_choices) {
        return false;
    }
    for (int i = 0; i < a->n_choices; i++) {
        if (!menu_streq(a->choices[i], b->choices[i])) {
            return false;
        }
    }
    return true;
}

bool
menu_equal(const Menu *a, const Menu *b)
{
    if (a->n_entries != b->n_entries || a->n_forms != b->n_forms || a->n_binds != b->n_binds) {
        return false;
    }
    for (int i = 0; i < a->n_entries; i++) {
        const MenuEntry *x = &a->entries[i], *y = &b->entries[i];
        if (x->kind != y->kind || x->depth != y->depth || x->parent != y->parent ||
            x->first_child != y->first_child || x->next != y->next || x->key != y->key ||
            !menu_streq(x->label, y->label) || x->op != y->op || x->accel != y->accel ||
            x->form != y->form || !menu_args_equal(x->args, x->n_args, y->args, y->n_args)) {
            return false;
        }
    }
    for (int i = 0; i < a->n_forms; i++) {
        const MenuForm *x = &a->forms[i], *y = &b->forms[i];
        if (!menu_streq(x->name, y->name) || x->op != y->op || !menu_streq(x->title, y->title) ||
            x->n_fields != y->n_fields) {
            return false;
        }
        for (int k = 0; k < x->n_fields; k++) {
            if (!menu_field_equal(&x->fields[k], &y->fields[k])) {
                return false;
            }
        }
    }
    for (int i = 0; i < a->n_binds; i++) {
        const MenuBind *x = &a->binds[i], *y = &b->binds[i];
        if (x->ctx != y->ctx || x->key != y->key || x->op != y->op || x->form != y->form ||
            !menu_args_equal(x->args, x->n_args, y->args, y->n_args)) {
            return false;
        }
    }
    return true;
}

/* ---- finding the script ---- */

int
menu_find(char *buf, size_t len, const char *name, const char *shipped_dir, Err *e)
{
    char cand[2][1024];
    int n = 0;
    const char *xdg = getenv("XDG_CONFIG_HOME");
    const char *home = getenv("HOME");
    /* why absolute only: the XDG spec says relative values are to be ignored */
    if (xdg && xdg[0] == '/') {
        snprintf(cand[n++], sizeof cand[0], "%s/anamica/%s", xdg, name);
    } else if (home && home[0]) {
        snprintf(cand[n++], sizeof cand[0], "%s/.config/anamica/%s", home, name);
    }
    snprintf(cand[n++], sizeof cand[0], "%s/%s", shipped_dir ? shipped_dir : "keymaps", name);
    for (int i = 0; i < n; i++) {
        if (rfile_is_file(cand[i]) && access(cand[i], R_OK) == 0) {
            if (strlen(cand[i]) >= len) {
                return err_set(e, ERR_RANGE, "%s: path too long", cand[i]);
            }
            memcpy(buf, cand[i], strlen(cand[i]) + 1);
            return ERR_OK;
        }
    }
    return err_set(e, ERR_IO, "no menu script %s: looked for %s%s%s", name, cand[0],
                   n > 1 ? " and " : "", n > 1 ? cand[1] : "");
}
