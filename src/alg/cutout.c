/* cutout.c - exact plane/box clipping of meshes, cut faces, Fig. 4 and Fig. 6 pictures. */
#include "cutout.h"

#include <math.h>
#include <string.h>

#include "../core/alloc.h"
#include "rast.h"

#define CUT_POLY_MAX 12

typedef struct CutPoly {
    int n;
    float p[CUT_POLY_MAX][3], nr[CUT_POLY_MAX][3];
    long id[CUT_POLY_MAX];   /* the input vertex, or -1 for a new one */
} CutPoly;

void
cutout_opts_default(CutOpts *o)
{
    memset(o, 0, sizeof *o);
    double p[3] = { 0, 0, 0 }, n[3] = { 0, 1, 0 };
    section_plane_normal(&o->plane, p, n, NULL);
    view_default(&o->view);
}

static double
cut_side(const float x[3], const double p[3], const double n[3])
{
    return (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2];
}

/* Sutherland-Hodgman: keep = the part with side <= 0 (sel 0) or > 0 (sel 1). */
static void
cut_poly_split(const CutPoly *in, const double p[3], const double n[3], int sel, CutPoly *out)
{
    out->n = 0;
    for (int i = 0; i < in->n; i++) {
        int j = (i + 1) % in->n;
        double di = cut_side(in->p[i], p, n), dj = cut_side(in->p[j], p, n);
        bool ki = sel ? di > 0 : di <= 0, kj = sel ? dj > 0 : dj <= 0;
        if (ki && out->n < CUT_POLY_MAX) {
            memcpy(out->p[out->n], in->p[i], sizeof out->p[0]);
            memcpy(out->nr[out->n], in->nr[i], sizeof out->nr[0]);
            out->id[out->n++] = in->id[i];
        }
        if (ki != kj && out->n < CUT_POLY_MAX) {
            double t = di / (di - dj);
            for (int k = 0; k < 3; k++) {
                out->p[out->n][k] = (float)(in->p[i][k] + t * (in->p[j][k] - in->p[i][k]));
                out->nr[out->n][k] = (float)(in->nr[i][k] + t * (in->nr[j][k] - in->nr[i][k]));
            }
            out->id[out->n++] = -1;
        }
    }
}

typedef struct CutOut {
    Mesh *m;
    const Mesh *in;
    uint32_t *remap;   /* input vertex -> output vertex, UINT32_MAX = not yet */
} CutOut;

static int
cut_vert(CutOut *co, const CutPoly *q, int i, uint32_t *idx, Err *e)
{
    if (q->id[i] >= 0 && co->remap[q->id[i]] != UINT32_MAX) {
        *idx = co->remap[q->id[i]];
        return ERR_OK;
    }
    long v = mesh_vert_add(co->m, q->p[i], q->nr[i], e);
    if (v < 0) {
        return ERR_NOMEM;
    }
    if (q->id[i] >= 0) {
        co->remap[q->id[i]] = (uint32_t)v;
    }
    *idx = (uint32_t)v;
    return ERR_OK;
}

static int
cut_emit(CutOut *co, const CutPoly *q, Err *e)
{
    if (q->n < 3) {
        return ERR_OK;
    }
    uint32_t ix[CUT_POLY_MAX];
    for (int i = 0; i < q->n; i++) {
        if (cut_vert(co, q, i, &ix[i], e)) {
            return ERR_NOMEM;
        }
    }
    for (int i = 1; i + 1 < q->n; i++) {
        if (mesh_tri_add(co->m, ix[0], ix[i], ix[i + 1], e)) {
            return ERR_NOMEM;
        }
    }
    return ERR_OK;
}

static void
cut_tri_poly(const Mesh *in, size_t t, CutPoly *q)
{
    q->n = 3;
    for (int k = 0; k < 3; k++) {
        uint32_t v = in->tri[3 * t + (size_t)k];
        memcpy(q->p[k], in->pos + 3 * (size_t)v, sizeof q->p[0]);
        if (in->nrm) {
            memcpy(q->nr[k], in->nrm + 3 * (size_t)v, sizeof q->nr[0]);
        } else {
            memset(q->nr[k], 0, sizeof q->nr[0]);
        }
        q->id[k] = (long)v;
    }
}

