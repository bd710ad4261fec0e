/* ui.h - the terminal user interface (the only code that includes curses).
 *
 * Layer: ui, a thin client.  It shows windows of results (slice views of the
 * loaded volume with a linked crosshair, images, plots, renderings, the job
 * list), tiles them, stows them in a tray, and draws images inline: sixel
 * where the terminal has it, coloured character cells where it does not.
 * Images are written to the terminal after curses has flushed its own
 * output, into window areas curses never writes, and are made at the window's
 * real pixel size.  All computing goes through the core and alg functions.
 */
#ifndef ANAMICA_UI_H
#define ANAMICA_UI_H

#include <stdbool.h>
#include <stdint.h>

#include "../core/img.h"
#include "../core/pix.h"
#include "../core/vol.h"
#include "../show/term.h"

typedef enum { UI_GFX_NONE, UI_GFX_CELLS, UI_GFX_SIXEL, UI_GFX_COUNT } UiGfx;

typedef enum {
    UIW_SLICE, UIW_IMAGE, UIW_PLOT, UIW_JOBS, UIW_HELP, UIW_SURFACE, UIW_RENDER, UIW_COUNT
} UiWinKind;

typedef struct UiWin {
    UiWinKind kind;
    char title[80];
    bool stowed;
    int y, x, h, w;          /* cells, border included */
    int axis;                /* UIW_SLICE: OsliceAxis */
    Img *img;                /* owned: what the window shows (NULL for slices: made on demand) */
    double lo, hi;           /* display window of img */
    bool dirty;              /* the image must be sent again */
    /* where the image landed, for mapping the crosshair (pixels) */
    int px_w, px_h;
    double fit_off[2], fit_sc[2]; /* raster pixel = fit_off + image pixel * fit_sc */
    int cx, cy;              /* UIW_IMAGE: the cursor, in image pixels */
    /* UIW_PLOT: the data, drawn anew at the window's size */
    double *plot_x, *plot_y; /* owned */
    double *plot_y2;         /* owned: a second series, or NULL */
    int plot_n;
    int plot_style;          /* PlotStyle */
    char plot_xlabel[48], plot_ylabel[48];
    char source[160];        /* how it was made, for the journal: "FILE --axis A --index N" */
    /* UIW_SURFACE: a mesh, drawn anew at the window's size from (az, el, zoom) */
    struct Mesh *mesh;       /* owned */
    double az, el, zoom;
    /* UIW_RENDER: a volume rendering, made again by a job when the view changes */
    char mode[16], preset[16];
    int wid;                 /* serial number: jobs find their window by it */
    bool rendering;          /* a render job for this window is queued or running */
    /* progressive refinement: a view change cancels ren_job and starts a coarse
     * preview; the preview's arrival starts the full frame of the same view */
    uint64_t ren_job;        /* job_id of the window's live render job, 0 when none */
    unsigned ren_gen;        /* view generation, +1 per change: older results are dropped */
    bool ren_preview;        /* img is the preview of the current view, refinement pending */
    int ren_pw, ren_ph;      /* pixel size the current view is rendered at (0: not yet) */
    double ren_full_s;       /* seconds the last full-resolution frame took (0: none yet) */
    double cuts[8][6];       /* cut-away blocks: voxel index ranges lo, hi */
    int n_cuts;
    void *plan;              /* owned RehearsePlan when the window is a rehearsal */
    void *rargs;             /* owned OpArgs: the render or rehearse operation it shows */
    int step, n_steps;       /* the rehearsal's current step (1..n_steps) */
} UiWin;

enum { UI_MAX_WINS = 24 };

typedef struct Ui {
    TermCaps caps;
    UiGfx gfx;
    int max_px_w, max_px_h;  /* the terminal's largest sixel image */
    Vol *vol;                /* owned reference; NULL when nothing is loaded */
    char path[1024];
    long cross[3];           /* crosshair voxel index i, j, k */
    double lo, hi;           /* display window of the volume */
    UiWin *wins[UI_MAX_WINS];
    int n_wins, focus;
    bool quit, relayout, full_redraw;
    char status[ERR_MSG_MAX + 64];
    const char *journal;     /* file the session's command lines go to, or NULL */
    const char *results;     /* UiOpts.results */
    void *journal_fp;        /* FILE *, opened for appending */
    struct Menu *menu;       /* owned: the menu script */
    struct Sched *sched;     /* owned: the job scheduler */
    int jobs_win;            /* index of the job list window, -1 when closed */
    double picks[64][2];     /* points placed with Enter, image pixels of the focused window */
    double picks_ras[64][3]; /* the same points in the patient (RAS mm), when known */
    bool picks_has_ras[64];
    int n_picks;
    int n_results;           /* numbering of result windows */
    int n_frames;            /* numbering of journalled render frames */
    struct VrenBricks *bricks;  /* owned: the renderer's brick grid of vol, made once by the
                                   first rendering job (lent read-only to later ones) */
    int next_wid;
    int zoomed;              /* wid of the window given the whole screen, 0 = tiled */
    const Vol *range_vol;    /* the volume range_lo/hi were computed for (NULL: none) */
    double range_lo, range_hi; /* vol_range of it, once: a full pass is too slow per frame */
} Ui;

typedef struct UiOpts {
    const char *path;        /* scan to open, may be NULL */
    UiGfx gfx;               /* UI_GFX_COUNT = probe */
    const char *journal;
    const char *keymap;      /* "anamica" (default) or "vi", or a path to a .menu file */
    const char *results;     /* folder keeping what journalled operations showed, or NULL */
} UiOpts;

/* Runs the TUI until the user quits; returns an exit status. */
int ui_run(const UiOpts *o);

/* ui_gfx.c: pixels of images on the terminal */
UiGfx ui_gfx_from_name(const char *name);       /* UI_GFX_COUNT if unknown */
const char *ui_gfx_name(UiGfx g);
/* Sends p to the terminal with its top-left corner at cell (row, col) (0-based). */
void ui_gfx_put(const Ui *ui, const Pix *p, int row, int col);

/* ui_win.c: windows and layout */
UiWin *ui_win_add(Ui *ui, UiWinKind kind, const char *title);
void ui_win_close(Ui *ui, int idx);
/* Focuses w (one of ui's windows). */
void ui_win_focus(Ui *ui, const UiWin *w);
void ui_layout(Ui *ui, int rows, int cols);
/* The pixel raster for a window's content area, made at its real size. */
Pix *ui_win_raster(Ui *ui, UiWin *w, int *cells_w, int *cells_h);
/* The pixel size ui_win_raster gives w; false when the window has no content area. */
bool ui_win_px(const Ui *ui, const UiWin *w, int *pw, int *ph);

#endif
