/* meshm.c - mesh measures (see meshm.h).
 *
 * Adjacency is held as two compressed lists by vertex: the directed edges
 * leaving each vertex (from the triangles' windings) and the triangles
 * around each vertex.  An undirected edge {u, v} is looked at once, from
 * u when u -> v exists and (u < v or v -> u does not exist).
 */
#include "meshm.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"

static uint32_t
meshm_find(uint32_t *p, uint32_t a)
{
    while (p[a] != a) {
        p[a] = p[p[a]];
        a = p[a];
    }
    return a;
}

static void
meshm_join(uint32_t *p, uint32_t a, uint32_t b)
{
    a = meshm_find(p, a);
    b = meshm_find(p, b);
    if (a != b) {
        if (a < b) {
            p[b] = a;
        } else {
            p[a] = b;
        }
    }
}

typedef struct MeshmWork {
    uint32_t *uf, *uf2, *comp;
    uint32_t *ostart, *odst;     /* directed edges by source */
    uint32_t *tstart, *tlist;    /* triangles by vertex */
} MeshmWork;

static void
meshm_work_free(MeshmWork *w)
{
    alloc_free(w->uf);
    alloc_free(w->uf2);
    alloc_free(w->comp);
    alloc_free(w->ostart);
    alloc_free(w->odst);
    alloc_free(w->tstart);
    alloc_free(w->tlist);
}

static long
meshm_count(const MeshmWork *w, uint32_t u, uint32_t v)
{
    long n = 0;
    for (uint32_t k = w->ostart[u]; k < w->ostart[u + 1]; k++) {
        n += w->odst[k] == v;
    }
    return n;
}

static double
meshm_tri_area(const float *a, const float *b, const float *c)
{
    double u[3], v[3];
    for (int i = 0; i < 3; i++) {
        u[i] = (double)b[i] - a[i];
        v[i] = (double)c[i] - a[i];
    }
    double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2];
    double z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

static void
meshm_sort3(const uint32_t *t, uint32_t s[3])
{
    uint32_t a = t[0], b = t[1], c = t[2], x;
    if (a > b) {
        x = a;
        a = b;
        b = x;
    }
    if (b > c) {
        x = b;
        b = c;
        c = x;
    }
    if (a > b) {
        x = a;
        a = b;
        b = x;
    }
    s[0] = a;
    s[1] = b;
    s[2] = c;
}

static int
meshm_cmp_comp(const void *pa, const void *pb)
{
    const MeshComp *a = pa, *b = pb;
    return (a->area_mm2 < b->area_mm2) - (a->area_mm2 > b->area_mm2);
}

/* Is vertex v's fan one path or one cycle?  Scratch holds 4 * degree. */
static bool
meshm_vertex_ok(const MeshmWork *w, const Mesh *m, uint32_t v, uint32_t *scr)
{
    uint32_t t0 = w->tstart[v], nt = w->tstart[v + 1] - t0;
    if (nt <= 1) {
        return true;
    }
    /* link edges a -> b of triangles (v, a, b); link vertices get local ids */
    uint32_t *ids = scr, *par = scr + 2 * nt, nl = 0;
    uint32_t deg[64];
    bool small = 2 * nt <= 64;
    for (uint32_t k = 0; k < nt; k++) {
        const uint32_t *t = m->tri + 3 * (size_t)w->tlist[t0 + k];
        int p = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
        uint32_t ab[2] = { t[(p + 1) % 3], t[(p + 2) % 3] }, loc[2];
        for (int s = 0; s < 2; s++) {
            uint32_t j = 0;
            while (j < nl && ids[j] != ab[s]) {
                j++;
            }
            if (j == nl) {
                ids[nl] = ab[s];
                par[nl] = nl;
                if (small) {
                    deg[nl] = 0;
                }
                nl++;
            }
            loc[s] = j;
        }
        meshm_join(par, loc[0], loc[1]);
        if (small && (++deg[loc[0]] > 2 || ++deg[loc[1]] > 2)) {
            return false;
        }
    }
    for (uint32_t j = 1; j < nl; j++) {
        if (meshm_find(par, j) != meshm_find(par, 0)) {
            return false;
        }
    }
    return true;
}

