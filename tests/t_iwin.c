/* Tests of intensity-window editing (src/alg/iwin.c). */
#include <math.h>
#include <string.h>

#include "alg/iwin.h"
#include "core/img.h"
#include "t.h"

/* 1 x 8 image: -100, 0, 50, 100, 150, 200, NaN, +Inf */
static Img *
row_img(void)
{
    Err e;
    Img *im = img_new(8, 1, 1, &e);
    if (im) {
        const float v[8] = { -100, 0, 50, 100, 150, 200, NAN, INFINITY };
        for (int i = 0; i < 8; i++) {
            im->data[i] = v[i];
        }
        im->spacing[0] = 0.8;
    }
    return im;
}

static void
inside_normalised_to_display_range(void)
{
    Img *im = row_img(), *o;
    Err e;
    size_t kept = 0;
    if (!im) {
        return;
    }
    T_EQ(iwin_apply(&o, im, 0, 200, false, &kept, &e), ERR_OK);
    if (o) {
        T_EQ(kept, 5);
        T_CHECK(isnan(o->data[0]));               /* below the window */
        T_NEAR(o->data[1], 0, 0);                 /* lo -> 0, bounds included */
        T_NEAR(o->data[2], 63.75, 1e-4);
        T_NEAR(o->data[3], 127.5, 1e-4);
        T_NEAR(o->data[5], 255, 0);               /* hi -> 255 */
        T_CHECK(isnan(o->data[6]));               /* NaN stays NaN */
        T_CHECK(isnan(o->data[7]));               /* Inf is never kept */
        T_NEAR(o->spacing[0], 0.8, 0);
        img_free(o);
    }
    img_free(im);
}

static void
outside_uses_the_kept_range(void)
{
    Img *im = row_img(), *o;
    Err e;
    size_t kept = 0;
    if (!im) {
        return;
    }
    /* keep < 10 or > 120: -100, 0, 150, 200 -> range -100..200 */
    T_EQ(iwin_apply(&o, im, 10, 120, true, &kept, &e), ERR_OK);
    if (o) {
        T_EQ(kept, 4);
        T_NEAR(o->data[0], 0, 0);
        T_NEAR(o->data[1], 85, 1e-4);
        T_CHECK(isnan(o->data[2]));
        T_CHECK(isnan(o->data[3]));
        T_NEAR(o->data[4], 212.5, 1e-4);
        T_NEAR(o->data[5], 255, 0);
        T_CHECK(isnan(o->data[6]) && isnan(o->data[7]));
        img_free(o);
    }
    /* one kept value: 255 */
    T_EQ(iwin_apply(&o, im, -50, 1000, true, &kept, &e), ERR_OK);
    if (o) {
        T_EQ(kept, 1);
        T_NEAR(o->data[0], 255, 0);
        img_free(o);
    }
    img_free(im);
}

static void
bad_windows_are_errors(void)
{
    Img *im = row_img(), *o;
    Err e;
    if (!im) {
        return;
    }
    T_EQ(iwin_apply(&o, im, 200, 0, false, NULL, &e), ERR_RANGE);
    T_CHECK(o == NULL);
    T_CONTAINS(e.msg, "lo must be below hi");
    T_EQ(iwin_apply(&o, im, 5, 5, false, NULL, &e), ERR_RANGE);
    T_EQ(iwin_apply(&o, im, NAN, 5, false, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "finite");
    T_EQ(iwin_apply(&o, im, 300, 400, false, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "no pixel lies inside the window 300:400 (the image's values span "
               "-100:200)");
    T_EQ(iwin_apply(&o, im, -1000, 1000, true, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "outside");
    img_free(im);
}

static void
rgb_per_sample(void)
{
    Err e;
    Img *im = img_new(1, 1, 3, &e), *o;
    if (!im) {
        return;
    }
    im->data[0] = 10;
    im->data[1] = 20;
    im->data[2] = 30;
    T_EQ(iwin_apply(&o, im, 10, 25, false, NULL, &e), ERR_OK);
    if (o) {
        T_EQ(o->nc, 3);
        T_NEAR(o->data[0], 0, 0);
        T_NEAR(o->data[1], 170, 1e-4);
        T_CHECK(isnan(o->data[2]));
        img_free(o);
    }
    img_free(im);
}

/* Every preset the viewer's level form offers is known, with lo < hi in HU. */
static void
presets_named_in_the_table(void)
{
    double lo = 0, hi = 0;
    T_CHECK(iwin_preset("bone", &lo, &hi));
    T_NEAR(lo, -450, 0);
    T_NEAR(hi, 1050, 0);
    char names[] = IWIN_PRESETS;
    int n = 0;
    for (char *p = strtok(names, "|"); p; p = strtok(NULL, "|"), n++) {
        lo = hi = 0;
        T_CHECK(iwin_preset(p, &lo, &hi));
        T_CHECK(lo < hi);
    }
    T_EQ(n, 4);
    T_CHECK(!iwin_preset("liver", &lo, &hi));
}

void t_iwin(void);
void
t_iwin(void)
{
    T_RUN(inside_normalised_to_display_range);
    T_RUN(outside_uses_the_kept_range);
    T_RUN(bad_windows_are_errors);
    T_RUN(rgb_per_sample);
    T_RUN(presets_named_in_the_table);
}
