/* Tests of the image-algebra language (src/alg/calc.c): parsing, errors, evaluation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alg/calc.h"
#include "alg/filt.h"
#include "core/alloc.h"
#include "core/img.h"
#include "t.h"

static char dump_buf[4096];

/* The parse tree of src, or the error message. */
static const char *
dump(const char *src)
{
    CalcProg *p;
    Err e;
    err_clear(&e);
    if (calc_parse(&p, src, &e)) {
        snprintf(dump_buf, sizeof dump_buf, "%s", e.msg);
        return dump_buf;
    }
    calc_dump(p, dump_buf, sizeof dump_buf);
    calc_free(p);
    return dump_buf;
}

static void
precedence_and_associativity(void)
{
    T_STREQ(dump("b = a + 2 * c"), "(= b (+ a (* 2 c)))");
    T_STREQ(dump("a - b - c"), "(- (- a b) c)");
    T_STREQ(dump("a / b * c"), "(* (/ a b) c)");
    T_STREQ(dump("a - b * c / d + e"), "(+ (- a (/ (* b c) d)) e)");
    T_STREQ(dump("(a + b) * c"), "(* (+ a b) c)");
    T_STREQ(dump("-a * b"), "(* (neg a) b)");
    T_STREQ(dump("2*-a"), "(* 2 (neg a))");
    T_STREQ(dump("- -a"), "(neg (neg a))");
    T_STREQ(dump("+a"), "a");
    T_STREQ(dump("a - -b"), "(- a (neg b))");
    T_STREQ(dump("b = a + sobel(a)"), "(= b (+ a (sobel a)))");
    T_STREQ(dump("x = gauss(a, 1.5e1); y = x - a;"), "(= x (gauss a 15)); (= y (- x a))");
    T_STREQ(dump("clamp(a, -1, 2.5E3)"), "(clamp a (neg 1) 2500)");
    T_STREQ(dump("laplacian(a,8)"), "(laplace a 8)");
    T_STREQ(dump(" .5 * a\n"), "(* 0.5 a)");
    T_STREQ(dump("min(a, max(b, 0))"), "(min a (max b 0))");
    CalcProg *p;
    Err e;
    T_EQ(calc_parse(&p, "m = a; b2 = m * 2", &e), ERR_OK);
    if (p) {
        T_STREQ(calc_output_name(p), "b2");
        calc_free(p);
    }
    T_EQ(calc_parse(&p, "a * 2", &e), ERR_OK);
    if (p) {
        T_CHECK(calc_output_name(p) == NULL);
        calc_free(p);
    }
}

static void
syntax_errors_give_columns(void)
{
    T_STREQ(dump("b = gauss(a, 2"), "calc: column 15: expected ')' after the arguments of "
            "gauss (the '(' at column 10), found end of input");
    T_STREQ(dump("b = a +"), "calc: column 8: expected a number, a name or '(' after '+', "
            "found end of input");
    T_STREQ(dump("b = (a"), "calc: column 7: expected ')' to close the '(' at column 5, "
            "found end of input");
    T_STREQ(dump("= a"), "calc: column 1: expected a number, a name or '(' at the start, "
            "found '='");
    T_STREQ(dump("b = a b"), "calc: column 7: expected an operator, ';' or the end after "
            "name 'a', found name 'b'");
    T_CONTAINS(dump("2 = a"), "calc: column 3: '=' must follow a single name");
    T_CONTAINS(dump("b = foo(a)"), "calc: column 5: unknown function 'foo' (the functions "
               "are sobel(a)");
    T_STREQ(dump("b = gauss(a)"), "calc: column 5: gauss takes 2 arguments (image, sigma), "
            "got 1");
    T_STREQ(dump("b = sobel(a, 2)"), "calc: column 5: sobel takes 1 argument (image), got 2");
    T_STREQ(dump("b = laplace(a, 4, 1)"), "calc: column 5: laplace takes 1 or 2 arguments "
            "(image[, 4 or 8]), got 3");
    T_STREQ(dump("b = a $ 2"), "calc: column 7: unexpected character '$'");
    T_STREQ(dump("b = a\x01"), "calc: column 6: unexpected character 0x01");
    T_CONTAINS(dump("b = 1e999"), "calc: column 5: number '1e999' is out of range");
    T_STREQ(dump("b = 2 * 1e+"), "calc: column 9: unexpected malformed number '1e+'");
    T_STREQ(dump("b = sobel(a,)"), "calc: column 13: expected a number, a name or '(' after "
            "',', found ')'");
    T_STREQ(dump("b = gauss(a 2)"), "calc: column 13: expected ',' or ')' after argument 1 of "
            "gauss, found number '2'");
    T_STREQ(dump("b = sobel + 1"), "calc: column 5: 'sobel' is a function: write "
            "sobel(image)");
    T_STREQ(dump("sobel = a"), "calc: column 1: cannot assign to 'sobel': it is a function");
    T_STREQ(dump("b = a; c = * a"), "calc: column 12: expected a number, a name or '(' after "
            "'=', found '*'");
    T_STREQ(dump(""), "calc: the expression is empty (e.g. 'b = a + sobel(a)')");
    T_STREQ(dump(" ; ;"), "calc: the expression is empty (e.g. 'b = a + sobel(a)')");
    T_STREQ(dump("b = ()"), "calc: column 6: expected a number, a name or '(' after '(', "
            "found ')'");
}

