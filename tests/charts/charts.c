/* charts.c - speed-against-error charts for `make charts` (doc/accuracy.md).
 *   charts_run OUTDIR PEERS CH2 FATSLICE [iso|vren|section|filt|meas]
 * For each method: the median time of warm runs (ms of CPU, 1 thread)
 * against the error versus an exact answer, one curve per setting swept,
 * drawn with anamica's own plotting (plot.h) into OUTDIR/NAME.png; the
 * figures behind every chart are printed as markdown tables.  PEERS: a file
 * of peer lines written by tests/charts/peers.py ("iso PHANTOM N PEER MS
 * AREA_ERR VOL_ERR"); missing = no peer points.  CH2, FATSLICE: the
 * samples; missing = that chart skipped.  The last argument runs one group. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/filt.h"
#include "alg/iso.h"
#include "alg/meas.h"
#include "alg/meshm.h"
#include "alg/phantom.h"
#include "alg/section.h"
#include "alg/tf.h"
#include "alg/vren.h"
#include "alg/vren_acc.h"
#include "core/alloc.h"
#include "io/vio.h"
#include "show/out_png.h"
#include "show/plot.h"

#define CHARTS_W 960
#define CHARTS_H 640
#define CHARTS_PTS 16
#define CHARTS_PI 3.14159265358979323846

static const char *charts_dir;
static int charts_failed;

typedef struct Curve {
    char name[64];
    double x[CHARTS_PTS], y[CHARTS_PTS];
    int n;
    PlotStyle style;
} Curve;

/* Process CPU time: every method runs on 1 thread here, so this is its wall
 * time on a free core, and stays steady on a shared machine. */
static double
now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int
cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double
median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmp_d);
    return t[n / 2];
}

/* ms = median over 9 warm runs of the per-call time of the statements, each
 * run repeating them enough times to last about 5 ms (fast calls time well). */
#define CHARTS_TIME(ms, ...) \
    do { \
        double t_[9], a_ = now_ms(); \
        { __VA_ARGS__; } \
        double d_ = now_ms() - a_; \
        int in_ = d_ > 0 ? (int)ceil(5.0 / d_) : 10000; \
        in_ = in_ < 1 ? 1 : in_ > 10000 ? 10000 : in_; \
        for (int r_ = 0; r_ < 9; r_++) { \
            a_ = now_ms(); \
            for (int q_ = 0; q_ < in_; q_++) { \
                __VA_ARGS__; \
            } \
            t_[r_] = (now_ms() - a_) / in_; \
        } \
        (ms) = median(t_, 9); \
    } while (0)

static void
die(const char *what, const Err *e)
{
    fprintf(stderr, "charts: %s: %s\n", what, e->msg);
    exit(1);
}

static void
curve_add(Curve *c, double x, double y)
{
    if (c->n < CHARTS_PTS) {
        c->x[c->n] = x;
        c->y[c->n] = y;
        c->n++;
    }
}

/* Draws the curves (x = time) into charts_dir/name.png. */
static void
chart_write(const char *name, const char *title, const char *xlabel, const char *ylabel,
            Curve *c, int nc, bool xlog, bool ylog)
{
    Plot p;
    Err e;
    err_clear(&e);
    plot_init(&p);
    p.title = title;
    p.xlabel = xlabel;
    p.ylabel = ylabel;
    p.xlog = xlog;
    p.ylog = ylog;
    for (int i = 0; i < nc; i++) {
        if (c[i].n > 0 && plot_add(&p, c[i].name, c[i].x, c[i].y, c[i].n, c[i].style, &e)) {
            die(name, &e);
        }
    }
    /* a margin around the data so no point sits on the frame */
    double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
    for (int i = 0; i < nc; i++) {
        for (int k = 0; k < c[i].n; k++) {
            if (isfinite(c[i].x[k]) && isfinite(c[i].y[k]) && (!xlog || c[i].x[k] > 0) &&
                (!ylog || c[i].y[k] > 0)) {
                xl = fmin(xl, c[i].x[k]);
                xh = fmax(xh, c[i].x[k]);
                yl = fmin(yl, c[i].y[k]);
                yh = fmax(yh, c[i].y[k]);
            }
        }
    }
    if (xl < xh) {
        p.xmin = xlog ? xl / 1.25 : xl - 0.05 * (xh - xl);
        p.xmax = xlog ? xh * 1.25 : xh + 0.05 * (xh - xl);
    }
    if (yl < yh) {
        p.ymin = ylog ? yl / 2 : yl - 0.05 * (yh - yl);
        p.ymax = ylog ? yh * 8 : yh + 0.3 * (yh - yl);   /* room for the legend */
    }
    Pix *px = NULL;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.png", charts_dir, name);
    if (plot_render(&px, &p, CHARTS_W, CHARTS_H, &e) ||
        out_png_write(path, px, "make charts (tests/charts/charts.c)", &e)) {
        fprintf(stderr, "charts: %s: %s\n", path, e.msg);
        charts_failed = 1;
    } else {
        printf("wrote %s\n", path);
    }
    pix_free(px);
}

