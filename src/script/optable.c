/* optable.c - the menu scripts' view of the operation table (src/ops): each
 * Op becomes a MenuOp with the fields a dialog may show (command-line-only
 * fields left out).  The legacy list below holds the operations not yet moved
 * to src/ops; an entry there is used only while no Op has its name. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "../ops/op.h"
#include "optable.h"

#define N(a) ((int)(sizeof a / sizeof a[0]))
#define HUGE_MM 1e6   /* coordinates and intensities: any finite value a scan may hold */

/* Field shorthands: NUM(name, min, max, integer, default, help) etc. */
#define NUM(n, lo, hi, in, d, h) { n, MENU_FIELD_NUMBER, lo, hi, in, NULL, d, h }
#define CHO(n, c, d, h) { n, MENU_FIELD_CHOICE, 0, 0, false, c, d, h }
#define TXT(n, d, h) { n, MENU_FIELD_TEXT, 0, 0, false, NULL, d, h }
#define FIL(n, d, h) { n, MENU_FIELD_FILE, 0, 0, false, NULL, d, h }
#define PNT(n, h) { n, MENU_FIELD_POINT, 0, 0, false, NULL, NULL, h }
#define ROI(n, h) { n, MENU_FIELD_ROI, 0, 0, false, NULL, NULL, h }

/* ---- File ---- */
static const MenuOpField f_open[] = {
    FIL("file", NULL, "a scan: NIfTI, MetaImage, DICOM (file or folder), NumPy, PNG"),
};
static const MenuOpField f_save_png[] = {
    FIL("output", "view.png", "the PNG to write (the window's image as shown)"),
};
static const MenuOpField f_convert[] = {
    FIL("output", "scan.nii.gz", "the volume to write: .nii, .nii.gz, .mha, .mhd"),
};

/* ---- View ---- */
static const MenuOpField f_slice[] = {
    CHO("axis", "axial|coronal|sagittal", "axial", "the plane of the slice"),
    NUM("index", 0, 65535, true, NULL, "voxel index along the cut axis (empty: the middle)"),
};
static const MenuOpField f_level[] = {
    CHO("preset", "auto|bone|soft|brain|lung|custom", "auto",
        "auto: 0.5 and 99.5 percentiles; custom: the values below"),
    NUM("lo", -HUGE_MM, HUGE_MM, false, NULL, "value drawn black (custom)"),
    NUM("hi", -HUGE_MM, HUGE_MM, false, NULL, "value drawn white (custom)"),
};
static const MenuOpField f_view_zoom[] = {
    NUM("factor", 0.125, 16, false, "2", "display magnification; below 1 shrinks"),
};
static const MenuOpField f_rotate[] = {
    NUM("quarter-turns", -3, 3, true, "1", "quarter turns counter-clockwise (below 0: clockwise)"),
};
static const MenuOpField f_slice_step[] = {
    NUM("by", -1000, 1000, true, "1", "slices to move along the cut axis"),
};
static const MenuOpField f_move[] = {
    CHO("dir", "left|right|up|down", "right", "direction of the crosshair"),
    CHO("big", "no|yes", "no", "yes: ten pixels at a time"),
};

/* ---- Image ---- */
static const MenuOpField f_filter[] = {
    CHO("op", "gaussian|lowpass|invgauss|highpass|sobel|laplacian", "gaussian",
        "the filter"),
    NUM("sigma", 0.1, 50, false, "1", "gaussian / invgauss width in pixels"),
    NUM("size", 3, 99, true, "3", "lowpass / highpass box size (odd)"),
    NUM("amount", 0, 10, false, "1", "invgauss: how much of the detail is added back"),
    CHO("component", "mag|x|y", "mag", "sobel: gradient magnitude or one component"),
    CHO("neighbours", "4|8", "4", "laplacian: 4 (5-point) or 8 neighbours"),
};
static const MenuOpField f_calc[] = {
    TXT("expr", "b = a", "image algebra, e.g. 'b = a - gauss(a, 2)' (see doc/calc.md)"),
};
static const MenuOpField f_zoom[] = {
    TXT("size", NULL, "WxH, the new size in pixels (bilinear resampling)"),
};
static const MenuOpField f_equalize[] = {
    TXT("range", NULL, "LO:HI, the intensities to equalise (empty: min .. max)"),
};
static const MenuOpField f_window[] = {
    TXT("range", NULL, "LO:HI, the intensity window to keep and stretch"),
    CHO("outside", "no|yes", "no", "yes: keep the pixels outside the window instead"),
};
static const MenuOpField f_roi[] = {
    CHO("shape", "rect|circle|poly|bspline", "rect", "the kind of region"),
    ROI("region", "the region, picked on the image"),
    CHO("outside", "no|yes", "no", "yes: keep the pixels outside the region"),
    CHO("crop", "no|yes", "no", "yes: crop to the region's bounding box"),
};