static void
limits_refused_cleanly(void)
{
    size_t n = 300;
    char *s = malloc(2 * n + 8);
    if (!s) {
        return;
    }
    /* 300 parentheses: refused; 200: fine */
    memset(s, '(', n);
    s[n] = 'a';
    memset(s + n + 1, ')', n);
    s[2 * n + 1] = '\0';
    T_CONTAINS(dump(s), "nested deeper than 256 levels");
    n = 200;
    memset(s, '(', n);
    s[n] = 'a';
    memset(s + n + 1, ')', n);
    s[2 * n + 1] = '\0';
    T_STREQ(dump(s), "a");
    free(s);
    /* 60000 unary minus signs: depth, not the C stack */
    s = malloc(60002);
    if (!s) {
        return;
    }
    memset(s, '-', 60000);
    s[60000] = 'a';
    s[60001] = '\0';
    T_CONTAINS(dump(s), "calc: column 256: expression nested deeper than 256 levels");
    free(s);
    /* longer than 64 KiB */
    s = malloc(70001);
    if (!s) {
        return;
    }
    memset(s, ' ', 70000);
    s[0] = 'a';
    s[70000] = '\0';
    T_STREQ(dump(s), "calc: the expression is longer than 65536 bytes");
    free(s);
    /* a long flat sum is not deep: 20000 terms parse and evaluate (loops, no recursion) */
    s = malloc(40002);
    if (!s) {
        return;
    }
    for (int i = 0; i < 20000; i++) {
        s[2 * i] = 'a';
        s[2 * i + 1] = '+';
    }
    s[39999] = '\0';
    Err e;
    Img *a = img_new(2, 2, 1, &e), *o = NULL;
    if (a) {
        for (int i = 0; i < 4; i++) {
            a->data[i] = 1.0f + (float)i;
        }
        const char *nm[1] = { "a" };
        const Img *im[1] = { a };
        T_EQ(calc_run(&o, s, nm, im, 1, 1, &e), ERR_OK);
        if (o) {
            T_NEAR(o->data[0], 20000, 0);
            T_NEAR(o->data[3], 80000, 0);
            img_free(o);
        }
        img_free(a);
    }
    free(s);
    char longname[100];
    memset(longname, 'x', 70);
    strcpy(longname + 70, " + 1");
    T_CONTAINS(dump(longname), "longer than 63 characters");
}

/* A w x h test image with values f(x, y). */
static Img *
test_img(int w, int h, int kind)
{
    Err e;
    Img *im = img_new(w, h, 1, &e);
    if (!im) {
        return NULL;
    }
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            double v = kind == 0 ? 3.0 * x - 2.0 * y + 0.25 * x * y
                                 : 100.0 * sin(0.7 * x) * cos(0.3 * y) + 7;
            *img_px(im, x, y) = (float)v;
        }
    }
    im->spacing[0] = 0.75;
    im->spacing[1] = 0.75;
    return im;
}

static Img *
run_th(const char *src, const Img *a, const Img *b, int threads, Err *e)
{
    const char *nm[2] = { "a", "b" };
    const Img *im[2] = { a, b };
    Img *o = NULL;
    err_clear(e);
    calc_run(&o, src, nm, im, b ? 2 : 1, threads, e);
    return o;
}

static Img *
run1(const char *src, const Img *a, const Img *b, Err *e)
{
    return run_th(src, a, b, 1, e);
}

