/* ui_int.h - what the TUI's files share among themselves (not an API). */
#ifndef ANAMICA_UI_INT_H
#define ANAMICA_UI_INT_H

#include "../job/sched.h"
#include "../ops/op.h"
#include "../script/key.h"
#include "../script/menu.h"
#include "../script/optable.h"
#include "ui.h"

/* Arguments of one operation call: the item's or binding's presets, then
 * the values a dialog form gave (later ones win). */
enum { UI_ARGS_MAX = 24 };
typedef struct UiArgs {
    int n;
    char name[UI_ARGS_MAX][32];
    char value[UI_ARGS_MAX][256];
} UiArgs;

void ui_args_add(UiArgs *a, const char *name, const char *value);
const char *ui_arg(const UiArgs *a, const char *name, const char *def);

KeyCode ui_key_from_curses(int ch);

/* What a job's result is (job_set_kind): results reach windows by it. */
enum { UI_JOB_OP = 1, UI_JOB_VREN };

/* Runs parsed arguments (taken over) on the focused window's image or volume
 * where they name no input; ui_op_collect journals the line and opens the result. */
void ui_op_submit(Ui *ui, OpArgs *args);
/* A finished UI_JOB_OP job: its result to a window or the status line. */
void ui_op_collect(Ui *ui, Job *j);
/* Fills a's fields that come from the crosshair or the points placed (OpPick)
 * and that no form gave; w NULL: the focused window. */
int ui_fill_picks(Ui *ui, UiWin *w, OpArgs *a, Err *e);
void ui_fill_picks_lax(Ui *ui, UiWin *w, OpArgs *a); /* what it can: a form's first values */
/* Whether f takes effect with a's values so far (its .when holds). */
bool ui_field_applies(const OpArgs *a, const OpField *f);
/* ui_vren.c: render and rehearsal windows; a finished UI_JOB_VREN job. */
void ui_op_render(Ui *ui, UiWin *w, const OpArgs *a, bool relative);
void ui_op_render_cut(Ui *ui, UiWin *w, const OpArgs *a);
void ui_op_rehearse(Ui *ui, UiWin *w, const OpArgs *a, bool step_only);
void ui_vren_job_done(Ui *ui, Job *j);
/* A plot window of n points (n + 1 x edges for steps and bars), copied. */
void ui_plot_window(Ui *ui, const char *title, const double *x, const double *y, int n,
                    int style, const char *xl, const char *yl);
/* Runs a `:` line: any command line of the table, on the focused window's
 * image or volume where it names no input; journalled like a menu operation. */
void ui_command_run(Ui *ui, const char *line);
/* ui_prompt.c: reads the `:` line at the bottom of the screen and runs it. */
void ui_command_prompt(Ui *ui);
/* --results: keeps what a journalled operation showed (an image under the
 * name its line writes, numbers in measures.txt after the line). */
void ui_keep_result(Ui *ui, const char *line, const char *name, const OpResult *res);
/* Worker threads for a job: the cores of this machine. */
int ui_threads(void);
void ui_say(Ui *ui, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ui_ops.c: runs operation op (index into optable_ops) with args. */
void ui_op_run(Ui *ui, int op, UiArgs *args);
/* Jobs that finished: make their windows, report failures. */
void ui_jobs_collect(Ui *ui);
/* Every job the scheduler knows, oldest first, in an array the caller frees
 * (*out; no fixed size: a session can run any number of jobs); the count,
 * or -1 when memory runs out (*out NULL). */
int ui_jobs_snapshot(Ui *ui, SchedInfo **out);
/* job_cancel: the newest running or queued job; all: every one. */
void ui_job_cancel(Ui *ui, bool all);
/* The image the focused window shows (a copy the caller frees), or NULL. */
Img *ui_focus_img(Ui *ui, UiWin **win);
void ui_journal(Ui *ui, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Starts the rendering of window w again for its current view and size: cancels its
 * live job, bumps its generation, submits a preview (the full frame follows it). */
void ui_vren_start(Ui *ui, UiWin *w);

/* ui_menu.c: the menu bar (modal); returns the chosen item entry or -1. */
int ui_menu_bar(Ui *ui, int start_entry);
/* A dialog form (modal) adding its values to args; false when cancelled. */
bool ui_form(Ui *ui, const MenuForm *f, UiArgs *args);
/* A list to choose from (modal): the index chosen, or -1 (Esc). */
int ui_choose(Ui *ui, const char *title, const char *const *lines, int n);
/* The focused window's pop-up menu: its context's key bindings, to run one. */
void ui_popup_menu(Ui *ui);
/* Shows lines in a box until a key is pressed. */
void ui_popup(Ui *ui, const char *title, const char *const *lines, int n);

/* ui_view.c */
Img *ui_view_slice(Ui *ui, const UiWin *w);
void ui_view_draw(Ui *ui, UiWin *w);
/* Pixel of the crosshair on slice window w (false when none). */
bool ui_view_cross_px(Ui *ui, const UiWin *w, int *x, int *y);

/* ui_main.c */
/* A help window with the keys in force for the focused window. */
void ui_help_open(Ui *ui);
void ui_cross_move(Ui *ui, UiWin *w, int dx, int dy, int dslice);
int ui_open(Ui *ui, const char *path);
void ui_dirty_all(Ui *ui);
void ui_relayout_now(Ui *ui);
/* A line to the ANAMICA_UI_LOG file (keys, render jobs), when it is set. */
void ui_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