/* ---- Measure ---- */
static const MenuOpField f_probe[] = {
    PNT("at", "the pixel to probe: value and gradient"),
};
static const MenuOpField f_profile[] = {
    PNT("from", "start of the line"),
    PNT("to", "end of the line"),
    NUM("samples", 2, 100000, true, NULL, "samples along the line (empty: one per pixel)"),
};
static const MenuOpField f_hist[] = {
    ROI("rect", "only the pixels of this rectangle (empty: the whole image)"),
    NUM("bins", 2, 4096, true, "64", "number of bins"),
    TXT("range", NULL, "LO:HI, the binned range (empty: min .. max of the pixels)"),
    CHO("log", "no|yes", "no", "yes: logarithmic count axis on the plot"),
};

/* ---- Surface ---- */
static const MenuOpField f_iso[] = {
    NUM("level", -HUGE_MM, HUGE_MM, false, NULL, "the iso value (empty: from the histogram)"),
    NUM("step", 1, 16, true, "1", "voxel step: 2 or more for a quick, coarse surface"),
    FIL("output", NULL, "write the mesh (.stl, .obj, .ply) instead of showing it"),
};
static const MenuOpField f_orbit[] = {
    NUM("by-az", -180, 180, false, "15", "turn the view about the vertical axis (degrees)"),
    NUM("by-el", -90, 90, false, "0", "tilt the view up (+) or down (degrees)"),
};
static const MenuOpField f_section[] = {
    TXT("normal", "0,0.5,1", "NX,NY,NZ: the plane's normal (patient RAS) through the crosshair"),
    TXT("angles", NULL, "A1,A2,B1,B2: template and plane angles instead (doc/sections.md)"),
    NUM("spacing", 0, 20, false, NULL, "mm per pixel (empty: the finest voxel spacing)"),
};
static const MenuOpField f_section_curve[] = {
    NUM("depth", 0, 1000, false, NULL, "mm swept across the slice (empty: the whole volume)"),
};
static const MenuOpField f_cutout[] = {
    NUM("level", -HUGE_MM, HUGE_MM, false, NULL,
        "the skin's iso value (empty: from the histogram)"),
    TXT("normal", "0,1,0", "NX,NY,NZ: what lies in front of the plane through the crosshair goes"),
};
static const MenuOpField f_render_cut[] = {
    TXT("box", NULL, "X0:X1,Y0:Y1,Z0:Z1 voxel indices to cut away (empty: the crosshair's "
        "octant toward the viewer); 'none' removes all cuts"),
};
static const MenuOpField f_rehearse[] = {
    NUM("width", 1, 200, false, "20", "channel width, mm"),
    NUM("height", 1, 200, false, "20", "channel height, mm"),
    NUM("steps", 1, 100, true, "5", "steps from the skin to the target"),
};
static const MenuOpField f_rehearse_step[] = {
    NUM("by", -100, 100, true, "1", "steps deeper (+) or back (-)"),
};
static const MenuOpField f_render[] = {
    CHO("view", "front|back|left|right|top|bottom", "front", "the side seen"),
    CHO("mode", "surface|transparent|mip", "surface",
        "volume rendering: shaded surface, transparent tissues, maximum intensity"),
    CHO("preset", "skin|bone|vessels|brain", "skin", "the tissue the transfer function shows"),
    NUM("azimuth", -180, 180, false, "0", "rotation about the vertical axis (degrees)"),
    NUM("elevation", -90, 90, false, "0", "tilt up or down (degrees)"),
};

