/* cutout.h - cut-out views and sections shown in 3-D with a template surface.
 *
 * Layer: alg.  Two pictures of the 1993 system, rendered by rast.h:
 *   CUTOUT_CUT       (Fig. 6) the isosurface with the part in front of a plane
 *                    (the side its normal points to) or inside a box removed;
 *                    triangles are clipped exactly at the plane (or the box's
 *                    faces), and the cut face shows the section's intensities
 *                    where the volume is inside the surface (value >= level);
 *   CUTOUT_TEMPLATE  (Fig. 4) the template (the skin isosurface) behind the plane
 *                    with the whole textured plane section (the air around the
 *                    head included, NaN outside the volume not drawn), and the
 *                    line where the plane cuts the template drawn on it (yellow,
 *                    depth-tested).  An opaque skin would hide the plane inside
 *                    it, so the part in front of the plane is left out here too.
 * The box is axis-aligned in patient mm.  The texture is the section's value
 * windowed lo..hi to grey (outside: section_val_rgb's colour).
 */
#ifndef ANAMICA_CUTOUT_H
#define ANAMICA_CUTOUT_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/mesh.h"
#include "../core/progress.h"
#include "../core/vol.h"
#include "section.h"
#include "view.h"

typedef enum { CUTOUT_CUT, CUTOUT_TEMPLATE } CutoutMode;

typedef struct CutOpts {
    CutoutMode mode;
    double level;          /* the template's isovalue (for the cut-face mask) */
    bool use_box;          /* CUTOUT_CUT only: remove box_min..box_max instead of a half-space */
    SectPlane plane;       /* the cutting plane (section_plane_normal) */
    double box_min[3], box_max[3];
    double lo, hi;         /* texture window; lo >= hi: the volume's range */
    double spacing;        /* section spacing, mm; 0 = the finest voxel spacing */
    View view;
    int threads;           /* 0 = all cores */
} CutOpts;

/* The default view of a cut-out picture: from the front-left and a little
 * above, so that a cut face (front, +y) and the surface around it both show;
 * and its size.  The default level is iso_level_auto's (the skin). */
#define CUTOUT_VIEW_AZ 30
#define CUTOUT_VIEW_EL 15
#define CUTOUT_VIEW_SIZE "800x600"

/* mode CUT, level 0, plane through the origin facing +y, view_default. */
void cutout_opts_default(CutOpts *o);

/* Appends to out the parts of the triangles of in with n . (x - p) <= 0
 * (the back side), cut exactly at the plane; normals interpolated. */
int cutout_clip_plane(Mesh *out, const Mesh *in, const double p[3], const double n[3], Err *e);

/* Appends the parts of in outside the box [bmin, bmax] (mm). */
int cutout_clip_box(Mesh *out, const Mesh *in, const double bmin[3], const double bmax[3],
                    Err *e);

/* The segments where the plane cuts the mesh: *seg (alloc_array) gets 6
 * floats a segment (two end points, mm), *n_seg how many. */
int cutout_plane_segments(float **seg, size_t *n_seg, const Mesh *m, const double p[3],
                          const double n[3], Err *e);

/* Renders the picture of o (template = the isosurface of v at o->level,
 * given by the caller so that it is built once) as an RGB Img. */
int cutout_render(Img **out, Vol *v, const Mesh *templ, const CutOpts *o, Progress *pg,
                  Err *e);

#endif
