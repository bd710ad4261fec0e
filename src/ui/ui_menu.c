/* ui_menu.c - the menu bar with its pull-downs, dialog forms and pop-ups,
 * all drawn from the menu script (src/script/menu.h).  Each is modal: it
 * runs its own key loop, and on closing the screen is repainted (the
 * pull-downs covered images that curses cannot restore). */
#include <curses.h>
#include <stdlib.h>
#include <string.h>

#include "ui_int.h"

static int
ui_menu_count(const Menu *m, int first)
{
    int n = 0;
    for (int i = first; i >= 0; i = m->entries[i].next) {
        n++;
    }
    return n;
}

static int
ui_menu_nth(const Menu *m, int first, int k)
{
    int i = first;
    while (i >= 0 && k-- > 0) {
        i = m->entries[i].next;
    }
    return i;
}

static int
ui_menu_bar_first(const Menu *m)
{
    for (int i = 0; i < m->n_entries; i++) {
        if (m->entries[i].parent < 0) {
            return i;
        }
    }
    return -1;
}

static void
ui_menu_draw_bar(const Menu *m, int sel)
{
    attron(A_REVERSE);
    mvhline(0, 0, ' ', COLS);
    int x = 1;
    for (int i = ui_menu_bar_first(m); i >= 0; i = m->entries[i].next) {
        if (i == sel) {
            attroff(A_REVERSE);
        }
        mvprintw(0, x, " %s ", m->entries[i].label);
        if (i == sel) {
            attron(A_REVERSE);
        }
        x += (int)strlen(m->entries[i].label) + 3;
    }
    attroff(A_REVERSE);
}

/* Draws one pull-down at (y, x); returns its window (caller deletes). */
static WINDOW *
ui_menu_drop(const Menu *m, int first, int sel, int y, int x)
{
    int n = ui_menu_count(m, first), w = 8;
    for (int i = first; i >= 0; i = m->entries[i].next) {
        int l = (int)strlen(m->entries[i].label) + 16;
        w = l > w ? l : w;
    }
    if (x + w > COLS) {
        x = COLS - w > 0 ? COLS - w : 0;
    }
    WINDOW *win = newwin(n + 2, w, y, x);
    if (!win) {
        return NULL;
    }
    box(win, 0, 0);
    int r = 1;
    for (int i = first; i >= 0; i = m->entries[i].next, r++) {
        const MenuEntry *en = &m->entries[i];
        if (en->kind == MENU_SEP) {
            mvwhline(win, r, 1, ACS_HLINE, w - 2);
            continue;
        }
        if (i == sel) {
            wattron(win, A_REVERSE);
        }
        char kn[KEY_NAME_MAX] = "", acc[KEY_NAME_MAX + 2] = "";
        key_to_name(en->key, kn, sizeof kn);
        if (en->kind == MENU_ITEM && en->accel != KEYC_NONE) {
            key_to_name(en->accel, acc, sizeof acc);
        }
        mvwprintw(win, r, 1, " %s %-*s%s%*s ", kn, w - 8 - (int)strlen(acc) - (int)strlen(kn),
                  en->label, en->kind == MENU_SUB ? ">" : "", (int)strlen(acc), acc);
        if (i == sel) {
            wattroff(win, A_REVERSE);
        }
    }
    redrawwin(win); /* every cell: curses thinks the image cells below are blank */
    wrefresh(win);
    fflush(stdout); /* stdout carries sixel too: push curses' bytes out before blocking */
    return win;
}

/* Runs the pull-down whose entries start at first; returns the chosen item,
 * -1 on Esc, -2 to move left, -3 to move right on the bar, and
 * UI_MENU_JUMP - k to open bar menu k (a key that is no item here but is
 * a bar menu's key, so F10 then a letter reaches any menu). */
