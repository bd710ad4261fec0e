/* op.h - the operation table: every operation anamica can run, declared once.
 *
 * Layer: ops (over core, io, alg; under cli and ui).  An Op names its typed
 * fields (option spelling, kind, unit, range, default or default rule, help),
 * its input kind, its result kind and one run function.  The command line
 * (cli_op.c), --help, `anamica ops --json`, shell completion, the viewer's
 * dialog forms, its `:` prompt and the journal are all made from it:
 *
 *     argv --op_parse--> OpArgs --run--> OpResult --cli/ui--> file, window
 *       ^                  |
 *       +---op_format------+   (the journal line; parses back to equal args)
 *
 * To add an operation: write src/ops/op_NAME.c with its fields, a run
 * function and one `OP_DECLARE(NAME)` line (the Makefile collects those into
 * the registry), then place it in keymaps/anamica.menu (doc/design.md).
 * Thread safety: the table is read-only; OpArgs belong to one caller.
 */
#ifndef ANAMICA_OP_H
#define ANAMICA_OP_H

#include <stdbool.h>
#include <stdio.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/mesh.h"
#include "../core/progress.h"
#include "../core/vol.h"

#define OP_MAX_FIELDS 48   /* own fields plus the shared groups */
#define OP_MAX_POS 64      /* positional arguments */
#define OP_MAX_POINTS 256  /* points in a POINTS field */
#define OP_MAX_MEASURES 32

typedef enum {
    OPF_NUMBER,   /* a real in [min, max] */
    OPF_INTEGER,  /* a whole number in [min, max] */
    OPF_CHOICE,   /* one of choices "a|b|c" */
    OPF_FLAG,     /* present or not: --json (no value) */
    OPF_POINT,    /* dims numbers "x,y[,z]", each in [min, max] */
    OPF_POINTS,   /* a list of points "x,y;x,y;..." (dims each) */
    OPF_ROI,      /* a region: "rect:x0,y0,x1,y1", "circle:cx,cy,r", "poly:x,y,..." */
    OPF_RANGE,    /* "LO:HI" with LO < HI, both in [min, max] */
    OPF_TEXT,     /* free text: an expression, a size WxH, a box */
    OPF_PATH,     /* a file name (an output, a mesh) */
    OPF_KIND_COUNT
} OpFieldKind;

/* Field flags. */
enum {
    OPF_REQUIRED = 1u << 0, /* the command line must give it (no default) */
    OPF_ODD = 1u << 1,      /* INTEGER: odd values only */
    OPF_CLI = 1u << 2,      /* command line only: not in the viewer's forms */
    OPF_NOFMT = 1u << 3,    /* never written by op_format (--json, --repeat ...) */
    OPF_POSITIVE = 1u << 4, /* NUMBER, POINT: > min rather than >= min */
    OPF_MULTI = 1u << 5,    /* TEXT, POINTS: may be given again; the values accumulate,
                             * joined by ';' (op_format writes them as repeated options).
                             * Any other option given twice is a usage error. */
    OPF_INFILE = 1u << 6,   /* PATH: a file the run reads; the caller loads its bytes into
                             * OpIn (op_in_file), so the run itself opens no file */
};

/* Where the viewer takes a field's value from when no form gives it. */
typedef enum {
    OPP_NONE,       /* the form (or the default) */
    OPP_CROSS_PX,   /* the crosshair on the focused image, pixels "x,y" */
    OPP_CROSS_IJK,  /* the crosshair, voxel indices "i,j,k" */
    OPP_CROSS_RAS,  /* the crosshair, patient mm "x,y,z" */
    OPP_PICKS_PX,   /* the points placed on the focused image, pixels */
    OPP_PICKS_RAS,  /* the points placed, patient mm */
    OPP_PICK_LAST,  /* the last point placed (RAS) */
    OPP_PICK_BEFORE,/* the point placed before it (RAS) */
    OPP_PICK_FIRST3,/* the first of the last three (RAS) */
} OpPick;

typedef struct OpField {
    const char *name;    /* the option without "--" */
    OpFieldKind kind;
    const char *unit;    /* "pixels", "mm", "degrees", or NULL */
    double min, max;     /* NUMBER/INTEGER/POINT/RANGE: inclusive bounds */
    const char *choices; /* CHOICE: "a|b|c" */
    const char *def;     /* default as text, or NULL */
    const char *rule;    /* the default when def is NULL, in words: "from the histogram" */
    const char *help;    /* one line */
    const char *when;    /* "op=gaussian|invgauss": only meaningful then; NULL: always */
    unsigned flags;      /* OPF_REQUIRED, ... */
    double step;         /* the form's step for NUMBER/INTEGER (0: 1 or a tenth of the range) */
    int dims;            /* POINT/POINTS: numbers per point (2 or 3) */
    char short_opt;      /* 'o' for -o, or 0 */
    const char *alias;   /* a second spelling ("neighbors"), or NULL */
    OpPick pick;         /* the viewer's source for it */
} OpField;

