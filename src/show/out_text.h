/* out_text.h - character-cell images, for terminals without sixel.
 *
 * Layer: out.  With colour, each cell shows two pixels stacked (the upper
 * half block U+2580 with foreground = top pixel, background = bottom), in
 * xterm's 256-colour palette (24 greys + black and white, or the 6x6x6 cube
 * for RGB).  Without colour, one ASCII character per cell from a density
 * ramp, with cells twice as tall as wide.  The Pix is averaged down to fit
 * max_cols x max_rows cells, keeping its aspect.
 */
#ifndef ANAMICA_OUT_TEXT_H
#define ANAMICA_OUT_TEXT_H

#include <stdbool.h>
#include <stdio.h>

#include "../core/err.h"
#include "../core/pix.h"

int out_text_write(FILE *fp, const Pix *p, int max_cols, int max_rows, bool color, Err *e);

#endif
