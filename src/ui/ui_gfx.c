/* ui_gfx.c - images on the terminal: sixel or coloured half-block cells.
 * Called only after curses has flushed (doupdate + fflush), and never for
 * cells curses writes, so the two never fight over the screen. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../show/out_sixel.h"
#include "ui.h"

static const char *const ui_gfx_names[UI_GFX_COUNT] = { "none", "cells", "sixel" };

UiGfx
ui_gfx_from_name(const char *name)
{
    for (int g = 0; g < UI_GFX_COUNT; g++) {
        if (name && strcmp(name, ui_gfx_names[g]) == 0) {
            return (UiGfx)g;
        }
    }
    return UI_GFX_COUNT;
}

const char *
ui_gfx_name(UiGfx g)
{
    return (g >= 0 && g < UI_GFX_COUNT) ? ui_gfx_names[g] : "?";
}

/* 256-colour index nearest to an RGB colour (greys use the 24-step ramp). */
static int
ui_gfx_c256(const uint8_t *c)
{
    int r = c[0], g = c[1], b = c[2];
    if (abs(r - g) < 8 && abs(g - b) < 8) {
        int v = (r + g + b) / 3;
        if (v < 4) {
            return 16;
        }
        if (v > 246) {
            return 231;
        }
        int k = (v - 3) / 10;
        return 232 + (k > 23 ? 23 : k);
    }
    int q[3] = { r, g, b };
    for (int i = 0; i < 3; i++) {
        q[i] = q[i] < 48 ? 0 : (q[i] < 115 ? 1 : (q[i] - 35) / 40);
        q[i] = q[i] > 5 ? 5 : q[i];
    }
    return 16 + 36 * q[0] + 6 * q[1] + q[2];
}

static void
ui_gfx_px(const Pix *p, int x, int y, uint8_t out[3])
{
    if (y >= p->h) {
        out[0] = out[1] = out[2] = 0;
        return;
    }
    const uint8_t *d = p->data + ((size_t)y * (size_t)p->w + (size_t)x) * (size_t)p->nc;
    for (int c = 0; c < 3; c++) {
        out[c] = d[p->nc == 3 ? c : 0];
    }
}

/* Cells: each character cell shows two pixels stacked (upper half block,
 * foreground = top, background = bottom); the Pix is made 1 px per column
 * and 2 px per row by the caller.  Truecolour when COLORTERM says so. */
static void
ui_gfx_cells(const Pix *p, int row, int col)
{
    const char *ct = getenv("COLORTERM");
    bool truecolor = ct && (strstr(ct, "truecolor") || strstr(ct, "24bit"));
    for (int r = 0; 2 * r < p->h; r++) {
        printf("\033[%d;%dH", row + r + 1, col + 1);
        for (int x = 0; x < p->w; x++) {
            uint8_t t[3], b[3];
            ui_gfx_px(p, x, 2 * r, t);
            ui_gfx_px(p, x, 2 * r + 1, b);
            if (truecolor) {
                printf("\033[38;2;%d;%d;%dm\033[48;2;%d;%d;%dm\xe2\x96\x80", t[0], t[1], t[2],
                       b[0], b[1], b[2]);
            } else {
                printf("\033[38;5;%dm\033[48;5;%dm\xe2\x96\x80", ui_gfx_c256(t), ui_gfx_c256(b));
            }
        }
        printf("\033[0m");
    }
}

void
ui_gfx_put(const Ui *ui, const Pix *p, int row, int col)
{
    if (ui->gfx == UI_GFX_NONE || !p) {
        return;
    }
    if (ui->gfx == UI_GFX_CELLS) {
        ui_gfx_cells(p, row, col);
    } else {
        Err e;
        /* sixel scrolling mode: the image is drawn at the cursor */
        printf("\033[?80l\033[%d;%dH", row + 1, col + 1);
        fflush(stdout);
        out_sixel_write(stdout, p, ui->caps.registers, &e);
    }
    fflush(stdout);
}
