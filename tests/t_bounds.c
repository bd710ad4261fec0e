/* t_bounds.c - hostile geometry past the readers (issue 14): volumes made
 * directly (vol_new + a matrix, no reader to refuse them) with voxel sizes
 * from 1e-7 to 1e308 mm, huge and tiny determinants, mirrored, sheared and
 * oblique axes.  Every renderer mode, the rehearsal, sections, cut-outs and
 * iso end quickly with a result or a clear error (never a crash or a spin);
 * a property test over random geometries; the viewer's job list past 64 jobs. */
#include <math.h>
#include <stdio.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../src/alg/cutout.h"
#include "../src/alg/iso.h"
#include "../src/alg/rehearse.h"
#include "../src/alg/section.h"
#include "../src/alg/tf.h"
#include "../src/alg/vren.h"
#include "../src/core/alloc.h"
#include "../src/core/mesh.h"
#include "t.h"
#include "ui/ui_int.h"

/* The time limits below are for an optimised build; a sanitised one runs
 * several times slower. */
#if defined(__SANITIZE_ADDRESS__)
#define B_SLOW 6
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define B_SLOW 6
#endif
#endif
#ifndef B_SLOW
#define B_SLOW 1
#endif

/* Processor time of the run (one thread works: the limits below hold on a
 * loaded machine too). */
static double
b_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t b_seed = 88172645463325252ull;

static double
b_rand(void)
{
    /* xorshift64: the same volumes on every run */
    b_seed ^= b_seed << 13;
    b_seed ^= b_seed >> 7;
    b_seed ^= b_seed << 17;
    return (double)(b_seed >> 11) / 9007199254740992.0;
}

/* An n^3 float volume, a ball of 100 in 0 with noise (so every mode has
 * something to show), with the matrix m. */
static Vol *
b_vol(int n, const Mat4 *m)
{
    Err e;
    err_clear(&e);
    size_t d[3] = { (size_t)n, (size_t)n, (size_t)n };
    Vol *v = vol_new(VOL_F32, d, "bounds", &e);
    T_CHECK(v != NULL);
    if (!v) {
        return NULL;
    }
    float *f = v->data;
    double c = 0.5 * (n - 1), r = 0.35 * n;
    for (int z = 0; z < n; z++) {
        for (int y = 0; y < n; y++) {
            for (int x = 0; x < n; x++) {
                double q = sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
                *f++ = (float)((q < r ? 100 : 0) + 10 * b_rand());
            }
        }
    }
    /* set directly: what a reader that checked nothing would hand on */
    v->ijk_to_ras = *m;
    for (int a = 0; a < 3; a++) {
        v->spacing[a] = mat4_col_norm(m, a);
    }
    return v;
}

static void
b_diag(Mat4 *m, double sx, double sy, double sz)
{
    mat4_identity(m);
    m->m[0][0] = sx;
    m->m[1][1] = sy;
    m->m[2][2] = sz;
}

/* A result, or an error that says what it is. */
static bool
b_ended(int rc, const Err *e)
{
    return rc == ERR_OK || (rc == ERR_RANGE && e->msg[0] != '\0');
}

#define B_ENDED(rc, e, what)                                                          \
    do {                                                                              \
        int rc_ = (rc);                                                               \
        t_check(b_ended(rc_, (e)), what, __FILE__, __LINE__);                         \
        if (!b_ended(rc_, (e))) {                                                     \
            printf("    %s: rc %d: %s\n", what, rc_, (e)->msg);                       \
        }                                                                             \
    } while (0)

static void
b_img_sane(const Img *im, bool rgb)
{
    if (!im) {
        return;
    }
    bool ok = true;
    size_t n = (size_t)im->w * (size_t)im->h * (size_t)im->nc;
    for (size_t i = 0; i < n && rgb; i++) {
        ok = ok && im->data[i] >= 0 && im->data[i] <= 255;
    }
    T_CHECK(ok);
}

