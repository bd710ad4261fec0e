/* Tests of regions of interest (src/alg/roi.c): masks, keep in/out, crop. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alg/roi.h"
#include "core/alloc.h"
#include "core/img.h"
#include "t.h"

static size_t
mask_count(RoiKind kind, const char *spec, int w, int h)
{
    Roi *r;
    Err e;
    err_clear(&e);
    if (roi_parse(&r, kind, spec, &e)) {
        t_check(false, e.msg, __FILE__, __LINE__);
        return (size_t)-1;
    }
    uint8_t *m;
    size_t c = 0;
    if (roi_mask(&m, &c, r, w, h, &e) == ERR_OK) {
        alloc_free(m);
    }
    roi_free(r);
    return c;
}

static bool
mask_at(RoiKind kind, const char *spec, int w, int h, int x, int y)
{
    Roi *r;
    Err e;
    if (roi_parse(&r, kind, spec, &e)) {
        return false;
    }
    uint8_t *m;
    size_t c;
    bool in = false;
    if (roi_mask(&m, &c, r, w, h, &e) == ERR_OK) {
        in = m[(size_t)y * (size_t)w + (size_t)x] != 0;
        alloc_free(m);
    }
    roi_free(r);
    return in;
}

static void
rect_counts(void)
{
    T_EQ(mask_count(ROI_RECT, "1,2,4,3", 8, 6), 8);      /* 4 x 2, edges included */
    T_EQ(mask_count(ROI_RECT, "4,3,1,2", 8, 6), 8);      /* corners in any order */
    T_EQ(mask_count(ROI_RECT, "0.5,0.5,2.5,2.5", 8, 6), 4);
    T_EQ(mask_count(ROI_RECT, "-5,-5,2,1", 8, 6), 6);    /* clipped to the image */
    T_EQ(mask_count(ROI_RECT, "3,3,3,3", 8, 6), 1);      /* a single pixel centre */
    T_EQ(mask_count(ROI_RECT, "10,10,20,20", 8, 6), 0);
    T_CHECK(mask_at(ROI_RECT, "1,2,4,3", 8, 6, 4, 3));
    T_CHECK(!mask_at(ROI_RECT, "1,2,4,3", 8, 6, 5, 3));
}