static int
meshm_run(MeshComp **comps, long *n_comps, MeshMeasure *mm, const Mesh *m, Err *e)
{
    memset(mm, 0, sizeof *mm);
    mm->closed = mm->manifold = mm->oriented = true;
    size_t nv = m->n_vert, nt = m->n_tri;
    for (size_t t = 0; t < 3 * nt; t++) {
        if (m->tri[t] >= nv) {
            return err_set(e, ERR_FORMAT, "mesh triangle %zu refers to vertex %u of %zu",
                           t / 3, m->tri[t], nv);
        }
    }
    if (comps) {
        *comps = NULL;
        *n_comps = 0;
    }
    if (nt == 0) {
        return ERR_OK;
    }
    if (nt > UINT32_MAX / 3) {
        return err_set(e, ERR_RANGE, "mesh has %zu triangles; at most 2^32 / 3 can be measured",
                       nt);
    }
    MeshmWork w;
    memset(&w, 0, sizeof w);
    if (!(w.uf = alloc_array(nv, 4, "mesh measure", e)) ||
        !(w.uf2 = alloc_array(nv, 4, "mesh measure", e)) ||
        !(w.comp = alloc_array(nv, 4, "mesh measure", e)) ||
        !(w.ostart = alloc_zero(nv + 1, 4, "mesh measure", e)) ||
        !(w.odst = alloc_array(3 * nt, 4, "mesh measure", e)) ||
        !(w.tstart = alloc_zero(nv + 1, 4, "mesh measure", e)) ||
        !(w.tlist = alloc_array(3 * nt, 4, "mesh measure", e))) {
        meshm_work_free(&w);
        return ERR_NOMEM;
    }
    for (uint32_t v = 0; v < nv; v++) {
        w.uf[v] = w.uf2[v] = v;
    }
    for (size_t t = 0; t < nt; t++) {
        const uint32_t *tr = m->tri + 3 * t;
        meshm_join(w.uf, tr[0], tr[1]);
        meshm_join(w.uf, tr[1], tr[2]);
        for (int k = 0; k < 3; k++) {
            w.ostart[tr[k] + 1]++;
        }
    }
    for (size_t v = 0; v < nv; v++) {
        w.ostart[v + 1] += w.ostart[v];
        w.tstart[v + 1] = w.ostart[v + 1];
    }
    /* fill: use comp[] as the running cursor, then reset */
    for (size_t v = 0; v < nv; v++) {
        w.comp[v] = w.ostart[v];
    }
    for (size_t t = 0; t < nt; t++) {
        const uint32_t *tr = m->tri + 3 * t;
        for (int k = 0; k < 3; k++) {
            uint32_t c = w.comp[tr[k]]++;
            w.odst[c] = tr[(k + 1) % 3];
            w.tlist[c] = (uint32_t)t;
        }
    }
    /* number the components by root; vertices used */
    long nc = 0;
    for (uint32_t v = 0; v < nv; v++) {
        w.comp[v] = UINT32_MAX;
    }
    for (uint32_t v = 0; v < nv; v++) {
        if (w.ostart[v + 1] > w.ostart[v]) {
            uint32_t r = meshm_find(w.uf, v);
            if (w.comp[r] == UINT32_MAX) {
                w.comp[r] = (uint32_t)nc++;
            }
        }
    }
    MeshComp *cs = alloc_zero((size_t)nc, sizeof *cs, "mesh components", e);
    if (!cs) {
        meshm_work_free(&w);
        return ERR_NOMEM;
    }
    for (long k = 0; k < nc; k++) {
        for (int i = 0; i < 3; i++) {
            cs[k].bbox_min[i] = INFINITY;
            cs[k].bbox_max[i] = -INFINITY;
        }
    }
    for (int i = 0; i < 3; i++) {
        mm->bbox_min[i] = INFINITY;
        mm->bbox_max[i] = -INFINITY;
    }
    uint32_t maxdeg = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t deg = w.ostart[v + 1] - w.ostart[v];
        if (!deg) {
            continue;
        }
        maxdeg = deg > maxdeg ? deg : maxdeg;
        MeshComp *c = &cs[w.comp[meshm_find(w.uf, v)]];
        c->n_vert++;
        mm->vertices_used++;
        const float *p = m->pos + 3 * (size_t)v;
        if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
            mm->nonfinite++;
        }
        for (int i = 0; i < 3; i++) {
            c->bbox_min[i] = fmin(c->bbox_min[i], p[i]);
            c->bbox_max[i] = fmax(c->bbox_max[i], p[i]);
        }
    }
    /* edges */
    for (uint32_t u = 0; u < nv; u++) {
        for (uint32_t k = w.ostart[u]; k < w.ostart[u + 1]; k++) {
            uint32_t v = w.odst[k];
            bool first = true;
            for (uint32_t j = w.ostart[u]; j < k; j++) {
                first &= w.odst[j] != v;
            }
            if (!first) {
                continue;
            }
            long cvu = meshm_count(&w, v, u);
            if (!(u < v || cvu == 0)) {
                continue;
            }
            long cuv = meshm_count(&w, u, v), mult = cuv + cvu;
            MeshComp *c = &cs[w.comp[meshm_find(w.uf, u)]];
            c->n_edge++;
            mm->edges++;
            if (mult == 1) {
                mm->boundary_edges++;
                c->closed = true;   /* marks "has boundary" for now */
                meshm_join(w.uf2, u, v);
            } else if (mult == 2) {
                if (cuv != 1) {
                    mm->misoriented_edges++;
                }
            } else {
                mm->nonmanifold_edges++;
            }
        }
    }
    /* vertex fans */
    uint32_t *scr = alloc_array(4 * (size_t)maxdeg + 4, 4, "mesh measure", e);
    if (!scr) {
        alloc_free(cs);
        meshm_work_free(&w);
        return ERR_NOMEM;
    }
    for (uint32_t v = 0; v < nv; v++) {
        if (w.ostart[v + 1] > w.ostart[v] && !meshm_vertex_ok(&w, m, v, scr)) {
            mm->nonmanifold_vertices++;
        }
    }
    /* boundary loops: classes of boundary-edge endpoints (uf2) */
    uint8_t *onb = alloc_zero(nv, 1, "mesh measure", e);
    if (!onb) {
        alloc_free(scr);
        alloc_free(cs);
        meshm_work_free(&w);
        return ERR_NOMEM;
    }
    for (uint32_t v = 0; v < nv; v++) {
        if (w.uf2[v] != v) {
            onb[v] = 1;
            onb[meshm_find(w.uf2, v)] = 1;
        }
    }
    for (uint32_t v = 0; v < nv; v++) {
        if (onb[v] && w.uf2[v] == v) {
            cs[w.comp[meshm_find(w.uf, v)]].boundary_loops++;
        }
    }
    alloc_free(onb);
    alloc_free(scr);
    /* triangles: area, volume about the box centre, degenerate, duplicate */
    double ref[3];
    for (long k = 0; k < nc; k++) {
        for (int i = 0; i < 3; i++) {
            mm->bbox_min[i] = fmin(mm->bbox_min[i], cs[k].bbox_min[i]);
            mm->bbox_max[i] = fmax(mm->bbox_max[i], cs[k].bbox_max[i]);
        }
    }
    for (int i = 0; i < 3; i++) {
        ref[i] = 0.5 * (mm->bbox_min[i] + mm->bbox_max[i]);
        ref[i] = isfinite(ref[i]) ? ref[i] : 0;
    }
    for (size_t t = 0; t < nt; t++) {
        const uint32_t *tr = m->tri + 3 * t;
        const float *a = m->pos + 3 * (size_t)tr[0], *b = m->pos + 3 * (size_t)tr[1];
        const float *c = m->pos + 3 * (size_t)tr[2];
        MeshComp *cp = &cs[w.comp[meshm_find(w.uf, tr[0])]];
        cp->n_tri++;
        double ar = meshm_tri_area(a, b, c);
        cp->area_mm2 += ar;
        if (!(ar > 0) || tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2]) {
            mm->degenerate++;
        }
        double p[3][3];
        for (int i = 0; i < 3; i++) {
            p[0][i] = a[i] - ref[i];
            p[1][i] = b[i] - ref[i];
            p[2][i] = c[i] - ref[i];
        }
        cp->volume_mm3 += (p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
                           p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                           p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0])) / 6.0;
        /* duplicates: another triangle at the lowest vertex with the same set */
        uint32_t s[3];
        meshm_sort3(tr, s);
        for (uint32_t k = w.tstart[s[0]]; k < w.tstart[s[0] + 1]; k++) {
            uint32_t o = w.tlist[k];
            if (o >= t) {
                continue;
            }
            uint32_t q[3];
            meshm_sort3(m->tri + 3 * (size_t)o, q);
            if (q[0] == s[0] && q[1] == s[1] && q[2] == s[2]) {
                mm->duplicate++;
                break;
            }
        }
    }
    for (long k = 0; k < nc; k++) {
        MeshComp *c = &cs[k];
        c->closed = !c->closed;
        c->euler = c->n_vert - c->n_edge + c->n_tri;
        c->genus = (2 - c->euler - c->boundary_loops) / 2;
        if (!c->closed) {
            c->volume_mm3 = 0;
        }
        mm->area_mm2 += c->area_mm2;
        mm->volume_mm3 += c->volume_mm3;
        mm->euler += c->euler;
        mm->genus_total += c->genus;
        mm->closed_components += c->closed;
    }
    mm->components = nc;
    mm->closed = mm->boundary_edges == 0 && mm->nonmanifold_edges == 0;
    mm->manifold = mm->nonmanifold_edges == 0 && mm->nonmanifold_vertices == 0;
    mm->oriented = mm->misoriented_edges == 0 && mm->nonmanifold_edges == 0;
    meshm_work_free(&w);
    if (comps) {
        qsort(cs, (size_t)nc, sizeof *cs, meshm_cmp_comp);
        *comps = cs;
        *n_comps = nc;
    } else {
        alloc_free(cs);
    }
    return ERR_OK;
}

int
meshm_measure(MeshMeasure *out, const Mesh *m, Err *e)
{
    return meshm_run(NULL, NULL, out, m, e);
}

int
meshm_components(MeshComp **comps, long *n_comps, MeshMeasure *out, const Mesh *m, Err *e)
{
    MeshMeasure tmp;
    return meshm_run(comps, n_comps, out ? out : &tmp, m, e);
}
