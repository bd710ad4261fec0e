/* section.c - planar sections: plane axes, box intersection, trilinear sampling.
 * The conventions are in section.h; doc/sections.md has the measurements. */
#include "section.h"

#include <math.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

#include "../core/alloc.h"
#include "../core/orient.h"
#include "../core/par.h"
#include "../core/pix.h"
#include "view.h"

#define SECTION_THREADS_MAX 64
#define SECTION_TOL_VOX 1e-6    /* index slack at the faces of the box */

static double
sec_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void
sec_cross(double out[3], const double a[3], const double b[3])
{
    double r[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0] };
    memcpy(out, r, sizeof r);
}

static bool
sec_unit(double v[3])
{
    double l = sqrt(sec_dot(v, v));
    if (!(l > 1e-300) || !isfinite(l)) {
        return false;
    }
    v[0] /= l;
    v[1] /= l;
    v[2] /= l;
    return true;
}

void
section_opts_default(SectOpts *o)
{
    memset(o, 0, sizeof *o);
}

int
section_plane_normal(SectPlane *pl, const double p[3], const double n[3], Err *e)
{
    if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
        return err_set(e, ERR_RANGE, "section: the plane's point is not finite");
    }
    double nn[3] = { n[0], n[1], n[2] };
    if (!isfinite(n[0]) || !isfinite(n[1]) || !isfinite(n[2]) || !sec_unit(nn)) {
        return err_set(e, ERR_RANGE, "section: the normal (%g, %g, %g) has zero length or is "
                       "not finite", n[0], n[1], n[2]);
    }
    int fam = 2;
    if (fabs(nn[0]) >= fabs(nn[1]) && fabs(nn[0]) >= fabs(nn[2])) {
        fam = 0;
    } else if (fabs(nn[1]) >= fabs(nn[2])) {
        fam = 1;
    }
    /* screen up and screen right of the orthogonal slice of that family */
    double up[3] = { 0, 0, 1 }, right[3] = { -1, 0, 0 };
    if (fam == 2) {
        up[1] = 1;
        up[2] = 0;
    } else if (fam == 0) {
        right[0] = 0;
        right[1] = -1;
    }
    double k = sec_dot(up, nn);
    double v[3] = { -(up[0] - k * nn[0]), -(up[1] - k * nn[1]), -(up[2] - k * nn[2]) };
    sec_unit(v);   /* |up . n| <= 1/sqrt 2: never degenerate */
    double u[3];
    sec_cross(u, v, nn);
    if (sec_dot(u, right) < 0) {
        u[0] = -u[0];
        u[1] = -u[1];
        u[2] = -u[2];
    }
    memcpy(pl->p, p, sizeof pl->p);
    memcpy(pl->n, nn, sizeof pl->n);
    memcpy(pl->u, u, sizeof pl->u);
    memcpy(pl->v, v, sizeof pl->v);
    return ERR_OK;
}

int
section_plane_angles(SectPlane *pl, const double p[3], double a1, double a2, double b1,
                     double b2, Err *e)
{
    if (!isfinite(a1) || !isfinite(a2) || !isfinite(b1) || !isfinite(b2)) {
        return err_set(e, ERR_RANGE, "section: the angles must be finite");
    }
    View vw;
    view_default(&vw);
    vw.az = a1;
    vw.el = a2;
    Camera c;
    double bmin[3] = { -1, -1, -1 }, bmax[3] = { 1, 1, 1 };
    if (view_camera(&c, &vw, bmin, bmax, e)) {
        return ERR_RANGE;
    }
    double r1 = b1 * M_PI / 180, r2 = b2 * M_PI / 180;
    double cam[3] = { sin(r1) * cos(r2), sin(r2), cos(r1) * cos(r2) }, n[3];
    camera_dir_to_world(&c, cam, n);
    return section_plane_normal(pl, p, n, e);
}

