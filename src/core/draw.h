/* draw.h - a built-in bitmap font and simple drawing on a Pix.
 *
 * Layer: core.  For orientation letters, plot axes and labels burnt into
 * rendered images.  The font covers printable ASCII (32..126) in a 5x7 glyph
 * cell; text advances DRAW_CELL_W pixels per character and DRAW_CELL_H per
 * line (times the scale).  Other bytes draw as '?'.  Every function clips at
 * the raster's edges, so any coordinates (even far outside) are safe.
 * Colours are RGB; on a grey Pix only rgb[0] is used.
 */
#ifndef ANAMICA_DRAW_H
#define ANAMICA_DRAW_H

#include <stdint.h>

#include "pix.h"

#define DRAW_GLYPH_W 5
#define DRAW_GLYPH_H 7
#define DRAW_CELL_W 6   /* glyph + 1 column of spacing */
#define DRAW_CELL_H 9   /* glyph + 2 rows of line spacing */

/* Draws s with its top-left corner at (x, y), each font pixel a
 * scale x scale block (scale is clamped to 1..4096).  No line breaks: '\n' is '?'. */
void draw_text(Pix *p, int x, int y, const char *s, int scale, const uint8_t rgb[3]);

/* As draw_text, with a 1-pixel outline of colour halo around every stroke,
 * so that the text stays readable on any background.  The outline reaches
 * one pixel beyond the box that draw_text_width/height give. */
void draw_text_halo(Pix *p, int x, int y, const char *s, int scale, const uint8_t rgb[3],
                    const uint8_t halo[3]);

/* Width in pixels of s drawn at scale: strlen(s) cells less the trailing
 * spacing column, 0 for "".  Height of one line of ink: 7 * scale. */
int draw_text_width(const char *s, int scale);
int draw_text_height(int scale);

/* 1 when font pixel (col, row) of character c is ink, else 0 (also outside
 * the 5x7 cell).  Bytes outside 32..126 give the pixels of '?'. */
int draw_glyph_pixel(int c, int col, int row);

/* A one-pixel line from (x0, y0) to (x1, y1), both ends included (Bresenham). */
void draw_line(Pix *p, int x0, int y0, int x1, int y1, const uint8_t rgb[3]);

/* Fills the w x h rectangle with top-left (x, y); w or h <= 0 draws nothing. */
void draw_rect_fill(Pix *p, int x, int y, int w, int h, const uint8_t rgb[3]);

/* One-pixel outline of the same rectangle. */
void draw_rect(Pix *p, int x, int y, int w, int h, const uint8_t rgb[3]);

/* Sets one pixel if it lies inside the raster. */
void draw_pixel(Pix *p, int x, int y, const uint8_t rgb[3]);

#endif