static void
b_render(Vol *v, int mode, bool persp, const VrenCut *cuts, int n_cuts, double az)
{
    VrenOpts o;
    vren_opts_default(&o);
    o.view.w = o.view.h = 16;
    o.view.perspective = persp;
    o.view.az = az;
    o.view.el = 0.37 * az;
    o.threads = 1;
    o.cuts = cuts;
    o.n_cuts = n_cuts;
    Err e;
    err_clear(&e);
    static const float skin[3] = { 225, 180, 150 };
    if (mode == TF_SURFACE) {
        tf_surface(&o.tf, 50, 1.5, 1.0, skin);
    } else if (mode == TF_TRANSPARENT) {
        T_EQ(tf_preset(&o.tf, "brain", false, 0, 110, &e), ERR_OK);
        o.tf.mode = TF_TRANSPARENT;
    } else {
        o.tf.mode = TF_MIP;
        o.tf.lo = 0;
        o.tf.hi = 110;
    }
    Img *im = NULL, *dp = NULL;
    int rc = tf_check(&o.tf, &e);
    if (rc == ERR_OK) {
        rc = vren_render(&im, &dp, v, &o, NULL, &e);
    }
    B_ENDED(rc, &e, "vren_render");
    if (rc == ERR_OK) {
        T_CHECK(im != NULL && im->w == 16 && im->h == 16);
        b_img_sane(im, mode != TF_MIP);
    }
    img_free(im);
    img_free(dp);
}

static void
b_centre(const Vol *v, double c[3])
{
    double ijk[3];
    for (int a = 0; a < 3; a++) {
        ijk[a] = 0.5 * ((double)v->dim[a] - 1);
    }
    mat4_apply(c, &v->ijk_to_ras, ijk);
}

/* Every algorithm on v: ends with a result or ERR_RANGE and a message. */
static void
b_all(Vol *v)
{
    Err e;
    double c[3];
    b_centre(v, c);
    for (int mode = TF_SURFACE; mode <= TF_MIP; mode++) {
        b_render(v, mode, false, NULL, 0, 0);
        b_render(v, mode, false, NULL, 0, 37);
        b_render(v, mode, true, NULL, 0, 120);
    }
    /* the rehearsal: entry one volume-size away from the centre */
    double ext = 0;
    for (int a = 0; a < 3; a++) {
        ext += v->spacing[a] * (double)v->dim[a];
    }
    double entry[3] = { c[0] + 0.3 * ext, c[1] - 0.5 * ext, c[2] + 0.2 * ext };
    RehearsePlan p;
    err_clear(&e);
    int rc = rehearse_plan(&p, v, entry, c, 0.2 * ext, 0.2 * ext, 4, &e);
    B_ENDED(rc, &e, "rehearse_plan");
    if (rc == ERR_OK) {
        for (int s = 0; s <= p.steps; s++) {
            VrenCut cut;
            err_clear(&e);
            rc = rehearse_cut(&cut, &p, s, &e);
            B_ENDED(rc, &e, "rehearse_cut");
            if (rc == ERR_OK && (s == 0 || s == p.steps)) {
                b_render(v, TF_SURFACE, false, &cut, 1, 10);
                b_render(v, TF_MIP, true, &cut, 1, 50);
            }
        }
        double *dist = NULL, *val = NULL;
        int n = 0;
        err_clear(&e);
        rc = rehearse_profile(&dist, &val, &n, v, &p, vren_min_spacing(v), &e);
        B_ENDED(rc, &e, "rehearse_profile");
        alloc_free(dist);
        alloc_free(val);
    }
    /* a section through the centre, oblique */
    SectPlane pl;
    double nrm[3] = { 0.3, 0.5, 0.8 };
    err_clear(&e);
    rc = section_plane_normal(&pl, c, nrm, &e);
    B_ENDED(rc, &e, "section_plane_normal");
    if (rc == ERR_OK) {
        SectOpts so;
        section_opts_default(&so);
        so.threads = 1;
        for (int k = 0; k < 2; k++) {
            so.w = so.h = k ? 16 : 0;
            Img *im = NULL;
            err_clear(&e);
            rc = section_extract(&im, v, &pl, &so, NULL, NULL, &e);
            B_ENDED(rc, &e, "section_extract");
            img_free(im);
        }
    }
    /* iso, and a cut-out of its surface */
    IsoOpts io;
    iso_opts_default(&io);
    io.level = 50;
    io.threads = 1;
    Mesh m;
    mesh_init(&m);
    err_clear(&e);
    rc = iso_extract(&m, v, &io, NULL, &e);
    B_ENDED(rc, &e, "iso_extract");
    if (rc == ERR_OK) {
        CutOpts co;
        cutout_opts_default(&co);
        co.level = 50;
        co.view.w = co.view.h = 16;
        co.threads = 1;
        section_plane_normal(&co.plane, c, nrm, NULL);
        Img *im = NULL;
        err_clear(&e);
        rc = cutout_render(&im, v, &m, &co, NULL, &e);
        B_ENDED(rc, &e, "cutout_render");
        img_free(im);
    }
    mesh_done(&m);
}

