/* shade.h - the Phong reflection model shared by the rasteriser and the ray caster.
 *
 * Layer: alg.  Intensity = ambient + diffuse max(0, n.l)
 *                        + specular max(0, r.v)^shininess   (only when n.l > 0),
 * r = 2 (n.l) n - l the mirror direction of the light.  All vectors are unit
 * length and point away from the surface: n the normal (already turned
 * toward the viewer for two-sided lighting), l toward the light, v toward
 * the viewer.  Renderers colour a pixel as
 *     rgb * (ambient + diffuse term) + 255 * specular term   (white highlights).
 * The light is given in camera space (x screen right, y screen up, z toward
 * the viewer), so it moves with the view: a head light.
 */
#ifndef ANAMICA_SHADE_H
#define ANAMICA_SHADE_H

#include <stdbool.h>

typedef struct Shade {
    double ambient, diffuse, specular, shininess;
    double light_dir[3];   /* camera space, toward the light (need not be unit) */
    bool gouraud;          /* true: light the vertices and interpolate; false: Phong */
} Shade;

/* ambient 0.15, diffuse 0.75, specular 0.25, shininess 24, light from
 * slightly up-left of the eye (-0.3, 0.3, 1), Phong (per-pixel normals). */
void shade_default(Shade *s);

/* The whole intensity (0 .. ambient + diffuse + specular). */
double shade_phong(const Shade *s, const double n[3], const double l[3], const double v[3]);

/* The two parts separately: *diffuse_part = ambient + diffuse max(0, n.l),
 * *specular_part = the specular term. */
void shade_terms(const Shade *s, const double n[3], const double l[3], const double v[3],
                 double *diffuse_part, double *specular_part);

#endif
