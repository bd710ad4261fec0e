/* tf.h - transfer functions for volume rendering: opacity and colour from
 * intensity and gradient magnitude (Levoy 1988), with presets.
 *
 * Layer: alg.  A Tf is a short list of tissues.  How a sample (value f,
 * gradient magnitude |g| in units per mm) is classified depends on the mode
 * (vren.h):
 *   surface       Levoy's isovalue contours: tissue n gives
 *                   a_n (1 - |v_n - f| / (r_n |g|))   when |v_n - f| <= r_n |g|,
 *                   a_n                               when |g| = 0 and f = v_n,
 *                 else 0 (v_n the isovalue, r_n the transition width in mm);
 *                 tissues combine as 1 - prod(1 - alpha_n).
 *   transparent   Levoy's region boundaries: tissues sorted by value, the
 *                 opacity interpolated linearly between neighbouring tissue
 *                 values (0 below the first and above the last), times
 *                 min(1, |g| / grad_ref), so only boundaries show; with
 *                 grad_max > 0 also times clamp(2 - 2 |g| / grad_max, 0, 1).
 *   mip           not classified: lo..hi only window the display.
 * The colour of a sample is the colour of the tissue whose value is nearest
 * (surface: the most opaque contributor).  lo, hi also give the grey of
 * cut-away walls.
 */
#ifndef ANAMICA_TF_H
#define ANAMICA_TF_H

#include <stdbool.h>

#include "../core/err.h"

#define TF_TISSUES_MAX 8

typedef struct TfTissue {
    double value;      /* isovalue (surface) or tissue value (transparent), scan units */
    double width;      /* surface: transition width r, mm */
    double opacity;    /* 0..1 */
    float rgb[3];      /* 0..255 */
} TfTissue;

typedef enum { TF_SURFACE = 0, TF_TRANSPARENT, TF_MIP } TfMode;

typedef struct Tf {
    TfMode mode;
    int n;
    TfTissue t[TF_TISSUES_MAX];
    double grad_ref;   /* transparent: |g| (units/mm) that gives full opacity; > 0 */
    double grad_max;   /* transparent: 0, or the |g| above which nothing shows (the
                        * opacity falls linearly from grad_max / 2): hides the
                        * steep air-skin edge while soft tissue boundaries show */
    double lo, hi;     /* display window (mip; cut walls) */
} Tf;

/* Presets: "bone", "skin", "vessels", "brain".  ct: values in HU (bone 300
 * HU surface, skin -300 HU surface, vessels 150..600 HU mip, brain 20..45 HU
 * transparent); otherwise (MRI and other unscaled data) fractions of vmax,
 * the volume's largest value (ch2: skin surface at 0.16 vmax, brain white
 * and grey matter transparent, bone = the dark skull between skin and
 * brain, vessels = mip of the brightest).  ERR_USAGE for an unknown name. */
int tf_preset(Tf *tf, const char *name, bool ct, double vmin, double vmax, Err *e);

/* Names of the presets, NULL-terminated. */
extern const char *const tf_preset_names[];

/* Whether a volume whose smallest value is vmin holds Hounsfield units (air is
 * about -1000): the presets' CT branch. */
bool tf_is_ct(double vmin);

/* What a rendering asks for, as the viewer's form and the command line give
 * it.  The one place a preset, a mode and a level become a Tf:
 *   preset NULL: the mode's own, surface an isovalue 16% up vmin..vmax (or
 *     level), transparent the brain preset, mip the window vmin..vmax;
 *   a preset in another mode: its tissues in that mode; in surface mode the
 *     most opaque one alone, fully opaque (a surface of several contours of
 *     low opacity shows nothing clearly);
 *   has_level (surface): the isovalue and width replace the preset's;
 *   has_window: lo..hi replace the display window (mip, cut walls). */
typedef struct TfSpec {
    const char *preset;    /* "bone", "skin", "vessels", "brain", or NULL */
    int mode;              /* a TfMode, or -1: the preset's */
    bool has_level;
    double level, width;   /* surface: isovalue (scan units), width (mm) */
    bool has_window;
    double lo, hi;
} TfSpec;

/* ERR_USAGE for an unknown preset, or for neither a preset nor a mode. */
int tf_from_spec(Tf *tf, const TfSpec *s, double vmin, double vmax, Err *e);

/* The display window of a rendering made with tf: 0..255 for RGB (surface,
 * transparent), tf's lo..hi for mip's scan values. */
void tf_display_window(const Tf *tf, double *lo, double *hi);

/* One surface tissue: isovalue, width r (mm), opacity, colour (a Tf of mode surface). */
void tf_surface(Tf *tf, double value, double width, double opacity, const float rgb[3]);

/* Checks a Tf: 1..TF_TISSUES_MAX tissues, finite values, opacity in [0, 1],
 * width > 0 (surface), grad_ref > 0 (transparent), lo < hi. */
int tf_check(const Tf *tf, Err *e);

/* Opacity (0..1) and colour of a sample (value f, gradient magnitude g). */
double tf_classify(const Tf *tf, double f, double g, float rgb[3]);

/* Whether any sample whose value lies in [vmin, vmax] with gradient
 * magnitude <= gmax can have a non-zero opacity (empty-space skipping;
 * exact, never skips an opaque sample).  mip: always true. */
bool tf_may_show(const Tf *tf, double vmin, double vmax, double gmax);

#endif
