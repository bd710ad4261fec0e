/* term.h - what the terminal on a file descriptor can show.
 *
 * Layer: out (the edge).  Asks the terminal, with a short timeout, whether
 * it draws sixel (DA1 attribute 4) and how many colour registers it has
 * (XTSMGRAPHICS), and reads its size in cells and pixels (TIOCGWINSZ), so
 * images are made at the size the terminal really shows.  No answer is not
 * an error: the fields keep safe defaults (no sixel, 256 registers, 80x24
 * cells, pixels unknown -> 8x16 per cell assumed).
 */
#ifndef ANAMICA_TERM_H
#define ANAMICA_TERM_H

#include <stdbool.h>

typedef struct TermCaps {
    bool is_tty;
    bool sixel;
    int registers;
    int cols, rows;          /* cells */
    int px_w, px_h;          /* pixels of the text area (0 when unknown) */
    int cell_w, cell_h;      /* pixels per cell (estimated when unknown) */
    int max_px_w, max_px_h;  /* largest sixel image the terminal draws (0 = unknown) */
    bool color256;           /* TERM suggests 256 colours */
} TermCaps;

/* Probes the terminal on fd (usually 1 with input on 0).  timeout_ms per query. */
void term_probe(TermCaps *caps, int in_fd, int out_fd, int timeout_ms);

#endif