static int
cut_begin(CutOut *co, Mesh *out, const Mesh *in, Err *e)
{
    co->m = out;
    co->in = in;
    co->remap = alloc_array(in->n_vert ? in->n_vert : 1, sizeof *co->remap, "clip map", e);
    if (!co->remap) {
        return ERR_NOMEM;
    }
    memset(co->remap, 0xff, (in->n_vert ? in->n_vert : 1) * sizeof *co->remap);
    return mesh_reserve(out, out->n_vert + in->n_vert, out->n_tri + in->n_tri, e);
}

int
cutout_clip_plane(Mesh *out, const Mesh *in, const double p[3], const double n[3], Err *e)
{
    CutOut co;
    if (cut_begin(&co, out, in, e)) {
        alloc_free(co.remap);
        return ERR_NOMEM;
    }
    int rc = ERR_OK;
    for (size_t t = 0; t < in->n_tri && !rc; t++) {
        CutPoly q, r;
        cut_tri_poly(in, t, &q);
        cut_poly_split(&q, p, n, 0, &r);
        rc = cut_emit(&co, &r, e);
    }
    alloc_free(co.remap);
    return rc;
}

int
cutout_clip_box(Mesh *out, const Mesh *in, const double bmin[3], const double bmax[3], Err *e)
{
    CutOut co;
    if (cut_begin(&co, out, in, e)) {
        alloc_free(co.remap);
        return ERR_NOMEM;
    }
    int rc = ERR_OK;
    for (size_t t = 0; t < in->n_tri && !rc; t++) {
        CutPoly rest, piece, next;
        cut_tri_poly(in, t, &rest);
        /* outside the box = outside face 0, or inside it and outside face 1, ... */
        for (int f = 0; f < 6 && rest.n >= 3 && !rc; f++) {
            int a = f / 2;
            double p[3] = { 0, 0, 0 }, n[3] = { 0, 0, 0 };
            p[a] = f % 2 ? bmax[a] : bmin[a];
            n[a] = f % 2 ? 1 : -1;
            cut_poly_split(&rest, p, n, 1, &piece);
            rc = cut_emit(&co, &piece, e);
            cut_poly_split(&rest, p, n, 0, &next);
            rest = next;
        }
    }
    alloc_free(co.remap);
    return rc;
}

int
cutout_plane_segments(float **seg, size_t *n_seg, const Mesh *m, const double p[3],
                      const double n[3], Err *e)
{
    *n_seg = 0;
    size_t cap = 1024, ns = 0;
    float *s = alloc_array(cap, 6 * sizeof(float), "plane segments", e);
    if (!s) {
        return ERR_NOMEM;
    }
    for (size_t t = 0; t < m->n_tri; t++) {
        const float *v[3];
        double d[3];
        for (int k = 0; k < 3; k++) {
            v[k] = m->pos + 3 * (size_t)m->tri[3 * t + (size_t)k];
            d[k] = cut_side(v[k], p, n);
        }
        float q[2][3];
        int nq = 0;
        for (int k = 0; k < 3 && nq < 2; k++) {
            int j = (k + 1) % 3;
            if ((d[k] > 0) != (d[j] > 0)) {
                double tt = d[k] / (d[k] - d[j]);
                for (int c = 0; c < 3; c++) {
                    q[nq][c] = (float)(v[k][c] + tt * (v[j][c] - v[k][c]));
                }
                nq++;
            }
        }
        if (nq < 2) {
            continue;
        }
        if (ns == cap) {
            float *b = alloc_array(2 * cap, 6 * sizeof(float), "plane segments", e);
            if (!b) {
                alloc_free(s);
                return ERR_NOMEM;
            }
            memcpy(b, s, cap * 6 * sizeof(float));
            alloc_free(s);
            s = b;
            cap *= 2;
        }
        memcpy(s + 6 * ns, q, sizeof q);
        ns++;
    }
    *seg = s;
    *n_seg = ns;
    return ERR_OK;
}