typedef enum {
    OPI_NONE,    /* no input (phantom) */
    OPI_IMAGE,   /* one 2-D image: a file, or a volume with --axis --index */
    OPI_VOLUME,  /* one volume */
    OPI_IMAGES,  /* named images NAME=FILE (calc) */
} OpInKind;

typedef enum {
    OPR_IMAGE,    /* an Img */
    OPR_VOLUME,   /* a Vol */
    OPR_MESH,     /* a Mesh (with measures) */
    OPR_PLOT,     /* x, y (and a second y) */
    OPR_MEASURES, /* named numbers with units */
    OPR_TEXT,     /* lines of text */
    OPR_NONE,     /* a viewer action with no result */
    OPR_FRAMES,   /* an animation: frames (with captions), text and plot as TEXT/PLOT */
} OpResKind;

/* Ops flags. */
enum {
    OP_UI = 1u << 0,     /* the viewer only (no command line) */
    OP_NOUI = 1u << 1,   /* the command line only */
    OP_WINDOW = 1u << 2, /* takes --window for its image output */
    OP_REPEAT = 1u << 3, /* takes --repeat N (benchmark harness) */
    OP_THREADS = 1u << 4,/* takes --threads N */
    OP_LABELS = 1u << 5, /* takes --no-labels */
    OP_OUT = 1u << 6,    /* takes -o/--output OUT */
    OP_OUT_REQ = 1u << 7,/* ... and needs it (or --json) */
    OP_SUBCMD = 1u << 8, /* "measure_area" is spelled `measure area` */
    OP_CMD = 1u << 11,   /* a command of the command line itself (view, demo, ...): no run,
                          * no shared fields; its handler is src/cli/cmd_NAME.c */
    OP_POS_OUT = 1u << 10, /* the last of max_pos arguments is -o OUT (convert IN OUT) */
    OP_IN2 = 1u << 9,    /* OPI_IMAGE: a second image in imgs[0]: IN2, or IN1 at --index2 */
};

typedef struct OpMeasure {
    const char *name;    /* JSON key: "distance_mm" */
    double value;
    const char *unit;    /* "mm", "mm2", or NULL */
} OpMeasure;

/* One frame of a FRAMES result. */
typedef struct OpFrame {
    Img *img;            /* RGB 0..255 (owned) */
    char caption[80];    /* "step 2 depth 10.00 mm": its line in the text and on a terminal */
    char *json;          /* its JSON members "\"step\": 2, ..." (owned), or NULL */
} OpFrame;

typedef struct OpResult {
    OpResKind kind;
    Img *img;            /* IMAGE (owned) */
    Img *depth;          /* IMAGE: its depth map too (mm, NaN where no surface; owned) */
    Vol *vol;            /* VOLUME (a reference) */
    Mesh mesh;           /* MESH (owned; mesh_init'ed by op_result_init); IMAGE: the
                          * surface the image lies on in 3-D, when there is one */
    float *mesh_rgb;     /* the mesh's vertex colours 0..255, 3 a vertex (owned), or NULL */
    OpFrame *frames;     /* FRAMES (owned, n_frames) */
    int n_frames;
    int delay_ms;        /* FRAMES: each frame shown so long */
    double *x, *y, *y2;  /* PLOT (owned, n each; y2 may be NULL) */
    int n;
    int plot_style;      /* PLOT_LINES or PLOT_STEPS (show/plot.h) */
    char xlabel[48], ylabel[48];
    OpMeasure m[OP_MAX_MEASURES];
    int n_m;
    char *text;          /* TEXT (owned), or a summary line for the viewer */
    char *json;          /* extra JSON members for --json: "\"k\": [1, 2], ..." (owned) */
    char title[96];      /* what the result window is called */
    double window[2];    /* IMAGE: the display window (lo < hi), from the run */
    double seconds;      /* the run alone (median with --repeat) */
} OpResult;

typedef struct OpVal {
    bool set;            /* given (on the line, in a form) rather than defaulted */
    bool has;            /* has a value (given or a default) */
    char *text;          /* canonical text (owned) */
    double num;          /* NUMBER, INTEGER; FLAG 0/1; CHOICE: the index */
    double *v;           /* POINT, POINTS, RANGE, ROI numbers (owned) */
    int n_v;
} OpVal;

struct Op;

typedef struct OpArgs {
    const struct Op *op;
    const OpField *f[OP_MAX_FIELDS]; /* own fields, then the shared groups */
    OpVal val[OP_MAX_FIELDS];
    int n;
    char *pos[OP_MAX_POS];           /* positional arguments (owned) */
    int n_pos;
} OpArgs;

#define OP_MAX_INFILES 4
#define OP_INFILE_MAX (64u << 20) /* bytes of one OPF_INFILE file (gzip: decompressed) */

/* The bytes of an OPF_INFILE field's file. */
typedef struct OpInFile {
    const char *field;               /* the field's name ("contours") */
    const char *path;                /* its value: the file, for messages */
    char *data;                      /* len bytes and a NUL (the caller's) */
    size_t len;
} OpInFile;

