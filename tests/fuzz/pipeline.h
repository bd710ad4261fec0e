/* pipeline.h - the structure-aware pipeline harness (issue 14): input bytes
 * become a small volume (dims 1..12, a type, a spacing or a full matrix,
 * scaling, samples) and a few numeric options; a volume vol_check refuses is
 * fine (the readers refuse it too), else slice, iso (mesh only), render
 * (every mode, 16x16), section, rehearse (one step, 16x16), measure voxels
 * and distance, and compare on two slices run on it through their run
 * functions with OpArgs made by op_args_set.  Each run must give a result or
 * an error with a message.  Shared by fuzz_pipeline.c (libFuzzer) and
 * tests/t_fuzzpipe.c (the seeds and the kept inputs under `make check`).
 *
 * The bytes, in order (past the end every byte reads 0):
 *   3 dims (1 + b % 12), type (1 + b % 8), geometry flags (bit 0: a full
 *   3x4 matrix, else a diagonal spacing; bit 1: slope and intercept),
 *   the geometry's numbers (3 or 12), slope, inter, then the options
 *   (iso level and step, render preset/view/az/el/roll/zoom/step/cut/window,
 *   section point and normal, rehearsal entry/target/steps, measure
 *   threshold and points, compare slices and ROIs), then the samples
 *   (the rest of the input, repeated; none: a ramp).
 * A number is a tag byte and one or more bytes (pl_num). */
#ifndef ANAMICA_FUZZ_PIPELINE_H
#define ANAMICA_FUZZ_PIPELINE_H

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "alg/oslice.h"
#include "core/err.h"
#include "core/img.h"
#include "core/vol.h"
#include "ops/op.h"

typedef struct PlIn {
    const uint8_t *p;
    size_t n, at;
    int bad;       /* runs that broke the contract (rc without a message ...) */
    int runs, ok;  /* runs made, runs that gave a result */
    char why[600]; /* the first break */
} PlIn;

static volatile float pl_sink;

static uint8_t
pl_u8(PlIn *s)
{
    return s->at < s->n ? s->p[s->at++] : 0;
}

/* A number: tag < 160 a mantissa byte times a power of ten 1e-12..1e12
 * (tag % 25); < 230 a small whole number; < 250 a fraction 0..1 of a
 * byte; else eight raw bytes (NaN, Inf and huge values). */
static double
pl_num(PlIn *s)
{
    uint8_t t = pl_u8(s);
    if (t < 160) {
        int8_t m = (int8_t)pl_u8(s);
        return (double)m / 16.0 * pow(10.0, (double)(t % 25) - 12.0);
    }
    if (t < 230) {
        return (double)t - 195.0;
    }
    if (t < 250) {
        return (double)pl_u8(s) / 255.0;
    }
    double d = 0;
    uint8_t b[8] = { 0 };
    for (int i = 0; i < 8; i++) {
        b[i] = pl_u8(s);
    }
    memcpy(&d, b, sizeof d);
    return d;
}

static void
pl_break(PlIn *s, const char *op, const char *what)
{
    s->bad++;
    if (!s->why[0]) {
        snprintf(s->why, sizeof s->why, "%s: %s", op, what);
    }
}

/* Sets a field; a value its range refuses leaves the default (a refusal
 * must say why). */
