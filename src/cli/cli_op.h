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
/* res->mesh drawn shaded (res->mesh_rgb its colours, or skin) to path (.png,
 * .six, -), seen from a's --az --el at its --size WxH (800x600). */
int cli_mesh_picture(const char *path, const OpArgs *a, const OpResult *res);
/* A FRAMES result: the frames to -o (numbered PNGs or one .apng), --play,
 * their captions as text or --json (cli_frames.c). */
int cli_emit_frames(const OpArgs *a, const OpResult *res);
/* Before the run: --play needs a terminal (a usage error otherwise). */
int cli_frames_check(const OpArgs *a);
/* An IMAGE result's depth map to --depth OUT (.png .six, or a volume name). */
int cli_emit_depth(const OpArgs *a, const OpResult *res);
/* The generic --json / text output of measures (res->m, res->json, res->text). */
int cli_emit_measures(const OpArgs *a, const OpResult *res);
/* Worker threads: --threads, else the cores of this machine. */
int cli_op_threads(const OpArgs *a);

#endif
