/* out_png.h - writing a Pix as PNG, and reading such PNGs back.
 *
 * Layer: out.  8-bit grey (Pix nc 1) or RGB (nc 3) through libpng, with
 * tEXt chunks "Software" = "anamica" and, when given, "Comment" = the
 * command line that made the image, so a figure says how to remake it.
 * Output goes through AFile: atomic, "-" = standard output.  libpng's
 * errors and warnings end up in the Err; nothing is printed.
 */
#ifndef ANAMICA_OUT_PNG_H
#define ANAMICA_OUT_PNG_H

#include <stddef.h>

#include "../core/err.h"
#include "../core/pix.h"

/* cmdline may be NULL (no Comment chunk). */
int out_png_write(const char *path, const Pix *p, const char *cmdline, Err *e);

/* Reads a PNG into a new 8-bit Pix: grey (and grey+alpha) gives nc 1,
 * everything else nc 3.  16-bit samples are cut to 8, alpha is dropped,
 * palettes are expanded. */
int out_png_read_pix(Pix **out, const char *path, Err *e);

/* Copies the text of the first tEXt/zTXt/iTXt chunk named key into buf
 * (NUL-terminated, cut to len - 1 bytes).  ERR_FORMAT when there is none. */
int out_png_text_get(const char *path, const char *key, char *buf, size_t len, Err *e);

#endif