enum { UI_MENU_JUMP = -100 };
static int
ui_menu_pull(Ui *ui, int first, int y, int x, int depth)
{
    const Menu *m = ui->menu;
    int n = ui_menu_count(m, first), k = 0;
    while (k < n && m->entries[ui_menu_nth(m, first, k)].kind == MENU_SEP) {
        k++;
    }
    for (;;) {
        int sel = ui_menu_nth(m, first, k);
        WINDOW *win = ui_menu_drop(m, first, sel, y, x);
        nodelay(stdscr, FALSE);
        int ch = getch();
        nodelay(stdscr, TRUE);
        KeyCode kc = ui_key_from_curses(ch);
        if (win) {
            delwin(win);
        }
        int chosen = -1;
        if (kc == KEYC_ESC) {
            return -1;
        } else if (kc == KEYC_UP || kc == KEYC_DOWN) {
            do {
                k = (k + (kc == KEYC_UP ? n - 1 : 1)) % n;
            } while (m->entries[ui_menu_nth(m, first, k)].kind == MENU_SEP);
            continue;
        } else if (kc == KEYC_LEFT) {
            return depth > 2 ? -1 : -2;
        } else if (kc == KEYC_RIGHT && m->entries[sel].kind != MENU_SUB) {
            return -3;
        } else if (kc == KEYC_ENTER || kc == KEYC_RIGHT) {
            chosen = sel;
        } else {
            for (int i = first; i >= 0; i = m->entries[i].next) {
                if (m->entries[i].kind != MENU_SEP && m->entries[i].key == kc) {
                    chosen = i;
                }
            }
            if (chosen < 0) {
                int b = 0;
                for (int i = ui_menu_bar_first(m); i >= 0; i = m->entries[i].next, b++) {
                    if (m->entries[i].key == kc) {
                        return UI_MENU_JUMP - b;
                    }
                }
                continue;
            }
        }
        if (m->entries[chosen].kind == MENU_SUB) {
            int r = ui_menu_pull(ui, m->entries[chosen].first_child, y + 1 + k, x + 12, depth + 1);
            touchwin(stdscr);
            refresh();
            fflush(stdout);
        fflush(stdout);
            if (r >= 0 || r == -2 || r == -3 || r <= UI_MENU_JUMP) {
                return r;
            }
            continue;
        }
        return chosen;
    }
}

int
ui_menu_bar(Ui *ui, int start)
{
    const Menu *m = ui->menu;
    int first = ui_menu_bar_first(m), n = ui_menu_count(m, first), k = 0;
    if (first < 0) {
        return -1;
    }
    if (start >= 0) {
        for (int i = 0; i < n; i++) {
            if (ui_menu_nth(m, first, i) == start) {
                k = i;
            }
        }
    }
    int result = -1;
    /* the bar first: a letter opens its menu, arrows move, Enter or Down drops */
    bool dropped = start >= 0;
    for (;;) {
        int sel = ui_menu_nth(m, first, k);
        ui_menu_draw_bar(m, sel);
        refresh();
        fflush(stdout);
        if (!dropped) {
            nodelay(stdscr, FALSE);
            KeyCode kc = ui_key_from_curses(getch());
            nodelay(stdscr, TRUE);
            if (kc == KEYC_ESC) {
                break;
            } else if (kc == KEYC_LEFT || kc == KEYC_RIGHT) {
                k = (k + (kc == KEYC_LEFT ? n - 1 : 1)) % n;
            } else if (kc == KEYC_ENTER || kc == KEYC_DOWN) {
                dropped = true;
            } else {
                for (int i = 0; i < n; i++) {
                    if (m->entries[ui_menu_nth(m, first, i)].key == kc) {
                        k = i;
                        dropped = true;
                    }
                }
            }
            continue;
        }
        int x = 1;
        for (int i = 0; i < k; i++) {
            x += (int)strlen(m->entries[ui_menu_nth(m, first, i)].label) + 3;
        }
        int r = m->entries[sel].kind == MENU_SUB
              ? ui_menu_pull(ui, m->entries[sel].first_child, 1, x, 2) : sel;
        touchwin(stdscr);
        if (r == -2 || r == -3) {
            k = (k + (r == -2 ? n - 1 : 1)) % n;
            continue;
        }
        if (r <= UI_MENU_JUMP) {
            k = UI_MENU_JUMP - r;
            continue;
        }
        result = r;
        break;
    }
    ui->relayout = true; /* the pull-downs covered images: repaint all */
    return result;
}

/* ---- dialog forms ---- */

static const char *
ui_form_value(const MenuField *f, const UiArgs *a, const char *fallback)
{
    const char *v = ui_arg(a, f->name, NULL);
    return v ? v : (f->def ? f->def : fallback);
}

