#include "term.h"

#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

/* Sends q and collects the reply up to (and including) the final byte `fin`. */
static int
term_query(int in_fd, int out_fd, const char *q, char fin, char *buf, int len, int timeout_ms)
{
    if (write(out_fd, q, strlen(q)) < 0) {
        return 0;
    }
    int n = 0;
    while (n < len - 1) {
        struct pollfd p = { in_fd, POLLIN, 0 };
        if (poll(&p, 1, timeout_ms) <= 0) {
            break;
        }
        ssize_t r = read(in_fd, buf + n, 1);
        if (r <= 0) {
            break;
        }
        n++;
        if (buf[n - 1] == fin && n > 2) {
            break;
        }
    }
    buf[n] = '\0';
    return n;
}

void
term_probe(TermCaps *c, int in_fd, int out_fd, int timeout_ms)
{
    memset(c, 0, sizeof *c);
    c->registers = 256;
    c->cols = 80;
    c->rows = 24;
    const char *term = getenv("TERM");
    c->color256 = term && (strstr(term, "256") || strstr(term, "xterm") || strstr(term, "kitty"));
    c->is_tty = isatty(in_fd) && isatty(out_fd);
    struct winsize ws;
    if (ioctl(out_fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
        c->cols = ws.ws_col;
        c->rows = ws.ws_row;
        c->px_w = ws.ws_xpixel;
        c->px_h = ws.ws_ypixel;
    }
    c->cell_w = (c->px_w > 0) ? c->px_w / c->cols : 8;
    c->cell_h = (c->px_h > 0) ? c->px_h / c->rows : 16;
    if (!c->is_tty) {
        return;
    }
    struct termios old, raw;
    if (tcgetattr(in_fd, &old) != 0) {
        return;
    }
    raw = old;
    raw.c_lflag &= ~(tcflag_t)(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(in_fd, TCSANOW, &raw);
    char buf[128];
    /* DA1: ESC [ ? 63 ; 1 ; 2 ; 4 ; ... c  -- attribute 4 is sixel */
    if (term_query(in_fd, out_fd, "\033[c", 'c', buf, sizeof buf, timeout_ms) > 0) {
        char *p = strchr(buf, '?');
        while (p && *p) {
            long v = strtol(p + 1, &p, 10);
            if (v == 4) {
                c->sixel = true;
            }
            if (*p != ';') {
                break;
            }
        }
    }
    if (c->sixel) {
        /* XTSMGRAPHICS needs three parameters: ESC [ ? 1 ; 1 ; 0 S -> ESC [ ? 1 ; 0 ; N S */
        if (term_query(in_fd, out_fd, "\033[?1;1;0S", 'S', buf, sizeof buf, timeout_ms) > 0) {
            char *p = strchr(buf, '?');
            long item = p ? strtol(p + 1, &p, 10) : 0;
            long status = (p && *p == ';') ? strtol(p + 1, &p, 10) : -1;
            long regs = (p && *p == ';') ? strtol(p + 1, &p, 10) : 0;
            if (item == 1 && status == 0 && regs >= 2) {
                c->registers = regs > 256 ? 256 : (int)regs;
            }
        }
    }
    if (c->sixel) {
        /* maximum sixel geometry: ESC [ ? 2 ; 4 ; 0 S -> ESC [ ? 2 ; 0 ; W ; H S.  xterm
         * draws nothing at all for an image one pixel larger. */
        if (term_query(in_fd, out_fd, "\033[?2;4;0S", 'S', buf, sizeof buf, timeout_ms) > 0) {
            char *p = strchr(buf, '?');
            long item = p ? strtol(p + 1, &p, 10) : 0;
            long status = (p && *p == ';') ? strtol(p + 1, &p, 10) : -1;
            long w = (p && *p == ';') ? strtol(p + 1, &p, 10) : 0;
            long h = (p && *p == ';') ? strtol(p + 1, &p, 10) : 0;
            if (item == 2 && status == 0 && w > 0 && h > 0) {
                c->max_px_w = (int)w;
                c->max_px_h = (int)h;
            }
        }
    }
    if (c->px_w <= 0 || c->px_h <= 0) {
        /* no pixel size from the kernel: ask the terminal for its cell size */
        if (term_query(in_fd, out_fd, "\033[16t", 't', buf, sizeof buf, timeout_ms) > 0) {
            char *p = strchr(buf, '[');
            long kind = p ? strtol(p + 1, &p, 10) : 0;
            long ch = (p && *p == ';') ? strtol(p + 1, &p, 10) : 0;
            long cw = (p && *p == ';') ? strtol(p + 1, &p, 10) : 0;
            if (kind == 6 && ch > 0 && cw > 0 && ch < 256 && cw < 256) {
                c->cell_w = (int)cw;
                c->cell_h = (int)ch;
            }
        }
    }
    tcsetattr(in_fd, TCSANOW, &old);
}
