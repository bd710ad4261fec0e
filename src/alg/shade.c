#include "shade.h"

#include <math.h>

void
shade_default(Shade *s)
{
    s->ambient = 0.15;
    s->diffuse = 0.75;
    s->specular = 0.25;
    s->shininess = 24;
    s->light_dir[0] = -0.3;
    s->light_dir[1] = 0.3;
    s->light_dir[2] = 1;
    s->gouraud = false;
}

void
shade_terms(const Shade *s, const double n[3], const double l[3], const double v[3],
            double *diffuse_part, double *specular_part)
{
    double ndl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    double spec = 0;
    if (ndl > 0) {
        double rv = 0;
        for (int i = 0; i < 3; i++) {
            rv += (2 * ndl * n[i] - l[i]) * v[i];
        }
        if (rv > 0) {
            spec = s->specular * pow(rv, s->shininess);
        }
    }
    *diffuse_part = s->ambient + s->diffuse * (ndl > 0 ? ndl : 0);
    *specular_part = spec;
}

double
shade_phong(const Shade *s, const double n[3], const double l[3], const double v[3])
{
    double d, sp;
    shade_terms(s, n, l, v, &d, &sp);
    return d + sp;
}