/* ---- isosurfaces ---------------------------------------------------- */

static void
peers_iso(Curve *c, const char *peers, const char *phantom, const char *peer, int area)
{
    FILE *f = peers ? fopen(peers, "r") : NULL;
    if (!f) {
        return;
    }
    char line[256];
    while (fgets(line, sizeof line, f)) {
        char ph[32], pe[32];
        int n;
        double ms, ea, ev;
        if (sscanf(line, "iso %31s %d %31s %lf %lf %lf", ph, &n, pe, &ms, &ea, &ev) == 6 &&
            !strcmp(ph, phantom) && !strcmp(pe, peer)) {
            curve_add(c, ms, area ? ea : ev);
        }
    }
    fclose(f);
}

static void
chart_iso(PhantomKind kind, const char *peers)
{
    static const int ns[] = { 16, 24, 32, 48, 64, 96, 128 };
    static const int steps[] = { 1, 2, 4 };
    const int nn = (int)(sizeof ns / sizeof ns[0]);
    const char *pname = phantom_name(kind);
    Curve c[8];
    memset(c, 0, sizeof c);
    for (int s = 0; s < 3; s++) {
        snprintf(c[s].name, sizeof c[s].name, "area, step %d", steps[s]);
        snprintf(c[3 + s].name, sizeof c[3 + s].name, "volume, step %d", steps[s]);
        c[s].style = c[3 + s].style = PLOT_LINESPOINTS;
    }
    printf("\n### isosurface: %s (100 mm box, 1 thread)\n\n", pname);
    printf("| n | step | ms | triangles | area rel. error | volume rel. error |\n");
    printf("|---|---|---|---|---|---|\n");
    for (int i = 0; i < nn; i++) {
        Err e;
        err_clear(&e);
        Vol *v = NULL;
        PhantomInfo info;
        if (phantom_make(&v, kind, ns[i], 100.0 / ns[i], &info, &e) || !vol_values(v, &e)) {
            die("phantom", &e);
        }
        for (int s = 0; s < 3; s++) {
            IsoOpts o;
            iso_opts_default(&o);
            o.level = info.level;
            o.step = steps[s];
            o.threads = 1;
            Mesh m;
            mesh_init(&m);
            double ms;
            CHARTS_TIME(ms, mesh_done(&m);
                        if (iso_extract(&m, v, &o, NULL, &e)) {
                            die("iso_extract", &e);
                        });
            MeshMeasure mm;
            if (meshm_measure(&mm, &m, &e)) {
                die("meshm_measure", &e);
            }
            /* a preview grid can end before the last sample and cut the
             * surface open: no volume then */
            double ea = m.n_tri ? fabs(mm.area_mm2 - info.area_mm2) / info.area_mm2 : NAN;
            double ev = mm.closed && m.n_tri
                ? fabs(mm.volume_mm3 - info.volume_mm3) / info.volume_mm3 : NAN;
            printf("| %d | %d | %.2f | %zu | %.2e | %.2e |\n", ns[i], steps[s], ms, m.n_tri,
                   ea, ev);
            curve_add(&c[s], ms, ea);
            curve_add(&c[3 + s], ms, ev);
            mesh_done(&m);
        }
        vol_unref(v);
    }
    /* peers: area only (the legend holds 8 series) */
    snprintf(c[6].name, sizeof c[6].name, "skimage area");
    snprintf(c[7].name, sizeof c[7].name, "vtkFlyingEdges3D area");
    c[6].style = c[7].style = PLOT_POINTS;
    peers_iso(&c[6], peers, pname, "skimage", 1);
    peers_iso(&c[7], peers, pname, "vtk", 1);
    for (int k = 6; k < 8; k++) {
        if (c[k].n) {
            printf("\n%s points (ms, area error):", c[k].name);
            for (int i = 0; i < c[k].n; i++) {
                printf(" (%.2f, %.2e)", c[k].x[i], c[k].y[i]);
            }
            printf("\n");
        }
    }
    char name[64], title[128];
    snprintf(name, sizeof name, "iso_%s", pname);
    snprintf(title, sizeof title, "Isosurface of the %s phantom: n = 16..128 per curve", pname);
    chart_write(name, title, "time per extraction (ms, 1 thread)",
                "relative error vs exact", c, 8, true, true);
}