/* --- the pictures ------------------------------------------------------------------ */

/* Appends the textured section of plane pl (masked: value < level, or for a
 * box face outside the face) to m, the vertex values to *vals. */
static int
cut_face(Mesh *m, float **vals, size_t *nvals, Vol *v, const SectPlane *pl, const CutOpts *o,
         bool mask, const double *bmin, const double *bmax, Err *e)
{
    SectOpts so;
    section_opts_default(&so);
    so.spacing = o->spacing;
    so.threads = o->threads;
    Img *im = NULL;
    Err e2;
    int rc = section_extract(&im, v, pl, &so, NULL, NULL, &e2);
    if (rc == ERR_RANGE) {
        return ERR_OK;   /* the plane misses the volume: no face */
    }
    if (rc) {
        if (e) {
            *e = e2;
        }
        return rc;
    }
    for (int y = 0; y < im->h && mask; y++) {
        for (int x = 0; x < im->w; x++) {
            float *px = img_px(im, x, y);
            bool out = !(*px >= o->level);
            for (int a = 0; a < 3 && bmin && !out; a++) {
                double q = im->org[a] + x * im->ux[a] + y * im->uy[a];
                double tol = 1e-6 * (fabs(bmax[a] - bmin[a]) + 1);
                out = q < bmin[a] - tol || q > bmax[a] + tol;
            }
            if (out) {
                *px = NAN;
            }
        }
    }
    float *nv = NULL;
    rc = section_grid_mesh(m, &nv, im, NULL, 1, e);
    img_free(im);
    if (rc) {
        return rc;
    }
    size_t add = m->n_vert - *nvals;
    float *all = alloc_array(m->n_vert, sizeof(float), "cut face values", e);
    if (!all) {
        alloc_free(nv);
        return ERR_NOMEM;
    }
    if (*nvals) {
        memcpy(all, *vals, *nvals * sizeof(float));
    }
    memcpy(all + *nvals, nv, add * sizeof(float));
    alloc_free(nv);
    alloc_free(*vals);
    *vals = all;
    *nvals = m->n_vert;
    return ERR_OK;
}

/* Draws the segments over rgb where they are not behind the surface in depth. */
static void
cut_draw_segments(Img *rgb, const Img *depth, const Camera *cam, const float *seg, size_t ns)
{
    static const float col[3] = { 255, 230, 40 };
    double tol = 1.5 / cam->scale + 0.5;   /* mm: a pixel's footprint plus slack */
    for (size_t s = 0; s < ns; s++) {
        double a[3], b[3], pa[3], pb[3];
        for (int k = 0; k < 3; k++) {
            a[k] = seg[6 * s + (size_t)k];
            b[k] = seg[6 * s + 3 + (size_t)k];
        }
        camera_project(cam, a, pa);
        camera_project(cam, b, pb);
        if (!isfinite(pa[0]) || !isfinite(pb[0])) {
            continue;
        }
        double len = fmax(fabs(pb[0] - pa[0]), fabs(pb[1] - pa[1]));
        int steps = (int)fmin(ceil(2 * len), 1e5) + 1;
        for (int i = 0; i <= steps; i++) {
            double t = (double)i / steps;
            double x = pa[0] + t * (pb[0] - pa[0]), y = pa[1] + t * (pb[1] - pa[1]);
            double z = pa[2] + t * (pb[2] - pa[2]);
            int ix = (int)floor(x), iy = (int)floor(y);
            if (ix < 0 || iy < 0 || ix >= rgb->w || iy >= rgb->h) {
                continue;
            }
            float zb = img_get(depth, ix, iy, 0);
            if (isfinite(zb) && z > zb + tol) {
                continue;
            }
            memcpy(img_px(rgb, ix, iy), col, sizeof col);
        }
    }
}

