/* cli_op.h - runs an operation of the table from the command line: parse,
 * load the input, run (with --repeat), write the result by its kind. */
#ifndef ANAMICA_CLI_OP_H
#define ANAMICA_CLI_OP_H

#include "../ops/op.h"

/* argv[0] is the command's last word.  Returns the exit status. */
int cli_op_main(const Op *op, int argc, char **argv);
/* Loads a's input into in (owning what it loads: free with cli_op_in_free).
 * Returns an exit status (the message printed). */
int cli_op_load(const OpArgs *a, OpIn *in);
void cli_op_in_free(OpIn *in);
/* Writes res as the command line does (-o, --json). */
int cli_op_emit(const OpArgs *a, const OpResult *res, int repeat, int threads);
/* The writers of the result kinds with files of their own: meshes
 * (cli_mesh.c) and plots (cli_plot.c). */
int cli_emit_mesh(const OpArgs *a, const OpResult *res);
int cli_emit_plot(const OpArgs *a, const OpResult *res);
/* The generic --json / text output of measures (res->m, res->json, res->text). */
int cli_emit_measures(const OpArgs *a, const OpResult *res);
/* Worker threads: --threads, else the cores of this machine. */
int cli_op_threads(const OpArgs *a);

#endif
