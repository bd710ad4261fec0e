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
#include "../core/text.h"
#include "../core/vol.h"
#include "../io/vio.h"
#include "../ops/op.h"

enum { CLI_OK = 0, CLI_ERROR = 1, CLI_USAGE = 2 };

/* The handler of a command of the command line itself (OP_CMD in the table,
 * src/ops/op_commands.c): `CLI_COMMAND(view) { ... }` in src/cli/cmd_view.c
 * gets the arguments the table parsed.  The Makefile collects these lines
 * into cli_cmds (build/.../cli_cmds.inc). */
#define CLI_COMMAND(name)                                                       \
    int cmd_##name(const OpArgs *a);                                            \
    int cmd_##name(const OpArgs *a)

typedef struct CliCmd {
    const char *name;
    int (*run)(const OpArgs *a);
} CliCmd;

extern const CliCmd cli_cmds[];
extern const int cli_n_cmds;

/* The full command line, for PNG tEXt chunks. */
extern const char *cli_cmdline;

/* Prints "anamica: MSG" and returns CLI_ERROR (or CLI_USAGE for ERR_USAGE). */
int cli_fail(const Err *e);
/* Prints "anamica CMD: MSG" + "try 'anamica CMD --help'" and returns CLI_USAGE. */
int cli_usage(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

bool cli_is_help(const char *arg);

/* Input options common to every command that reads a scan:
 * --frame N, --raw DIMS --type T --endian E --spacing SX,SY,SZ --skip B,
 * --slice-spacing MM. */
typedef struct CliInput {
    const char *frame, *raw, *type, *endian, *spacing, *skip, *slice_mm;
    const char *paths[1024];
    int n_paths;
} CliInput;

/* Loads the input(s); on error prints and returns non-zero (an exit status). */
int cli_input_load(const CliInput *in, Vol **out);

/* A 2-D input: an image file (PNG, PGM, a one-slice DICOM or volume), or
 * a volume with --axis A --index N picking an orthogonal slice (default:
 * axial, the middle slice), as float values with spacing and position. */
typedef struct CliImgIn {
    CliInput in;
    const char *axis, *index;
    bool neurological;
} CliImgIn;

/* On error prints and returns the exit status. */
int cli_img_load(const CliImgIn *in, Img **out);

/* Numbers. */
bool cli_parse_double(const char *s, double *out);
bool cli_parse_long(const char *s, long *out);

/* Writes an Img: .png (windowed grey/RGB), .six/.sixel or "-" (sixel),
 * a volume name (float values kept).  lo/hi window the display outputs. */
int cli_img_write(const char *path, const Img *im, double lo, double hi, bool labels);

#endif