/* What a run function reads: its input, already loaded by the caller. */
typedef struct OpIn {
    const Img *img;                  /* OPI_IMAGE */
    Vol *vol;                        /* OPI_VOLUME (borrowed) */
    const Img *imgs[16];             /* OPI_IMAGES */
    const char *names[16];
    int n_imgs;
    int threads;                     /* worker threads for this call (>= 1) */
    OpInFile files[OP_MAX_INFILES];  /* the OPF_INFILE fields given */
    int n_files;
} OpIn;

typedef int (*OpRunFn)(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e);

typedef struct Op {
    const char *name;      /* the command ("filter"); "measure_area" is `measure area` */
    const char *summary;   /* one line */
    const char *usage;     /* the positional part of the usage line: "IN", or NULL */
    const char *details;   /* a paragraph for --help, or NULL */
    const OpField *fields;
    int n_fields;
    OpInKind in;
    OpResKind res;
    unsigned flags;        /* OP_UI, OP_WINDOW, ... */
    OpRunFn run;           /* NULL for viewer actions */
    int min_pos, max_pos;  /* positional arguments accepted */
} Op;

/* ---- the registry (src/ops/op_table.c, generated from OP_DECLARE lines) ---- */

#define OP_DECLARE(name) const Op opdecl_##name

extern const Op *const op_table[];
extern const int op_table_n;

/* The op called name ("filter", "measure_area"), or NULL. */
const Op *op_find(const char *name);
/* The op of a command line's first words: "measure" "area" gives measure_area;
 * *used gets 1 or 2 (the words taken). */
const Op *op_find_argv(int argc, char **argv, int *used);
/* "measure area" for measure_area, into buf. */
const char *op_cli_name(const Op *op, char *buf, size_t len);
const char *op_kind_name(OpFieldKind k);
const char *op_res_name(OpResKind k);
const char *op_in_name(OpInKind k);

/* ---- arguments ---- */

/* Sets up a with op's fields and the shared groups its input kind and flags
 * call for, every field at its default. */
void op_args_init(OpArgs *a, const Op *op);
void op_args_free(OpArgs *a);
/* Copies src into dst (dst is initialised; ERR_NOMEM). */
int op_args_copy(OpArgs *dst, const OpArgs *src, Err *e);
/* The index of field name (or its alias) in a, or -1. */
int op_args_find(const OpArgs *a, const char *name);
/* Sets a field from text, checked against its kind and range; text NULL or
 * "" clears it back to its default.  ERR_USAGE naming the option and the
 * allowed values. */
int op_args_set(OpArgs *a, const char *name, const char *text, Err *e);
/* Checks a value without storing it (the viewer's form). */
int op_field_check(const OpField *f, const char *text, Err *e);
/* Adds a positional argument. */
int op_args_pos(OpArgs *a, const char *s, Err *e);
/* Checks that every OPF_REQUIRED field is given and the positional count. */
/* (OP_POS_OUT: moves a last positional OUT into --output.) */
int op_args_complete(OpArgs *a, Err *e);

/* Accessors by field name; a name the op lacks is a programming error that
 * the table test catches (they return 0 / NULL / false). */
bool op_has(const OpArgs *a, const char *name);   /* given or defaulted */
bool op_given(const OpArgs *a, const char *name); /* given */
double op_num(const OpArgs *a, const char *name);
long op_int(const OpArgs *a, const char *name);
bool op_flag(const OpArgs *a, const char *name);
int op_choice(const OpArgs *a, const char *name); /* index into choices, -1: none */
const char *op_str(const OpArgs *a, const char *name); /* text or NULL */
/* POINT, POINTS, RANGE, ROI: the numbers and their count. */
const double *op_vec(const OpArgs *a, const char *name, int *n);

/* ---- the command line ---- */

/* Parses argv (argv[0] is the command's last word) into a, strictly: an
 * unknown option, a malformed or out-of-range value is ERR_USAGE naming the
 * option and what is allowed.  *help is set for --help / -h. */
int op_parse(OpArgs *a, const Op *op, int argc, char **argv, bool *help, Err *e);
/* The same without the completeness check (op_args_complete): the viewer's
 * `:` line, whose input and points may come from the focused window. */
int op_parse_opts(OpArgs *a, const Op *op, int argc, char **argv, bool *help, Err *e);
/* The command line of a ("anamica filter IN --op gaussian --sigma 2"), every
 * given field and positional argument, shell-quoted where needed, into a new
 * string (free()).  Defaulted fields are left out: they replay to the same. */
char *op_format(const OpArgs *a, Err *e);
/* Appends s to buf (of len, used *n), quoted for sh when it needs it. */
void op_quote(char *buf, size_t len, size_t *n, const char *s);

/* --help for op. */
void op_help(FILE *fp, const Op *op);
/* Every op with its fields as JSON (`anamica ops --json`). */
void op_json(FILE *fp);
/* Shell completion script: "bash" or "zsh". */
int op_completion(FILE *fp, const char *shell, Err *e);

/* The file of OPF_INFILE field name that the caller read, or NULL. */
const OpInFile *op_in_file(const OpIn *in, const char *name);

/* ---- results ---- */

void op_result_init(OpResult *r);
void op_result_free(OpResult *r);
/* Adds a named measure. */
void op_measure(OpResult *r, const char *name, double value, const char *unit);

#endif
