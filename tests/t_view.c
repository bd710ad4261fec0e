/* Tests of the view and camera: the anatomical convention, scale, rays, errors. */
#include <math.h>
#include <string.h>

#include "alg/view.h"
#include "t.h"

static const double BOX_MIN[3] = { -100, -100, -100 }, BOX_MAX[3] = { 100, 100, 100 };

static void
cam_at(Camera *c, double az, double el, double roll, bool persp)
{
    View v;
    Err e;
    view_default(&v);
    v.az = az;
    v.el = el;
    v.roll = roll;
    v.perspective = persp;
    v.w = 200;
    v.h = 100;
    T_EQ(view_camera(c, &v, BOX_MIN, BOX_MAX, &e), ERR_OK);
}

/* screen x, y and depth of a patient point */
static void
proj(const Camera *c, double x, double y, double z, double out[3])
{
    double p[3] = { x, y, z };
    camera_project(c, p, out);
}

static void
view_defaults(void)
{
    View v;
    view_default(&v);
    T_EQ(v.w, 512);
    T_EQ(v.h, 512);
    T_NEAR(v.zoom, 1, 0);
    T_NEAR(v.fov_deg, 30, 0);
    T_CHECK(!v.perspective);
    T_CHECK(v.az == 0 && v.el == 0 && v.roll == 0);
    T_CHECK(isnan(v.center[0]) && isnan(v.center[1]) && isnan(v.center[2]));
}

/* az 0, el 0: from the front, R on the screen's left, S up, anterior nearest */
static void
view_front_convention(void)
{
    Camera c;
    double r[3], s[3], a[3], p[3], o[3];
    cam_at(&c, 0, 0, 0, false);
    proj(&c, 0, 0, 0, o);
    T_NEAR(o[0], 100, 1e-9);
    T_NEAR(o[1], 50, 1e-9);
    proj(&c, 50, 0, 0, r);
    proj(&c, 0, 0, 50, s);
    proj(&c, 0, 50, 0, a);
    proj(&c, 0, -50, 0, p);
    T_CHECK(r[0] < o[0] - 10);      /* patient's right on the screen's left */
    T_NEAR(r[1], o[1], 1e-9);
    T_CHECK(s[1] < o[1] - 10);      /* superior up */
    T_NEAR(s[0], o[0], 1e-9);
    T_NEAR(a[0], o[0], 1e-9);       /* the view axis is A-P */
    T_NEAR(a[1], o[1], 1e-9);
    T_NEAR(a[2], o[2] - 50, 1e-9);  /* anterior is nearer by 50 mm */
    T_NEAR(p[2], o[2] + 50, 1e-9);
    T_NEAR(c.fwd[1], -1, 1e-12);
    T_NEAR(c.right[0], -1, 1e-12);
    T_NEAR(c.up[2], 1, 1e-12);
}

static void
view_azimuth_elevation_roll(void)
{
    Camera c;
    double o[3], q[3];
    /* az 90: the eye at the patient's left, the nose to the screen's left */
    cam_at(&c, 90, 0, 0, false);
    proj(&c, 0, 0, 0, o);
    proj(&c, 0, 50, 0, q);
    T_CHECK(q[0] < o[0] - 10);
    proj(&c, -50, 0, 0, q);
    T_NEAR(q[2], o[2] - 50, 1e-9);  /* the left side is nearest */
    /* az 180: from behind, R on the screen's right */
    cam_at(&c, 180, 0, 0, false);
    proj(&c, 50, 0, 0, q);
    T_CHECK(q[0] > o[0] + 10);
    /* az -90 (= 270): from the right, the nose to the screen's right */
    cam_at(&c, -90, 0, 0, false);
    proj(&c, 0, 50, 0, q);
    T_CHECK(q[0] > o[0] + 10);
    /* el 90: from above, anterior at the bottom, R still on the left */
    cam_at(&c, 0, 90, 0, false);
    proj(&c, 0, 50, 0, q);
    T_CHECK(q[1] > o[1] + 10);
    T_NEAR(q[0], o[0], 1e-9);
    proj(&c, 50, 0, 0, q);
    T_CHECK(q[0] < o[0] - 10);
    proj(&c, 0, 0, 50, q);
    T_NEAR(q[2], o[2] - 50, 1e-9);
    /* el -90: from the feet: anterior on top, R on the left (radiological axial) */
    cam_at(&c, 0, -90, 0, false);
    proj(&c, 0, 50, 0, q);
    T_CHECK(q[1] < o[1] - 10);
    proj(&c, 50, 0, 0, q);
    T_CHECK(q[0] < o[0] - 10);
    /* roll 90: the picture turns counter-clockwise, S points to the screen's left */
    cam_at(&c, 0, 0, 90, false);
    proj(&c, 0, 0, 50, q);
    T_CHECK(q[0] < o[0] - 10);
    T_NEAR(q[1], o[1], 1e-9);
    proj(&c, 50, 0, 0, q);          /* R now at the bottom */
    T_CHECK(q[1] > o[1] + 10);
}

