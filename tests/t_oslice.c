/* Orthogonal slices: orientation conventions, storage-order independence,
 * anatomy of real scans, and the helpers behind slice display. */
#include <math.h>
#include <string.h>

#include "alg/oslice.h"
#include "alg/pctl.h"
#include "alg/phantom.h"
#include "alg/zoom.h"
#include "core/orient.h"
#include "io/vio.h"
#include "t.h"

static Vol *
ramp(int n)
{
    Err e;
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_RAMP, n, 1.0, NULL, &e), ERR_OK);
    return v;
}

/* Screen steps of the ramp f = x + 2y + 3z tell which patient direction
 * each screen direction runs in. */
static void
radiological_directions(void)
{
    Err e;
    Vol *v = ramp(8);
    if (!v) {
        return;
    }
    static const struct {
        OsliceAxis ax;
        OsliceConv conv;
        double dx, dy;
        const char *l, *r, *t, *b;
    } cases[] = {
        { OSLICE_AXIAL, OSLICE_RADIOLOGICAL, -1, -2, "R", "L", "A", "P" },
        { OSLICE_AXIAL, OSLICE_NEUROLOGICAL, 1, -2, "L", "R", "A", "P" },
        { OSLICE_CORONAL, OSLICE_RADIOLOGICAL, -1, -3, "R", "L", "S", "I" },
        { OSLICE_CORONAL, OSLICE_NEUROLOGICAL, 1, -3, "L", "R", "S", "I" },
        { OSLICE_SAGITTAL, OSLICE_RADIOLOGICAL, -2, -3, "A", "P", "S", "I" },
        { OSLICE_SAGITTAL, OSLICE_NEUROLOGICAL, -2, -3, "A", "P", "S", "I" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        Img *im = NULL;
        T_EQ(oslice_extract(&im, v, cases[k].ax, 3, cases[k].conv, &e), ERR_OK);
        if (!im) {
            continue;
        }
        T_NEAR(img_get(im, 1, 0, 0) - img_get(im, 0, 0, 0), cases[k].dx, 1e-5);
        T_NEAR(img_get(im, 0, 1, 0) - img_get(im, 0, 0, 0), cases[k].dy, 1e-5);
        T_STREQ(im->edge[IMG_EDGE_LEFT], cases[k].l);
        T_STREQ(im->edge[IMG_EDGE_RIGHT], cases[k].r);
        T_STREQ(im->edge[IMG_EDGE_TOP], cases[k].t);
        T_STREQ(im->edge[IMG_EDGE_BOTTOM], cases[k].b);
        /* every pixel's recorded patient position gives back its value */
        for (int y = 0; y < im->h; y += 3) {
            for (int x = 0; x < im->w; x += 3) {
                double p[3];
                for (int i = 0; i < 3; i++) {
                    p[i] = im->org[i] + x * im->ux[i] + y * im->uy[i];
                }
                T_NEAR(img_get(im, x, y, 0), phantom_eval(PHANTOM_RAMP, 8, 1.0, p), 1e-4);
            }
        }
        img_free(im);
    }
    vol_unref(v);
}

/* The same patient stored in another voxel order (x reversed, axes
 * permuted) with a matching matrix must show the same pictures: display
 * follows the patient, not the file. */
static void
storage_order_does_not_matter(void)
{
    Err e;
    Vol *a = ramp(6);
    if (!a) {
        return;
    }
    size_t d[3] = { 6, 6, 6 };
    Vol *b = vol_new(VOL_F32, d, "b", &e);
    const float *fa = a->data;
    float *fb = b->data;
    /* b(i,j,k) = a(5-k, i, j): i of b runs along a's y, j along z, k along -x */
    for (size_t k = 0; k < 6; k++) {
        for (size_t j = 0; j < 6; j++) {
            for (size_t i = 0; i < 6; i++) {
                fb[vol_index(b, i, j, k)] = fa[vol_index(a, 5 - k, i, j)];
            }
        }
    }
    Mat4 m;
    memset(&m, 0, sizeof m);
    m.m[1][0] = 1;  /* b's i -> patient y (A) */
    m.m[2][1] = 1;  /* b's j -> patient z (S) */
    m.m[0][2] = -1; /* b's k -> patient -x (L) */
    m.m[0][3] = a->ijk_to_ras.m[0][3] + 5;
    m.m[1][3] = a->ijk_to_ras.m[1][3];
    m.m[2][3] = a->ijk_to_ras.m[2][3];
    m.m[3][3] = 1;
    vol_geometry_set(b, &m, VOL_XFORM_SFORM);
    char codes[4];
    orient_codes(&b->ijk_to_ras, codes);
    T_STREQ(codes, "ASL");
    for (int ax = 0; ax < OSLICE_COUNT; ax++) {
        for (long s = 0; s < 6; s++) {
            Img *ia = NULL, *ib = NULL;
            /* slice s of a is slice index of b along the same patient axis */
            long sb = ax == OSLICE_SAGITTAL ? 5 - s : s;
            T_EQ(oslice_extract(&ia, a, (OsliceAxis)ax, s, OSLICE_RADIOLOGICAL, &e), 0);
            T_EQ(oslice_extract(&ib, b, (OsliceAxis)ax, sb, OSLICE_RADIOLOGICAL, &e), 0);
            if (ia && ib) {
                T_EQ(ia->w, ib->w);
                T_EQ(ia->h, ib->h);
                T_CHECK(memcmp(ia->data, ib->data, sizeof(float) * 36) == 0);
                T_STREQ(ia->edge[IMG_EDGE_LEFT], ib->edge[IMG_EDGE_LEFT]);
            }
            img_free(ia);
            img_free(ib);
        }
    }
    vol_unref(a);
    vol_unref(b);
}

static void
oblique_letters_and_codes(void)
{
    Mat4 m;
    mat4_identity(&m);
    /* rotated 20 degrees about z: still mostly R, A, S */
    double c = cos(20 * M_PI / 180), s = sin(20 * M_PI / 180);
    m.m[0][0] = -c; m.m[0][1] = s;
    m.m[1][0] = -s; m.m[1][1] = -c;
    char codes[4];
    orient_codes(&m, codes);
    T_STREQ(codes, "LPS");
    T_NEAR(orient_obliquity_deg(&m), 20, 1e-9);
    double d[3] = { 0.1, -0.2, 0.9 };
    T_EQ(orient_letter(d), 'S');
    double z[3] = { 0, 0, 0 };
    T_EQ(orient_letter(z), '?');
}

static void
index_out_of_range(void)
{
    Err e;
    Vol *v = ramp(4);
    Img *im = NULL;
    T_EQ(oslice_extract(&im, v, OSLICE_AXIAL, 4, OSLICE_RADIOLOGICAL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "0..3");
    T_EQ(oslice_extract(&im, v, OSLICE_AXIAL, -1, OSLICE_RADIOLOGICAL, &e), ERR_RANGE);
    T_CHECK(im == NULL);
    T_EQ(oslice_axis_from_name("cor"), OSLICE_CORONAL);
    T_EQ(oslice_axis_from_name("oblique"), OSLICE_COUNT);
    vol_unref(v);
}

/* Rows of the image (top to bottom) that hold tissue above thr. */
static void
rows_with_tissue(const Img *im, double thr, int *first, int *last)
{
    *first = -1;
    *last = -1;
    for (int y = 0; y < im->h; y++) {
        for (int x = 0; x < im->w; x++) {
            if (img_get(im, x, y, 0) > thr) {
                if (*first < 0) {
                    *first = y;
                }
                *last = y;
                break;
            }
        }
    }
}

/* ch2 (MNI space): the top of the head is at the top of coronal and
 * sagittal views, the neck reaches the bottom edge, and the sagittal face
 * looks left (anterior on the left). */
static void
ch2_anatomy(void)
{
    Err e;
    const char *p = t_sample("ch2.nii.gz");
    if (!p) {
        return;
    }
    Vol *v = NULL;
    T_EQ(vio_read(&v, p, NULL, &e), ERR_OK);
    if (!v) {
        return;
    }
    Img *sag = NULL, *cor = NULL;
    T_EQ(oslice_extract(&sag, v, OSLICE_SAGITTAL, 90, OSLICE_RADIOLOGICAL, &e), 0);
    T_EQ(oslice_extract(&cor, v, OSLICE_CORONAL, 108, OSLICE_RADIOLOGICAL, &e), 0);
    if (sag && cor) {
        int first, last;
        rows_with_tissue(sag, 40, &first, &last);
        /* the vertex is near the top edge, air above it; the neck is cut by the bottom */
        T_CHECK(first > 2 && first < 20);
        T_EQ(last, sag->h - 1);
        /* the vertex lies posterior of the AC (MNI y ~ -20 mm), so with anterior
         * on the left the top of the skull sits right of the centre */
        double sx = 0, n = 0;
        for (int y = first; y < first + 10; y++) {
            for (int x = 0; x < sag->w; x++) {
                if (img_get(sag, x, y, 0) > 40) {
                    sx += x;
                    n++;
                }
            }
        }
        T_CHECK(n > 0 && sx / n > sag->w / 2.0 + 5);
        rows_with_tissue(cor, 40, &first, &last);
        T_CHECK(first > 2 && first < 30);
        /* the patient position of the top-left sagittal pixel is anterior-superior */
        T_CHECK(sag->org[1] > 80 && sag->org[2] > 100);
        /* top-left coronal pixel is the patient's right (RAS: +x = right) */
        T_CHECK(cor->org[0] > 80);
    }
    img_free(sag);
    img_free(cor);
    vol_unref(v);
}

static void
zoom_keeps_values_and_positions(void)
{
    Err e;
    Vol *v = ramp(8);
    Img *im = NULL, *z = NULL;
    T_EQ(oslice_extract(&im, v, OSLICE_AXIAL, 2, OSLICE_RADIOLOGICAL, &e), 0);
    if (!im) {
        vol_unref(v);
        return;
    }
    /* linear field: bilinear zoom is exact wherever it interpolates */
    T_EQ(zoom_bilinear(&z, im, 16, 32, &e), 0);
    if (z) {
        T_NEAR(z->spacing[0], 0.5, 1e-12);
        T_NEAR(z->spacing[1], 0.25, 1e-12);
        for (int y = 4; y < 28; y += 5) {
            for (int x = 2; x < 14; x += 3) {
                double p[3];
                for (int i = 0; i < 3; i++) {
                    p[i] = z->org[i] + x * z->ux[i] + y * z->uy[i];
                }
                T_NEAR(img_get(z, x, y, 0), phantom_eval(PHANTOM_RAMP, 8, 1.0, p), 1e-4);
            }
        }
    }
    img_free(z);
    /* square pixels: 2 x 3 mm pixels become 2 mm pixels, 1.5 times as many rows */
    im->spacing[0] = 2;
    im->spacing[1] = 3;
    T_EQ(zoom_square_pixels(&z, im, &e), 0);
    T_CHECK(z && z->w == 8 && z->h == 12);
    img_free(z);
    img_free(im);
    vol_unref(v);
}

static void
percentiles(void)
{
    Err e;
    Img *im = img_new(100, 100, 1, &e);
    for (int i = 0; i < 10000; i++) {
        im->data[i] = (float)i;
    }
    im->data[5] = NAN;
    double lo, hi;
    T_EQ(pctl_img(im, 1, 99, &lo, &hi, &e), 0);
    T_NEAR(lo, 100, 3);
    T_NEAR(hi, 9900, 3);
    img_free(im);
}

static void
phantom_answers(void)
{
    Err e;
    Vol *v = NULL;
    PhantomInfo info;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 40, 0.5, &info, &e), 0);
    T_NEAR(info.radius_mm[0], 7.0, 1e-12);
    T_NEAR(info.volume_mm3, 4.0 / 3.0 * M_PI * 343.0, 1e-9);
    /* the centre voxel pair straddles the origin: f = R - sqrt(3)*0.25 */
    const float *f = v->data;
    T_NEAR(f[vol_index(v, 20, 20, 20)], 7.0 - sqrt(3.0) * 0.25, 1e-5);
    vol_unref(v);
    T_EQ(phantom_make(&v, PHANTOM_TORUS, 50, 1.0, &info, &e), 0);
    T_NEAR(info.area_mm2, 4 * M_PI * M_PI * 14 * 5, 1e-9);
    vol_unref(v);
    T_EQ(phantom_make(&v, PHANTOM_SHEPP_LOGAN, 32, 1.0, NULL, &e), 0);
    double lo, hi;
    vol_range(v, &lo, &hi);
    T_NEAR(lo, 0, 1e-6);
    T_CHECK(hi > 0.25 && hi <= 1.0);
    vol_unref(v);
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 1, 1.0, NULL, &e), ERR_RANGE);
    T_EQ(phantom_make(&v, PHANTOM_COUNT, 8, 1.0, NULL, &e), ERR_USAGE);
}

void t_oslice(void);
void
t_oslice(void)
{
    T_RUN(radiological_directions);
    T_RUN(storage_order_does_not_matter);
    T_RUN(oblique_letters_and_codes);
    T_RUN(index_out_of_range);
    T_RUN(ch2_anatomy);
    T_RUN(zoom_keeps_values_and_positions);
    T_RUN(percentiles);
    T_RUN(phantom_answers);
}