/* ---- volume rendering ------------------------------------------------ */

static double
vren_time(Img **out, Vol *v, const VrenOpts *o, int reps)
{
    double t[8];
    Img *im = NULL;
    Err e;
    err_clear(&e);
    for (int r = 0; r <= reps; r++) {
        img_free(im);
        im = NULL;
        double t0 = now_ms();
        if (vren_render(&im, NULL, v, o, NULL, &e)) {
            die("vren_render", &e);
        }
        if (r > 0) {
            t[r - 1] = now_ms() - t0;
        }
    }
    *out = im;
    return median(t, reps);
}

static void
chart_vren(const char *ch2)
{
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    if (vio_read(&v, ch2, NULL, &e)) {
        printf("\nvolume rendering: skipped (%s)\n", e.msg);
        return;
    }
    double vmin, vmax;
    vol_range(v, &vmin, &vmax);
    VrenOpts o;
    vren_opts_default(&o);
    if (tf_preset(&o.tf, "skin", false, vmin, vmax, &e)) {
        die("tf_preset", &e);
    }
    o.view.w = o.view.h = 256;
    o.threads = 1;
    /* the min/max bricks are made once per volume (as the TUI does), not
     * per frame: the chart times the frames */
    VrenBricks *br = NULL;
    if (vren_bricks_new(&br, v, &e)) {
        die("vren_bricks_new", &e);
    }
    o.bricks = br;
    Img *ref = NULL;
    o.step = 0.1;
    double rms = vren_time(&ref, v, &o, 1);
    printf("\n### volume rendering: ch2, skin preset, 256x256, 1 thread\n\n");
    printf("reference: step 0.1 voxel, %.0f ms\n\n", rms);
    printf("| step (voxels) | preview | ms | RMSE (0..255) | PSNR dB |\n");
    printf("|---|---|---|---|---|\n");
    static const double steps[] = { 0.25, 0.5, 0.75, 1, 1.5, 2 };
    static const int prev[] = { 1, 2, 4 };
    Curve c[3];
    memset(c, 0, sizeof c);
    for (int p = 0; p < 3; p++) {
        snprintf(c[p].name, sizeof c[p].name, "preview %d, step 0.25..2 voxels", prev[p]);
        c[p].style = PLOT_LINESPOINTS;
        for (int s = 0; s < 6; s++) {
            o.step = steps[s] * v->spacing[0];
            o.preview = prev[p];
            Img *im = NULL;
            double ms = vren_time(&im, v, &o, 5);
            double r = vren_rmse(im, ref, &o.tf);
            printf("| %g | %d | %.1f | %.3f | %.1f |\n", steps[s], prev[p], ms, r,
                   r > 0 ? 20 * log10(255 / r) : INFINITY);
            curve_add(&c[p], ms, r);
            img_free(im);
        }
    }
    img_free(ref);
    vren_bricks_free(br);
    vol_unref(v);
    chart_write("vren_ch2", "Volume rendering (ch2, skin, 256x256) vs step 0.1 voxel",
                "time per frame (ms, 1 thread)", "RMSE (8-bit RGB levels)", c, 3, true, true);
}

