/* out_apng.h - animated PNG (APNG) from a run of same-size Pix frames.
 *
 * Layer: out.  Debian's libpng has no APNG support, so the chunks are
 * written here with zlib: signature, IHDR, acTL (num_plays 0 = loop),
 * tEXt "Software" = "anamica" and, when given, "Comment" = the command
 * line, then per frame an fcTL (whole image, dispose 0, blend 0) and the
 * frame's deflated scanlines (each row filtered None/Sub/Up/Paeth, the
 * one with the smallest sum of absolute differences): frame 1 in IDAT,
 * later frames in fdAT.  fcTL and fdAT share one sequence counter from 0.
 * A viewer without APNG support shows frame 1 as a plain PNG.
 *
 * The writer is incremental, so only one frame need be in memory:
 *     OutApng *a;
 *     out_apng_open(&a, path, w, h, nc, n, delay_ms, cmdline, e);
 *     for each frame: out_apng_add(a, pix, e);
 *     out_apng_close(a, e);          // commits; error if frames are missing
 * After an error from out_apng_add call out_apng_abort (or out_apng_close,
 * which then fails too): the writer is freed and nothing is left at path.
 * Output goes through AFile: atomic, "-" = standard output.
 */
#ifndef ANAMICA_OUT_APNG_H
#define ANAMICA_OUT_APNG_H

#include "../core/err.h"
#include "../core/pix.h"

typedef struct OutApng OutApng;

/* w x h pixels, nc 1 (grey) or 3 (RGB), n_frames >= 1 frames shown
 * delay_ms each (0..65535; 0 = as fast as the viewer goes).  cmdline may be
 * NULL (no Comment chunk). */
int out_apng_open(OutApng **out, const char *path, int w, int h, int nc, int n_frames,
                  int delay_ms, const char *cmdline, Err *e);

/* Appends the next frame.  It must be w x h; a grey Pix is accepted by an
 * RGB writer (expanded), an RGB Pix by a grey writer is an error. */
int out_apng_add(OutApng *a, const Pix *p, Err *e);

/* Ends the file and renames it into place; fails (leaving nothing) when
 * fewer frames than n_frames were added or an add failed.  Always frees. */
int out_apng_close(OutApng *a, Err *e);

/* Drops the file being written and frees the writer; NULL is a no-op. */
void out_apng_abort(OutApng *a);

/* The whole animation at once: n same-size frames. */
int out_apng_write(const char *path, const Pix *const *frames, int n, int delay_ms,
                   const char *cmdline, Err *e);

#endif
