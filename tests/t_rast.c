/* Tests of the surface rasteriser: fill rule, depth, orientation, shading, limits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alg/rast.h"
#include "core/alloc.h"
#include "core/pix.h"
#include "show/out_png.h"
#include "t.h"

/* --- test meshes ---------------------------------------------------------- */

static void
add_v(Mesh *m, double x, double y, double z, const double *n)
{
    float p[3] = { (float)x, (float)y, (float)z };
    float fn[3] = { n ? (float)n[0] : 0, n ? (float)n[1] : 0, n ? (float)n[2] : 0 };
    T_CHECK(mesh_vert_add(m, p, fn, NULL) >= 0);
}

/* A triangle (a, b, c), wound counter-clockwise seen from outside: its
 * normal points away from the point `inside` (for convex shapes). */
static void
add_t_out(Mesh *m, uint32_t a, uint32_t b, uint32_t c, const double inside[3])
{
    const float *p = m->pos;
    double e1[3], e2[3], d[3];
    for (int j = 0; j < 3; j++) {
        e1[j] = p[3 * b + j] - p[3 * a + j];
        e2[j] = p[3 * c + j] - p[3 * a + j];
        d[j] = p[3 * a + j] - inside[j];
    }
    double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                    e1[0] * e2[1] - e1[1] * e2[0] };
    bool flip = n[0] * d[0] + n[1] * d[1] + n[2] * d[2] < 0;
    T_EQ(mesh_tri_add(m, a, flip ? c : b, flip ? b : c, NULL), ERR_OK);
}