/* ---- sections --------------------------------------------------------- */

static double sect_k[3];

static double
sect_field(const double p[3])
{
    return sin(sect_k[0] * p[0]) * cos(sect_k[1] * p[1]) * sin(sect_k[2] * p[2]);
}

/* Bilinear value of a grey image at (x, y); NaN when a neighbour is. */
static double
img_bilinear(const Img *im, double x, double y)
{
    int x0 = (int)floor(x), y0 = (int)floor(y);
    if (x0 < 0 || y0 < 0 || x0 + 1 >= im->w || y0 + 1 >= im->h) {
        return NAN;
    }
    double fx = x - x0, fy = y - y0;
    double a = img_get(im, x0, y0, 0), b = img_get(im, x0 + 1, y0, 0);
    double c = img_get(im, x0, y0 + 1, 0), d = img_get(im, x0 + 1, y0 + 1, 0);
    return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

static void
chart_section(void)
{
    static const double lambda[] = { 16, 32 };
    static const double sp[] = { 0.25, 0.5, 1, 1.5, 2, 3, 4 };
    Curve c[4];
    memset(c, 0, sizeof c);
    printf("\n### sections: sin(ax)cos(by)sin(cz) on a 96^3 volume of 1 mm voxels, "
           "oblique plane, normal (1, 2, 3)\n\n");
    printf("| wavelength mm | spacing mm | pixels | ms | max err at pixels | "
           "RMS at pixels | max err between pixels |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (int l = 0; l < 2; l++) {
        Err e;
        err_clear(&e);
        /* wavelengths lambda, 1.25 lambda, 1.5 lambda along x, y, z */
        sect_k[0] = 2 * CHARTS_PI / lambda[l];
        sect_k[1] = 2 * CHARTS_PI / (1.25 * lambda[l]);
        sect_k[2] = 2 * CHARTS_PI / (1.5 * lambda[l]);
        size_t dim[3] = { 96, 96, 96 };
        Vol *v = vol_new(VOL_F32, dim, "charts field", &e);
        if (!v) {
            die("vol_new", &e);
        }
        vol_spacing_set(v, 1, 1, 1);
        float *f = v->data;
        for (size_t k = 0; k < 96; k++) {
            for (size_t j = 0; j < 96; j++) {
                for (size_t i = 0; i < 96; i++) {
                    double ijk[3] = { (double)i, (double)j, (double)k }, p[3];
                    vol_index_to_ras(v, ijk, p);
                    f[vol_index(v, i, j, k)] = (float)sect_field(p);
                }
            }
        }
        snprintf(c[2 * l].name, sizeof c[2 * l].name, "at pixels, wavelength %g mm", lambda[l]);
        snprintf(c[2 * l + 1].name, sizeof c[2 * l + 1].name, "between pixels, wavelength %g mm",
                 lambda[l]);
        c[2 * l].style = c[2 * l + 1].style = PLOT_LINESPOINTS;
        SectPlane pl;
        double p0[3] = { 47.5, 47.5, 47.5 }, nrm[3] = { 1, 2, 3 };
        if (section_plane_normal(&pl, p0, nrm, &e)) {
            die("section_plane_normal", &e);
        }
        for (int s = 0; s < (int)(sizeof sp / sizeof sp[0]); s++) {
            SectOpts o;
            section_opts_default(&o);
            o.spacing = sp[s];
            o.threads = 1;
            Img *im = NULL;
            double ms;
            CHARTS_TIME(ms, img_free(im); im = NULL;
                        if (section_extract(&im, v, &pl, &o, NULL, NULL, &e)) {
                            die("section_extract", &e);
                        });
            double emax = 0, esq = 0, ebet = 0;
            size_t cnt = 0;
            for (int y = 0; y < im->h; y++) {
                for (int x = 0; x < im->w; x++) {
                    double val = img_get(im, x, y, 0);
                    if (!isfinite(val)) {
                        continue;
                    }
                    double q[3];
                    for (int a = 0; a < 3; a++) {
                        q[a] = im->org[a] + x * im->ux[a] + y * im->uy[a];
                    }
                    double d = fabs(val - sect_field(q));
                    emax = d > emax ? d : emax;
                    esq += d * d;
                    cnt++;
                    /* what a viewer shows between pixels: bilinear in the image */
                    double bv = img_bilinear(im, x + 0.5, y + 0.5);
                    if (isfinite(bv)) {
                        for (int a = 0; a < 3; a++) {
                            q[a] = im->org[a] + (x + 0.5) * im->ux[a] + (y + 0.5) * im->uy[a];
                        }
                        d = fabs(bv - sect_field(q));
                        ebet = d > ebet ? d : ebet;
                    }
                }
            }
            double erms = cnt ? sqrt(esq / (double)cnt) : NAN;
            printf("| %g | %g | %dx%d | %.3f | %.2e | %.2e | %.2e |\n", lambda[l], sp[s], im->w,
                   im->h, ms, emax, erms, ebet);
            curve_add(&c[2 * l], ms, emax);
            curve_add(&c[2 * l + 1], ms, ebet);
            img_free(im);
        }
        vol_unref(v);
    }
    chart_write("section_spacing",
                "Oblique section, pixel spacing 4..0.25 mm (1 mm voxels)",
                "time per section (ms, 1 thread)", "max error (field amplitude 1)", c, 4, true,
                true);
}

/* ---- 2-D filters ------------------------------------------------------- */

static Img *
img_from_vol(const Vol *v, Err *e)
{
    Img *im = img_new((int)v->dim[0], (int)v->dim[1], 1, e);
    if (!im) {
        return NULL;
    }
    for (size_t i = 0; i < v->dim[0] * v->dim[1]; i++) {
        im->data[i] = (float)vol_value_at(v, i);
    }
    return im;
}

static double
img_maxdiff(const Img *a, const Img *b)
{
    double m = 0;
    for (size_t i = 0; i < (size_t)a->w * (size_t)a->h; i++) {
        double d = fabs((double)a->data[i] - (double)b->data[i]);
        m = d > m ? d : m;
    }
    return m;
}

static void
chart_filt(const char *slice)
{
    static const double sig[] = { 1, 2, 4 };
    static const double tr[] = { 1, 1.5, 2, 2.5, 3, 3.5, 4, 5 };
    const int ntr = (int)(sizeof tr / sizeof tr[0]);
    Err e;
    err_clear(&e);
    Vol *sv = NULL;
    Img *real = NULL;
    if (vio_read(&sv, slice, NULL, &e) || !(real = img_from_vol(sv, &e))) {
        printf("\nfilters: skipped (%s)\n", e.msg);
        vol_unref(sv);
        return;
    }
    double lo, hi;
    img_range(real, &lo, &hi);
    /* timing on the slice tiled 2 x 2: the size of a CT slice */
    Img *big = img_new(2 * real->w, 2 * real->h, 1, &e);
    if (!big) {
        die("img_new", &e);
    }
    for (int y = 0; y < big->h; y++) {
        for (int x = 0; x < big->w; x++) {
            *img_px(big, x, y) = img_get(real, x % real->w, y % real->h, 0);
        }
    }
    Img *imp = img_new(161, 161, 1, &e);
    if (!imp) {
        die("img_new", &e);
    }
    imp->data[80 * 161 + 80] = 1;
    Curve c[6];
    memset(c, 0, sizeof c);
    printf("\n### Gaussian filter: truncation vs trunc 8 (%dx%d MRI slice; impulse 161x161)\n\n",
           real->w, real->h);
    printf("| sigma px | trunc sigma | radius | ms (512x512) | impulse max err / peak | "
           "slice max err / range |\n");
    printf("|---|---|---|---|---|---|\n");
    for (int s = 0; s < 3; s++) {
        Img *ri = NULL, *rr = NULL;
        if (filt_gauss_trunc(&ri, imp, sig[s], 8, 1, &e) ||
            filt_gauss_trunc(&rr, real, sig[s], 8, 1, &e)) {
            die("filt_gauss_trunc", &e);
        }
        double peak = ri->data[80 * 161 + 80];
        snprintf(c[s].name, sizeof c[s].name, "impulse, sigma %g px", sig[s]);
        snprintf(c[3 + s].name, sizeof c[3 + s].name, "MRI slice, sigma %g px", sig[s]);
        c[s].style = c[3 + s].style = PLOT_LINESPOINTS;
        for (int k = 0; k < ntr; k++) {
            Img *oi = NULL, *orl = NULL;
            double ms;
            CHARTS_TIME(ms, img_free(orl); orl = NULL;
                        if (filt_gauss_trunc(&orl, big, sig[s], tr[k], 1, &e)) {
                            die("filt_gauss_trunc", &e);
                        });
            img_free(orl);
            orl = NULL;
            if (filt_gauss_trunc(&orl, real, sig[s], tr[k], 1, &e) ||
                filt_gauss_trunc(&oi, imp, sig[s], tr[k], 1, &e)) {
                die("filt_gauss_trunc", &e);
            }
            double ei = img_maxdiff(oi, ri) / peak, er = img_maxdiff(orl, rr) / (hi - lo);
            printf("| %g | %g | %d | %.3f | %.2e | %.2e |\n", sig[s], tr[k],
                   (int)ceil(tr[k] * sig[s]), ms, ei, er);
            curve_add(&c[s], ms, ei);
            curve_add(&c[3 + s], ms, er);
            img_free(oi);
            img_free(orl);
        }
        img_free(ri);
        img_free(rr);
    }
    img_free(imp);
    img_free(big);
    img_free(real);
    vol_unref(sv);
    chart_write("filt_gauss_trunc", "Gaussian filter, truncation 1..5 sigma vs 8 sigma",
                "time per filter, 512x512 float image (ms, 1 thread)",
                "max error (fraction of peak / range)", c, 6, true, true);
}

/* ---- volumetrics -------------------------------------------------------- */

static void
circle_pts(double *xy, int n, double r, double cx, double cy, double phase)
{
    for (int i = 0; i < n; i++) {
        double a = 2 * CHARTS_PI * (i + phase) / n;
        xy[2 * i] = cx + r * cos(a);
        xy[2 * i + 1] = cy + r * sin(a);
    }
}

static void
chart_stack(void)
{
    static const double ds[] = { 0.5, 1, 2, 3, 5, 7.5, 10 };
    static const int npts[] = { 16, 64 };
    const double R = 25;   /* sphere radius, mm */
    const double exact = 4.0 / 3.0 * CHARTS_PI * R * R * R;
    Curve c[2];
    memset(c, 0, sizeof c);
    printf("\n### stacked contours: sphere R = 25 mm, 1 mm pixels, contours = circles of "
           "the exact cross-section\n\n");
    printf("| points per contour | slice spacing mm | slices | ms | volume rel. error |\n");
    printf("|---|---|---|---|---|\n");
    for (int p = 0; p < 2; p++) {
        snprintf(c[p].name, sizeof c[p].name, "%d points per contour, spacing 10..0.5 mm",
                 npts[p]);
        c[p].style = PLOT_LINESPOINTS;
        for (int s = 0; s < (int)(sizeof ds / sizeof ds[0]); s++) {
            double d = ds[s];
            /* slices at z = (k + 1/2) d - (m d) / 2 ..., symmetric about the centre */
            int m = (int)floor(2 * R / d);
            while (m > 0 && fabs((m - 1) / 2.0 * d) >= R) {
                m--;
            }
            if (m < 1 || m > MEAS_MAX_CONTOURS) {
                continue;
            }
            double *xy = malloc(sizeof(double) * 2 * (size_t)npts[p] * (size_t)m);
            MeasContour *mc = malloc(sizeof *mc * (size_t)m);
            if (!xy || !mc) {
                exit(1);
            }
            for (int k = 0; k < m; k++) {
                double z = (k - (m - 1) / 2.0) * d;
                double r = sqrt(R * R - z * z);
                circle_pts(xy + 2 * npts[p] * k, npts[p], r, 40, 40, 0.37 * k);
                mc[k].slice = k;
                mc[k].xy = xy + 2 * npts[p] * k;
                mc[k].n = npts[p];
            }
            MeasStack st = { mc, m, 1, 1, d, 0 };
            MeasVolume mv = { 0 };
            Err e;
            err_clear(&e);
            double ms;
            CHARTS_TIME(ms, meas_volume_free(&mv);
                        if (meas_stack_volume(&mv, &st, &e)) {
                            die("meas_stack_volume", &e);
                        });
            double err = fabs(mv.volume_mm3 - exact) / exact;
            printf("| %d | %g | %d | %.4f | %.2e |\n", npts[p], d, m, ms, err);
            curve_add(&c[p], ms, err);
            meas_volume_free(&mv);
            free(xy);
            free(mc);
        }
    }
    chart_write("meas_stack_volume", "Stacked-contour volume of a sphere (R 25 mm)",
                "time per volume (ms, 1 thread)", "relative volume error", c, 2, true, true);
}

/* Shoelace area of a closed polyline. */
static double
poly_area(const double *xy, int n)
{
    double a = 0;
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n;
        a += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
    }
    return fabs(a) / 2;
}