/* Patient position of box corner k (bit a set: index n_a - 1 along axis a). */
static void
sec_corner(const Vol *v, int k, double out[3])
{
    double ijk[3];
    for (int a = 0; a < 3; a++) {
        ijk[a] = (k >> a & 1) ? (double)(v->dim[a] - 1) : 0.0;
    }
    vol_index_to_ras(v, ijk, out);
}

int
section_intersect(SectInfo *info, const Vol *v, const SectPlane *pl, Err *e)
{
    memset(info, 0, sizeof *info);
    double c[8][3], d[8];
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int k = 0; k < 8; k++) {
        sec_corner(v, k, c[k]);
        double r[3] = { c[k][0] - pl->p[0], c[k][1] - pl->p[1], c[k][2] - pl->p[2] };
        d[k] = sec_dot(r, pl->n);
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], c[k][a]);
            hi[a] = fmax(hi[a], c[k][a]);
        }
    }
    double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    double tol = 1e-9 * (diag + 1.0);
    double pts[20][3];
    int np = 0;
    for (int k = 0; k < 8; k++) {
        if (fabs(d[k]) <= tol) {
            memcpy(pts[np++], c[k], sizeof pts[0]);
        }
    }
    for (int a = 0; a < 8; a++) {
        for (int bit = 0; bit < 3; bit++) {
            int b = a | (1 << bit);
            if (b == a || fabs(d[a]) <= tol || fabs(d[b]) <= tol || (d[a] > 0) == (d[b] > 0)) {
                continue;
            }
            double t = d[a] / (d[a] - d[b]);
            for (int j = 0; j < 3; j++) {
                pts[np][j] = c[a][j] + t * (c[b][j] - c[a][j]);
            }
            np++;
        }
    }
    if (np == 0) {
        double dm = INFINITY;
        for (int k = 0; k < 8; k++) {
            dm = fmin(dm, fabs(d[k]));
        }
        info->dist_mm = dm;
        return err_set(e, ERR_RANGE, "section: the plane misses the volume (it passes %.3g mm "
                       "from the box of voxel centres)", dm);
    }
    /* drop duplicates (a corner met by a one-voxel-thin box, say) */
    int m = 0;
    double uv[20][2];
    for (int i = 0; i < np; i++) {
        bool dup = false;
        for (int j = 0; j < m && !dup; j++) {
            double dd = fabs(pts[i][0] - pts[j][0]) + fabs(pts[i][1] - pts[j][1]) +
                        fabs(pts[i][2] - pts[j][2]);
            dup = dd <= 3 * tol;
        }
        if (!dup) {
            memcpy(pts[m++], pts[i], sizeof pts[0]);
        }
    }
    double cu = 0, cv = 0;
    for (int i = 0; i < m; i++) {
        double r[3] = { pts[i][0] - pl->p[0], pts[i][1] - pl->p[1], pts[i][2] - pl->p[2] };
        uv[i][0] = sec_dot(r, pl->u);
        uv[i][1] = sec_dot(r, pl->v);
        cu += uv[i][0] / m;
        cv += uv[i][1] / m;
    }
    /* order around the centroid (insertion sort: at most a dozen points) */
    double ang[20];
    for (int i = 0; i < m; i++) {
        ang[i] = atan2(uv[i][1] - cv, uv[i][0] - cu);
    }
    for (int i = 1; i < m; i++) {
        for (int j = i; j > 0 && ang[j] < ang[j - 1]; j--) {
            double t = ang[j];
            ang[j] = ang[j - 1];
            ang[j - 1] = t;
            double tp[3], tu[2];
            memcpy(tp, pts[j], sizeof tp);
            memcpy(pts[j], pts[j - 1], sizeof tp);
            memcpy(pts[j - 1], tp, sizeof tp);
            memcpy(tu, uv[j], sizeof tu);
            memcpy(uv[j], uv[j - 1], sizeof tu);
            memcpy(uv[j - 1], tu, sizeof tu);
        }
    }
    info->n_corners = m > 6 ? 6 : m;
    info->umin = info->vmin = INFINITY;
    info->umax = info->vmax = -INFINITY;
    for (int i = 0; i < m; i++) {
        if (i < 6) {
            memcpy(info->corner[i], pts[i], sizeof pts[0]);
        }
        info->umin = fmin(info->umin, uv[i][0]);
        info->umax = fmax(info->umax, uv[i][0]);
        info->vmin = fmin(info->vmin, uv[i][1]);
        info->vmax = fmax(info->vmax, uv[i][1]);
    }
    return ERR_OK;
}

