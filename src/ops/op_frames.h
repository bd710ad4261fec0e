/* op_frames.h - the command line's extra outputs of render and rehearse:
 * numbered PNG frames, one animated PNG, frames played in place on the
 * terminal (--play), and the mip depth map (--depth OUT).
 *
 * Layer: ops, as a stop-gap: OpResult carries one image and the CLI driver
 * writes only that, so these outputs are written from the run, and only for
 * fields the viewer never sets (OPF_CLI).  They belong in a CLI emitter of a
 * frames result kind (doc: the H4 report of issue 13).
 */
#ifndef ANAMICA_OP_FRAMES_H
#define ANAMICA_OP_FRAMES_H

#include <stdbool.h>
#include <stddef.h>

#include "../core/err.h"
#include "../core/img.h"

typedef struct OpFrames OpFrames;

/* out NULL: nothing written (--json alone); a name ending in .apng: one
 * animated PNG of n frames, delay_ms each; else out_001.png ...  play: the
 * frames are kept, encoded for this terminal, and shown by op_frames_close
 * (ERR_USAGE when standard output is no terminal).  cmdline: the tEXt. */
int op_frames_open(OpFrames **out, const char *out_path, int n, int delay_ms, bool play,
                   const char *cmdline, Err *e);
/* Frame s of n (RGB 0..255); path gets the file it went to ("" for none). */
int op_frames_add(OpFrames *f, const Img *im, int s, double depth_mm, char *path, size_t len,
                  Err *e);
bool op_frames_apng(const OpFrames *f);
/* ok: finish the animation and play the frames; !ok: remove a partial
 * animation.  Frees f. */
int op_frames_close(OpFrames *f, bool ok, Err *e);

/* The depth map (mm, NaN where the ray missed): near bright, to a PNG,
 * sixel or volume name. */
int op_frames_depth(const char *path, const Img *dp, const char *cmdline, Err *e);

#endif
