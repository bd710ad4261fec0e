/* rast.h - software rasteriser for triangle meshes (z-buffer, Phong or Gouraud).
 *
 * Layer: alg.  Renders several meshes, each in its own colour, at exactly
 * the View's pixel size, orthographic or perspective, from any azimuth,
 * elevation, roll and zoom (view.h gives the anatomical convention).
 *
 * How (doc/render.md has the measurements):
 *   1. every vertex is transformed once to screen space: 24.8 fixed-point x, y
 *      and the depth value the z-buffer interpolates (depth for ortho, -1/depth
 *      for perspective, both linear in screen space);
 *   2. triangles are binned by horizontal band of rows (in parallel, in
 *      triangle order); fully outside ones, zero-area ones and NaN ones are
 *      dropped there;
 *   3. each band (one thread at a time, its own rows of the z-buffer) is
 *      rasterised with exact integer edge functions and the top-left fill
 *      rule, so triangles sharing an edge cover every pixel centre exactly
 *      once; the z-buffer keeps the nearest triangle's id (ties: the earlier
 *      triangle wins, so the picture does not depend on the thread count);
 *   4. each visible pixel is shaded once (deferred): the pixel ray meets its
 *      triangle, giving exact perspective-correct barycentrics, the normal
 *      is interpolated (Phong) or the vertex light is (Gouraud).
 * Triangles crossing the perspective near plane or reaching beyond a guard
 * band of +-2^19 pixels (huge zoom) are clipped, then rasterised the same way.
 *
 * Lighting is two-sided: nothing is culled by default, and a triangle seen
 * from its back is lit with its normal turned toward the viewer, so inner
 * surfaces seen through a cut-away are shaded, not black.  The vertex normals
 * of a mesh may point either way (outward or along the volume gradient):
 * each is turned to agree with its triangle's face normal first.  Meshes
 * without normals (nrm NULL, or a zero normal at a vertex of the triangle)
 * are shaded flat with the face normal.  cull_back drops triangles seen from
 * behind (outward orientation assumed) -- for closed meshes only.
 */
#ifndef ANAMICA_RAST_H
#define ANAMICA_RAST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/mesh.h"
#include "../core/progress.h"
#include "shade.h"
#include "view.h"

typedef struct RastMesh {
    const Mesh *mesh;      /* NULL or empty: skipped */
    uint8_t rgb[3];
    const float *vert_rgb; /* 3 per vertex, 0..255, NULL = mesh colour: a textured
                              surface (a section); interpolated across each triangle
                              with the same barycentrics as the normal, then lit.
                              Read only when RastScene.use_vert_rgb is set, so that
                              code filling RastMesh field by field stays safe */
} RastMesh;

typedef struct RastScene {
    const RastMesh *meshes;
    int n_meshes;
    View view;
    Shade shade;
    uint8_t bg[3];
    int threads;           /* 0 = all cores */
    bool cull_back;        /* false (default): two-sided, nothing culled */
    bool box_set;          /* true: zoom 1 fits box_min..box_max (e.g. the volume's box,
                              so that a changing mesh keeps the frame); false: the
                              meshes' box */
    double box_min[3], box_max[3];
    bool use_vert_rgb;     /* false (default): every RastMesh.vert_rgb is ignored */
} RastScene;

/* view_default, shade_default, black background, all cores, no meshes. */
void rast_scene_default(RastScene *s);

/* The scene's box: box_min/max when box_set, else the box of the finite
 * vertices of the meshes that have triangles (min > max when there are none). */
void rast_scene_bbox(const RastScene *s, double bmin[3], double bmax[3]);

/* The camera rast_render uses for this scene (for picking, overlays and the
 * ray caster to line up with a surface rendering). */
int rast_camera(Camera *c, const RastScene *s, Err *e);

/* RGB image (nc 3, values 0..255 as floats), exactly view.w x view.h, with
 * edge letters; orthographic views also get has_pos, spacing and the patient
 * position of each pixel on the plane through the look-at point. */
int rast_render(Img **out, const RastScene *scene, Progress *pg, Err *e);

/* As rast_render, and depth (nc 1): distance from the eye along the viewing
 * axis in mm per pixel (Camera.fwd; see view.h), NaN = background.  Either
 * output may be NULL when not wanted. */
int rast_render_depth(Img **rgb, Img **depth, const RastScene *scene, Progress *pg, Err *e);

/* The fill rule on its own, for tests: adds 1 to count[y * w + x] for every
 * pixel centre each triangle covers (xy: 2 floats a vertex, screen pixels).
 * Vertices must be finite and within the guard band (|x|, |y| < 2^19). */
void rast_cover_count(uint32_t *count, int w, int h, const float *xy, const uint32_t *tri,
                      size_t n_tri);

#endif