/* --- sampling -------------------------------------------------------------------- */

typedef struct SecCtx {
    const float *f;
    long n[3];
    size_t stride[3];
    long lim[3];          /* largest base index of a cell along each axis */
    double i0[3], dx[3], dy[3];  /* index of pixel (0, 0) and per step in x and y */
    Img *im;
    atomic_int next_row;
    Progress *pg;
} SecCtx;

static inline float
sec_tri(const float *f, const size_t st[3], const long lim[3], double fi, double fj, double fk)
{
    long i = (long)fi, j = (long)fj, k = (long)fk;
    i = i < 0 ? 0 : (i > lim[0] ? lim[0] : i);
    j = j < 0 ? 0 : (j > lim[1] ? lim[1] : j);
    k = k < 0 ? 0 : (k > lim[2] ? lim[2] : k);
    float tx = (float)(fi - (double)i), ty = (float)(fj - (double)j), tz = (float)(fk - (double)k);
    tx = tx < 0 ? 0 : (tx > 1 ? 1 : tx);
    ty = ty < 0 ? 0 : (ty > 1 ? 1 : ty);
    tz = tz < 0 ? 0 : (tz > 1 ? 1 : tz);
    const float *q = f + (size_t)i * st[0] + (size_t)j * st[1] + (size_t)k * st[2];
    float c00 = q[0] + tx * (q[st[0]] - q[0]);
    float c10 = q[st[1]] + tx * (q[st[1] + st[0]] - q[st[1]]);
    float c01 = q[st[2]] + tx * (q[st[2] + st[0]] - q[st[2]]);
    float c11 = q[st[2] + st[1]] + tx * (q[st[2] + st[1] + st[0]] - q[st[2] + st[1]]);
    float c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
    return c0 + tz * (c1 - c0);
}

/* The x range [*xa, *xb] of a row a + x d that stays inside the box. */
static void
sec_row_range(const SecCtx *c, const double a[3], const double d[3], int w, int *xa, int *xb)
{
    double lo = 0, hi = w - 1;
    for (int k = 0; k < 3; k++) {
        double l = -SECTION_TOL_VOX, h = (double)(c->n[k] - 1) + SECTION_TOL_VOX;
        if (fabs(d[k]) < 1e-12) {
            if (a[k] < l || a[k] > h) {
                *xa = 1;
                *xb = 0;
                return;
            }
            continue;
        }
        double t0 = (l - a[k]) / d[k], t1 = (h - a[k]) / d[k];
        if (t0 > t1) {
            double t = t0;
            t0 = t1;
            t1 = t;
        }
        lo = fmax(lo, t0);
        hi = fmin(hi, t1);
    }
    if (!(lo <= hi)) {
        *xa = 1;
        *xb = 0;
        return;
    }
    *xa = (int)ceil(lo - 1e-9);
    *xb = (int)floor(hi + 1e-9);
    /* the slack above may admit a pixel a hair outside: check the ends exactly */
    while (*xa <= *xb) {
        bool ok = true;
        for (int k = 0; k < 3 && ok; k++) {
            double q = a[k] + *xa * d[k];
            ok = q >= -SECTION_TOL_VOX && q <= (double)(c->n[k] - 1) + SECTION_TOL_VOX;
        }
        if (ok) {
            break;
        }
        (*xa)++;
    }
    while (*xb >= *xa) {
        bool ok = true;
        for (int k = 0; k < 3 && ok; k++) {
            double q = a[k] + *xb * d[k];
            ok = q >= -SECTION_TOL_VOX && q <= (double)(c->n[k] - 1) + SECTION_TOL_VOX;
        }
        if (ok) {
            break;
        }
        (*xb)--;
    }
}