/* Axis-aligned box, outward, normals zero (flat shading). */
static void
mk_box(Mesh *m, double x0, double y0, double z0, double x1, double y1, double z1)
{
    mesh_init(m);
    for (int k = 0; k < 8; k++) {
        add_v(m, k & 1 ? x1 : x0, k & 2 ? y1 : y0, k & 4 ? z1 : z0, NULL);
    }
    static const uint32_t f[6][4] = { { 0, 2, 6, 4 }, { 1, 3, 7, 5 }, { 0, 1, 5, 4 },
                                      { 2, 3, 7, 6 }, { 0, 1, 3, 2 }, { 4, 5, 7, 6 } };
    double c[3] = { (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2 };
    for (int i = 0; i < 6; i++) {
        add_t_out(m, f[i][0], f[i][1], f[i][2], c);
        add_t_out(m, f[i][0], f[i][2], f[i][3], c);
    }
}

/* UV sphere with outward normals. */
static void
mk_sphere(Mesh *m, double cx, double cy, double cz, double r, int nu, int nv)
{
    mesh_init(m);
    for (int j = 0; j <= nv; j++) {
        double th = M_PI * j / nv;
        for (int i = 0; i < nu; i++) {
            double ph = 2 * M_PI * i / nu;
            double n[3] = { sin(th) * cos(ph), sin(th) * sin(ph), cos(th) };
            add_v(m, cx + r * n[0], cy + r * n[1], cz + r * n[2], n);
        }
    }
    double c[3] = { cx, cy, cz };
    for (int j = 0; j < nv; j++) {
        for (int i = 0; i < nu; i++) {
            uint32_t a = (uint32_t)(j * nu + i), b = (uint32_t)(j * nu + (i + 1) % nu);
            uint32_t d = a + (uint32_t)nu, e = b + (uint32_t)nu;
            if (j > 0) {
                add_t_out(m, a, b, e, c);
            }
            if (j < nv - 1) {
                add_t_out(m, a, e, d, c);
            }
        }
    }
}

/* A square in the coronal plane y = y0 (facing anterior), |x|, |z| <= a. */
static void
mk_square(Mesh *m, double a, double y0)
{
    mesh_init(m);
    add_v(m, -a, y0, -a, NULL);
    add_v(m, a, y0, -a, NULL);
    add_v(m, a, y0, a, NULL);
    add_v(m, -a, y0, a, NULL);
    double out[3] = { 0, y0 - 1, 0 };
    add_t_out(m, 0, 1, 2, out);
    add_t_out(m, 0, 2, 3, out);
}

static void
scene1(RastScene *s, RastMesh *rm, const Mesh *m, int w, int h)
{
    rast_scene_default(s);
    rm->mesh = m;
    rm->rgb[0] = 200;
    rm->rgb[1] = 180;
    rm->rgb[2] = 160;
    s->meshes = rm;
    s->n_meshes = 1;
    s->view.w = w;
    s->view.h = h;
    s->threads = 2;
}

static bool
px_bg(const Img *im, int x, int y, const uint8_t bg[3])
{
    return img_get(im, x, y, 0) == bg[0] && img_get(im, x, y, 1) == bg[1] &&
           img_get(im, x, y, 2) == bg[2];
}

static void
save_png(const Img *im, const char *name)
{
    Err e;
    Pix *p = pix_from_img(im, 0, 255, &e);
    T_CHECK(p != NULL);
    if (p) {
        const char *dir = getenv("T_RAST_PNG");
        if (dir) {
            char path[512];
            snprintf(path, sizeof path, "%s/%s", dir, name);
            out_png_write(path, p, NULL, &e);
        } else {
            out_png_write(t_tmp(name), p, NULL, &e);
        }
    }
    pix_free(p);
}

/* --- the fill rule ------------------------------------------------------ */

static void
rast_fill_square_two_triangles(void)
{
    /* the square (2.5, 2.5)-(6.5, 6.5): its edges and diagonal run through
     * pixel centres; top-left rule: the top and left edges belong to it */
    float xy[] = { 2.5f, 2.5f, 6.5f, 2.5f, 6.5f, 6.5f, 2.5f, 6.5f };
    uint32_t tri[] = { 0, 1, 2, 0, 2, 3 };
    uint32_t cnt[100] = { 0 };
    rast_cover_count(cnt, 10, 10, xy, tri, 2);
    for (int y = 0; y < 10; y++) {
        for (int x = 0; x < 10; x++) {
            int want = x >= 2 && x <= 5 && y >= 2 && y <= 5;
            if (cnt[y * 10 + x] != (uint32_t)want) {
                T_EQ(cnt[y * 10 + x], want);
                return;
            }
        }
    }
    /* the other winding and the other diagonal: the same pixels */
    uint32_t tri2[] = { 0, 3, 1, 1, 3, 2 };
    memset(cnt, 0, sizeof cnt);
    rast_cover_count(cnt, 10, 10, xy, tri2, 2);
    int n = 0;
    for (int i = 0; i < 100; i++) {
        T_CHECK(cnt[i] <= 1);
        n += (int)cnt[i];
    }
    T_EQ(n, 16);
    T_EQ(cnt[2 * 10 + 2], 1);
    T_EQ(cnt[6 * 10 + 6], 0);
}

/* A jittered grid of triangles over more than the screen: every pixel
 * centre is covered exactly once (no gaps, no double hits), also with
 * vertices on pixel centres and in fans around one vertex. */
static void
rast_fill_no_gaps_no_overlaps(void)
{
    enum { W = 61, H = 47, G = 14 };
    float *xy = malloc(sizeof(float) * 2 * (G + 1) * (G + 1) + 2 * sizeof(float) * 13);
    uint32_t *tri = malloc(sizeof(uint32_t) * 6 * G * G + 3 * 12 * sizeof(uint32_t));
    uint32_t *cnt = malloc(sizeof(uint32_t) * W * H);
    unsigned seed = 12345;
    for (int pass = 0; pass < 3; pass++) {
        for (int j = 0; j <= G; j++) {
            for (int i = 0; i <= G; i++) {
                seed = seed * 1103515245u + 12345u;
                double jx = ((seed >> 8) % 1000) / 1000.0 - 0.5;
                seed = seed * 1103515245u + 12345u;
                double jy = ((seed >> 8) % 1000) / 1000.0 - 0.5;
                double x = -3 + (W + 6) * (double)i / G, y = -3 + (H + 6) * (double)j / G;
                bool inner = i > 0 && i < G && j > 0 && j < G;
                if (inner) {
                    x += 2.5 * jx;
                    y += 2.5 * jy;
                }
                if (pass == 1) {   /* snapped to pixel centres */
                    x = floor(x) + 0.5;
                    y = floor(y) + 0.5;
                } else if (pass == 2) {   /* snapped to the 1/256 grid and integers */
                    x = (j % 2) ? floor(x) : round(x * 256) / 256;
                    y = round(y * 4) / 4;
                }
                xy[2 * (j * (G + 1) + i)] = (float)x;
                xy[2 * (j * (G + 1) + i) + 1] = (float)y;
            }
        }
        size_t nt = 0;
        for (int j = 0; j < G; j++) {
            for (int i = 0; i < G; i++) {
                uint32_t a = (uint32_t)(j * (G + 1) + i), b = a + 1, c = a + G + 1, d = c + 1;
                bool flip = (i + j + pass) % 2;
                if (flip) {
                    tri[3 * nt] = a; tri[3 * nt + 1] = b; tri[3 * nt + 2] = d; nt++;
                    tri[3 * nt] = a; tri[3 * nt + 1] = d; tri[3 * nt + 2] = c; nt++;
                } else {
                    tri[3 * nt] = a; tri[3 * nt + 1] = b; tri[3 * nt + 2] = c; nt++;
                    /* the other winding for this one */
                    tri[3 * nt] = b; tri[3 * nt + 1] = c; tri[3 * nt + 2] = d; nt++;
                }
            }
        }
        memset(cnt, 0, sizeof(uint32_t) * W * H);
        rast_cover_count(cnt, W, H, xy, tri, nt);
        int bad = 0;
        for (int i = 0; i < W * H; i++) {
            bad += cnt[i] != 1;
        }
        T_EQ(bad, 0);
    }
    /* a fan of 12 triangles around a vertex on a pixel centre */
    float fan[2 * 13];
    uint32_t ft[36];
    fan[0] = 10.5f;
    fan[1] = 10.5f;
    for (int k = 0; k < 12; k++) {
        double a = 2 * M_PI * k / 12;
        fan[2 + 2 * k] = (float)(10.5 + 8 * cos(a));
        fan[3 + 2 * k] = (float)(10.5 + 8 * sin(a));
        ft[3 * k] = 0;
        ft[3 * k + 1] = (uint32_t)(1 + k);
        ft[3 * k + 2] = (uint32_t)(1 + (k + 1) % 12);
    }
    memset(cnt, 0, sizeof(uint32_t) * 21 * 21);
    rast_cover_count(cnt, 21, 21, fan, ft, 12);
    T_EQ(cnt[10 * 21 + 10], 1);
    int over = 0;
    for (int i = 0; i < 21 * 21; i++) {
        over += cnt[i] > 1;
    }
    T_EQ(over, 0);
    free(xy);
    free(tri);
    free(cnt);
}

/* --- whole renderings ------------------------------------------------------- */

static void
rast_exact_size_and_background(void)
{
    Mesh m;
    mk_box(&m, -1, -1, -1, 1, 1, 1);
    RastScene s;
    RastMesh rm;
    int sizes[][2] = { { 7, 3 }, { 1, 1 }, { 1, 201 }, { 333, 1 }, { 800, 600 } };
    for (int k = 0; k < 5; k++) {
        scene1(&s, &rm, &m, sizes[k][0], sizes[k][1]);
        s.bg[0] = 10;
        s.bg[1] = 20;
        s.bg[2] = 30;
        Img *im = NULL, *dp = NULL;
        Err e;
        T_EQ(rast_render_depth(&im, &dp, &s, NULL, &e), ERR_OK);
        T_EQ(im->w, sizes[k][0]);
        T_EQ(im->h, sizes[k][1]);
        T_EQ(im->nc, 3);
        T_EQ(dp->nc, 1);
        /* the centre pixel shows the box (odd sizes: the box, under a pixel
         * high in 1x201, still covers the middle pixel's centre); corners of
         * big images the background */
        T_CHECK(!px_bg(im, im->w / 2, im->h / 2, s.bg));
        T_CHECK(isfinite(img_get(dp, dp->w / 2, dp->h / 2, 0)));
        if (im->w > 100 && im->h > 100) {
            T_CHECK(px_bg(im, 0, 0, s.bg));
            T_CHECK(isnan(img_get(dp, 0, 0, 0)));
        }
        img_free(im);
        img_free(dp);
    }
    /* an empty scene: all background, all depths NaN */
    rast_scene_default(&s);
    s.view.w = 9;
    s.view.h = 4;
    s.bg[1] = 77;
    Img *im, *dp;
    Err e;
    T_EQ(rast_render_depth(&im, &dp, &s, NULL, &e), ERR_OK);
    int nbg = 0, nnan = 0;
    for (int y = 0; y < 4; y++) {
        for (int x = 0; x < 9; x++) {
            nbg += px_bg(im, x, y, s.bg);
            nnan += isnan(img_get(dp, x, y, 0));
        }
    }
    T_EQ(nbg, 36);
    T_EQ(nnan, 36);
    img_free(im);
    img_free(dp);
    mesh_done(&m);
}

/* A 2-triangle square seen face on covers exactly the expected pixels. */
static void
rast_square_exact_pixels(void)
{
    Mesh m;
    mk_square(&m, 1, 0);
    RastScene s;
    RastMesh rm;
    scene1(&s, &rm, &m, 100, 100);
    Img *im, *dp;
    Err e;
    T_EQ(rast_render_depth(&im, &dp, &s, NULL, &e), ERR_OK);
    /* radius sqrt 2 fits 50 px: the square spans 50 +- 35.36 -> pixels 15..84 */
    int n = 0, outside = 0;
    for (int y = 0; y < 100; y++) {
        for (int x = 0; x < 100; x++) {
            bool cov = !px_bg(im, x, y, s.bg);
            bool want = x >= 15 && x <= 84 && y >= 15 && y <= 84;
            n += cov;
            outside += cov != want;
        }
    }
    T_EQ(n, 70 * 70);
    T_EQ(outside, 0);
    /* flat, facing the light's plane: all covered pixels one colour, lit */
    T_NEAR(img_get(im, 20, 20, 0), img_get(im, 80, 70, 0), 1e-3);
    T_CHECK(img_get(im, 50, 50, 0) > 0.5 * 200);
    /* ortho depth: the eye plane's distance */
    Camera c;
    T_EQ(rast_camera(&c, &s, &e), ERR_OK);
    T_NEAR(img_get(dp, 50, 50, 0), c.dist, 1e-3);
    /* the image knows its patient position: pixel centres map onto the plane */
    T_CHECK(im->has_pos);
    double px = im->org[0] + 15 * im->ux[0] + 15 * im->uy[0];
    double pz = im->org[2] + 15 * im->ux[2] + 15 * im->uy[2];
    T_NEAR(px, (50 - 15.5) / c.scale, 1e-9);   /* screen left = patient's right (+x) */
    T_NEAR(pz, (50 - 15.5) / c.scale, 1e-9);
    T_STREQ(im->edge[IMG_EDGE_LEFT], "R");
    T_STREQ(im->edge[IMG_EDGE_RIGHT], "L");
    T_STREQ(im->edge[IMG_EDGE_TOP], "S");
    T_STREQ(im->edge[IMG_EDGE_BOTTOM], "I");
    img_free(im);
    img_free(dp);
    mesh_done(&m);
}

/* The nearer of two overlapping meshes wins, whatever their order. */
static void
rast_depth_order(void)
{
    Mesh front, back;
    mk_square(&front, 1, 3);    /* anterior: nearer at az 0 */
    mk_square(&back, 2, -3);
    for (int order = 0; order < 2; order++) {
        RastMesh rm[2];
        rm[order].mesh = &front;
        rm[order].rgb[0] = 255;
        rm[order].rgb[1] = rm[order].rgb[2] = 0;
        rm[1 - order].mesh = &back;
        rm[1 - order].rgb[2] = 255;
        rm[1 - order].rgb[0] = rm[1 - order].rgb[1] = 0;
        for (int az = 0; az <= 180; az += 180) {
            RastScene s;
            rast_scene_default(&s);
            s.meshes = rm;
            s.n_meshes = 2;
            s.view.w = s.view.h = 64;
            s.view.az = az;
            Img *im, *dp;
            Err e;
            T_EQ(rast_render_depth(&im, &dp, &s, NULL, &e), ERR_OK);
            if (az == 0) {
                T_CHECK(img_get(im, 32, 32, 0) > 50 && img_get(im, 32, 32, 2) < 20);
            } else {
                T_CHECK(img_get(im, 32, 32, 2) > 50 && img_get(im, 32, 32, 0) < 20);
            }
            /* the big back square shows around the small one */
            T_CHECK(img_get(im, 32, 20, 2) > 50);
            /* depth: 6 mm between the planes from the front; from behind the
             * big square hides the small one */
            T_NEAR(img_get(dp, 32, 20, 0) - img_get(dp, 32, 32, 0), az ? 0 : 6, 1e-3);
            if (order == 0 && az == 0) {
                save_png(im, "rast_depth.png");
            }
            img_free(im);
            img_free(dp);
        }
    }
    mesh_done(&front);
    mesh_done(&back);
}

/* centroid of the pixels of one colour channel dominating */
static bool
centroid(const Img *im, int ch, double *cx, double *cy)
{
    double sx = 0, sy = 0;
    long n = 0;
    for (int y = 0; y < im->h; y++) {
        for (int x = 0; x < im->w; x++) {
            double v = img_get(im, x, y, ch);
            double o = img_get(im, x, y, (ch + 1) % 3) + img_get(im, x, y, (ch + 2) % 3);
            if (v > 40 && o < 40) {
                sx += x;
                sy += y;
                n++;
            }
        }
    }
    if (!n) {
        return false;
    }
    *cx = sx / n;
    *cy = sy / n;
    return true;
}

/* Markers: red at the patient's right, green superior, blue anterior. */
static void
rast_orientation_markers(void)
{
    Mesh mr, mg, mb, core;
    mk_box(&mr, 40, -5, -5, 50, 5, 5);
    mk_box(&mg, -5, -5, 40, 5, 5, 50);
    mk_box(&mb, -5, 40, -5, 5, 50, 5);
    mk_box(&core, -20, -20, -20, 20, 20, 20);
    RastMesh rm[4] = { { &mr, { 255, 0, 0 }, NULL }, { &mg, { 0, 255, 0 }, NULL },
                       { &mb, { 0, 0, 255 }, NULL }, { &core, { 128, 128, 128 }, NULL } };
    struct {
        double az, el, roll;
        int red, green, blue;   /* expected place: 1 left / top, 2 right / bottom, 0 centre,
                                   -1 hidden; red and blue horizontal, green vertical */
    } cases[] = {
        { 0, 0, 0, 1, 1, 0 },      /* front: R left, S top, A at the centre (nearest) */
        { 180, 0, 0, 2, 1, -1 },   /* behind: R right, A hidden behind the core */
        { 90, 0, 0, -1, 1, 1 },    /* from the left: A to the left, R hidden */
        { -90, 0, 0, 0, 1, 2 },    /* from the right: A to the right, R in front */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        RastScene s;
        rast_scene_default(&s);
        s.meshes = rm;
        s.n_meshes = 4;
        s.view.w = 160;
        s.view.h = 120;
        s.view.az = cases[k].az;
        s.view.el = cases[k].el;
        s.view.center[0] = s.view.center[1] = s.view.center[2] = 0;
        Img *im;
        Err e;
        T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
        double cx, cy;
        bool r = centroid(im, 0, &cx, &cy);
        T_EQ(r, cases[k].red >= 0);
        if (r && cases[k].red > 0) {
            T_CHECK(cases[k].red == 1 ? cx < 60 : cx > 100);
        } else if (r) {
            T_NEAR(cx, 79.5, 1.5);
        }
        bool g = centroid(im, 1, &cx, &cy);
        T_CHECK(g && cy < 40);
        T_NEAR(cx, 79.5, 1.5);
        bool b = centroid(im, 2, &cx, &cy);
        T_EQ(b, cases[k].blue >= 0);
        if (b && cases[k].blue > 0) {
            T_CHECK(cases[k].blue == 1 ? cx < 60 : cx > 100);
        } else if (b) {
            T_NEAR(cx, 79.5, 1.5);
            T_NEAR(cy, 59.5, 1.5);
        }
        if (k == 0) {
            save_png(im, "rast_markers_front.png");
        }
        img_free(im);
    }
    /* el 90 (from above): anterior (blue) at the bottom, R (red) on the left;
     * roll 90: S (green) to the screen's left */
    RastScene s;
    rast_scene_default(&s);
    s.meshes = rm;
    s.n_meshes = 4;
    s.view.w = 160;
    s.view.h = 120;
    s.view.el = 90;
    s.view.center[0] = s.view.center[1] = s.view.center[2] = 0;
    Img *im;
    Err e;
    double cx, cy;
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
    T_CHECK(centroid(im, 2, &cx, &cy) && cy > 80);
    T_CHECK(centroid(im, 0, &cx, &cy) && cx < 60);
    T_STREQ(im->edge[IMG_EDGE_TOP], "P");
    img_free(im);
    s.view.el = 0;
    s.view.roll = 90;
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
    T_CHECK(centroid(im, 1, &cx, &cy) && cx < 60);
    T_CHECK(centroid(im, 0, &cx, &cy) && cy > 80);
    img_free(im);
    mesh_done(&mr);
    mesh_done(&mg);
    mesh_done(&mb);
    mesh_done(&core);
}

static long
count_covered(const Img *im, const uint8_t bg[3])
{
    long n = 0;
    for (int y = 0; y < im->h; y++) {
        for (int x = 0; x < im->w; x++) {
            n += !px_bg(im, x, y, bg);
        }
    }
    return n;
}

/* Perspective: the near box looks bigger than the equal far one; ortho: equal. */
static void
rast_perspective_vs_ortho(void)
{
    Mesh nearb, farb;
    mk_box(&nearb, -30, 30, -5, -20, 40, 5);     /* anterior, on the patient's left */
    mk_box(&farb, 20, -40, -5, 30, -30, 5);      /* posterior, on the right */
    RastMesh rm[2] = { { &nearb, { 255, 0, 0 }, NULL }, { &farb, { 0, 0, 255 }, NULL } };
    long cnt[2][2];
    for (int persp = 0; persp < 2; persp++) {
        RastScene s;
        rast_scene_default(&s);
        s.meshes = rm;
        s.n_meshes = 2;
        s.view.w = s.view.h = 200;
        s.view.perspective = persp;
        s.view.az = 0;
        Img *im;
        Err e;
        T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
        long r = 0, b = 0;
        for (int y = 0; y < 200; y++) {
            for (int x = 0; x < 200; x++) {
                r += img_get(im, x, y, 0) > 40 && img_get(im, x, y, 2) < 40;
                b += img_get(im, x, y, 2) > 40 && img_get(im, x, y, 0) < 40;
            }
        }
        cnt[persp][0] = r;
        cnt[persp][1] = b;
        if (persp) {
            save_png(im, "rast_persp.png");
        }
        img_free(im);
    }
    T_NEAR((double)cnt[0][0] / cnt[0][1], 1, 0.03);
    T_CHECK(cnt[1][0] > 1.3 * cnt[1][1]);
    mesh_done(&nearb);
    mesh_done(&farb);
}

/* The brightest pixel of a sphere lies toward the light (Phong and Gouraud). */
static void
rast_lighting_toward_light(void)
{
    Mesh m;
    mk_sphere(&m, 0, 0, 0, 50, 96, 48);
    for (int gour = 0; gour < 2; gour++) {
        for (int li = 0; li < 2; li++) {
            RastScene s;
            RastMesh rm;
            scene1(&s, &rm, &m, 200, 200);
            s.shade.gouraud = gour;
            if (li) {
                s.shade.light_dir[0] = 1;
                s.shade.light_dir[1] = -0.5;
                s.shade.light_dir[2] = 1;
            }
            Img *im;
            Err e;
            T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
            double best = -1;
            int bx = 0, by = 0;
            for (int y = 0; y < 200; y++) {
                for (int x = 0; x < 200; x++) {
                    double v = img_get(im, x, y, 0) + img_get(im, x, y, 1);
                    if (v > best) {
                        best = v;
                        bx = x;
                        by = y;
                    }
                }
            }
            /* the highlight is where the normal halves light and eye: for a
             * light direction L the sphere point n = (L + V) / |L + V| */
            double L[3] = { s.shade.light_dir[0], s.shade.light_dir[1], s.shade.light_dir[2] };
            double ll = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
            double H[3] = { L[0] / ll, L[1] / ll, L[2] / ll + 1 };
            double hl = sqrt(H[0] * H[0] + H[1] * H[1] + H[2] * H[2]);
            double r_px = 100 / sqrt(3.0);   /* sphere radius 50 of bbox radius 50 sqrt 3 */
            /* the brightest point lies between the highlight (normal = H) and
             * the diffuse peak (normal = L), in the light's screen direction */
            double dx = bx + 0.5 - 100, dy = 100 - (by + 0.5);
            double dl = sqrt(dx * dx + dy * dy), ll2 = sqrt(L[0] * L[0] + L[1] * L[1]);
            T_CHECK((dx * L[0] + dy * L[1]) / (dl * ll2) > 0.97);
            T_CHECK(dl > r_px * sqrt(H[0] * H[0] + H[1] * H[1]) / hl - 3);
            T_CHECK(dl < r_px * ll2 / ll + 3);
            /* the highlight is white-ish: specular adds to every channel */
            T_CHECK(img_get(im, bx, by, 2) > 190);
            /* the limb is dark (ambient + a little diffuse) */
            double limb = img_get(im, 100 - (int)(r_px * 0.98) * (li ? 1 : -1), 100, 0);
            T_CHECK(limb < 0.5 * img_get(im, bx, by, 0));
            if (li == 0) {
                save_png(im, gour ? "rast_sphere_gouraud.png" : "rast_sphere_phong.png");
            }
            img_free(im);
        }
    }
    mesh_done(&m);
}

/* A triangle seen from its back is lit like its front (two-sided);
 * cull_back drops it. */
static void
rast_two_sided_and_cull(void)
{
    Mesh m;
    mk_square(&m, 1, 0);    /* faces anterior */
    double val[2];
    for (int k = 0; k < 2; k++) {
        RastScene s;
        RastMesh rm;
        scene1(&s, &rm, &m, 32, 32);
        s.view.az = k ? 180 : 0;
        Img *im;
        Err e;
        T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
        val[k] = img_get(im, 16, 16, 0);
        img_free(im);
        s.cull_back = true;
        T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
        T_EQ(count_covered(im, s.bg), k ? 0 : 22 * 22);   /* 16 +- 11.31 px: 5..26 */
        img_free(im);
    }
    T_NEAR(val[0], val[1], 1e-3);
    T_CHECK(val[0] > 200 * (0.15 + 0.5));
    mesh_done(&m);
}

/* The picture does not depend on the thread count. */
static void
rast_threads_same_picture(void)
{
    Mesh a, b;
    mk_sphere(&a, 0, 0, 0, 40, 64, 32);
    mk_box(&b, -60, -10, -60, 60, 10, -30);
    RastMesh rm[2] = { { &a, { 220, 200, 180 }, NULL }, { &b, { 100, 160, 220 }, NULL } };
    Img *ref = NULL;
    int th[] = { 1, 2, 3, 7, 16 };
    for (int k = 0; k < 5; k++) {
        RastScene s;
        rast_scene_default(&s);
        s.meshes = rm;
        s.n_meshes = 2;
        s.view.w = 301;
        s.view.h = 203;
        s.view.az = 30;
        s.view.el = 20;
        s.view.perspective = true;
        s.threads = th[k];
        Img *im;
        Err e;
        T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
        if (!ref) {
            ref = im;
            save_png(im, "rast_threads.png");
        } else {
            T_CHECK(memcmp(ref->data, im->data, sizeof(float) * 3 * 301 * 203) == 0);
            img_free(im);
        }
    }
    img_free(ref);
    mesh_done(&a);
    mesh_done(&b);
}

static void
rast_degenerate_triangles(void)
{
    Mesh m;
    mk_square(&m, 1, 0);
    float nanp[3] = { NAN, 0, 0 };
    long vn = mesh_vert_add(&m, nanp, NULL, NULL);
    /* zero area: a repeated vertex, a collinear triple; a NaN vertex; an index
     * past the end */
    T_EQ(mesh_tri_add(&m, 0, 0, 2, NULL), ERR_OK);
    T_EQ(mesh_tri_add(&m, 0, 1, 1, NULL), ERR_OK);
    T_EQ(mesh_tri_add(&m, (uint32_t)vn, 1, 2, NULL), ERR_OK);
    T_EQ(mesh_tri_add(&m, 0, 1, 99, NULL), ERR_OK);
    RastScene s;
    RastMesh rm;
    scene1(&s, &rm, &m, 100, 100);
    Img *im;
    Err e;
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
    T_EQ(count_covered(im, s.bg), 70 * 70);    /* as the plain square */
    img_free(im);
    /* only degenerate triangles: nothing drawn */
    Mesh d;
    mesh_init(&d);
    add_v(&d, 0, 0, 0, NULL);
    add_v(&d, 1, 0, 0, NULL);
    add_v(&d, 2, 0, 0, NULL);
    T_EQ(mesh_tri_add(&d, 0, 1, 2, NULL), ERR_OK);
    T_EQ(mesh_tri_add(&d, 0, 0, 0, NULL), ERR_OK);
    scene1(&s, &rm, &d, 50, 50);
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
    T_EQ(count_covered(im, s.bg), 0);
    img_free(im);
    /* a mesh without a normal array shades flat */
    Mesh sp;
    mk_sphere(&sp, 0, 0, 0, 10, 24, 12);
    alloc_free(sp.nrm);
    sp.nrm = NULL;
    scene1(&s, &rm, &sp, 64, 64);
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_OK);
    T_CHECK(count_covered(im, s.bg) > 1000);
    T_CHECK(img_get(im, 32, 32, 0) > 100);
    img_free(im);
    mesh_done(&m);
    mesh_done(&d);
    mesh_done(&sp);
}