int
cutout_render(Img **out, Vol *v, const Mesh *templ, const CutOpts *o, Progress *pg, Err *e)
{
    *out = NULL;
    double lo = o->lo, hi = o->hi;
    if (!(lo < hi)) {
        vol_range(v, &lo, &hi);
    }
    Mesh surf, face;
    mesh_init(&surf);
    mesh_init(&face);
    float *vals = NULL, *vrgb = NULL, *seg = NULL;
    size_t nvals = 0, nseg = 0;
    Img *rgb = NULL, *depth = NULL;
    int rc;
    const Mesh *shown = templ;
    if (o->mode == CUTOUT_CUT && o->use_box) {
        for (int a = 0; a < 3; a++) {
            if (!(o->box_min[a] < o->box_max[a])) {
                return err_set(e, ERR_RANGE, "cut-out: the box is empty along axis %d", a);
            }
        }
        if ((rc = cutout_clip_box(&surf, templ, o->box_min, o->box_max, e))) {
            goto done;
        }
        for (int f = 0; f < 6; f++) {
            int a = f / 2;
            double p[3] = { 0.5 * (o->box_min[0] + o->box_max[0]),
                            0.5 * (o->box_min[1] + o->box_max[1]),
                            0.5 * (o->box_min[2] + o->box_max[2]) }, n[3] = { 0, 0, 0 };
            p[a] = f % 2 ? o->box_max[a] : o->box_min[a];
            n[a] = 1;
            SectPlane pl;
            section_plane_normal(&pl, p, n, NULL);
            if ((rc = cut_face(&face, &vals, &nvals, v, &pl, o, true, o->box_min, o->box_max,
                               e))) {
                goto done;
            }
        }
        shown = &surf;
    } else if (o->mode == CUTOUT_CUT) {
        if ((rc = cutout_clip_plane(&surf, templ, o->plane.p, o->plane.n, e))) {
            goto done;
        }
        if ((rc = cut_face(&face, &vals, &nvals, v, &o->plane, o, true, NULL, NULL, e))) {
            goto done;
        }
        shown = &surf;
    } else {
        if ((rc = cutout_clip_plane(&surf, templ, o->plane.p, o->plane.n, e))) {
            goto done;
        }
        shown = &surf;
        if ((rc = cut_face(&face, &vals, &nvals, v, &o->plane, o, false, NULL, NULL, e))) {
            goto done;
        }
        if ((rc = cutout_plane_segments(&seg, &nseg, templ, o->plane.p, o->plane.n, e))) {
            goto done;
        }
    }
    if (nvals && (rc = section_val_rgb(&vrgb, vals, nvals, lo, hi, e))) {
        goto done;
    }
    RastScene sc;
    rast_scene_default(&sc);
    RastMesh rm[2] = { { shown, { 230, 200, 170 }, NULL }, { &face, { 255, 255, 255 }, vrgb } };
    sc.meshes = rm;
    sc.n_meshes = 2;
    sc.use_vert_rgb = true;
    sc.view = o->view;
    sc.threads = o->threads;
    /* a cut frames the whole template, so that moving the cut keeps the zoom;
     * the template picture frames the template and the plane together */
    if (o->mode == CUTOUT_CUT) {
        RastMesh whole = { templ, { 0, 0, 0 }, NULL };
        RastScene ws;
        rast_scene_default(&ws);
        ws.meshes = &whole;
        ws.n_meshes = 1;
        rast_scene_bbox(&ws, sc.box_min, sc.box_max);
        sc.box_set = sc.box_min[0] <= sc.box_max[0];
    }
    if ((rc = rast_render_depth(&rgb, nseg ? &depth : NULL, &sc, pg, e))) {
        goto done;
    }
    if (nseg) {
        Camera cam;
        if ((rc = rast_camera(&cam, &sc, e))) {
            goto done;
        }
        cut_draw_segments(rgb, depth, &cam, seg, nseg);
    }
    *out = rgb;
    rgb = NULL;
done:
    img_free(rgb);
    img_free(depth);
    mesh_done(&surf);
    mesh_done(&face);
    alloc_free(vals);
    alloc_free(vrgb);
    alloc_free(seg);
    return rc;
}