static void
sec_worker(void *p, int worker)
{
    SecCtx *c = p;
    int w = c->im->w, h = c->im->h;
    for (;;) {
        int y0 = atomic_fetch_add(&c->next_row, 8);
        if (y0 >= h || progress_cancelled(c->pg)) {
            return;
        }
        int y1 = y0 + 8 > h ? h : y0 + 8;
        for (int y = y0; y < y1; y++) {
            float *row = c->im->data + (size_t)y * (size_t)w;
            double a[3];
            for (int k = 0; k < 3; k++) {
                a[k] = c->i0[k] + y * c->dy[k];
            }
            int xa, xb;
            sec_row_range(c, a, c->dx, w, &xa, &xb);
            for (int x = 0; x < w; x++) {
                if (x < xa || x > xb) {
                    row[x] = NAN;
                    continue;
                }
                row[x] = sec_tri(c->f, c->stride, c->lim, a[0] + x * c->dx[0],
                                 a[1] + x * c->dx[1], a[2] + x * c->dx[2]);
            }
        }
        progress_step(c->pg, (unsigned long)(y1 - y0));
    }
}

static void
sec_ctx_geom(SecCtx *c, const Vol *v)
{
    for (int k = 0; k < 3; k++) {
        c->n[k] = (long)v->dim[k];
        c->lim[k] = c->n[k] >= 2 ? c->n[k] - 2 : 0;
    }
    c->stride[0] = c->n[0] >= 2 ? 1 : 0;
    c->stride[1] = c->n[1] >= 2 ? v->dim[0] : 0;
    c->stride[2] = c->n[2] >= 2 ? v->dim[0] * v->dim[1] : 0;
}

double
section_sample(const Vol *v, const float *f, const double p[3])
{
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        return NAN;
    }
    double q[3];
    mat4_apply(q, &inv, p);
    return section_sample_index(v, f, q);
}

double
section_sample_index(const Vol *v, const float *f, const double q[3])
{
    SecCtx c;
    memset(&c, 0, sizeof c);
    sec_ctx_geom(&c, v);
    for (int k = 0; k < 3; k++) {
        if (!(q[k] >= -SECTION_TOL_VOX && q[k] <= (double)(c.n[k] - 1) + SECTION_TOL_VOX)) {
            return NAN;
        }
    }
    return sec_tri(f, c.stride, c.lim, q[0], q[1], q[2]);
}

static double
sec_finest(const Vol *v)
{
    double s = INFINITY;
    for (int k = 0; k < 3; k++) {
        if (v->dim[k] > 1 || s == INFINITY) {
            s = fmin(s, v->spacing[k]);
        }
    }
    return s;
}

