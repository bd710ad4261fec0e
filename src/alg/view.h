/* view.h - the view of a 3-D scene (azimuth, elevation, roll, zoom) and its camera.
 *
 * Layer: alg.  Shared by the surface rasteriser (rast.h), the ray caster and
 * the TUI, so that one View looks the same in every renderer.
 *
 * Anatomical convention (patient frame RAS+ mm: +x right, +y anterior,
 * +z superior; see doc/render.md):
 *   az 0, el 0   the eye is anterior, looking toward posterior at the face,
 *                S up on the screen, the patient's right on the screen's
 *                left -- as a radiologist faces a patient (and as a coronal
 *                slice is shown radiologically).
 *   az           rotates the eye about the S axis, right-handed: az 90 puts
 *                the eye at the patient's left (the nose points to the
 *                screen's left), az 180 behind (R on the screen's right),
 *                az 270 (= -90) at the patient's right.
 *   el           lifts the eye toward S: el 90 looks down from above
 *                (anterior at the bottom of the screen), el -90 up from the
 *                feet (anterior at the top, R on the left: the radiological
 *                axial picture).
 *   roll         turns the picture counter-clockwise on the screen by roll
 *                degrees (the camera rolls clockwise about the view axis).
 * The picture is never mirrored: screen right, screen up and the direction
 * toward the viewer form a right-handed frame.
 *
 * Screen coordinates: x to the right, y down, in pixels; pixel (i, j)
 * covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5).
 * Depth: distance from the eye along the viewing axis, mm.  For an
 * orthographic view the "eye" is a plane in front of the whole scene.
 */
#ifndef ANAMICA_VIEW_H
#define ANAMICA_VIEW_H

#include <stdbool.h>

#include "../core/err.h"

/* Largest number of output pixels (w * h) a renderer accepts. */
#define VIEW_PIXELS_MAX (1L << 26)
/* Largest zoom: beyond it screen coordinates of any scene lose all precision. */
#define VIEW_ZOOM_MAX 1e9

typedef struct View {
    double az, el, roll;   /* degrees (see above) */
    double zoom;           /* 1 = the scene's bounding sphere just fits the smaller image side */
    bool perspective;      /* false = orthographic */
    double fov_deg;        /* perspective: full view angle across the smaller image side */
    int w, h;              /* output pixels: renderers give exactly this size */
    double center[3];      /* look-at point in patient mm; NaN (per component) = scene centre */
} View;

/* az 0, el 0, roll 0, zoom 1, orthographic, 30 degrees, 512x512, centre NaN. */
void view_default(View *v);

/* The sides a view is named by, in VIEW_SIDES order ("front|back|left|right|
 * top|bottom"): side k is seen from azimuth, elevation *az, *el (degrees);
 * k out of range is the front. */
#define VIEW_SIDES "front|back|left|right|top|bottom"
void view_side(int k, double *az, double *el);

typedef struct Camera {
    int w, h;
    bool perspective;
    double center[3];      /* look-at point, mm */
    double right[3];       /* world unit vector of screen +x */
    double up[3];          /* world unit vector of screen up (-y) */
    double fwd[3];         /* world unit viewing direction (into the screen) */
    double eye[3];         /* perspective: the eye; ortho: centre of the origin plane */
    double dist;           /* eye to the look-at point along fwd, mm */
    double radius;         /* the scene's bounding-sphere radius, mm */
    double scale;          /* ortho: pixels per mm; perspective: focal length in pixels */
    double cx, cy;         /* the screen point of the look-at point (w/2, h/2) */
    double znear, zfar;    /* depth range of the scene's box (znear > 0 for perspective) */
} Camera;

/* Builds the camera of v for a scene inside [bbox_min, bbox_max] (mm).  An
 * empty or non-finite box (e.g. an empty scene) is taken as a 1 mm sphere
 * at the look-at point (or the origin).  ERR_RANGE for a bad view: w or h
 * outside 1..IMG_DIM_MAX, w*h > VIEW_PIXELS_MAX, zoom not in
 * (0, VIEW_ZOOM_MAX], fov_deg not in [0.1, 179], non-finite angles. */
int view_camera(Camera *c, const View *v, const double bbox_min[3], const double bbox_max[3],
                Err *e);

/* Screen x, y (pixels, see above) and depth (mm) of the point p.  For a
 * perspective camera a point at or behind the eye (depth <= 0) gives NaN
 * x and y. */
void camera_project(const Camera *c, const double p[3], double out_xyz[3]);

/* The ray through screen point (px, py) (use i + 0.5, j + 0.5 for pixel
 * centres): origin on the eye plane (ortho) or the eye (perspective), unit
 * direction.  A point at ray parameter t has depth t * dot(dir, fwd). */
void camera_ray(const Camera *c, double px, double py, double origin[3], double dir[3]);

/* World vector of a camera-space direction (x screen right, y screen up,
 * z toward the viewer), e.g. a light direction. */
void camera_dir_to_world(const Camera *c, const double cam[3], double world[3]);

#endif
