/* iwin.h - intensity-window editing: keep the pixels inside (or outside) an
 * intensity window [lo, hi] and normalise them to the display range.
 *
 * Layer: alg.  Rules (decided, tested):
 *   inside   a sample v with lo <= v <= hi is kept and becomes
 *            255 * (v - lo) / (hi - lo), so the window fills 0..255;
 *   outside  a sample with v < lo or v > hi is kept; the kept samples are
 *            mapped linearly from their own range [min, max] onto 0..255
 *            (a single kept value becomes 255);
 *   the samples not kept become NaN ("no data": shown in the outside
 *   colour, skipped by histograms), never 0, so they are not mistaken for
 *   the darkest kept value.  NaN and +-Inf samples are never kept (NaN).
 *   lo >= hi, or a non-finite bound: ERR_RANGE.  No kept sample at all:
 *   ERR_RANGE naming the image's range.  RGB images: each channel sample
 *   on its own.  The output keeps spacing, position and edge letters.
 */
#ifndef ANAMICA_IWIN_H
#define ANAMICA_IWIN_H

#include <stdbool.h>
#include <stddef.h>

#include "../core/err.h"
#include "../core/img.h"

/* *kept (may be NULL) gets the number of samples kept. */
int iwin_apply(Img **out, const Img *in, double lo, double hi, bool outside, size_t *kept,
               Err *e);

/* Display windows of CT by tissue, in HU (width/level as on scanner
 * consoles): IWIN_PRESETS names them in order.  Sets lo..hi and returns
 * true for a known name. */
#define IWIN_PRESETS "bone|soft|brain|lung"
bool iwin_preset(const char *name, double *lo, double *hi);

#endif