static void
b_one_diag(double sx, double sy, double sz)
{
    Mat4 m;
    b_diag(&m, sx, sy, sz);
    Vol *v = b_vol(8, &m);
    if (v) {
        b_all(v);
    }
    vol_unref(v);
}

/* The reproducers of issue 14 (spacing 1e200 and 1e308 crashed or spun in
 * vren_ray, vf_composite and the rehearsal) and the small end. */
static void
extreme_spacings_end(void)
{
    double t0 = b_now();
    static const double s[][3] = {
        { 1e-7, 1e-7, 1e-7 }, { 1e200, 1e200, 1 }, { 1e200, 1e200, 1e200 },
        { 1e308, 1e308, 1 }, { 1e308, 1e308, 1e308 }, { 1e-7, 1, 1e7 },
        { 1e150, 1e150, 1e150 }, { 1e-300, 1, 1 }, { 5e-324, 5e-324, 5e-324 },
    };
    for (size_t i = 0; i < sizeof s / sizeof s[0]; i++) {
        b_one_diag(s[i][0], s[i][1], s[i][2]);
    }
    T_CHECK(b_now() - t0 < 10 * B_SLOW);
}

/* Huge and tiny determinants, mirrored, sheared, nearly singular and not
 * finite matrices. */
static void
odd_matrices_end(void)
{
    double t0 = b_now();
    for (int k = 0; k < 9; k++) {
        Mat4 m;
        b_diag(&m, 1, 1, 1);
        switch (k) {
        case 0:   /* mirrored */
            m.m[0][0] = -1;
            m.m[2][2] = -2.5;
            break;
        case 1:   /* sheared */
            m.m[0][1] = 0.8;
            m.m[1][2] = -0.6;
            break;
        case 2:   /* nearly singular: two columns almost parallel */
            m.m[0][1] = 1;
            m.m[1][1] = 1e-12;
            break;
        case 3:   /* huge determinant */
            b_diag(&m, 1e100, 1e100, 1e100);
            break;
        case 4:   /* tiny determinant */
            b_diag(&m, 1e-100, 1e-100, 1e-100);
            break;
        case 5:   /* far from the origin */
            m.m[0][3] = 1e300;
            m.m[1][3] = -1e300;
            break;
        case 6:   /* not finite */
            m.m[0][0] = INFINITY;
            break;
        case 7:
            m.m[1][2] = NAN;
            break;
        default:  /* oblique, mirrored and sheared at once */
            m.m[0][0] = 0.6;
            m.m[1][0] = 0.8;
            m.m[0][1] = 0.8;
            m.m[1][1] = -0.6;
            m.m[0][2] = 0.3;
            m.m[2][2] = 3;
            break;
        }
        Vol *v = b_vol(8, &m);
        if (v) {
            b_all(v);
        }
        vol_unref(v);
    }
    T_CHECK(b_now() - t0 < 10 * B_SLOW);
}

/* The property test: random geometries, spacing over 12 orders of
 * magnitude (1e-6 .. 1e6 mm), random rotations, mirrors and shears, small
 * random volumes; every algorithm ends with a result or a clear error, all
 * of it in under 2 s. */