/* never mirrored: right x up = toward the viewer, at any angles */
static void
view_right_handed(void)
{
    const double angles[][3] = { { 0, 0, 0 }, { 37, 21, -13 }, { 200, -80, 45 }, { -90, 90, 0 } };
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        Camera c;
        cam_at(&c, angles[i][0], angles[i][1], angles[i][2], false);
        double x[3] = { c.right[1] * c.up[2] - c.right[2] * c.up[1],
                        c.right[2] * c.up[0] - c.right[0] * c.up[2],
                        c.right[0] * c.up[1] - c.right[1] * c.up[0] };
        for (int j = 0; j < 3; j++) {
            T_NEAR(x[j], -c.fwd[j], 1e-12);
        }
        double d = c.right[0] * c.up[0] + c.right[1] * c.up[1] + c.right[2] * c.up[2];
        T_NEAR(d, 0, 1e-12);
    }
}

/* zoom 1: the bounding sphere just fits the smaller side (ortho and perspective) */
static void
view_scale_fits_sphere(void)
{
    Camera c;
    double rad = sqrt(3.0) * 100, q[3];
    cam_at(&c, 0, 0, 0, false);
    T_NEAR(c.radius, rad, 1e-9);
    T_NEAR(c.scale, 50 / rad, 1e-12);
    proj(&c, -rad, 0, 0, q);        /* patient's left edge of the sphere */
    T_NEAR(q[0], 150, 1e-9);
    T_CHECK(c.znear > 0);
    /* perspective: the sphere's silhouette (tangent cone) has radius h/2 */
    cam_at(&c, 0, 0, 0, true);
    double hf = 15 * M_PI / 180;
    T_NEAR(c.dist, rad / sin(hf), 1e-9);
    T_NEAR(c.scale, 50 / tan(hf), 1e-9);
    /* the tangent point of the cone in the plane of the eye and the up axis */
    double t = c.dist - rad * sin(hf), hgt = rad * cos(hf);
    proj(&c, 0, c.eye[1] - t, hgt, q);
    T_NEAR(q[1], 0, 1e-6);
    /* the look-at plane looks smaller in perspective by cos(fov/2) */
    double qo[3];
    proj(&c, 0, 0, 100, q);
    Camera co;
    cam_at(&co, 0, 0, 0, false);
    proj(&co, 0, 0, 100, qo);
    T_NEAR((50 - q[1]) / (50 - qo[1]), cos(hf), 1e-9);
    /* nearer is bigger in perspective only */
    double n1[3], f1[3];
    proj(&c, 0, 100, 50, n1);
    proj(&c, 0, -100, 50, f1);
    T_CHECK(50 - n1[1] > 1.2 * (50 - f1[1]));
    proj(&co, 0, 100, 50, n1);
    proj(&co, 0, -100, 50, f1);
    T_NEAR(n1[1], f1[1], 1e-9);
    /* zoom 2 doubles the offsets */
    View v;
    Err e;
    view_default(&v);
    v.w = 200;
    v.h = 100;
    v.zoom = 2;
    T_EQ(view_camera(&co, &v, BOX_MIN, BOX_MAX, &e), ERR_OK);
    proj(&co, -rad, 0, 0, q);
    T_NEAR(q[0], 200, 1e-9);
}

