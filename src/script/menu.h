/* menu.h - the menu/keymap script: parse, validate, dump.
 *
 * Layer: script (core only; no curses, no algorithms).  The TUI's whole menu
 * structure lives in a plain text script (keymaps/anamica.menu; the format is
 * in doc/menu.md): the menu bar, pull-down menus nested at most three levels,
 * the operation each item invokes with preset arguments and an optional
 * accelerator, the dialog forms (which of an operation's fields a dialog
 * shows, in which order, with which labels), and the key bindings of each
 * context.  Everything else about a field (kind, range, step, default,
 * choices, help) comes from the operation table handed in as data (MenuOp;
 * the program passes optable_ops from optable.h, tests pass a small table),
 * never from the script, so src/script never links against the algorithms
 * and no range is written twice.  `include FILE` reads another script's
 * statements (keymaps/forms.menu holds the forms both shipped scripts use).
 *
 * Validation collects every error, each as "FILE:LINE:COL: message" with the
 * column of the offending token (1-based), up to MENU_MAX_ERRORS; nothing is
 * skipped silently.  A script with errors gives no Menu.
 *
 *     MenuErrors errs = { 0 };
 *     Menu *m;
 *     if (menu_load(&m, path, optable_ops, optable_n_ops, &errs, &e)) {
 *         for (int i = 0; i < errs.n; i++) { puts(errs.v[i].text); }
 *     }
 *     menu_errors_free(&errs);
 *
 * The dumper writes the canonical form (comments dropped, includes expanded):
 * menu_parse(menu_dump(m)) equals m (menu_equal) and dumping that again gives
 * the same bytes.
 * Thread safety: no shared state; a Menu is read-only after parsing.
 */
#ifndef ANAMICA_MENU_H
#define ANAMICA_MENU_H

#include <stdbool.h>
#include <stddef.h>

#include "../core/err.h"
#include "key.h"

#define MENU_VERSION 1
#define MENU_MAX_ERRORS 100
#define MENU_MAX_BYTES (1 << 20)    /* 1 MiB: a script larger than this is refused */
#define MENU_MAX_LINE 1024          /* bytes per line, without the newline */
#define MENU_MAX_DEPTH 3            /* menu bar = 1, its pull-downs = 2, one more = 3 */
#define MENU_MAX_INCLUDE 4          /* include nesting: a script, and 4 levels under it */
#define MENU_MAX_FILES 32           /* scripts read in all, the first one included */

/* ---- the operation table (data handed in by the caller) ---- */

typedef enum {
    MENU_FIELD_NUMBER,   /* a number in [min, max]; slider */
    MENU_FIELD_CHOICE,   /* one of choices; button box */
    MENU_FIELD_TEXT,     /* free text (an expression, a name) */
    MENU_FIELD_FILE,     /* a file name */
    MENU_FIELD_POINT,    /* a point picked on an image: "x,y" */
    MENU_FIELD_ROI,      /* a rectangle picked on an image: "x0,y0,x1,y1" */
    MENU_FIELD_KIND_COUNT
} MenuFieldKind;

typedef struct MenuOpField {
    const char *name;     /* as the CLI option without "--" */
    MenuFieldKind kind;
    double min, max;      /* NUMBER: the allowed range */
    bool integer;         /* NUMBER: whole numbers only */
    const char *choices;  /* CHOICE: "a|b|c" */
    const char *def;      /* default value as text, or NULL */
    const char *help;     /* one line */
    double step;          /* NUMBER: the form's step; 0: 1 for whole numbers, else a
                           * round number near a tenth of the range */
} MenuOpField;

typedef struct MenuOp {
    const char *name;     /* e.g. "filter": the CLI subcommand where there is one */
    const char *help;     /* one line */
    const MenuOpField *fields;
    int n_fields;
} MenuOp;

/* Index of the operation called name, or -1. */
int menu_op_find(const MenuOp *ops, int n_ops, const char *name);
/* Index of field name in op, or -1. */
int menu_op_field(const MenuOp *op, const char *name);
const char *menu_field_kind_name(MenuFieldKind k);

/* ---- the parsed script ---- */

typedef enum {
    MENU_CTX_GLOBAL,
    MENU_CTX_IMAGE,
    MENU_CTX_SURFACE,
    MENU_CTX_RENDER,
    MENU_CTX_JOBLIST,
    MENU_CTX_COUNT
} MenuContext;

const char *menu_context_name(MenuContext c);

typedef struct MenuArg {      /* a preset argument: field=value */
    char *name;
    char *value;              /* canonical text (numbers reformatted) */
} MenuArg;