/* Huge zoom (guard-band clipping) and perspective views from inside the scene
 * (near-plane clipping): defined pictures, no NaN. */
static void
rast_huge_zoom_and_near_clip(void)
{
    Mesh m;
    mk_sphere(&m, 0, 0, 0, 50, 48, 24);
    double zooms[] = { 1e3, 1e6, 1e9 };
    for (int k = 0; k < 3; k++) {
        for (int persp = 0; persp < 2; persp++) {
            RastScene s;
            RastMesh rm;
            scene1(&s, &rm, &m, 40, 30);
            s.view.zoom = zooms[k];
            s.view.perspective = persp;
            Img *im, *dp;
            Err e;
            T_EQ(rast_render_depth(&im, &dp, &s, NULL, &e), ERR_OK);
            /* the centre of the view is the sphere's front pole: covered,
             * one flat-looking colour */
            T_EQ(count_covered(im, s.bg), 40 * 30);
            T_CHECK(fabs(img_get(im, 0, 0, 0) - img_get(im, 39, 29, 0)) < 2);
            T_CHECK(isfinite(img_get(dp, 20, 15, 0)));
            img_free(im);
            img_free(dp);
        }
    }
    /* a floor below the eye, running from in front of it to behind it */
    Mesh f;
    mesh_init(&f);
    add_v(&f, -10, -100, -5, NULL);
    add_v(&f, 10, -100, -5, NULL);
    add_v(&f, 10, 100, -5, NULL);
    add_v(&f, -10, 100, -5, NULL);
    double above[3] = { 0, 0, 10 };
    add_t_out(&f, 0, 1, 2, above);
    add_t_out(&f, 0, 2, 3, above);
    RastScene s;
    RastMesh rm;
    scene1(&s, &rm, &f, 80, 60);
    s.view.perspective = true;
    s.view.center[0] = 0;
    s.view.center[1] = -300;   /* the eye at y = -300 + 100.5 / sin 15 = 88 mm */
    s.view.center[2] = 0;
    Img *im, *dp;
    Err e;
    T_EQ(rast_render_depth(&im, &dp, &s, NULL, &e), ERR_OK);
    int above_horizon = 0, bottom = 0;
    for (int y = 0; y < 60; y++) {
        for (int x = 0; x < 80; x++) {
            bool cov = !px_bg(im, x, y, s.bg);
            above_horizon += cov && y < 30;
            bottom += cov && y == 59;
            if (cov) {
                T_CHECK(isfinite(img_get(dp, x, y, 0)) && img_get(dp, x, y, 0) > 0);
            }
        }
    }
    T_EQ(above_horizon, 0);
    T_CHECK(bottom > 10);      /* the floor reaches the bottom of the screen */
    /* and ends where its far edge (y = -100, 188 mm deep) projects: row 33 */
    T_CHECK(!px_bg(im, 40, 33, s.bg));
    T_CHECK(px_bg(im, 40, 32, s.bg));
    save_png(im, "rast_floor.png");
    img_free(im);
    img_free(dp);
    mesh_done(&f);
    mesh_done(&m);
}