/* a point on a pixel's ray projects back onto that pixel, at the ray's depth */
static void
view_ray_inverts_project(void)
{
    for (int persp = 0; persp < 2; persp++) {
        Camera c;
        cam_at(&c, 33, -17, 8, persp);
        double px[][2] = { { 0.5, 0.5 }, { 199.5, 99.5 }, { 17.25, 80.75 }, { 100, 50 } };
        for (int i = 0; i < 4; i++) {
            double o[3], d[3], p[3], q[3];
            camera_ray(&c, px[i][0], px[i][1], o, d);
            T_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1, 1e-12);
            double t = 123.0;
            for (int j = 0; j < 3; j++) {
                p[j] = o[j] + t * d[j];
            }
            camera_project(&c, p, q);
            T_NEAR(q[0], px[i][0], 1e-9);
            T_NEAR(q[1], px[i][1], 1e-9);
            T_NEAR(q[2], t * (d[0] * c.fwd[0] + d[1] * c.fwd[1] + d[2] * c.fwd[2]),
                   1e-9);
        }
        /* behind the eye: NaN screen position */
        if (persp) {
            double p[3], q[3];
            for (int j = 0; j < 3; j++) {
                p[j] = c.eye[j] - 10 * c.fwd[j];
            }
            camera_project(&c, p, q);
            T_CHECK(isnan(q[0]) && isnan(q[1]) && q[2] < 0);
        }
    }
}

static void
view_center_and_empty_box(void)
{
    View v;
    Camera c;
    Err e;
    view_default(&v);
    v.center[0] = 10;   /* y, z: NaN = the box centre */
    double bmin[3] = { 0, 0, 0 }, bmax[3] = { 2, 4, 6 };
    T_EQ(view_camera(&c, &v, bmin, bmax, &e), ERR_OK);
    T_NEAR(c.center[0], 10, 0);
    T_NEAR(c.center[1], 2, 0);
    T_NEAR(c.center[2], 3, 0);
    T_NEAR(c.radius, sqrt(1 + 4 + 9.0), 1e-12);
    /* every point of the box lies in front of the ortho eye plane */
    double q[3], far[3] = { 0, 0, 0 };
    camera_project(&c, far, q);
    T_CHECK(q[2] >= c.znear - 1e-9 && q[2] > 0);
    /* empty box: a 1 mm sphere at the centre (or the origin) */
    double emin[3] = { INFINITY, INFINITY, INFINITY }, emax[3] = { -INFINITY, -INFINITY,
                                                                   -INFINITY };
    view_default(&v);
    T_EQ(view_camera(&c, &v, emin, emax, &e), ERR_OK);
    T_NEAR(c.radius, 1, 0);
    T_NEAR(c.center[0], 0, 0);
    T_NEAR(c.scale, 256, 1e-12);
    /* a single point: also 1 mm */
    T_EQ(view_camera(&c, &v, bmin, bmin, &e), ERR_OK);
    T_NEAR(c.radius, 1, 0);
}

static void
view_rejects_bad_views(void)
{
    View v;
    Camera c;
    Err e;
    view_default(&v);
    v.w = 0;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "view size 0x512");
    view_default(&v);
    v.w = 65535;
    v.h = 65535;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "more than");
    view_default(&v);
    v.w = 1;
    v.h = 1;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_OK);
    v.zoom = 0;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    v.zoom = NAN;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    v.zoom = 1e10;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    v.zoom = 1e9;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_OK);
    v.perspective = true;
    v.fov_deg = 0;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "field of view");
    v.fov_deg = 30;
    v.az = INFINITY;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
    v.az = 0;
    v.center[1] = -INFINITY;
    T_EQ(view_camera(&c, &v, BOX_MIN, BOX_MAX, &e), ERR_RANGE);
}

void t_view(void);

void
t_view(void)
{
    T_RUN(view_defaults);
    T_RUN(view_front_convention);
    T_RUN(view_azimuth_elevation_roll);
    T_RUN(view_right_handed);
    T_RUN(view_scale_fits_sphere);
    T_RUN(view_ray_inverts_project);
    T_RUN(view_center_and_empty_box);
    T_RUN(view_rejects_bad_views);
}