static void
circle_counts(void)
{
    /* lattice points with x^2 + y^2 <= r^2 */
    T_EQ(mask_count(ROI_CIRCLE, "5,5,1", 11, 11), 5);
    T_EQ(mask_count(ROI_CIRCLE, "5,5,1.5", 11, 11), 9);
    T_EQ(mask_count(ROI_CIRCLE, "5,5,2", 11, 11), 13);
    T_EQ(mask_count(ROI_CIRCLE, "5,5,0.5", 11, 11), 1);
    T_EQ(mask_count(ROI_CIRCLE, "0,0,2", 11, 11), 6);    /* a quarter inside the image */
    T_EQ(mask_count(ROI_CIRCLE, "100,100,5", 11, 11), 0);
    Roi *r;
    Err e;
    T_EQ(roi_parse(&r, ROI_CIRCLE, "5,5,0", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "radius must be > 0");
    T_EQ(roi_parse(&r, ROI_CIRCLE, "5,5", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--circle takes X,Y,R");
}

static void
polygon_counts(void)
{
    /* top-left rule: integer-vertex rectilinear polygons hold exactly their area */
    T_EQ(mask_count(ROI_POLY, "0,0;4,0;4,4;0,4", 10, 10), 16);
    T_EQ(mask_count(ROI_POLY, "0,0;0,4;4,4;4,0", 10, 10), 16);     /* either orientation */
    T_EQ(mask_count(ROI_POLY, "0,0;8,0;0,8", 10, 10), 36);         /* rows of 8 - j */
    /* concave L: 6x2 + 2x4 */
    T_EQ(mask_count(ROI_POLY, "0,0;6,0;6,2;2,2;2,6;0,6", 10, 10), 20);
    T_CHECK(mask_at(ROI_POLY, "0,0;6,0;6,2;2,2;2,6;0,6", 10, 10, 1, 5));
    T_CHECK(!mask_at(ROI_POLY, "0,0;6,0;6,2;2,2;2,6;0,6", 10, 10, 4, 4)); /* the notch */
    /* two polygons sharing an edge cover each pixel once */
    size_t a = mask_count(ROI_POLY, "0,0;3,0;3,5;0,5", 10, 10);
    size_t b = mask_count(ROI_POLY, "3,0;7,0;7,5;3,5", 10, 10);
    T_EQ(a + b, mask_count(ROI_POLY, "0,0;7,0;7,5;0,5", 10, 10));
    /* repeated and closing points are dropped */
    T_EQ(mask_count(ROI_POLY, "0,0;4,0;4,0;4,4;0,4;0,0", 10, 10), 16);
}

static void
self_intersecting_polygon_even_odd(void)
{
    Roi *r;
    Err e;
    /* bow tie: rows 1, 2, 3 hold 2, 4, 2 pixels by the even-odd rule */
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;4,4;4,0;0,4", &e), ERR_OK);
    if (r) {
        T_CHECK(roi_self_intersects(r));
        uint8_t *m;
        size_t c;
        T_EQ(roi_mask(&m, &c, r, 6, 6, &e), ERR_OK);
        T_EQ(c, 8);
        T_EQ(m[2 * 6 + 0], 1);
        T_EQ(m[1 * 6 + 1], 0);
        alloc_free(m);
        roi_free(r);
    }
    /* pentagram: its centre is covered twice, so it is out */
    char spec[256];
    int off = 0;
    for (int k = 0; k < 5; k++) {
        double t = -M_PI / 2 + k * 4 * M_PI / 5;
        off += snprintf(spec + off, sizeof spec - (size_t)off, "%s%.6f,%.6f", k ? ";" : "",
                        20 + 15 * cos(t), 20 + 15 * sin(t));
    }
    T_CHECK(!mask_at(ROI_POLY, spec, 41, 41, 20, 20));
    T_CHECK(mask_at(ROI_POLY, spec, 41, 41, 20, 8));     /* the top tip */
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;4,0;4,4;0,4", &e), ERR_OK);
    if (r) {
        T_CHECK(!roi_self_intersects(r));
        roi_free(r);
    }
}

static void
point_errors(void)
{
    Roi *r;
    Err e;
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;4,4", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "a polygon needs at least 3 points, got 2");
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;4,4;4,4;0,0", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "3 distinct points, got 2");
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;1,1;3,3", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "lie on one line");
    T_EQ(roi_parse(&r, ROI_BSPLINE, "0,0;1,1;3,3", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "b-spline lie on one line");
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;4,0;4", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "not whole points");
    T_EQ(roi_parse(&r, ROI_POLY, "0,0;x,1;4,4", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "expected a number at character 5");
    T_EQ(roi_parse(&r, ROI_POLY, "0;0,4,4", &e), ERR_USAGE);
    T_EQ(roi_parse(&r, ROI_RECT, "1,2,3", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "--rect takes X0,Y0,X1,Y1");
    T_EQ(roi_parse(&r, ROI_RECT, "1, 2, 3, 4", &e), ERR_OK);  /* spaces are fine */
    roi_free(r);
    /* a B-spline through points in bow-tie order crosses itself: an error */
    T_EQ(roi_parse(&r, ROI_BSPLINE, "10,10;50,50;50,10;10,50", &e), ERR_RANGE);
    T_CONTAINS(e.msg, "crosses itself");
}

static Img *
ramp(int w, int h)
{
    Err e;
    Img *im = img_new(w, h, 1, &e);
    if (im) {
        for (int y = 0; y < h; y++) {
            for (int x = 0; x < w; x++) {
                *img_px(im, x, y) = (float)(100 * y + x);
            }
        }
        im->spacing[0] = 0.5;
        im->spacing[1] = 0.7;
        im->has_pos = true;
        double org[3] = { 10, 20, 30 }, ux[3] = { 0.5, 0, 0 }, uy[3] = { 0, 0.7, 0 };
        memcpy(im->org, org, sizeof org);
        memcpy(im->ux, ux, sizeof ux);
        memcpy(im->uy, uy, sizeof uy);
        strcpy(im->edge[IMG_EDGE_LEFT], "R");
    }
    return im;
}

static void
keep_inside_outside_and_crop(void)
{
    Img *im = ramp(12, 10), *o;
    Roi *r;
    Err e;
    if (!im || roi_parse(&r, ROI_CIRCLE, "5,5,2", &e)) {
        img_free(im);
        return;
    }
    int box[4];
    size_t c;
    T_EQ(roi_apply(&o, im, r, false, false, box, &c, &e), ERR_OK);
    if (o) {
        T_EQ(o->w, 12);
        T_EQ(o->h, 10);
        T_EQ(c, 13);
        T_NEAR(*img_px(o, 5, 5), 505, 0);
        T_NEAR(*img_px(o, 7, 5), 507, 0);
        T_CHECK(isnan(*img_px(o, 7, 6)));
        T_CHECK(isnan(*img_px(o, 0, 0)));
        img_free(o);
    }
    T_EQ(box[0], 3);
    T_EQ(box[1], 3);
    T_EQ(box[2], 7);
    T_EQ(box[3], 7);
    T_EQ(roi_apply(&o, im, r, true, false, NULL, NULL, &e), ERR_OK);
    if (o) {
        size_t nan = 0;
        for (int i = 0; i < 120; i++) {
            nan += isnan(o->data[i]);
        }
        T_EQ(nan, 13);
        T_NEAR(*img_px(o, 0, 0), 0, 0);
        T_CHECK(isnan(*img_px(o, 5, 5)));
        img_free(o);
    }
    T_EQ(roi_apply(&o, im, r, false, true, NULL, NULL, &e), ERR_OK);
    if (o) {
        T_EQ(o->w, 5);
        T_EQ(o->h, 5);
        T_NEAR(*img_px(o, 2, 2), 505, 0);           /* the centre */
        T_CHECK(isnan(*img_px(o, 0, 0)));           /* a corner of the box */
        T_NEAR(o->org[0], 10 + 3 * 0.5, 1e-12);     /* position follows the crop */
        T_NEAR(o->org[1], 20 + 3 * 0.7, 1e-12);
        T_NEAR(o->spacing[1], 0.7, 0);
        T_STREQ(o->edge[IMG_EDGE_LEFT], "R");
        img_free(o);
    }
    T_EQ(roi_apply(&o, im, r, true, true, NULL, NULL, &e), ERR_OK);
    if (o) {
        T_EQ(o->w, 5);
        T_NEAR(*img_px(o, 0, 0), 303, 0);
        T_CHECK(isnan(*img_px(o, 2, 2)));
        img_free(o);
    }
    roi_free(r);
    /* a circle outside the image is an error, in either mode */
    T_EQ(roi_parse(&r, ROI_CIRCLE, "40,40,3", &e), ERR_OK);
    if (r) {
        T_EQ(roi_apply(&o, im, r, false, false, NULL, NULL, &e), ERR_RANGE);
        T_CONTAINS(e.msg, "no pixel centre of the 12x10 image lies inside the circle");
        T_EQ(roi_apply(&o, im, r, true, true, NULL, NULL, &e), ERR_RANGE);
        roi_free(r);
    }
    /* a rectangle crop is the rectangle clipped to the image */
    T_EQ(roi_parse(&r, ROI_RECT, "8,-3,20,2", &e), ERR_OK);
    if (r) {
        T_EQ(roi_apply(&o, im, r, false, true, box, NULL, &e), ERR_OK);
        if (o) {
            T_EQ(o->w, 4);
            T_EQ(o->h, 3);
            T_NEAR(*img_px(o, 0, 0), 8, 0);
            T_NEAR(*img_px(o, 3, 2), 211, 0);
            img_free(o);
        }
        roi_free(r);
    }
    img_free(im);
}

static void
bspline_roi_close_to_circle(void)
{
    /* 8 points on a circle of radius 20: the mask holds about pi r^2 pixels */
    char spec[512];
    int off = 0;
    for (int k = 0; k < 8; k++) {
        off += snprintf(spec + off, sizeof spec - (size_t)off, "%s%.9f,%.9f", k ? ";" : "",
                        32 + 20 * cos(k * M_PI / 4), 32 + 20 * sin(k * M_PI / 4));
    }
    size_t c = mask_count(ROI_BSPLINE, spec, 64, 64);
    size_t circ = mask_count(ROI_CIRCLE, "32,32,20", 64, 64);
    T_CHECK(fabs((double)c - M_PI * 400) < 0.01 * M_PI * 400);
    T_CHECK(fabs((double)c - (double)circ) < 0.01 * (double)circ);
    T_CHECK(mask_at(ROI_BSPLINE, spec, 64, 64, 32, 32));
    T_CHECK(!mask_at(ROI_BSPLINE, spec, 64, 64, 32, 53));
    /* three points make a rounded triangle that contains the triangle's centroid */
    T_CHECK(mask_at(ROI_BSPLINE, "10,10;50,12;30,50", 64, 64, 30, 24));
}

void t_roi(void);
void
t_roi(void)
{
    T_RUN(rect_counts);
    T_RUN(circle_counts);
    T_RUN(polygon_counts);
    T_RUN(self_intersecting_polygon_even_odd);
    T_RUN(point_errors);
    T_RUN(keep_inside_outside_and_crop);
    T_RUN(bspline_roi_close_to_circle);
}
