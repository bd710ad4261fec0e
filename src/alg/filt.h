/* filt.h - smoothing, sharpening and edge filters on 2-D float images.
 *
 * Layer: alg.  Every filter is a plain function from an Img to a new Img.
 * Border rule for every filter: replicate (clamp-to-edge): samples outside the
 * image take the value of the nearest edge pixel.  Floats in, floats out, no
 * clipping.  NaN pixels propagate to the outputs they touch.  Grey (nc == 1)
 * images; RGB input -> ERR_UNSUPPORTED.  Every output keeps the input's
 * spacing, position and edge letters.
 *
 * Kernels (correlation, x to the right, y down):
 *   gauss    sampled Gaussian exp(-k^2 / 2 sigma^2), normalised to sum 1,
 *            radius ceil(trunc * sigma), default trunc FILT_GAUSS_TRUNC;
 *   lowpass  size x size box, each weight 1/size per axis (separable);
 *   sobel    x: [1 2 1]^T (x) [-1 0 1] (right minus left), y: its transpose
 *            (lower row minus upper row), unscaled: on f = a*x + b*y the
 *            interior gives x = 8a, y = 8b, magnitude 8*sqrt(a^2 + b^2);
 *   laplace  4: the 5-point stencil (exact on quadratics: x^2 + y^2 -> 4);
 *            8: 1 1 1 / 1 -8 1 / 1 1 1 (3x the Laplacian on quadratics).
 * The inner loops are AVX2 when the CPU has it (chosen at run time), else
 * plain C doing the same float operations in the same order, so both give
 * bit-identical results.
 *
 * threads (the argument before Err of each filter): rows are split into that
 * many bands, one a thread (src/core/par.h); 0 = the online processors, at
 * most FILT_THREADS_MAX; images under FILT_PAR_PIXELS pixels, or with fewer
 * than 8 rows a band, stay on the caller's thread.  Every count gives
 * bit-identical results.
 */
#ifndef ANAMICA_FILT_H
#define ANAMICA_FILT_H

#include "../core/err.h"
#include "../core/img.h"

/* Default Gaussian truncation (radius = ceil(4 sigma), as scipy.ndimage and
 * OpenCV's float default): the kernel mass left out is 6e-5, below what a
 * float image of CT values resolves after normalisation. */
#define FILT_GAUSS_TRUNC 4.0
/* Largest sigma in pixels (beyond it the result no longer changes in float:
 * every pixel is (first + last) / 2 of its row and column). */
#define FILT_SIGMA_MAX 1.0e5
/* Largest box size for lowpass / highpass. */
#define FILT_SIZE_MAX 4095
/* Most threads a filter uses, and the smallest image it splits. */
#define FILT_THREADS_MAX 16
#define FILT_PAR_PIXELS 32768

typedef enum { FILT_SOBEL_MAG, FILT_SOBEL_X, FILT_SOBEL_Y, FILT_SOBEL_COUNT } FiltSobel;

/* sigma in pixels; 0 = copy */
int filt_gauss(Img **out, const Img *in, double sigma, int threads, Err *e);
/* radius = ceil(trunc*sigma); trunc in (0, 64]. */
int filt_gauss_trunc(Img **out, const Img *in, double sigma, double trunc, int threads, Err *e);
/* box mean, size odd >= 1 */
int filt_lowpass(Img **out, const Img *in, int size, int threads, Err *e);
/* in + amount*(in - gauss(in)) */
int filt_invgauss(Img **out, const Img *in, double sigma, double amount, int threads, Err *e);
/* in - lowpass(in, size) */
int filt_highpass(Img **out, const Img *in, int size, int threads, Err *e);
int filt_sobel(Img **out, const Img *in, FiltSobel which, int threads, Err *e);
/* neighbours 4 (default) or 8 */
int filt_laplace(Img **out, const Img *in, int neighbours, int threads, Err *e);

/* The Gaussian weights filt_gauss uses: w[0..radius] (w[k] for offsets +-k),
 * written to w (room for cap values).  Returns the radius, or -1 when sigma or
 * trunc is out of range or cap is too small. */
int filt_gauss_kernel(double *w, int cap, double sigma, double trunc);

/* 0 forces the plain C loops even on an AVX2 CPU (tests compare the two);
 * returns the previous setting.  filt_simd_active() tells which runs. */
int filt_simd_set(int on);
int filt_simd_active(void);

/* Short names for the command line: "gaussian", "lowpass", ... */
const char *filt_sobel_name(FiltSobel s);
FiltSobel filt_sobel_from_name(const char *s);   /* "mag", "x", "y"; COUNT if unknown */

#endif