static void
pl_set(PlIn *s, OpArgs *a, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void
pl_set(PlIn *s, OpArgs *a, const char *name, const char *fmt, ...)
{
    char text[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    Err e = { 0 };
    if (op_args_set(a, name, text, &e) != ERR_OK && !e.msg[0]) {
        pl_break(s, name, "op_args_set refused without a message");
    }
}

/* Runs op on the input; checks the contract and frees the result. */
static void
pl_run(PlIn *s, OpArgs *a, const OpIn *in)
{
    OpResult res;
    op_result_init(&res);
    Err e = { 0 };
    s->runs++;
    /* as the command line and the viewer do: required fields first */
    int rc = op_args_complete(a, &e);
    rc = rc ? rc : a->op->run(&res, a, in, NULL, &e);
    if (rc != ERR_OK) {
        if (!e.msg[0]) {
            pl_break(s, a->op->name, "an error without a message");
        }
    } else {
        s->ok++;
        if (res.kind == OPR_IMAGE) {
            if (!res.img || res.img->w < 1 || res.img->h < 1) {
                pl_break(s, a->op->name, "an image result without an image");
            } else {
                size_t np = (size_t)res.img->w * (size_t)res.img->h * (size_t)res.img->nc;
                float sum = 0;
                for (size_t i = 0; i < np; i++) {
                    sum += res.img->data[i]; /* ASan sees a short buffer */
                }
                pl_sink = sum;
            }
        }
        if (res.kind == OPR_FRAMES && res.n_frames < 1) {
            pl_break(s, a->op->name, "a frames result without frames");
        }
    }
    op_result_free(&res);
    op_args_free(a);
}

static void
pl_init(PlIn *s, OpArgs *a, const char *name)
{
    const Op *op = op_find(name);
    if (!op) {
        pl_break(s, name, "no such op");
        op = op_find("info");
    }
    op_args_init(a, op);
    op_args_pos(a, "fuzz.mha", &(Err){ 0 });
}

static void
pl_fill(Vol *v, PlIn *s)
{
    size_t nb = vol_bytes(v);
    uint8_t *d = v->data;
    size_t left = s->n - s->at;
    for (size_t i = 0; i < nb; i++) {
        d[i] = left ? s->p[s->at + i % left] : (uint8_t)(i * 7 + i / 13);
    }
}

/* The centre of voxel (fi, fj, fk) given as fractions 0..1 of the dims, in mm. */
static void
pl_ras(const Vol *v, double f0, double f1, double f2, double ras[3])
{
    double ijk[3] = { f0 * (double)(v->dim[0] - 1), f1 * (double)(v->dim[1] - 1),
                      f2 * (double)(v->dim[2] - 1) };
    vol_index_to_ras(v, ijk, ras);
}

/* 0..12 from any number (0 for NaN and Inf). */
static long
pl_small(double d)
{
    return isfinite(d) ? (long)fabs(fmod(d, 13)) : 0;
}

static void
pl_picture(PlIn *s, OpArgs *a, const Vol *v, const double pnum[8], uint8_t flags)
{
    static const char *const views[] = { "front", "back", "left", "right", "top", "bottom" };
    static const char *const presets[] = { "skin", "bone", "vessels", "brain" };
    pl_set(s, a, "size", "16x16");
    pl_set(s, a, "view", "%s", views[flags % 6]);
    if (flags & 0x08) {
        pl_set(s, a, "preset", "%s", presets[(flags >> 4) & 3]);
    }
    pl_set(s, a, "azimuth", "%.17g", pnum[0]);
    pl_set(s, a, "elevation", "%.17g", pnum[1]);
    pl_set(s, a, "roll", "%.17g", pnum[2]);
    if (flags & 0x40) {
        pl_set(s, a, "zoom", "%.17g", pnum[3]);
        pl_set(s, a, "perspective", "yes");
    }
    if (flags & 0x80) {
        pl_set(s, a, "step", "%.17g", pnum[4]);
        pl_set(s, a, "no-shade", "yes");
    }
    if (pnum[5] != 0) {
        long x0 = pl_small(pnum[5]), x1 = x0 + pl_small(pnum[6]);
        pl_set(s, a, "cut", "%ld:%ld,0:%zu,%ld:%ld", x0, x1, v->dim[1] / 2, x0 / 2, x1);
    }
    if (pnum[7] != 0) {
        double lo = pnum[6], hi = pnum[6] + fabs(pnum[7]);
        pl_set(s, a, "window", "%.17g:%.17g", lo, hi);
    }
}

/* Runs the table's operations on the volume the input makes.  Returns the
 * number of contract breaks (0: clean); s->why names the first. */
static int
pl_pipeline(PlIn *s)
{
    size_t dim[3];
    for (int k = 0; k < 3; k++) {
        dim[k] = 1 + pl_u8(s) % 12;
    }
    VolType t = (VolType)(1 + pl_u8(s) % 8);
    uint8_t gflags = pl_u8(s);
    Err e = { 0 };
    Vol *v = vol_new(t, dim, "fuzz", &e);
    if (!v) {
        pl_break(s, "vol_new", e.msg[0] ? e.msg : "NULL without a message");
        return s->bad;
    }
    if (gflags & 1) {
        Mat4 m;
        mat4_identity(&m);
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 4; c++) {
                m.m[r][c] = pl_num(s);
            }
        }
        vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    } else {
        double sp[3];
        for (int k = 0; k < 3; k++) {
            sp[k] = pl_num(s);
            sp[k] = sp[k] == 0 ? 1 : sp[k];
        }
        vol_spacing_set(v, sp[0], sp[1], sp[2]);
    }
    if (gflags & 2) {
        v->slope = pl_num(s);
        v->inter = pl_num(s);
    }
    /* the options, read before the samples take the rest */
    double level = pl_num(s);
    uint8_t istep = pl_u8(s);
    uint8_t rflags = pl_u8(s);
    double pnum[8];
    for (int k = 0; k < 8; k++) {
        pnum[k] = pl_num(s);
    }
    double spt[3] = { pl_u8(s) / 255.0, pl_u8(s) / 255.0, pl_u8(s) / 255.0 };
    double nrm[3] = { pl_num(s), pl_num(s), pl_num(s) };
    uint8_t sflags = pl_u8(s);
    double sspace = pl_num(s);
    double reh[6];
    for (int k = 0; k < 6; k++) {
        reh[k] = pl_u8(s) / 255.0;
    }
    uint8_t steps = pl_u8(s), cut = pl_u8(s);
    double thr[2] = { pl_num(s), pl_num(s) };
    double mp[6];
    for (int k = 0; k < 6; k++) {
        mp[k] = pl_num(s);
    }
    uint8_t cmp[8];
    for (int k = 0; k < 8; k++) {
        cmp[k] = pl_u8(s);
    }
    pl_fill(v, s);
    if (vol_check(v, "fuzz", &e) != ERR_OK) {
        if (!e.msg[0]) {
            pl_break(s, "vol_check", "refused without a message");
        }
        vol_unref(v);
        return s->bad;
    }
    OpIn in = { .vol = v, .threads = 1 };
    OpArgs a;
    static const char *const axes[] = { "axial", "coronal", "sagittal" };

    pl_init(s, &a, "slice");
    pl_set(s, &a, "axis", "%s", axes[cmp[0] % 3]);
    pl_set(s, &a, "index", "%d", cmp[1] % 14);
    if (cmp[2] & 1) {
        pl_set(s, &a, "neurological", "yes");
    }
    if (cmp[2] & 2) {
        pl_set(s, &a, "native", "yes");
    }
    if (cmp[2] & 4) {
        pl_set(s, &a, "zoom", "%.17g", pnum[3]);
    }
    pl_run(s, &a, &in);

    pl_init(s, &a, "iso");
    pl_set(s, &a, "level", "%.17g", level);
    pl_set(s, &a, "step", "%d", 1 + istep % 4);
    pl_run(s, &a, &in);

    static const char *const modes[] = { "surface", "transparent", "mip" };
    for (int m = 0; m < 3; m++) {
        pl_init(s, &a, "render");
        pl_set(s, &a, "mode", "%s", modes[m]);
        if (m == 0) {
            pl_set(s, &a, "level", "%.17g", level);
        }
        pl_picture(s, &a, v, pnum, rflags);
        pl_run(s, &a, &in);
    }

    pl_init(s, &a, "section");
    double p[3];
    pl_ras(v, spt[0], spt[1], spt[2], p);
    pl_set(s, &a, "point", "%.17g,%.17g,%.17g", p[0], p[1], p[2]);
    if (sflags & 1) {
        pl_set(s, &a, "angles", "%.17g,%.17g,%.17g,%.17g", nrm[0], nrm[1], nrm[2], sspace);
    } else {
        pl_set(s, &a, "normal", "%.17g,%.17g,%.17g", nrm[0], nrm[1], nrm[2]);
    }
    if (sflags & 2) {
        pl_set(s, &a, "spacing", "%.17g", sspace);
    }
    if (sflags & 4) {
        pl_set(s, &a, "size", "%dx%d", 1 + (sflags >> 3) % 32, 1 + cmp[3] % 32);
    }
    pl_run(s, &a, &in);

    pl_init(s, &a, "rehearse");
    double en[3], ta[3];
    pl_ras(v, reh[0], reh[1], reh[2], en);
    pl_ras(v, reh[3], reh[4], reh[5], ta);
    if (cut & 0x80) { /* outside the volume, and as the bytes give it */
        en[0] += pnum[5];
        ta[1] += pnum[6];
    }
    pl_set(s, &a, "entry", "%.17g,%.17g,%.17g", en[0], en[1], en[2]);
    pl_set(s, &a, "target", "%.17g,%.17g,%.17g", ta[0], ta[1], ta[2]);
    int ns = 1 + steps % 8;
    pl_set(s, &a, "steps", "%d", ns);
    pl_set(s, &a, "show-step", "%d", 1 + (steps >> 3) % ns);
    if (cut & 1) {
        pl_set(s, &a, "cut-size", "%dx%d", 1 + (cut >> 1) % 40, 1 + (cut >> 3) % 40);
    } else {
        pl_set(s, &a, "width", "%.17g", sspace);
        pl_set(s, &a, "height", "%.17g", pnum[4]);
    }
    pl_picture(s, &a, v, pnum, (uint8_t)(rflags & 0x7f));
    pl_run(s, &a, &in);

    pl_init(s, &a, "measure_voxels");
    pl_set(s, &a, "threshold", "%.17g:%.17g", fmin(thr[0], thr[1]),
           fmax(thr[0], thr[1]) + (thr[0] == thr[1]));
    pl_run(s, &a, &in);

    pl_init(s, &a, "measure_distance");
    pl_set(s, &a, "from", "%.17g,%.17g,%.17g", mp[0], mp[1], mp[2]);
    pl_set(s, &a, "to", "%.17g,%.17g,%.17g", mp[3], mp[4], mp[5]);
    pl_run(s, &a, &in);

    /* compare: two slices of the volume, a rectangle and a circle */
    OsliceAxis ax = (OsliceAxis)(cmp[4] % 3);
    long cnt = oslice_count(v, ax);
    Img *im[2] = { NULL, NULL };
    for (int k = 0; k < 2; k++) {
        long idx = cnt > 0 ? (long)cmp[5 + k] % cnt : 0;
        if (oslice_extract(&im[k], v, ax, idx, OSLICE_RADIOLOGICAL, &e) != ERR_OK
            && !e.msg[0]) {
            pl_break(s, "oslice_extract", "an error without a message");
        }
    }
    if (im[0] && im[1]) {
        OpIn ci = { .img = im[0], .imgs = { im[1] }, .n_imgs = 1, .threads = 1 };
        pl_init(s, &a, "compare");
        int w = im[0]->w, h = im[0]->h;
        pl_set(s, &a, "roi1", "rect:%d,%d,%d,%d", cmp[7] % w, cmp[7] / 16 % h, w - 1, h - 1);
        pl_set(s, &a, "roi2", "circle:%d,%d,%.17g", cmp[5] % 16, cmp[6] % 16, 0.5 + mp[0]);
        if (cmp[7] & 1) {
            pl_set(s, &a, "bins", "%d", 1 + cmp[3]);
        }
        pl_run(s, &a, &ci);
    }
    img_free(im[0]);
    img_free(im[1]);
    vol_unref(v);
    return s->bad;
}

#endif
