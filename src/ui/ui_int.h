/* ui_int.h - what the TUI's files share among themselves (not an API). */
#ifndef ANAMICA_UI_INT_H
#define ANAMICA_UI_INT_H

#include "../job/sched.h"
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

/* ui_ops.c: runs operation op (index into optable_ops) with args. */
void ui_op_run(Ui *ui, int op, UiArgs *args);
/* Jobs that finished: make their windows, report failures. */
void ui_jobs_collect(Ui *ui);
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
void ui_cross_move(Ui *ui, UiWin *w, int dx, int dy, int dslice);
int ui_open(Ui *ui, const char *path);
void ui_dirty_all(Ui *ui);
void ui_relayout_now(Ui *ui);
/* A line to the ANAMICA_UI_LOG file (keys, render jobs), when it is set. */
void ui_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
