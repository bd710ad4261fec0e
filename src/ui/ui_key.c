/* ui_key.c - curses input as anamica key codes (src/script/key.h), so that
 * the menu script's key names mean the same keys here. */
#include <curses.h>

#include "ui_int.h"

KeyCode
ui_key_from_curses(int ch)
{
    switch (ch) {
    case KEY_LEFT: return KEYC_LEFT;
    case KEY_RIGHT: return KEYC_RIGHT;
    case KEY_UP: return KEYC_UP;
    case KEY_DOWN: return KEYC_DOWN;
    case KEY_SLEFT: return KEYC_SHIFT | KEYC_LEFT;
    case KEY_SRIGHT: return KEYC_SHIFT | KEYC_RIGHT;
    case KEY_SR: return KEYC_SHIFT | KEYC_UP;
    case KEY_SF: return KEYC_SHIFT | KEYC_DOWN;
    case KEY_PPAGE: return KEYC_PGUP;
    case KEY_NPAGE: return KEYC_PGDN;
    case KEY_HOME: return KEYC_HOME;
    case KEY_END: return KEYC_END;
    case KEY_DC: return KEYC_DELETE;
    case KEY_IC: return KEYC_INSERT;
    case KEY_BACKSPACE: case 127: case 8: return KEYC_BACKSPACE;
    case KEY_ENTER: case '\n': case '\r': return KEYC_ENTER;
    case '\t': return KEYC_TAB;
    case KEY_BTAB: return KEYC_SHIFT | KEYC_TAB;
    case ' ': return KEYC_SPACE;
    case 27: {
        /* ESC alone, or ESC + key = alt-key */
        int nx = getch();
        if (nx == ERR) {
            return KEYC_ESC;
        }
        KeyCode k = ui_key_from_curses(nx);
        return k == KEYC_NONE ? KEYC_ESC : (KeyCode)(k | KEYC_ALT);
    }
    default:
        break;
    }
    if (ch >= KEY_F(1) && ch <= KEY_F(12)) {
        return (KeyCode)(KEYC_F1 + (ch - KEY_F(1)));
    }
    if (ch >= 1 && ch <= 26) {
        return (KeyCode)(KEYC_CTRL | ('a' + ch - 1));
    }
    if (ch > 0x20 && ch < 0x7f) {
        return (KeyCode)ch;
    }
    return KEYC_NONE;
}