typedef struct MenuField {    /* one field of a dialog form */
    MenuFieldKind kind;       /* the rest but name and label: copied from the op table */
    char *name;               /* the op's field */
    char *label;              /* the script's */
    char *help;               /* one line */
    double min, max, step;    /* NUMBER; 0 otherwise */
    char *def;                /* default value text (numbers canonical), or NULL */
    char **choices;           /* CHOICE: the buttons, in the table's order */
    int n_choices;
    int line;
} MenuField;

typedef struct MenuForm {
    char *name;
    int op;                   /* index into the op table */
    char *title;
    MenuField *fields;
    int n_fields;
    int line;
} MenuForm;

typedef enum { MENU_SUB, MENU_ITEM, MENU_SEP } MenuEntryKind;

typedef struct MenuEntry {
    MenuEntryKind kind;
    int depth;                /* 1 = on the menu bar, 2 = in its pull-down, ... */
    int parent;               /* index of the enclosing MENU_SUB, -1 on the bar */
    int first_child;          /* MENU_SUB: first entry inside, -1 if none */
    int next;                 /* next sibling, -1 if last */
    KeyCode key;              /* mnemonic, unique within its menu (NONE for sep) */
    char *label;
    int op;                   /* MENU_ITEM: index into the op table */
    MenuArg *args;
    int n_args;
    KeyCode accel;            /* MENU_ITEM: global accelerator, or KEYC_NONE */
    int form;                 /* MENU_ITEM: index into forms, or -1 */
    int line;
} MenuEntry;

typedef struct MenuBind {
    MenuContext ctx;
    KeyCode key;
    int op;
    MenuArg *args;
    int n_args;
    int form;                 /* index into forms, or -1 */
    int line;
} MenuBind;

typedef struct Menu {
    const MenuOp *ops;        /* borrowed: must outlive the Menu */
    int n_ops;
    MenuEntry *entries;       /* in file order; the bar is entries with parent -1 */
    int n_entries;
    MenuForm *forms;
    int n_forms;
    MenuBind *binds;          /* bind lines in file order (accelerators are on items) */
    int n_binds;
} Menu;

/* ---- errors ---- */

typedef struct MenuDiag {
    int file;                 /* 0: the script parsed; 1, 2, ...: included ones, in order */
    int line, col;            /* 1-based; col 0 = the whole file */
    char text[320];           /* "FILE:LINE:COL: message" */
} MenuDiag;

typedef struct MenuErrors {
    MenuDiag *v;
    int n, cap;
    bool truncated;           /* more than MENU_MAX_ERRORS; the rest were not checked */
} MenuErrors;

void menu_errors_free(MenuErrors *errs);

/* ---- parse, load, dump ---- */

/* Parses len bytes of text (need not be NUL-terminated); path names the
 * script in messages, and `include NAME` reads NAME next to it (an absolute
 * NAME as it is; with path NULL a script may not include).  Includes nest at
 * most MENU_MAX_INCLUDE deep, at most MENU_MAX_FILES scripts in all, and a
 * script that includes itself (directly or not) is an error.  Errors are in
 * order of file, then line and column.  On success *out is a new Menu and
 * errs is untouched.
 * With errors: *out NULL, every error appended to errs (may be NULL), and e
 * says "PATH: N errors" with the first (ERR_FORMAT; ERR_NOMEM when memory
 * ran out).  ops must stay valid while the Menu lives. */
int menu_parse(Menu **out, const char *text, size_t len, const char *path, const MenuOp *ops,
               int n_ops, MenuErrors *errs, Err *e);

/* Reads path (at most MENU_MAX_BYTES; ERR_IO when unreadable, ERR_FORMAT and
 * one error in errs when too big) and parses it. */
int menu_load(Menu **out, const char *path, const MenuOp *ops, int n_ops, MenuErrors *errs,
              Err *e);

void menu_free(Menu *m);

/* The canonical text of m in a new NUL-terminated buffer (free()); *len gets
 * its length.  NULL and ERR_NOMEM when memory runs out. */
char *menu_dump(const Menu *m, size_t *len, Err *e);

/* True when a and b have the same structure and values (lines ignored). */
bool menu_equal(const Menu *a, const Menu *b);

/* Finds the script to load, name e.g. "anamica.menu", into buf:
 *   1. $XDG_CONFIG_HOME/anamica/NAME when XDG_CONFIG_HOME is set and absolute,
 *      else $HOME/.config/anamica/NAME (the user's copy overrides);
 *   2. SHIPPED_DIR/NAME (the shipped keymaps folder, e.g. "keymaps" in the
 *      source tree or PREFIX/share/anamica/keymaps).
 * The first readable regular file wins.  ERR_IO naming the places tried when
 * none is; ERR_RANGE when a path does not fit in buf. */
int menu_find(char *buf, size_t len, const char *name, const char *shipped_dir, Err *e);

#endif
