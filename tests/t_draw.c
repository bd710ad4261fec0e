/* Tests of the bitmap font and the drawing primitives on a Pix. */
#include <limits.h>
#include <string.h>

#include "core/draw.h"
#include "core/pix.h"
#include "t.h"

static const uint8_t T_WHITE[3] = { 255, 255, 255 };
static const uint8_t T_RED[3] = { 200, 10, 20 };
static const uint8_t T_BLACK[3] = { 0, 0, 0 };

static int
tcount(const Pix *p, uint8_t v)
{
    int n = 0;
    for (int i = 0; i < p->w * p->h * p->nc; i += p->nc) {
        n += p->data[i] == v;
    }
    return n;
}

static uint8_t
tat(const Pix *p, int x, int y, int c)
{
    return p->data[((size_t)y * (size_t)p->w + (size_t)x) * (size_t)p->nc + (size_t)c];
}

static void
text_metrics(void)
{
    T_EQ(draw_text_width("", 1), 0);
    T_EQ(draw_text_width(NULL, 1), 0);
    T_EQ(draw_text_width("A", 1), 5);
    T_EQ(draw_text_width("AB", 1), 11);
    T_EQ(draw_text_width("R", 3), 15);
    T_EQ(draw_text_width("12.5 mm", 2), (7 * 6 - 1) * 2);
    T_EQ(draw_text_width("x", 0), 5);        /* scale < 1 counts as 1 */
    T_EQ(draw_text_height(1), 7);
    T_EQ(draw_text_height(2), 14);
    T_EQ(draw_text_height(-5), 7);
    T_EQ(draw_text_height(INT_MAX), 7 * 4096);
}

static void
font_covers_printable_ascii(void)
{
    int ink[95];
    for (int c = 32; c <= 126; c++) {
        int n = 0;
        for (int r = 0; r < DRAW_GLYPH_H; r++) {
            for (int k = 0; k < DRAW_GLYPH_W; k++) {
                n += draw_glyph_pixel(c, k, r);
            }
        }
        ink[c - 32] = n;
        if (c == ' ') {
            T_EQ(n, 0);
        } else {
            T_CHECK(n > 0);
        }
    }
    /* every glyph differs from every other one */
    int same = 0;
    for (int a = 33; a <= 126; a++) {
        for (int b = a + 1; b <= 126; b++) {
            if (ink[a - 32] != ink[b - 32]) {
                continue;
            }
            bool eq = true;
            for (int r = 0; r < DRAW_GLYPH_H && eq; r++) {
                for (int k = 0; k < DRAW_GLYPH_W && eq; k++) {
                    eq = draw_glyph_pixel(a, k, r) == draw_glyph_pixel(b, k, r);
                }
            }
            same += eq;
        }
    }
    T_EQ(same, 0);
    /* bytes outside the font draw as '?' */
    T_EQ(draw_glyph_pixel(200, 1, 0), draw_glyph_pixel('?', 1, 0));
    T_EQ(draw_glyph_pixel('A', -1, 0), 0);
    T_EQ(draw_glyph_pixel('A', 0, 7), 0);
    /* 'L': left column and bottom row */
    T_EQ(draw_glyph_pixel('L', 0, 0), 1);
    T_EQ(draw_glyph_pixel('L', 1, 0), 0);
    T_EQ(draw_glyph_pixel('L', 4, 6), 1);
}

static void
letter_l_sets_expected_pixels(void)
{
    Err e;
    Pix *p = pix_new(12, 10, 1, &e);
    T_CHECK(p != NULL);
    if (!p) {
        return;
    }
    draw_text(p, 2, 1, "L", 1, T_WHITE);
    T_EQ(tcount(p, 255), 11);   /* 7 down + 4 more along the bottom */
    for (int y = 1; y <= 7; y++) {
        T_EQ(tat(p, 2, y, 0), 255);
        T_EQ(tat(p, 3, y, 0), y == 7 ? 255 : 0);
    }
    for (int x = 2; x <= 6; x++) {
        T_EQ(tat(p, x, 7, 0), 255);
    }
    T_EQ(tat(p, 7, 7, 0), 0);
    T_EQ(tat(p, 2, 0, 0), 0);
    T_EQ(tat(p, 2, 8, 0), 0);
    pix_free(p);

    /* scale 2 on RGB: 2x2 blocks, full colour */
    p = pix_new(20, 20, 3, &e);
    if (!p) {
        return;
    }
    draw_text(p, 1, 1, "L", 2, T_RED);
    T_EQ(tcount(p, 200), 11 * 4);
    T_EQ(tat(p, 1, 1, 0), 200);
    T_EQ(tat(p, 2, 14, 1), 10);
    T_EQ(tat(p, 10, 14, 2), 20);   /* right end of the foot */
    T_EQ(tat(p, 11, 14, 0), 0);
    T_EQ(tat(p, 3, 1, 0), 0);
    pix_free(p);
}