static const MenuOp legacy_ops[] = {
    { "open", "open a scan in a new set of slice views", f_open, N(f_open) },
    { "save_png", "save the current window's image as PNG", f_save_png, N(f_save_png) },
    { "convert", "write the loaded volume in another format", f_convert, N(f_convert) },
    { "info", "dimensions, spacing, orientation of the loaded scan", NULL, 0 },
    { "quit", "leave anamica (running jobs are cancelled)", NULL, 0 },

    { "slice", "an axial, coronal or sagittal slice", f_slice, N(f_slice) },
    { "slice_step", "the next or previous slice", f_slice_step, N(f_slice_step) },
    { "level", "window / level of the display", f_level, N(f_level) },
    { "view_zoom", "magnify the view", f_view_zoom, N(f_view_zoom) },
    { "rotate", "rotate the image by quarter turns", f_rotate, N(f_rotate) },
    { "move", "move the crosshair", f_move, N(f_move) },
    { "pick", "place a point at the crosshair", NULL, 0 },
    { "unpick", "remove the last point placed", NULL, 0 },

    { "filter", "filter the image (gaussian, lowpass, sobel, ...)", f_filter, N(f_filter) },
    { "calc", "image algebra", f_calc, N(f_calc) },
    { "equalize", "histogram equalisation", f_equalize, N(f_equalize) },
    { "zoom", "resample the image to a new size", f_zoom, N(f_zoom) },
    { "window", "keep an intensity window, stretched", f_window, N(f_window) },
    { "roi", "keep a region of interest", f_roi, N(f_roi) },

    { "probe", "value and gradient at a point", f_probe, N(f_probe) },
    { "profile", "values along a line, as a plot", f_profile, N(f_profile) },
    { "hist", "histogram of a region, as a plot", f_hist, N(f_hist) },

    { "iso", "isosurface (marching cubes) of the volume", f_iso, N(f_iso) },
    { "render", "view of the surface or volume rendering", f_render, N(f_render) },
    { "section", "an oblique plane through the crosshair, as an image", f_section,
      N(f_section) },
    { "section_curve", "a curved section through the points placed on a slice", f_section_curve,
      N(f_section_curve) },
    { "cutout", "the skin with the part in front of a plane removed, the section on the cut",
      f_cutout, N(f_cutout) },
    { "measure_distance", "distance in mm between the last two points placed", NULL, 0 },
    { "measure_angle", "angle at the middle one of the last three points placed", NULL, 0 },
    { "measure_area", "area in mm2 of the closed B-spline through the points placed", NULL, 0 },
    { "compare", "compare two rectangles (last 4 points placed) by their histograms' shapes",
      NULL, 0 },
    { "rehearse", "surgery rehearsal: a channel from the last point placed (entry) to the "
      "crosshair (target)", f_rehearse, N(f_rehearse) },
    { "rehearse_step", "deepen the rehearsal channel by a step (or go back)", f_rehearse_step,
      N(f_rehearse_step) },
    { "render_cut", "cut a block away from the volume rendering, its walls opaque",
      f_render_cut, N(f_render_cut) },
    { "orbit", "turn the view of a surface or rendering by some degrees", f_orbit, N(f_orbit) },

    { "jobs", "show the job list", NULL, 0 },
    { "job_cancel", "cancel the selected job (in the job list: the job under the cursor)",
      NULL, 0 },
    { "job_cancel_all", "cancel every job", NULL, 0 },

    { "menu", "open the menu bar", NULL, 0 },
    { "command", "type an anamica command line (as in the batch CLI)", NULL, 0 },
    { "help", "the keys of this window and what they do", NULL, 0 },
    { "win_next", "go to the next window", NULL, 0 },
    { "win_close", "close the window", NULL, 0 },
    { "win_stow", "stow the window in the tray", NULL, 0 },
    { "tray", "bring back a stowed window", NULL, 0 },
    { "redraw", "repaint the screen", NULL, 0 },
    { "popup", "the pop-up menu of the focused window: what its keys do", NULL, 0 },
    { "win_zoom", "give the focused window the whole screen, or tile again", NULL, 0 },
    { "win_move", "move the focused window one place on in the tiling", NULL, 0 },
};


static OpTable table;
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static MenuFieldKind
menu_kind(OpFieldKind k)
{
    switch (k) {
    case OPF_NUMBER:
    case OPF_INTEGER:
        return MENU_FIELD_NUMBER;
    case OPF_CHOICE:
    case OPF_FLAG:
        return MENU_FIELD_CHOICE;
    case OPF_POINT:
        return MENU_FIELD_POINT;
    case OPF_ROI:
        return MENU_FIELD_ROI;
    case OPF_PATH:
        return MENU_FIELD_FILE;
    default:
        return MENU_FIELD_TEXT;
    }
}

static void
table_build(void)
{
    int cap = op_table_n + N(legacy_ops);
    MenuOp *ops = calloc((size_t)cap, sizeof *ops);
    if (!ops) {
        return; /* no table: every menu script fails to check, with a message */
    }
    int n = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        MenuOpField *f = calloc((size_t)op->n_fields + 1, sizeof *f);
        int nf = 0;
        for (int k = 0; f && k < op->n_fields; k++) {
            const OpField *of = &op->fields[k];
            if (of->flags & OPF_CLI) {
                continue;
            }
            bool flag = of->kind == OPF_FLAG;
            f[nf++] = (MenuOpField){
                .name = of->name,
                .kind = menu_kind(of->kind),
                .min = of->min,
                .max = of->max,
                .integer = of->kind == OPF_INTEGER,
                .choices = flag ? "no|yes" : of->choices,
                .def = flag ? "no" : of->def,
                .help = of->help,
            };
        }
        ops[n++] = (MenuOp){ op->name, op->summary, f, nf };
    }
    for (int i = 0; i < N(legacy_ops); i++) {
        if (!op_find(legacy_ops[i].name)) {
            ops[n++] = legacy_ops[i];
        }
    }
    table.ops = ops;
    table.n = n;
}

const OpTable *
optable_get(void)
{
    pthread_once(&table_once, table_build);
    return &table;
}
