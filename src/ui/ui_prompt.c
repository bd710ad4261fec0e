/* ui_prompt.c - the `:` prompt: a command line typed at the bottom of the
 * screen, run by ui_command_run on the focused window's image or volume. */
#include <curses.h>
#include <string.h>

#include "ui_int.h"

void
ui_command_prompt(Ui *ui)
{
    char line[1024] = "";
    size_t n = 0;
    for (;;) {
        int rows = LINES;
        mvhline(rows - 1, 0, ' ', COLS);
        mvprintw(rows - 1, 0, ":%.*s", COLS - 2, n + 2 > (size_t)COLS
                 ? line + n - (size_t)COLS + 2 : line);
        refresh();
        fflush(stdout); /* stdout carries sixel too: push curses' bytes out before blocking */
        nodelay(stdscr, FALSE);
        int ch = getch();
        nodelay(stdscr, TRUE);
        KeyCode kc = ui_key_from_curses(ch);
        if (kc == KEYC_ESC) {
            ui_say(ui, ":cancelled");
            break;
        }
        if (kc == KEYC_ENTER) {
            ui_command_run(ui, line);
            break;
        }
        if (kc == KEYC_BACKSPACE) {
            if (n > 0) {
                line[--n] = '\0';
            }
        } else if ((kc == KEYC_SPACE || (kc >= 0x20 && kc < 0x7f)) && n + 1 < sizeof line) {
            line[n++] = (char)(kc == KEYC_SPACE ? ' ' : kc);
            line[n] = '\0';
        }
    }
    ui->relayout = true;
}
