/* cli.h - the batch command line: shared option parsing and output.
 *
 * Layer: cli (a thin client over io, alg and out).  Each subcommand lives in
 * cmd_NAME.c and returns its exit status: 0 success, 1 error (one line on
 * stderr naming the file and what is wrong), 2 usage error.
 */
#ifndef ANAMICA_CLI_H
#define ANAMICA_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/vol.h"
#include "../io/vio.h"

enum { CLI_OK = 0, CLI_ERROR = 1, CLI_USAGE = 2 };

/* Defines a subcommand: `CLI_COMMAND(info, "one-line summary") { ... }` in
 * src/cli/cmd_info.c.  The Makefile collects these lines into the command
 * table (build/.../cli_cmds.inc), so adding a command edits no shared file.
 * The summary must be a plain string literal on the same line. */
#define CLI_COMMAND(name, summary)                                              \
    int cmd_##name(int argc, char **argv);                                      \
    int cmd_##name(int argc, char **argv)

typedef struct CliCmd {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} CliCmd;

extern const CliCmd cli_cmds[];
extern const int cli_n_cmds;

/* The full command line, for PNG tEXt chunks. */
extern const char *cli_cmdline;

/* Prints "anamica: MSG" and returns CLI_ERROR (or CLI_USAGE for ERR_USAGE). */
int cli_fail(const Err *e);
/* Prints "anamica CMD: MSG" + "try 'anamica CMD --help'" and returns CLI_USAGE. */
int cli_usage(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* If argv[*i] is `name` (with the value in the next argument or after '='),
 * stores the value, advances *i and returns true. */
bool cli_opt(char **argv, int argc, int *i, const char *name, const char **val);
bool cli_flag(char **argv, int *i, const char *name);
bool cli_is_help(const char *arg);

/* Input options common to every command that reads a scan:
 * --frame N, --raw DIMS --type T --endian E --spacing SX,SY,SZ --skip B,
 * --slice-spacing MM. */
typedef struct CliInput {
    const char *frame, *raw, *type, *endian, *spacing, *skip, *slice_mm;
    const char *paths[1024];
    int n_paths;
} CliInput;

bool cli_input_opt(CliInput *in, char **argv, int argc, int *i);
/* Loads the input(s); on error prints and returns non-zero (an exit status). */
int cli_input_load(const CliInput *in, Vol **out);
extern const char *const cli_input_help;

/* A 2-D input: an image file (PNG, PGM, a one-slice DICOM or volume), or
 * a volume with --axis A --index N picking an orthogonal slice (default:
 * axial, the middle slice), as float values with spacing and position. */
typedef struct CliImgIn {
    CliInput in;
    const char *axis, *index;
    bool neurological;
} CliImgIn;

bool cli_img_opt(CliImgIn *in, char **argv, int argc, int *i);
/* On error prints and returns the exit status. */
int cli_img_load(const CliImgIn *in, Img **out);
extern const char *const cli_img_help;

/* Output options shared by the image commands: -o/--output OUT,
 * --window LO:HI, --repeat N, --json, --no-labels.  cli_out_opt returns 1
 * when argv[*i] was one of them (advancing *i past a value), 0 when not,
 * and CLI_USAGE's negation when -o has no value (the message is printed).
 * A command taking only some of them names those with cli_out_init_only;
 * the others are not recognised, so they stay unknown options to it. */
enum {
    CLI_OUT_FILE = 1u << 0,   /* -o/--output OUT */
    CLI_OUT_WINDOW = 1u << 1, /* --window LO:HI */
    CLI_OUT_REPEAT = 1u << 2, /* --repeat N */
    CLI_OUT_JSON = 1u << 3,   /* --json */
    CLI_OUT_LABELS = 1u << 4, /* --no-labels */
    CLI_OUT_ALL = (1u << 5) - 1,
};

typedef struct CliOut {
    const char *out, *window, *repeat; /* NULL: not given; repeat defaults to "1" */
    bool json, labels;
    unsigned accept; /* CLI_OUT_* bits: the options cli_out_opt recognises */
} CliOut;

/* Every output option accepted. */
void cli_out_init(CliOut *o);
/* Only the options in `accept` (CLI_OUT_* bits). */
void cli_out_init_only(CliOut *o, unsigned accept);
int cli_out_opt(CliOut *o, const char *cmd, char **argv, int argc, int *i);

/* Numbers. */
bool cli_parse_double(const char *s, double *out);
bool cli_parse_long(const char *s, long *out);
bool cli_parse_range(const char *s, double *lo, double *hi);    /* "LO:HI" */

/* Writes an Img: .png (windowed grey/RGB), .six/.sixel or "-" (sixel),
 * a volume name (float values kept).  lo/hi window the display outputs. */
int cli_img_write(const char *path, const Img *im, double lo, double hi, bool labels);

/* JSON string with escapes. */
void cli_json_str(FILE *fp, const char *s);

#endif