static void
arithmetic_pixelwise(void)
{
    Img *a = test_img(9, 7, 1), *c = test_img(9, 7, 0);
    Err e;
    if (!a || !c) {
        img_free(a);
        img_free(c);
        return;
    }
    Img *o = run1("r = 2*a - a/2", a, c, &e);
    T_CHECK(o != NULL);
    size_t n = 63, bad = 0;
    for (size_t i = 0; o && i < n; i++) {
        float x = a->data[i];
        float want = (float)((double)(float)(2.0 * x) - (double)(float)(x / 2.0));
        bad += o->data[i] != want;
    }
    T_EQ(bad, 0);
    if (o) {
        T_NEAR(o->spacing[0], 0.75, 0);
        T_EQ(o->w, 9);
        T_EQ(o->h, 7);
    }
    img_free(o);
    /* two images, broadcasting, unary minus, parentheses */
    o = run1("r = (a + b) * -0.5 + 10 - b / 4", a, c, &e);
    bad = 0;
    for (size_t i = 0; o && i < n; i++) {
        double x = a->data[i], y = c->data[i];
        float s = (float)(x + y), m = (float)((double)s * -0.5), p = (float)((double)m + 10);
        float q = (float)(y / 4), want = (float)((double)p - (double)q);
        bad += o->data[i] != want;
    }
    T_CHECK(o != NULL);
    T_EQ(bad, 0);
    img_free(o);
    /* several statements; the last is the result */
    o = run1("m = a * 2; k = m + 1; out = m * k - b", a, c, &e);
    bad = 0;
    for (size_t i = 0; o && i < n; i++) {
        float m = (float)(2.0 * a->data[i]), k = (float)((double)m + 1);
        float want = (float)((double)(float)((double)m * k) - c->data[i]);
        bad += o->data[i] != want;
    }
    T_CHECK(o != NULL);
    T_EQ(bad, 0);
    img_free(o);
    /* the inputs are never written */
    float a0 = a->data[5];
    o = run1("-a", a, NULL, &e);
    T_NEAR(a->data[5], a0, 0);
    if (o) {
        T_NEAR(o->data[5], -a0, 0);
    }
    img_free(o);
    o = run1("r = a", a, NULL, &e);
    T_CHECK(o != NULL && o != a);
    if (o) {
        T_NEAR(o->data[8], a->data[8], 0);
    }
    img_free(o);
    img_free(a);
    img_free(c);
}

static void
functions_match_the_filters(void)
{
    Img *a = test_img(16, 12, 1);
    Err e;
    if (!a) {
        return;
    }
    Img *f = NULL, *o = run1("b = a + sobel(a)", a, NULL, &e);
    T_EQ(filt_sobel(&f, a, FILT_SOBEL_MAG, 1, &e), ERR_OK);
    size_t n = 16 * 12, bad = 0;
    for (size_t i = 0; o && f && i < n; i++) {
        bad += o->data[i] != (float)((double)a->data[i] + f->data[i]);
    }
    T_CHECK(o != NULL);
    T_EQ(bad, 0);
    img_free(o);
    img_free(f);
    struct {
        const char *src;
        int which;
    } cases[] = {
        { "sobelx(a)", 1 }, { "sobely(a)", 2 }, { "gauss(a, 1.5)", 3 }, { "lowpass(a, 3)", 4 },
        { "invgauss(a, 2, 0.7)", 5 }, { "highpass(a, 5)", 6 }, { "laplace(a)", 7 },
        { "laplace(a, 8)", 8 }, { "gaussian(a, 1.5)", 3 }, { "laplacian(a, 4)", 7 },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        f = NULL;
        switch (cases[c].which) {
        case 1: filt_sobel(&f, a, FILT_SOBEL_X, 1, &e); break;
        case 2: filt_sobel(&f, a, FILT_SOBEL_Y, 1, &e); break;
        case 3: filt_gauss(&f, a, 1.5, 1, &e); break;
        case 4: filt_lowpass(&f, a, 3, 1, &e); break;
        case 5: filt_invgauss(&f, a, 2, 0.7, 1, &e); break;
        case 6: filt_highpass(&f, a, 5, 1, &e); break;
        case 7: filt_laplace(&f, a, 4, 1, &e); break;
        default: filt_laplace(&f, a, 8, 1, &e); break;
        }
        o = run1(cases[c].src, a, NULL, &e);
        T_CHECK(o != NULL && f != NULL);
        bad = 0;
        for (size_t i = 0; o && f && i < n; i++) {
            bad += memcmp(&o->data[i], &f->data[i], sizeof(float)) != 0;
        }
        if (bad) {
            t_check(false, cases[c].src, __FILE__, __LINE__);
        }
        img_free(o);
        img_free(f);
    }
    img_free(a);
}

/* The threads argument reaches the filters an expression calls: one, three
 * and all threads give the same bits as the filters on one thread, on an
 * image big enough to be split (FILT_PAR_PIXELS). */
