/* out_sixel.h - a Pix as a sixel image for terminals (through libsixel).
 *
 * Layer: out.  The encoder is fed our own pixel buffer (libsixel never
 * opens a file).  A grey Pix uses libsixel's built-in 8-bit grey palette,
 * which keeps the ~101 grey levels sixel can carry (its colours are in
 * percent); an RGB Pix gets a palette of n_colors built from the image.
 * Output is 7-bit: ESC P ... ESC \, no 8-bit C1 controls, which xterm in a
 * UTF-8 locale would print as text.
 */
#ifndef ANAMICA_OUT_SIXEL_H
#define ANAMICA_OUT_SIXEL_H

#include <stddef.h>
#include <stdio.h>

#include "../core/err.h"
#include "../core/pix.h"

/* n_colors: colour registers for an RGB Pix (<= 0 means 256; clamped to
 * 2..256); ignored for a grey Pix.  Writes to fp (not closed, not flushed). */
int out_sixel_write(FILE *fp, const Pix *p, int n_colors, Err *e);

/* As out_sixel_write, to a file written atomically ("-" = standard output). */
int out_sixel_write_path(const char *path, const Pix *p, int n_colors, Err *e);

/* Decodes a sixel stream (libsixel's decoder) and gives its size. */
int out_sixel_decode_size(const unsigned char *buf, size_t n, int *w, int *h, Err *e);

#endif