bool
ui_form(Ui *ui, const MenuForm *f, UiArgs *args)
{
    char val[16][256];
    int n = f->n_fields < 16 ? f->n_fields : 16;
    const Op *op = op_find(optable_ops[f->op].name);
    /* point and region fields start from what the run would take: the
     * crosshair or the points placed (ui_fill_picks), so the form shows it */
    OpArgs pre;
    bool have_pre = op != NULL;
    if (have_pre) {
        Err e;
        op_args_init(&pre, op);
        for (int i = 0; i < args->n; i++) {
            if (args->value[i][0] && op_args_find(&pre, args->name[i]) >= 0) {
                op_args_set(&pre, args->name[i], args->value[i], &e);
            }
        }
        ui_fill_picks_lax(ui, NULL, &pre);
    }
    for (int i = 0; i < n; i++) {
        const MenuField *fl = &f->fields[i];
        const char *v = ui_form_value(fl, args, "");
        int k = have_pre ? op_args_find(&pre, fl->name) : -1;
        const char *picked = k >= 0 && pre.f[k]->pick != OPP_NONE && pre.val[k].set
                           ? op_str(&pre, fl->name) : NULL;
        snprintf(val[i], sizeof val[i], "%s", !v[0] && picked ? picked : v);
        if (fl->kind == MENU_FIELD_CHOICE && !val[i][0] && fl->n_choices > 0) {
            snprintf(val[i], sizeof val[i], "%s", fl->choices[0]);
        }
    }
    if (have_pre) {
        op_args_free(&pre);
    }
    int cur = 0, h = n + 6, w = 72;
    w = w > COLS ? COLS : w;
    bool ok = false;
    char bad[ERR_MSG_MAX] = ""; /* a value the table refuses, shown in the form */
    for (;;) {
        WINDOW *win = newwin(h, w, (LINES - h) / 2, (COLS - w) / 2);
        if (!win) {
            break;
        }
        keypad(win, TRUE);
        box(win, 0, 0);
        mvwprintw(win, 0, 2, " %s ", f->title);
        for (int i = 0; i < n; i++) {
            const MenuField *fl = &f->fields[i];
            mvwprintw(win, 1 + i, 2, "%-18.18s", fl->label);
            if (i == cur) {
                wattron(win, A_REVERSE);
            }
            if (fl->kind == MENU_FIELD_NUMBER) {
                /* slider: the position of the value in its range */
                double x = atof(val[i]);
                double t = fl->max > fl->min ? (x - fl->min) / (fl->max - fl->min) : 0;
                int sl = 16, p = (int)(t * sl + 0.5);
                p = p < 0 ? 0 : (p > sl ? sl : p);
                mvwprintw(win, 1 + i, 21, "%-12.12s [%.*s|%.*s]", val[i][0] ? val[i] : "-", p,
                          "================", sl - p, "----------------");
            } else if (fl->kind == MENU_FIELD_CHOICE) {
                wmove(win, 1 + i, 21);
                for (int c = 0; c < fl->n_choices; c++) {
                    wprintw(win, strcmp(fl->choices[c], val[i]) == 0 ? "(%s) " : " %s  ",
                            fl->choices[c]);
                }
            } else {
                mvwprintw(win, 1 + i, 21, "%-*.*s", w - 24, w - 24, val[i]);
            }
            if (i == cur) {
                wattroff(win, A_REVERSE);
            }
        }
        const MenuField *cf = n > 0 ? &f->fields[cur] : NULL;
        if (bad[0]) {
            wattron(win, A_BOLD);
        }
        /* an empty value is the field's default: say which when the table
         * gives it as a rule ("1; 2 with --op invgauss") */
        char help[512];
        const char *rule = NULL;
        for (int k = 0; op && cf && !val[cur][0] && k < op->n_fields; k++) {
            if (strcmp(op->fields[k].name, cf->name) == 0) {
                rule = op->fields[k].rule;
            }
        }
        snprintf(help, sizeof help, "%s%s%s%s", cf && cf->help ? cf->help : "",
                 rule ? " (empty: " : "", rule ? rule : "", rule ? ")" : "");
        mvwprintw(win, n + 2, 2, "%-*.*s", w - 4, w - 4, bad[0] ? bad : help);
        wattroff(win, A_BOLD);
        mvwprintw(win, n + 4, 2, "[ Enter: OK ]  [ Esc: cancel ]   up/down: field, left/right: "
                  "change");
        redrawwin(win);
        wrefresh(win);
    fflush(stdout); /* stdout carries sixel too: push curses' bytes out before blocking */
        int ch = wgetch(win);
        delwin(win);
        KeyCode kc = ui_key_from_curses(ch);
        if (kc == KEYC_ESC) {
            break;
        }
        if (kc == KEYC_ENTER) {
            /* every value checked against its field: an error stays in the form */
            bad[0] = '\0';
            for (int i = 0; op && i < n && !bad[0]; i++) {
                Err e;
                for (int k = 0; k < op->n_fields; k++) {
                    if (strcmp(op->fields[k].name, f->fields[i].name) == 0 && val[i][0]
                        && op_field_check(&op->fields[k], val[i], &e)) {
                        snprintf(bad, sizeof bad, "%s", e.msg);
                        cur = i;
                    }
                }
            }
            if (!bad[0]) {
                ok = true;
                break;
            }
            continue;
        }
        bad[0] = '\0';
        if (!cf) {
            continue;
        }
        size_t len = strlen(val[cur]);
        if (kc == KEYC_UP || kc == (KEYC_SHIFT | KEYC_TAB)) {
            cur = (cur + n - 1) % n;
        } else if (kc == KEYC_DOWN || kc == KEYC_TAB) {
            cur = (cur + 1) % n;
        } else if ((kc == KEYC_LEFT || kc == KEYC_RIGHT) && cf->kind == MENU_FIELD_NUMBER) {
            double step = cf->step > 0 ? cf->step : 1, x = atof(val[cur]);
            x += kc == KEYC_LEFT ? -step : step;
            x = x < cf->min ? cf->min : (x > cf->max ? cf->max : x);
            snprintf(val[cur], sizeof val[cur], "%g", x);
        } else if ((kc == KEYC_LEFT || kc == KEYC_RIGHT) && cf->kind == MENU_FIELD_CHOICE) {
            int c = 0;
            while (c < cf->n_choices && strcmp(cf->choices[c], val[cur]) != 0) {
                c++;
            }
            c = (c + (kc == KEYC_LEFT ? cf->n_choices - 1 : 1))
                % (cf->n_choices ? cf->n_choices : 1);
            snprintf(val[cur], sizeof val[cur], "%s", cf->n_choices ? cf->choices[c] : "");
        } else if (kc == KEYC_BACKSPACE && len > 0 && cf->kind != MENU_FIELD_CHOICE) {
            val[cur][len - 1] = '\0';
        } else if (cf->kind != MENU_FIELD_CHOICE && ((kc >= 0x20 && kc < 0x7f) || kc == KEYC_SPACE)
                   && len + 1 < sizeof val[cur]) {
            val[cur][len] = (char)(kc == KEYC_SPACE ? ' ' : kc);
            val[cur][len + 1] = '\0';
        }
    }
    if (ok) {
        for (int i = 0; i < n; i++) {
            ui_args_add(args, f->fields[i].name, val[i]);
        }
    }
    ui->relayout = true;
    return ok;
}