int
section_extract(Img **out, Vol *v, const SectPlane *pl, const SectOpts *o, SectInfo *info,
                Progress *pg, Err *e)
{
    *out = NULL;
    SectInfo si;
    if (!info) {
        info = &si;
    }
    SectOpts od;
    if (!o) {
        section_opts_default(&od);
        o = &od;
    }
    if (!isfinite(o->spacing) || o->spacing < 0) {
        return err_set(e, ERR_RANGE, "section: spacing %g mm must be a positive number",
                       o->spacing);
    }
    if (o->w < 0 || o->h < 0 || o->w > IMG_DIM_MAX || o->h > IMG_DIM_MAX ||
        (o->w == 0) != (o->h == 0)) {
        return err_set(e, ERR_RANGE, "section: size %dx%d is out of range (1..%d each)", o->w,
                       o->h, IMG_DIM_MAX);
    }
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "section: the volume's matrix is singular");
    }
    if (section_intersect(info, v, pl, e)) {
        return ERR_RANGE;
    }
    double eu = info->umax - info->umin, ev = info->vmax - info->vmin;
    double sp = o->spacing > 0 ? o->spacing : sec_finest(v);
    double ou, ov;
    long w, h;
    if (o->w == 0) {
        if (!(sp > 0)) {
            return err_set(e, ERR_RANGE, "section: spacing 0 mm; give a positive spacing");
        }
        w = (long)fmin(floor(eu / sp + 1e-9) + 1, (double)IMG_DIM_MAX + 1);
        h = (long)fmin(floor(ev / sp + 1e-9) + 1, (double)IMG_DIM_MAX + 1);
        ou = info->umin;
        ov = info->vmin;
    } else {
        w = o->w;
        h = o->h;
        if (o->spacing == 0) {
            double su = w > 1 ? eu / (double)(w - 1) : 0, sv = h > 1 ? ev / (double)(h - 1) : 0;
            sp = fmax(su, sv);
            if (!(sp > 0)) {
                sp = sec_finest(v);
            }
        }
        ou = 0.5 * (info->umin + info->umax) - 0.5 * (double)(w - 1) * sp;
        ov = 0.5 * (info->vmin + info->vmax) - 0.5 * (double)(h - 1) * sp;
    }
    if (w > IMG_DIM_MAX || h > IMG_DIM_MAX || w * h > SECTION_PIXELS_MAX) {
        return err_set(e, ERR_RANGE, "section: %ldx%ld pixels at %g mm is too big; give a "
                       "coarser spacing", w, h, sp);
    }
    const float *f = vol_values(v, e);
    if (!f) {
        return ERR_NOMEM;
    }
    Img *im = img_new((int)w, (int)h, 1, e);
    if (!im) {
        return ERR_NOMEM;
    }
    im->spacing[0] = im->spacing[1] = sp;
    im->has_pos = true;
    for (int k = 0; k < 3; k++) {
        im->org[k] = pl->p[k] + ou * pl->u[k] + ov * pl->v[k];
        im->ux[k] = sp * pl->u[k];
        im->uy[k] = sp * pl->v[k];
    }
    double nu[3] = { -pl->u[0], -pl->u[1], -pl->u[2] }, nv[3] = { -pl->v[0], -pl->v[1],
                                                                   -pl->v[2] };
    im->edge[IMG_EDGE_LEFT][0] = orient_letter(nu);
    im->edge[IMG_EDGE_RIGHT][0] = orient_letter(pl->u);
    im->edge[IMG_EDGE_TOP][0] = orient_letter(nv);
    im->edge[IMG_EDGE_BOTTOM][0] = orient_letter(pl->v);
    SecCtx c;
    memset(&c, 0, sizeof c);
    sec_ctx_geom(&c, v);
    c.f = f;
    c.im = im;
    c.pg = pg;
    mat4_apply(c.i0, &inv, im->org);
    mat4_apply_dir(c.dx, &inv, im->ux);
    mat4_apply_dir(c.dy, &inv, im->uy);
    for (int k = 0; k < 3; k++) {
        /* a row's range and every sample's index need finite numbers (a
         * NaN step would pass the range test and index anywhere) */
        if (!isfinite(c.i0[k] + c.dx[k] * (double)w + c.dy[k] * (double)h) ||
            !isfinite(c.dx[k]) || !isfinite(c.dy[k])) {
            img_free(im);
            return err_set(e, ERR_RANGE, "section: the volume's geometry (voxels %g x %g x %g"
                           " mm) gives no finite pixel positions", v->spacing[0],
                           v->spacing[1], v->spacing[2]);
        }
    }
    atomic_store(&c.next_row, 0);
    if (pg) {
        atomic_store(&pg->total, (unsigned long)h);
    }
    int nt = par_threads(o->threads, SECTION_THREADS_MAX);
    nt = nt > (int)(h / 8 + 1) ? (int)(h / 8 + 1) : nt;
    par_run(nt, sec_worker, &c);   /* the workers share rows 8 at a time */
    if (progress_cancelled(pg)) {
        img_free(im);
        return err_set(e, ERR_CANCELLED, "section: cancelled");
    }
    *out = im;
    return ERR_OK;
}

