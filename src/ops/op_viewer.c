/* op_viewer.c - the viewer's own actions: navigation, windows, jobs, picks.
 * They have no command line (OP_UI) and no run function: the viewer does
 * them itself (src/ui/ui_ops.c); they are here so that menus, keys, forms and
 * help name them from the same table as everything else. */
#include "../alg/iwin.h"
#include "op.h"

#define N(a) ((int)(sizeof a / sizeof a[0]))
#define OP_ACTION(id, text) \
    OP_DECLARE(id) = { .name = #id, .summary = text, .flags = OP_UI, .res = OPR_NONE }
#define OP_ACTION_F(id, text, f) \
    OP_DECLARE(id) = { .name = #id, .summary = text, .flags = OP_UI, .res = OPR_NONE, \
                       .fields = f, .n_fields = N(f) }

static const OpField f_open[] = {
    { .name = "file", .kind = OPF_PATH, .flags = OPF_REQUIRED,
      .help = "a scan: NIfTI, MetaImage, DICOM (file or folder), NumPy, PNG" },
};
static const OpField f_save_png[] = {
    { .name = "output", .kind = OPF_PATH, .def = "view.png",
      .help = "the PNG to write (the window's image as shown)" },
};
static const OpField f_slice_step[] = {
    { .name = "by", .kind = OPF_INTEGER, .min = -1000, .max = 1000, .def = "1",
      .help = "slices to move along the cut axis" },
};
static const OpField f_level[] = {
    { .name = "preset", .kind = OPF_CHOICE, .choices = "auto|" IWIN_PRESETS "|custom",
      .def = "auto", .help = "auto: 0.5 and 99.5 percentiles; custom: the values below" },
    { .name = "lo", .kind = OPF_NUMBER, .min = -1e6, .max = 1e6, .step = 10,
      .when = "preset=custom", .help = "value drawn black" },
    { .name = "hi", .kind = OPF_NUMBER, .min = -1e6, .max = 1e6, .step = 10,
      .when = "preset=custom", .help = "value drawn white" },
};
static const OpField f_view_zoom[] = {
    { .name = "factor", .kind = OPF_NUMBER, .min = 0.125, .max = 16, .def = "2", .step = 0.25,
      .help = "display magnification; below 1 shrinks" },
};
static const OpField f_move[] = {
    { .name = "dir", .kind = OPF_CHOICE, .choices = "left|right|up|down", .def = "right",
      .help = "direction of the crosshair" },
    { .name = "big", .kind = OPF_FLAG, .help = "ten pixels at a time" },
};
static const OpField f_orbit[] = {
    { .name = "by-az", .kind = OPF_NUMBER, .min = -180, .max = 180, .def = "15", .step = 5,
      .unit = "degrees", .help = "turn the view about the vertical axis" },
    { .name = "by-el", .kind = OPF_NUMBER, .min = -90, .max = 90, .def = "0", .step = 5,
      .unit = "degrees", .help = "tilt the view up (+) or down" },
};
static const OpField f_rehearse_step[] = {
    { .name = "by", .kind = OPF_INTEGER, .min = -100, .max = 100, .def = "1",
      .help = "steps deeper (+) or back (-)" },
};
static const OpField f_render_cut[] = {
    { .name = "box", .kind = OPF_TEXT,
      .rule = "the crosshair's octant toward the viewer",
      .help = "X0:X1,Y0:Y1,Z0:Z1 voxel indices to cut away; 'none' removes all cuts" },
};

OP_ACTION_F(open, "open a scan in a new set of slice views", f_open);
OP_ACTION_F(save_png, "save the current window's image as PNG", f_save_png);
OP_ACTION(quit, "leave anamica (running jobs are cancelled)");
OP_ACTION_F(slice_step, "the next or previous slice", f_slice_step);
OP_ACTION_F(level, "window / level of the display", f_level);
OP_ACTION_F(view_zoom, "magnify the view", f_view_zoom);
OP_ACTION_F(move, "move the crosshair", f_move);
OP_ACTION(pick, "place a point at the crosshair");
OP_ACTION(unpick, "remove the last point placed");
OP_ACTION_F(orbit, "turn the view of a surface or rendering by some degrees", f_orbit);
OP_ACTION_F(rehearse_step, "deepen the rehearsal channel by a step (or go back)", f_rehearse_step);
OP_ACTION_F(render_cut, "cut a block away from the volume rendering, its walls opaque",
         f_render_cut);
OP_ACTION(jobs, "show the job list");
OP_ACTION(job_cancel, "cancel the selected job (in the job list: the job under the cursor)");
OP_ACTION(job_cancel_all, "cancel every job");
OP_ACTION(menu, "open the menu bar");
OP_ACTION(command, "type an anamica command line; it runs on the focused image or volume");
OP_ACTION(help, "the keys of this window and what they do");
OP_ACTION(win_next, "go to the next window");
OP_ACTION(win_close, "close the window");
OP_ACTION(win_stow, "stow the window in the tray");
OP_ACTION(tray, "bring back a stowed window");
OP_ACTION(redraw, "repaint the screen");
OP_ACTION(popup, "the pop-up menu of the focused window: what its keys do");
OP_ACTION(win_zoom, "give the focused window the whole screen, or tile again");
OP_ACTION(win_move, "move the focused window one place on in the tiling");