static void
text_halo_outlines(void)
{
    Err e;
    Pix *p = pix_new(16, 12, 1, &e);
    if (!p) {
        return;
    }
    memset(p->data, 128, 16 * 12);
    static const uint8_t fg[3] = { 250, 0, 0 }, halo[3] = { 5, 0, 0 };
    draw_text_halo(p, 4, 2, "I", 1, fg, halo);
    /* 'I': ".###." top row, "..#.." below */
    T_EQ(tat(p, 6, 4, 0), 250);     /* stem */
    T_EQ(tat(p, 5, 4, 0), 5);       /* left of the stem */
    T_EQ(tat(p, 7, 4, 0), 5);
    T_EQ(tat(p, 5, 1, 0), 5);       /* above the top bar */
    T_EQ(tat(p, 4, 2, 0), 5);       /* left of the top bar */
    T_EQ(tat(p, 5, 2, 0), 250);
    T_EQ(tat(p, 3, 4, 0), 128);     /* two pixels away: untouched */
    T_EQ(tat(p, 6, 10, 0), 128);
    T_EQ(tcount(p, 250), 11);
    pix_free(p);
}

static void
lines_and_rects(void)
{
    Err e;
    Pix *p = pix_new(10, 10, 1, &e);
    if (!p) {
        return;
    }
    draw_line(p, 0, 0, 9, 0, T_WHITE);
    T_EQ(tcount(p, 255), 10);
    memset(p->data, 0, 100);
    draw_line(p, 4, 4, 0, 0, T_WHITE);
    T_EQ(tcount(p, 255), 5);
    for (int i = 0; i <= 4; i++) {
        T_EQ(tat(p, i, i, 0), 255);
    }
    memset(p->data, 0, 100);
    draw_line(p, 0, 0, 9, 3, T_WHITE);   /* shallow: one pixel per column */
    T_EQ(tcount(p, 255), 10);
    T_EQ(tat(p, 0, 0, 0), 255);
    T_EQ(tat(p, 9, 3, 0), 255);
    memset(p->data, 0, 100);
    draw_line(p, -10, 5, 100, 5, T_WHITE);   /* clipped */
    T_EQ(tcount(p, 255), 10);
    T_EQ(tat(p, 0, 5, 0), 255);
    T_EQ(tat(p, 9, 5, 0), 255);
    memset(p->data, 0, 100);
    draw_line(p, -100, -100, 100, 100, T_WHITE);
    T_EQ(tcount(p, 255), 10);
    for (int i = 0; i < 10; i++) {
        T_EQ(tat(p, i, i, 0), 255);
    }
    memset(p->data, 0, 100);
    draw_line(p, INT_MIN, INT_MIN, INT_MAX, INT_MAX, T_WHITE);
    T_EQ(tcount(p, 255), 10);
    memset(p->data, 0, 100);
    draw_line(p, -5, 20, 20, 30, T_WHITE);   /* misses the raster */
    T_EQ(tcount(p, 255), 0);

    memset(p->data, 0, 100);
    draw_rect_fill(p, 2, 3, 4, 2, T_WHITE);
    T_EQ(tcount(p, 255), 8);
    T_EQ(tat(p, 5, 4, 0), 255);
    T_EQ(tat(p, 6, 4, 0), 0);
    draw_rect_fill(p, -5, -5, 7, 7, T_WHITE);    /* clipped to 2x2 */
    T_EQ(tcount(p, 255), 12);
    draw_rect_fill(p, 8, 8, INT_MAX, INT_MAX, T_WHITE);
    T_EQ(tcount(p, 255), 16);
    draw_rect_fill(p, 0, 0, 0, 5, T_WHITE);
    draw_rect_fill(p, 0, 0, 5, -1, T_WHITE);
    T_EQ(tcount(p, 255), 16);
    memset(p->data, 0, 100);
    draw_rect(p, 1, 1, 4, 3, T_WHITE);
    T_EQ(tcount(p, 255), 10);
    T_EQ(tat(p, 2, 2, 0), 0);
    pix_free(p);
}

static void
drawing_outside_is_clipped(void)
{
    Err e;
    Pix *p = pix_new(7, 5, 3, &e);
    if (!p) {
        return;
    }
    draw_text(p, -3, -4, "Hello, World!", 1, T_WHITE);
    draw_text(p, 5, 3, "WXYZ", 2, T_WHITE);
    draw_text(p, INT_MAX - 3, INT_MAX - 3, "abc", 3, T_WHITE);
    draw_text(p, INT_MIN, INT_MIN, "abc", INT_MAX, T_WHITE);
    draw_text(p, -20, 0, "\x01\xff\n~", 1, T_WHITE);
    draw_text_halo(p, -2, -2, "M", 100, T_WHITE, T_BLACK);
    draw_text_halo(p, INT_MAX, INT_MIN, "M", 1, T_WHITE, T_BLACK);
    draw_text(p, 0, 0, NULL, 1, T_WHITE);
    draw_pixel(p, 7, 0, T_WHITE);
    draw_pixel(p, -1, 0, T_WHITE);
    draw_rect(p, INT_MIN, INT_MIN, INT_MAX, INT_MAX, T_WHITE);
    draw_rect(p, INT_MAX, INT_MAX, INT_MAX, INT_MAX, T_WHITE);
    /* a 100x scaled 'M' from (-2,-2) covers the whole small raster */
    T_EQ(tcount(p, 255), 35);
    pix_free(p);
}

void t_draw(void);
void
t_draw(void)
{
    T_RUN(text_metrics);
    T_RUN(font_covers_printable_ascii);
    T_RUN(letter_l_sets_expected_pixels);
    T_RUN(text_halo_outlines);
    T_RUN(lines_and_rects);
    T_RUN(drawing_outside_is_clipped);
}