static void
threads_give_the_same_bits(void)
{
    enum { W = 256, H = 160 };
    T_CHECK(W * H >= FILT_PAR_PIXELS);
    Img *a = test_img(W, H, 1);
    Err e;
    if (!a) {
        return;
    }
    Img *g = NULL, *l = NULL;
    T_EQ(filt_gauss(&g, a, 2.5, 1, &e), ERR_OK);
    T_EQ(filt_laplace(&l, a, 8, 1, &e), ERR_OK);
    const char *src = "m = gauss(a, 2.5); b = m + laplace(a, 8)";
    static const int counts[] = { 1, 3, 0 };
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) {
        Img *o = run_th(src, a, NULL, counts[c], &e);
        T_CHECK(o != NULL && g != NULL && l != NULL);
        size_t bad = 0;
        for (size_t i = 0; o && g && l && i < (size_t)W * H; i++) {
            float want = (float)((double)g->data[i] + l->data[i]);
            bad += memcmp(&o->data[i], &want, sizeof want) != 0;
        }
        T_EQ(bad, 0);
        img_free(o);
    }
    img_free(g);
    img_free(l);
    img_free(a);
}

static void
elementwise_functions_and_ieee(void)
{
    Err e;
    Img *a = img_new(5, 1, 1, &e), *o;
    if (!a) {
        return;
    }
    const float v[5] = { -4, 0, 2.25, 9, NAN };
    for (int i = 0; i < 5; i++) {
        a->data[i] = v[i];
    }
    o = run1("abs(a)", a, NULL, &e);
    T_CHECK(o && o->data[0] == 4 && o->data[3] == 9 && isnan(o->data[4]));
    img_free(o);
    o = run1("sqrt(a)", a, NULL, &e);
    T_CHECK(o && isnan(o->data[0]) && o->data[2] == 1.5f && o->data[3] == 3);
    img_free(o);
    o = run1("min(a, 1)", a, NULL, &e);
    T_CHECK(o && o->data[0] == -4 && o->data[3] == 1 && isnan(o->data[4]));
    img_free(o);
    o = run1("max(1, a)", a, NULL, &e);
    T_CHECK(o && o->data[0] == 1 && o->data[3] == 9 && isnan(o->data[4]));
    img_free(o);
    o = run1("clamp(a, 0, 5)", a, NULL, &e);
    T_CHECK(o && o->data[0] == 0 && o->data[2] == 2.25f && o->data[3] == 5 && isnan(o->data[4]));
    img_free(o);
    o = run1("a / 0", a, NULL, &e);
    T_CHECK(o && isinf(o->data[0]) && o->data[0] < 0 && isnan(o->data[1]) && o->data[3] > 1e30);
    img_free(o);
    o = run1("a * 0 + sqrt(16) + abs(-2) - min(1, 2) + max(3, 4) * clamp(7, 0, 1)", a, NULL,
             &e);
    T_CHECK(o && o->data[2] == 9);
    img_free(o);
    o = run1("k = 3; r = a * k", a, NULL, &e);
    T_CHECK(o && o->data[0] == -12);
    img_free(o);
    img_free(a);
}

