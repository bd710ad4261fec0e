/* Plots: nice ticks and labels, layout at terminal sizes, series colours,
 * legend, log axes, histograms as bars, and the limits. */
#include <math.h>
#include <string.h>

#include "core/pix.h"
#include "show/out_png.h"
#include "show/plot.h"
#include "t.h"

static const uint8_t *
tpl_at(const Pix *p, int x, int y)
{
    return p->data + ((size_t)y * (size_t)p->w + (size_t)x) * 3;
}

static int
tpl_count(const Pix *p, const uint8_t rgb[3])
{
    int n = 0;
    for (int y = 0; y < p->h; y++) {
        for (int x = 0; x < p->w; x++) {
            n += memcmp(tpl_at(p, x, y), rgb, 3) == 0;
        }
    }
    return n;
}

static void
ticks(void)
{
    double t[PLOT_TICKS_MAX], step;
    int n = plot_ticks(0, 1, 5, false, t, PLOT_TICKS_MAX, &step);
    T_NEAR(step, 0.2, 1e-12);
    T_EQ(n, 6);
    T_NEAR(t[5], 1.0, 1e-12);
    n = plot_ticks(-896, 1167, 7, false, t, PLOT_TICKS_MAX, &step);
    T_NEAR(step, 500, 0);
    T_EQ(n, 4);
    T_NEAR(t[0], -500, 0);
    T_NEAR(t[1], 0, 0);                 /* exactly zero, not -1e-14 */
    n = plot_ticks(0, 71.4, 8, false, t, PLOT_TICKS_MAX, &step);
    T_NEAR(step, 10, 0);
    T_EQ(n, 8);
    n = plot_ticks(0, 1, 4, false, t, PLOT_TICKS_MAX, &step);
    T_NEAR(step, 0.25, 1e-12);
    n = plot_ticks(1, 1e4, 8, true, t, PLOT_TICKS_MAX, &step);
    T_EQ(n, 5);
    T_NEAR(t[4], 1e4, 1e-9);
    n = plot_ticks(2, 300, 8, true, t, PLOT_TICKS_MAX, &step);
    T_EQ(n, 7);                         /* 2 5 10 20 50 100 200: few decades */
    T_NEAR(t[0], 2, 1e-12);
    T_EQ(plot_ticks(1, 1, 5, false, t, PLOT_TICKS_MAX, &step), 0);
    T_EQ(plot_ticks(0, 10, 5, true, t, PLOT_TICKS_MAX, &step), 0);
    char b[32];
    plot_tick_label(b, sizeof b, 0.25, 0.25, false);
    T_STREQ(b, "0.25");
    plot_tick_label(b, sizeof b, 1500, 500, false);
    T_STREQ(b, "1500");
    plot_tick_label(b, sizeof b, -0.4, 0.2, false);
    T_STREQ(b, "-0.4");
    plot_tick_label(b, sizeof b, 2e6, 1e6, false);
    T_STREQ(b, "2e6");
    plot_tick_label(b, sizeof b, 1.5e-5, 5e-6, false);
    T_STREQ(b, "1.5e-5");
    plot_tick_label(b, sizeof b, 0.01, 1, true);
    T_STREQ(b, "0.01");
    plot_tick_label(b, sizeof b, 0, 1, false);
    T_STREQ(b, "0");
}

static void
render_lines(void)
{
    Err e;
    double x[50], y1[50], y2[50];
    for (int i = 0; i < 50; i++) {
        x[i] = i * 0.5;
        y1[i] = sin(i * 0.2) * 100;
        y2[i] = i == 20 ? NAN : cos(i * 0.2) * 80;
    }
    int sizes[][2] = { { 480, 320 }, { 240, 160 }, { 800, 600 } };
    for (size_t s = 0; s < 3; s++) {
        Plot p;
        plot_init(&p);
        p.title = "two waves";
        p.xlabel = "distance (mm)";
        p.ylabel = "intensity";
        T_EQ(plot_add(&p, "sine", x, y1, 50, PLOT_LINES, &e), ERR_OK);
        T_EQ(plot_add(&p, "cosine", x, y2, 50, PLOT_LINESPOINTS, &e), ERR_OK);
        Pix *px = NULL;
        T_EQ(plot_render(&px, &p, sizes[s][0], sizes[s][1], &e), ERR_OK);
        if (!px) {
            continue;
        }
        T_EQ(px->w, sizes[s][0]);
        T_EQ(px->h, sizes[s][1]);
        T_EQ(px->nc, 3);
        static const uint8_t white[3] = { 255, 255, 255 }, black[3] = { 0, 0, 0 };
        T_EQ(memcmp(tpl_at(px, 0, 0), white, 3), 0);
        /* both series colours show, the second also in the legend */
        T_CHECK(tpl_count(px, plot_palette(0)) > 50);
        T_CHECK(tpl_count(px, plot_palette(1)) > 50);
        /* mostly background, and a black frame */
        T_CHECK(tpl_count(px, white) > px->w * px->h / 2);
        T_CHECK(tpl_count(px, black) > px->w + px->h);
        if (s == 0) {
            T_EQ(out_png_write(t_tmp("plot_lines.png"), px, NULL, &e), ERR_OK);
        }
        pix_free(px);
    }
}