/* --- meshes and colours ---------------------------------------------------------- */

int
section_grid_mesh(Mesh *out, float **val, const Img *im, const float *pos, int step, Err *e)
{
    *val = NULL;
    if (!pos && !im->has_pos) {
        return err_set(e, ERR_RANGE, "section mesh: the image has no patient positions");
    }
    if (step < 1) {
        step = 1;
    }
    int gw = (im->w - 1) / step + 1 + ((im->w - 1) % step != 0);
    int gh = (im->h - 1) / step + 1 + ((im->h - 1) % step != 0);
    size_t nv = (size_t)gw * (size_t)gh;
    size_t ntri = 2 * (size_t)(gw > 1 ? gw - 1 : 0) * (size_t)(gh > 1 ? gh - 1 : 0);
    if (nv >= UINT32_MAX) {
        return err_set(e, ERR_RANGE, "section mesh: %zu vertices is too many", nv);
    }
    float *vals = alloc_array(nv, sizeof *vals, "section mesh values", e);
    if (!vals || mesh_reserve(out, out->n_vert + nv, out->n_tri + ntri, e)) {
        alloc_free(vals);
        return ERR_NOMEM;
    }
    uint32_t base = (uint32_t)out->n_vert;
    for (int gy = 0; gy < gh; gy++) {
        int y = gy * step < im->h ? gy * step : im->h - 1;
        for (int gx = 0; gx < gw; gx++) {
            int x = gx * step < im->w ? gx * step : im->w - 1;
            float p[3];
            if (pos) {
                memcpy(p, pos + 3 * ((size_t)y * (size_t)im->w + (size_t)x), sizeof p);
            } else {
                for (int k = 0; k < 3; k++) {
                    p[k] = (float)(im->org[k] + x * im->ux[k] + y * im->uy[k]);
                }
            }
            vals[(size_t)gy * (size_t)gw + (size_t)gx] = img_get(im, x, y, 0);
            mesh_vert_add(out, p, NULL, e);   /* reserved: cannot fail */
        }
    }
    for (int gy = 0; gy + 1 < gh; gy++) {
        for (int gx = 0; gx + 1 < gw; gx++) {
            size_t a = (size_t)gy * (size_t)gw + (size_t)gx, b = a + 1, c = a + (size_t)gw,
                   d = c + 1;
            if (!isfinite(vals[a]) || !isfinite(vals[b]) || !isfinite(vals[c]) ||
                !isfinite(vals[d])) {
                continue;
            }
            mesh_tri_add(out, base + (uint32_t)a, base + (uint32_t)c, base + (uint32_t)b, e);
            mesh_tri_add(out, base + (uint32_t)b, base + (uint32_t)c, base + (uint32_t)d, e);
        }
    }
    *val = vals;
    return ERR_OK;
}

int
section_val_rgb(float **rgb, const float *val, size_t n, double lo, double hi, Err *e)
{
    *rgb = alloc_array(n, 3 * sizeof(float), "section colours", e);
    if (!*rgb) {
        return ERR_NOMEM;
    }
    double span = hi > lo ? hi - lo : 0;
    for (size_t i = 0; i < n; i++) {
        float *o = *rgb + 3 * i;
        if (!isfinite(val[i])) {
            o[0] = PIX_OUTSIDE_RGB[0];
            o[1] = PIX_OUTSIDE_RGB[1];
            o[2] = PIX_OUTSIDE_RGB[2];
            continue;
        }
        double g = span > 0 ? 255.0 * (val[i] - lo) / span : (val[i] >= lo ? 255.0 : 0.0);
        g = g < 0 ? 0 : (g > 255 ? 255 : g);
        o[0] = o[1] = o[2] = (float)g;
    }
    return ERR_OK;
}