static void
random_geometries_end(void)
{
    double t0 = b_now();
    int n_ok = 0;
    for (int it = 0; it < 24; it++) {
        Mat4 m;
        mat4_identity(&m);
        double s[3], q[4], l = 0;
        for (int a = 0; a < 3; a++) {
            s[a] = pow(10, -6 + 12 * b_rand());
            s[a] *= b_rand() < 0.3 ? -1 : 1;   /* mirrored axes */
        }
        for (int k = 0; k < 4; k++) {
            q[k] = b_rand() - 0.5;
            l += q[k] * q[k];
        }
        l = sqrt(l);
        for (int k = 0; k < 4; k++) {
            q[k] /= l;
        }
        /* a rotation from a random unit quaternion */
        double w = q[0], x = q[1], y = q[2], z = q[3];
        double r[3][3] = {
            { 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y) },
            { 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x) },
            { 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y) },
        };
        double sh = b_rand() < 0.5 ? 2 * b_rand() - 1 : 0;
        for (int i = 0; i < 3; i++) {
            for (int a = 0; a < 3; a++) {
                m.m[i][a] = r[i][a] * s[a];
            }
            m.m[i][1] += sh * r[i][0] * s[1];   /* a shear of axis 1 along axis 0 */
            m.m[i][3] = (b_rand() - 0.5) * 100 * fabs(s[i]);
        }
        Vol *v = b_vol(8, &m);
        if (!v) {
            continue;
        }
        b_all(v);
        n_ok += !t_case_failed();
        vol_unref(v);
    }
    T_EQ(n_ok, 24);
    T_CHECK(b_now() - t0 < 2 * B_SLOW);
}

/* --- the viewer's job list past 64 jobs ------------------------------------- */

static atomic_bool b_gate;

static int
b_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    *out = NULL;
    while (!atomic_load(&b_gate) && !progress_cancelled(pg)) {
        usleep(200);
    }
    return progress_cancelled(pg) ? err_set(e, ERR_CANCELLED, "cancelled") : ERR_OK;
}

/* 100 jobs (more than the 64 rows the job list once had on the stack): the
 * list holds them all, and x cancels the newest. */
static void
job_list_past_64(void)
{
    Ui ui;
    memset(&ui, 0, sizeof ui);
    Err e;
    err_clear(&e);
    T_EQ(sched_new(&ui.sched, 1, &e), ERR_OK);
    if (!ui.sched) {
        return;
    }
    atomic_store(&b_gate, false);
    enum { NJ = 100 };
    uint64_t last = 0;
    for (int i = 0; i < NJ; i++) {
        char name[32];
        snprintf(name, sizeof name, "job%d", i);
        Job *j = job_new(name, b_job_run, NULL, NULL, NULL, &e);
        T_CHECK(j != NULL);
        if (j) {
            last = job_id(j);
            T_EQ(sched_submit(ui.sched, j, &e), ERR_OK);
            job_unref(j);
        }
    }
    SchedInfo *info = NULL;
    int n = ui_jobs_snapshot(&ui, &info);
    T_EQ(n, NJ);
    T_CHECK(info != NULL);
    if (info && n == NJ) {
        T_EQ(info[NJ - 1].id, last);
        T_STREQ(info[NJ - 1].name, "job99");
    }
    free(info);
    ui_job_cancel(&ui, false);
    T_STREQ(ui.status, "cancelling job99");
    ui_job_cancel(&ui, false);
    T_STREQ(ui.status, "cancelling job98");
    atomic_store(&b_gate, true);
    sched_wait_idle(ui.sched);
    ui_job_cancel(&ui, false);
    T_STREQ(ui.status, "no running job to cancel");
    Job *j;
    int done = 0, cancelled = 0;
    while ((j = sched_completed_pop(ui.sched)) != NULL) {
        done += job_state(j) == JOB_DONE;
        cancelled += job_state(j) == JOB_CANCELLED;
        job_unref(j);
    }
    T_EQ(cancelled, 2);
    T_EQ(done, NJ - 2);
    sched_free(ui.sched);
}

void t_bounds(void);

void
t_bounds(void)
{
    T_RUN(extreme_spacings_end);
    T_RUN(odd_matrices_end);
    T_RUN(random_geometries_end);
    T_RUN(job_list_past_64);
}
