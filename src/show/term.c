#include "term.h"

#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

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
    /* All queries at once, DA1 last: every terminal answers DA1, and it
     * answers in order, so DA1's reply marks the end of the replies and the
     * queries a terminal ignores cost no timeout each.  XTSMGRAPHICS needs
     * three parameters (registers; maximum sixel geometry); CSI 16 t gives
     * the cell size where the kernel has no pixel size. */
    const char *q = (c->px_w > 0 && c->px_h > 0) ? "\033[?1;1;0S\033[?2;4;0S\033[c"
                                                   : "\033[?1;1;0S\033[?2;4;0S\033[16t\033[c";
    char buf[512];
    int n = 0;
    if (write(out_fd, q, strlen(q)) > 0) {
        for (;;) {
            struct pollfd pfd = { in_fd, POLLIN, 0 };
            if (n >= (int)sizeof buf - 1 || poll(&pfd, 1, timeout_ms) <= 0) {
                break;
            }
            ssize_t r = read(in_fd, buf + n, sizeof buf - 1 - (size_t)n);
            if (r <= 0) {
                break;
            }
            n += (int)r;
            buf[n] = '\0';
            /* the DA1 reply: ESC [ ? ... c */
            char *da = strstr(buf, "\033[?");
            bool done = false;
            while (da && !done) {
                char *e2 = da + 3;
                while (*e2 && ((*e2 >= '0' && *e2 <= '9') || *e2 == ';')) {
                    e2++;
                }
                done = *e2 == 'c';
                da = done ? da : strstr(da + 1, "\033[?");
            }
            if (done) {
                break;
            }
        }
    }
    buf[n] = '\0';
    /* parse every reply found: CSI ? Ps ... final */
    for (char *p = strchr(buf, '\033'); p; p = strchr(p + 1, '\033')) {
        if (p[1] != '[') {
            continue;
        }
        bool priv = p[2] == '?';
        long v[32];
        int nv = 0;
        char *t = p + (priv ? 3 : 2);
        for (;;) {
            long x = strtol(t, &t, 10);
            if (nv < 32) {
                v[nv++] = x;
            }
            if (*t != ';') {
                break;
            }
            t++;
        }
        char fin = *t;
        if (priv && fin == 'c') {
            for (int i = 1; i < nv; i++) {
                c->sixel = c->sixel || v[i] == 4; /* DA1 attribute 4: sixel */
            }
        } else if (priv && fin == 'S' && nv >= 3 && v[0] == 1 && v[1] == 0 && v[2] >= 2) {
            c->registers = v[2] > 256 ? 256 : (int)v[2];
        } else if (priv && fin == 'S' && nv >= 4 && v[0] == 2 && v[1] == 0 && v[2] > 0
                   && v[3] > 0) {
            c->max_px_w = (int)v[2]; /* xterm draws nothing for an image 1 pixel larger */
            c->max_px_h = (int)v[3];
        } else if (!priv && fin == 't' && nv >= 3 && v[0] == 6 && v[1] > 0 && v[2] > 0
                   && v[1] < 256 && v[2] < 256) {
            c->cell_h = (int)v[1];
            c->cell_w = (int)v[2];
        }
    }
    tcsetattr(in_fd, TCSANOW, &old);
}