static void
evaluation_errors(void)
{
    Img *a = test_img(4, 3, 0), *b = test_img(5, 3, 0), *o;
    Err e;
    if (!a || !b) {
        img_free(a);
        img_free(b);
        return;
    }
    o = run1("r = a + b", a, b, &e);
    T_CHECK(o == NULL);
    T_EQ(e.code, ERR_RANGE);
    T_STREQ(e.msg, "calc: column 7: '+' needs images of the same size, got a 4x3 image and a "
            "5x3 image");
    o = run1("r = min(a, b)", a, b, &e);
    T_CONTAINS(e.msg, "column 12: min needs images of the same size");
    o = run1("r = a + c", a, b, &e);
    T_EQ(e.code, ERR_USAGE);
    T_STREQ(e.msg, "calc: column 9: unknown image 'c' (known: a, b)");
    o = run1("r = 2 + 3", a, NULL, &e);
    T_CONTAINS(e.msg, "calc: column 5: the result is a number, not an image");
    o = run1("r = sobel(2)", a, NULL, &e);
    T_STREQ(e.msg, "calc: column 11: sobel needs an image as argument 1, got a number");
    o = run1("r = gauss(a, a)", a, NULL, &e);
    T_STREQ(e.msg, "calc: column 14: the sigma of gauss (argument 2) must be a number, not an "
            "image");
    o = run1("r = lowpass(a, 2.5)", a, NULL, &e);
    T_STREQ(e.msg, "calc: column 16: the size of lowpass must be a whole number, not 2.5");
    o = run1("r = laplace(a, 6)", a, NULL, &e);
    T_STREQ(e.msg, "calc: column 16: laplace takes 4 or 8 neighbours, not 6");
    o = run1("r = clamp(a, 5, 1)", a, NULL, &e);
    T_STREQ(e.msg, "calc: column 14: clamp's lo (5) must not be above its hi (1)");
    o = run1("r = gauss(a, -1)", a, NULL, &e);
    T_CHECK(o == NULL);
    T_CONTAINS(e.msg, "calc: column 5: gaussian: sigma -1 is out of range");
    /* a name used before its statement is unknown at that point */
    o = run1("r = m + a; m = a", a, NULL, &e);
    T_CONTAINS(e.msg, "unknown image 'm'");
    T_CHECK(o == NULL);
    /* bad input names */
    const char *nm[2] = { "a", "a" };
    const Img *im[2] = { a, a };
    T_EQ(calc_run(&o, "a", nm, im, 2, 1, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "given twice");
    nm[0] = "sobel";
    T_EQ(calc_run(&o, "a", nm, im, 1, 1, &e), ERR_USAGE);
    T_CONTAINS(e.msg, "'sobel' cannot name an image");
    T_CHECK(calc_name_ok("img_2"));
    T_CHECK(!calc_name_ok("2img"));
    T_CHECK(!calc_name_ok("max"));
    T_CHECK(!calc_name_ok("a-b"));
    /* RGB images work with arithmetic, not with filters */
    Img *rgb = img_new(4, 3, 3, &e);
    if (rgb) {
        rgb->data[0] = 5;
        o = run1("a * 2", rgb, NULL, &e);
        T_CHECK(o && o->nc == 3 && o->data[0] == 10);
        img_free(o);
        o = run1("sobel(a)", rgb, NULL, &e);
        T_STREQ(e.msg, "calc: column 7: sobel works on grey images, got a 4x3 rgb image");
        o = run1("a + b", rgb, a, &e);
        T_CONTAINS(e.msg, "got a 4x3 rgb image and a 4x3 image");
        img_free(rgb);
    }
    img_free(a);
    img_free(b);
}

/* Every allocation failing in turn: a clean error each time, nothing leaked
 * (the sanitizer build checks the leaks). */
static void
allocation_failures_are_clean(void)
{
    Img *a = test_img(8, 8, 1);
    Err e;
    if (!a) {
        return;
    }
    const char *src = "m = gauss(a, 1); k = m * 2 - a; b = clamp(k + sobel(a), -50, 50) / m";
    Img *ok = run1(src, a, NULL, &e);
    T_CHECK(ok != NULL);
    int fails = 0, k;
    for (k = 1; k < 200; k++) {
        alloc_fail_after(k);
        Img *o = run1(src, a, NULL, &e);
        alloc_fail_after(0);
        if (o) {
            T_CHECK(ok && memcmp(o->data, ok->data, 64 * sizeof(float)) == 0);
            img_free(o);
            break;
        }
        fails++;
        T_EQ(e.code, ERR_NOMEM);
    }
    T_CHECK(fails > 5 && k < 200);
    img_free(ok);
    img_free(a);
}

static void
real_slice_edge_enhanced(void)
{
    /* a + sobel(a) on a smooth ramp plus a step: the step's edge is brightened */
    Err e;
    Img *a = img_new(20, 10, 1, &e), *o;
    if (!a) {
        return;
    }
    for (int y = 0; y < 10; y++) {
        for (int x = 0; x < 20; x++) {
            *img_px(a, x, y) = x < 10 ? 100.0f : 300.0f;
        }
    }
    o = run1("b = a + sobel(a)", a, NULL, &e);
    if (o) {
        T_NEAR(*img_px(o, 2, 5), 100, 0);          /* flat: unchanged */
        T_NEAR(*img_px(o, 9, 5), 100 + 800, 0);    /* 8 * step / 2 at the edge */
        T_NEAR(*img_px(o, 10, 5), 300 + 800, 0);
        T_NEAR(*img_px(o, 15, 5), 300, 0);
        img_free(o);
    }
    img_free(a);
}

void t_calc(void);
void
t_calc(void)
{
    T_RUN(precedence_and_associativity);
    T_RUN(syntax_errors_give_columns);
    T_RUN(limits_refused_cleanly);
    T_RUN(arithmetic_pixelwise);
    T_RUN(functions_match_the_filters);
    T_RUN(threads_give_the_same_bits);
    T_RUN(elementwise_functions_and_ieee);
    T_RUN(evaluation_errors);
    T_RUN(allocation_failures_are_clean);
    T_RUN(real_slice_edge_enhanced);
}
