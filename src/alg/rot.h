/* rot.h - rotating 2-D images by multiples of 90 degrees (no resampling).
 *
 * Layer: alg.  k quarter turns counterclockwise as displayed (k = 1: the
 * top-right corner moves to the top-left, like numpy.rot90); negative k turns
 * clockwise, any k is taken modulo 4.  Grey and RGB.  Width and height and
 * the two spacings swap, the patient position follows (a pixel still maps to
 * the same point) and the edge letters move with the edges.
 */
#ifndef ANAMICA_ROT_H
#define ANAMICA_ROT_H

#include "../core/err.h"
#include "../core/img.h"

int rot_quarter(Img **out, const Img *in, int k, Err *e);

#endif