static void
render_hist_log(void)
{
    Err e;
    double edges[33], cnt[32];
    for (int i = 0; i <= 32; i++) {
        edges[i] = -1000 + i * 62.5;
    }
    for (int i = 0; i < 32; i++) {
        cnt[i] = i == 5 ? 0 : pow(10, (i % 8) * 0.5);
    }
    Plot p;
    plot_init(&p);
    p.title = "histogram";
    p.ylog = true;
    T_EQ(plot_add(&p, NULL, edges, cnt, 32, PLOT_BARS, &e), ERR_OK);
    Pix *px = NULL;
    T_EQ(plot_render(&px, &p, 480, 320, &e), ERR_OK);
    if (px) {
        /* bars are filled with a lighter shade of the series colour */
        const uint8_t *c = plot_palette(0);
        uint8_t fill[3] = { (uint8_t)((c[0] * 3 + 255) / 4), (uint8_t)((c[1] * 3 + 255) / 4),
                            (uint8_t)((c[2] * 3 + 255) / 4) };
        T_CHECK(tpl_count(px, fill) > 2000);
        T_EQ(out_png_write(t_tmp("plot_hist.png"), px, NULL, &e), ERR_OK);
        pix_free(px);
    }
    p.s[0].style = PLOT_STEPS;
    p.ylog = false;
    T_EQ(plot_render(&px, &p, 240, 160, &e), ERR_OK);
    pix_free(px);
}

static void
limits(void)
{
    Err e;
    Plot p;
    plot_init(&p);
    double y[3] = { 1, 2, 3 };
    Pix *px = NULL;
    /* no series at all: empty axes, still a plot */
    T_EQ(plot_render(&px, &p, 200, 120, &e), ERR_OK);
    pix_free(px);
    T_EQ(plot_render(&px, &p, 100, 60, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "too small");
    T_CHECK(px == NULL);
    for (int i = 0; i < PLOT_SERIES_MAX; i++) {
        T_EQ(plot_add(&p, "s", NULL, y, 3, PLOT_POINTS, &e), ERR_OK);
    }
    T_EQ(plot_add(&p, "s", NULL, y, 3, PLOT_POINTS, &e), ERR_RANGE);
    T_EQ(plot_add(&p, "s", NULL, y, 0, PLOT_POINTS, &e), ERR_RANGE);
    /* one value: the range is widened; a fixed empty range is an error */
    Plot q;
    plot_init(&q);
    double c[1] = { 5 };
    T_EQ(plot_add(&q, NULL, NULL, c, 1, PLOT_POINTS, &e), ERR_OK);
    T_EQ(plot_render(&px, &q, 240, 160, &e), ERR_OK);
    pix_free(px);
    q.ymin = 3;
    q.ymax = 3;
    T_EQ(plot_render(&px, &q, 240, 160, &e), ERR_RANGE);
    q.ymin = -1;
    q.ymax = 10;
    q.ylog = true;
    T_EQ(plot_render(&px, &q, 240, 160, &e), ERR_RANGE);
    /* all values NaN: default axes */
    double nn[2] = { NAN, NAN };
    plot_init(&q);
    T_EQ(plot_add(&q, NULL, NULL, nn, 2, PLOT_LINES, &e), ERR_OK);
    T_EQ(plot_render(&px, &q, 240, 160, &e), ERR_OK);
    pix_free(px);
}

void t_plot(void);
void
t_plot(void)
{
    T_RUN(ticks);
    T_RUN(render_lines);
    T_RUN(render_hist_log);
    T_RUN(limits);
}