static void
rast_errors_and_cancel(void)
{
    Mesh m;
    mk_box(&m, -1, -1, -1, 1, 1, 1);
    RastScene s;
    RastMesh rm;
    scene1(&s, &rm, &m, 20000, 20000);
    Img *im = (Img *)&s;
    Err e;
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_RANGE);
    T_CHECK(im == NULL);
    T_CONTAINS(e.msg, "more than");
    s.view.w = 0;
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_RANGE);
    s.view.w = s.view.h = 64;
    s.n_meshes = -1;
    T_EQ(rast_render(&im, &s, NULL, &e), ERR_RANGE);
    s.n_meshes = 1;
    Progress pg;
    progress_init(&pg, 0);
    progress_cancel(&pg);
    T_EQ(rast_render(&im, &s, &pg, &e), ERR_CANCELLED);
    T_CHECK(im == NULL);
    progress_init(&pg, 0);
    T_EQ(rast_render(&im, &s, &pg, &e), ERR_OK);
    T_CHECK(progress_fraction(&pg) == 1.0);
    img_free(im);
    /* allocation failures are errors, not crashes */
    for (int k = 1; k < 8; k++) {
        alloc_fail_after(k);
        int rc = rast_render(&im, &s, NULL, &e);
        alloc_fail_after(0);
        T_CHECK(rc == ERR_OK || rc == ERR_NOMEM);
        T_CHECK(rc == ERR_OK ? im != NULL : im == NULL);
        img_free(im);
    }
    mesh_done(&m);
}

void t_rast(void);

void
t_rast(void)
{
    T_RUN(rast_fill_square_two_triangles);
    T_RUN(rast_fill_no_gaps_no_overlaps);
    T_RUN(rast_exact_size_and_background);
    T_RUN(rast_square_exact_pixels);
    T_RUN(rast_depth_order);
    T_RUN(rast_orientation_markers);
    T_RUN(rast_perspective_vs_ortho);
    T_RUN(rast_lighting_toward_light);
    T_RUN(rast_two_sided_and_cull);
    T_RUN(rast_threads_same_picture);
    T_RUN(rast_degenerate_triangles);
    T_RUN(rast_huge_zoom_and_near_clip);
    T_RUN(rast_errors_and_cancel);
}
