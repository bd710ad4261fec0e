/* t_uipicks.c - the viewer's side of the table: the fields it fills from the
 * points placed (ui_fill_picks), and that the journal line made from them
 * parses back to the same arguments. */
#include <stdlib.h>
#include <string.h>

#include "t.h"
#include "ui/ui_int.h"

/* A viewer with one image window focused and the points placed at xy. */
static void
ui_with_picks(Ui *ui, const double (*xy)[2], int n)
{
    memset(ui, 0, sizeof *ui);
    UiWin *w = ui_win_add(ui, UIW_IMAGE, "image");
    if (w) {
        w->cx = 7;
        w->cy = 9;
    }
    for (int i = 0; i < n; i++) {
        ui->picks[i][0] = xy[i][0];
        ui->picks[i][1] = xy[i][1];
        /* a patient position 2 mm per pixel, on the plane z = 5 */
        ui->picks_ras[i][0] = 2 * xy[i][0];
        ui->picks_ras[i][1] = 2 * xy[i][1];
        ui->picks_ras[i][2] = 5;
        ui->picks_has_ras[i] = true;
    }
    ui->n_picks = n;
}

static void
ui_done(Ui *ui)
{
    while (ui->n_wins > 0) {
        ui_win_close(ui, ui->n_wins - 1);
    }
}

/* Fills op's pick fields; returns the error code (the message in e). */
static int
fill(Ui *ui, OpArgs *a, const char *op, Err *e)
{
    const Op *o = op_find(op);
    T_CHECK(o != NULL);
    if (!o) {
        memset(a, 0, sizeof *a);
        return ERR_USAGE;
    }
    op_args_init(a, o);
    return ui_fill_picks(ui, NULL, a, e);
}

static void
profile_takes_the_last_two_points(void)
{
    const double xy[3][2] = { { 10, 20 }, { 30, 40 }, { 50, 60 } };
    Ui ui;
    ui_with_picks(&ui, xy, 3);
    OpArgs a;
    Err e;
    T_EQ(fill(&ui, &a, "profile", &e), ERR_OK);
    T_STREQ(op_str(&a, "from"), "30,40");
    T_STREQ(op_str(&a, "to"), "50,60");
    op_args_free(&a);
    ui.n_picks = 1;
    T_EQ(fill(&ui, &a, "profile", &e), ERR_USAGE);
    T_CONTAINS(e.msg, "place");
    op_args_free(&a);
    ui_done(&ui);
}

static void
compare_takes_two_rectangles_in_order(void)
{
    const double xy[4][2] = { { 40, 8 }, { 10, 2 }, { 60, 70 }, { 90, 95 } };
    Ui ui;
    ui_with_picks(&ui, xy, 4);
    OpArgs a;
    Err e;
    T_EQ(fill(&ui, &a, "compare", &e), ERR_OK);
    /* corners in any order make the rectangle they span */
    T_STREQ(op_str(&a, "roi1"), "rect:10,2,40,8");
    T_STREQ(op_str(&a, "roi2"), "rect:60,70,90,95");
    op_args_free(&a);
    ui_done(&ui);
}

static void
roi_shape_decides_the_points_taken(void)
{
    const double xy[3][2] = { { 1, 2 }, { 5, 2 }, { 3, 6 } };
    Ui ui;
    ui_with_picks(&ui, xy, 3);
    OpArgs a;
    Err e;
    const Op *o = op_find("roi");
    T_CHECK(o != NULL);
    if (!o) {
        return;
    }
    op_args_init(&a, o);
    T_EQ(op_args_set(&a, "shape", "poly", &e), ERR_OK);
    T_EQ(ui_fill_picks(&ui, NULL, &a, &e), ERR_OK);
    T_STREQ(op_str(&a, "region"), "poly:1,2,5,2,3,6");
    op_args_free(&a);
    op_args_init(&a, o);
    T_EQ(op_args_set(&a, "shape", "circle", &e), ERR_OK);
    T_EQ(ui_fill_picks(&ui, NULL, &a, &e), ERR_OK);
    T_STREQ(op_str(&a, "region"), "circle:5,2,4.472135955");
    op_args_free(&a);
    /* a form's value wins over the points placed */
    op_args_init(&a, o);
    T_EQ(op_args_set(&a, "region", "rect:0,0,3,3", &e), ERR_OK);
    T_EQ(ui_fill_picks(&ui, NULL, &a, &e), ERR_OK);
    T_STREQ(op_str(&a, "region"), "rect:0,0,3,3");
    op_args_free(&a);
    ui_done(&ui);
}

/* The journal line of a distance from the points placed says patient mm,
 * and parses back to the same points. */
static void
distance_line_replays(void)
{
    const double xy[2][2] = { { 0, 0 }, { 3, 4 } };
    Ui ui;
    ui_with_picks(&ui, xy, 2);
    OpArgs a, b;
    Err e;
    T_EQ(fill(&ui, &a, "measure_distance", &e), ERR_OK);
    T_EQ(op_args_pos(&a, "scan.nii", &e), ERR_OK);
    char *line = op_format(&a, &e);
    T_CHECK(line != NULL);
    if (line) {
        T_CONTAINS(line, "anamica measure distance scan.nii");
        T_CONTAINS(line, "--from-ras 0,0,5");
        T_CONTAINS(line, "--to-ras 6,8,5");
        /* split at spaces (no quoting in this line) and parse as the CLI does */
        char *argv[32];
        int argc = 0;
        for (char *t = strtok(line, " "); t && argc < 32; t = strtok(NULL, " ")) {
            argv[argc++] = t;
        }
        bool help;
        const Op *o = op_find("measure_distance");
        T_EQ(op_parse(&b, o, argc - 2, argv + 2, &help, &e), ERR_OK);
        int n0, n1;
        const double *p = op_vec(&b, "to-ras", &n0), *q = op_vec(&a, "to-ras", &n1);
        T_EQ(n0, 3);
        T_EQ(n1, 3);
        for (int i = 0; p && q && i < 3; i++) {
            T_NEAR(p[i], q[i], 0);
        }
        op_args_free(&b);
        free(line);
    }
    op_args_free(&a);
    ui_done(&ui);
}

void t_uipicks(void);
void
t_uipicks(void)
{
    T_RUN(profile_takes_the_last_two_points);
    T_RUN(compare_takes_two_rectangles_in_order);
    T_RUN(roi_shape_decides_the_points_taken);
    T_RUN(distance_line_replays);
}