void
ui_popup(Ui *ui, const char *title, const char *const *lines, int n)
{
    int w = 20;
    for (int i = 0; i < n; i++) {
        int l = (int)strlen(lines[i]) + 4;
        w = l > w ? l : w;
    }
    w = w > COLS ? COLS : w;
    int h = n + 4 > LINES ? LINES : n + 4;
    WINDOW *win = newwin(h, w, (LINES - h) / 2, (COLS - w) / 2);
    if (win) {
        box(win, 0, 0);
        mvwprintw(win, 0, 2, " %s ", title);
        for (int i = 0; i < n && i < h - 4; i++) {
            mvwaddnstr(win, 1 + i, 2, lines[i], w - 4);
        }
        mvwprintw(win, h - 2, 2, "(any key)");
        redrawwin(win);
        wrefresh(win);
    fflush(stdout); /* stdout carries sixel too: push curses' bytes out before blocking */
        nodelay(stdscr, FALSE);
        getch();
        nodelay(stdscr, TRUE);
        delwin(win);
    }
    ui->relayout = true;
}

int
ui_choose(Ui *ui, const char *title, const char *const *lines, int n)
{
    int w = (int)strlen(title) + 8, cur = 0;
    for (int i = 0; i < n; i++) {
        int l = (int)strlen(lines[i]) + 4;
        w = l > w ? l : w;
    }
    w = w > COLS ? COLS : w;
    int h = n + 2 > LINES - 2 ? LINES - 2 : n + 2;
    int result = -1;
    for (;;) {
        WINDOW *win = newwin(h, w, (LINES - h) / 2, (COLS - w) / 2);
        if (!win) {
            break;
        }
        keypad(win, TRUE);
        box(win, 0, 0);
        mvwprintw(win, 0, 2, " %s ", title);
        int first = cur >= h - 2 ? cur - (h - 3) : 0;
        for (int i = first; i < n && i - first < h - 2; i++) {
            if (i == cur) {
                wattron(win, A_REVERSE);
            }
            mvwprintw(win, 1 + i - first, 1, " %-*.*s ", w - 4, w - 4, lines[i]);
            if (i == cur) {
                wattroff(win, A_REVERSE);
            }
        }
        redrawwin(win);
        wrefresh(win);
        fflush(stdout);
        KeyCode kc = ui_key_from_curses(wgetch(win));
        delwin(win);
        if (kc == KEYC_ESC) {
            break;
        } else if (kc == KEYC_ENTER) {
            result = cur;
            break;
        } else if (kc == KEYC_UP && n > 0) {
            cur = (cur + n - 1) % n;
        } else if (kc == KEYC_DOWN && n > 0) {
            cur = (cur + 1) % n;
        }
    }
    ui->relayout = true;
    return result;
}
