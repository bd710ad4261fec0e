/* plot.h - line plots, point plots and histograms drawn into a Pix.
 *
 * Layer: out.  A Plot holds up to PLOT_SERIES_MAX series (borrowed arrays,
 * each with a style and colour), optional title and axis titles, linear or
 * log axes and fixed or automatic ranges; plot_render() draws it at any size
 * from about 160x100 up: white background, axes with outward ticks, tick
 * labels at "nice" values (1, 2, 2.5, 5 x 10^k; decades on log axes), a light
 * grid, the y title written upwards, and a legend when two or more series
 * have names.  Text is the 5x7 font of draw.h, doubled at 720x480 and up, so
 * plots stay readable on a terminal.  NaN (and, on log axes, values <= 0)
 * break lines and are skipped.
 */
#ifndef ANAMICA_PLOT_H
#define ANAMICA_PLOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/pix.h"

#define PLOT_SERIES_MAX 8
#define PLOT_TICKS_MAX 32

typedef enum {
    PLOT_LINES,         /* polyline through (x[i], y[i]) */
    PLOT_POINTS,        /* a small square at each point */
    PLOT_LINESPOINTS,
    PLOT_STEPS,         /* histogram outline: bin i spans x[i] .. x[i+1], height y[i] */
    PLOT_BARS,          /* filled histogram bars, same layout as STEPS */
    PLOT_STYLE_COUNT
} PlotStyle;

typedef struct PlotSeries {
    const char *name;   /* legend text; NULL or "" = not in the legend */
    const double *x;    /* n values (n + 1 bin edges for STEPS and BARS);
                           NULL = 0, 1, 2, ... */
    const double *y;    /* n values */
    int n;
    PlotStyle style;
    uint8_t rgb[3];
} PlotSeries;

typedef struct Plot {
    const char *title, *xlabel, *ylabel;   /* NULL or "" = none */
    bool xlog, ylog;
    double xmin, xmax, ymin, ymax;         /* NaN = from the data */
    bool grid;
    int n;
    PlotSeries s[PLOT_SERIES_MAX];
} Plot;

/* Empty plot: automatic ranges, linear axes, grid on. */
void plot_init(Plot *p);

/* Adds a series with the next palette colour; ERR_RANGE when full, n < 1,
 * or the style is unknown. */
int plot_add(Plot *p, const char *name, const double *x, const double *y, int n,
             PlotStyle style, Err *e);

/* Draws the plot as a w x h RGB Pix.  ERR_RANGE when the size leaves no room
 * for the plot area (below about 120x80) or a fixed range is empty or not
 * usable on a log axis. */
int plot_render(Pix **out, const Plot *p, int w, int h, Err *e);

/* The i-th palette colour (cycles). */
const uint8_t *plot_palette(int i);

/* Tick positions for an axis from lo to hi (lo < hi), at most about
 * max_ticks of them; log axes need lo > 0.  Returns the count (<= cap) and
 * the step (linear) or the decade step (log) in *step. */
int plot_ticks(double lo, double hi, int max_ticks, bool log, double *ticks, int cap,
               double *step);

/* Formats a tick value with as many decimals as the step needs ("0.25",
 * "1500", "1e6", "-2.5"). */
void plot_tick_label(char *buf, size_t n, double v, double step, bool log);

#endif