static void
chart_bspline(void)
{
    static const int ns[] = { 4, 6, 8, 12, 16, 24, 32, 48, 64 };
    static const int per[] = { 1, 4, 16 };
    const double r = 20;
    const double exact = CHARTS_PI * r * r;
    Curve c[4];
    memset(c, 0, sizeof c);
    snprintf(c[0].name, sizeof c[0].name, "exact spline area (meas_area), 4..64 points");
    for (int k = 0; k < 3; k++) {
        snprintf(c[1 + k].name, sizeof c[1 + k].name, "polygon of %d sample%s per piece",
                 per[k], per[k] > 1 ? "s" : "");
    }
    for (int k = 0; k < 4; k++) {
        c[k].style = PLOT_LINESPOINTS;
    }
    printf("\n### B-spline area of a circle, r = 20 px, points on the circle\n\n");
    printf("| points | method | us | area rel. error |\n|---|---|---|---|\n");
    for (int i = 0; i < (int)(sizeof ns / sizeof ns[0]); i++) {
        double xy[2 * 64];
        circle_pts(xy, ns[i], r, 50, 50, 0);
        Err e;
        err_clear(&e);
        double a = 0, ms;
        CHARTS_TIME(ms, if (meas_area(&a, NULL, xy, ns[i], 1, 1, &e)) {
                            die("meas_area", &e);
                        });
        double err = fabs(a - exact) / exact;
        printf("| %d | spline (Green) | %.2f | %.2e |\n", ns[i], ms * 1e3, err);
        curve_add(&c[0], ms, err);
        for (int k = 0; k < 3; k++) {
            double pa = 0;
            CHARTS_TIME(ms, BSpline *s = NULL; double *pts = NULL; int np = 0;
                        if (bspline_fit(&s, xy, ns[i], &e) ||
                            bspline_sample(s, per[k], &pts, &np, &e)) {
                            die("bspline", &e);
                        }
                        pa = poly_area(pts, np);
                        alloc_free(pts);
                        bspline_free(s));
            err = fabs(pa - exact) / exact;
            printf("| %d | polygon, %d per piece | %.2f | %.2e |\n", ns[i], per[k], ms * 1e3,
                   err);
            curve_add(&c[1 + k], ms, err);
        }
    }
    chart_write("bspline_area", "Area of a circle (r 20 px) from 4..64 points",
                "time per area (ms, 1 thread)", "relative area error", c, 4, true, true);
}

int
main(int argc, char **argv)
{
    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: charts_run OUTDIR PEERS CH2 FATSLICE [only]\n");
        return 2;
    }
    charts_dir = argv[1];
    const char *only = argc == 6 ? argv[5] : "";
    bool all = !*only;
    if (all || !strcmp(only, "iso")) {
        chart_iso(PHANTOM_SPHERE, argv[2]);
        chart_iso(PHANTOM_TORUS, argv[2]);
    }
    if (all || !strcmp(only, "vren")) {
        chart_vren(argv[3]);
    }
    if (all || !strcmp(only, "section")) {
        chart_section();
    }
    if (all || !strcmp(only, "filt")) {
        chart_filt(argv[4]);
    }
    if (all || !strcmp(only, "meas")) {
        chart_stack();
        chart_bspline();
    }
    return charts_failed;
}
