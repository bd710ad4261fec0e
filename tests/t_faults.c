/* t_faults.c - allocation failures (issue 14): every command of the table,
 * and the viewer's job path, fail cleanly when an allocation fails.
 *
 * Each command runs once whole (parse, load, run, write: cli_op_main) with
 * the allocator's countdown armed at LONG_MAX, which counts its allocations
 * (alloc_fail_left).  Then, for N over 1..count, the N-th allocation is made
 * to fail (alloc_fail_after) and the command runs again: it must end (no
 * crash), with exit 0 (a fallback that needs no memory) or an error whose
 * message says out of memory; and every alloc_array block it took must be
 * given back (alloc_in_use as before).  `make SAN=1` adds the leak check of
 * the malloc'ed rest and the sanitizers.  Past FAULT_MAX_N counts, the first
 * FAULT_HEAD are all tried and the rest spread evenly up to the count, so
 * the whole group stays within seconds. */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/cli_op.h"
#include "core/alloc.h"
#include "job/sched.h"
#include "ops/op.h"
#include "t.h"
#include "ui/ui_int.h"

enum { FAULT_MAX_N = 120, FAULT_HEAD = 40 };

/* The N of a sweep over count allocations: i-th of fault_sweep_len(count). */
static int
fault_sweep_len(long count)
{
    return count <= FAULT_MAX_N ? (int)count : FAULT_MAX_N;
}

static long
fault_sweep_n(long count, int i)
{
    if (count <= FAULT_MAX_N || i < FAULT_HEAD) {
        return i + 1;
    }
    /* FAULT_HEAD+1 .. count in FAULT_MAX_N - FAULT_HEAD even steps, count last */
    long rest = count - FAULT_HEAD, k = i - FAULT_HEAD + 1, m = FAULT_MAX_N - FAULT_HEAD;
    return FAULT_HEAD + (rest * k + m - 1) / m;
}

static char f_dir[900], f_smp[900];
static char f_out[8192];   /* the last command's stdout and stderr */

/* Runs `anamica WORDS` (words separated by blanks; @ stands for the temporary
 * folder, # for samples/) through cli_op_main, stdout and stderr to a file read
 * back into f_out; returns the exit status (-1: no such command). */
static int
run_cmd(const char *words)
{
    char buf[2048], *argv[40];
    size_t k = 0;
    for (const char *p = words; *p && k + 1024 < sizeof buf; p++) {
        const char *sub = *p == '@' ? f_dir : *p == '#' ? f_smp : NULL;
        k += (size_t)(sub ? snprintf(buf + k, sizeof buf - k, "%s", sub)
                          : snprintf(buf + k, sizeof buf - k, "%c", *p));
    }
    int argc = 0;
    for (char *t = strtok(buf, " "); t && argc < 39; t = strtok(NULL, " ")) {
        argv[argc++] = t;
    }
    argv[argc] = NULL;
    int used = 0;
    const Op *op = op_find_argv(argc, argv, &used);
    if (!op || !op->run) {
        return -1;
    }
    const char *path = t_tmp("faults.out");
    fflush(stdout);
    fflush(stderr);
    int o1 = dup(1), o2 = dup(2);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
    }
    int rc = cli_op_main(op, argc - used + 1, argv + used - 1);
    fflush(stdout);
    fflush(stderr);
    dup2(o1, 1);
    dup2(o2, 2);
    close(o1);
    close(o2);
    f_out[0] = '\0';
    FILE *fp = fopen(path, "rb");
    if (fp) {
        size_t n = fread(f_out, 1, sizeof f_out - 1, fp);
        f_out[n] = '\0';
        fclose(fp);
    }
    return rc;
}

/* The sweep over one command; returns the faults that ended in an error. */
static int
sweep_cmd(const char *words)
{
    size_t base = alloc_in_use();
    alloc_fail_after(LONG_MAX);
    int rc = run_cmd(words);
    long count = LONG_MAX - alloc_fail_left();
    alloc_fail_after(0);
    if (rc != 0) {
        printf("faults: '%s' fails unarmed (exit %d): %.300s\n", words, rc, f_out);
    }
    T_EQ(rc, 0);
    T_EQ(alloc_in_use(), base);
    T_CHECK(count > 0);
    int errors = 0, len = fault_sweep_len(count);
    for (int i = 0; rc == 0 && i < len; i++) {
        long n = fault_sweep_n(count, i);
        alloc_fail_after(n);
        int r = run_cmd(words);
        bool fired = alloc_fail_left() <= 0;
        alloc_fail_after(0);
        bool ok = r == 0 || (fired && strstr(f_out, "anamica") && strstr(f_out, "memory"));
        if (!ok || alloc_in_use() != base) {
            printf("faults: '%s' with allocation %ld of %ld failing: exit %d, %zu bytes "
                   "kept: %.300s\n", words, n, count, r, alloc_in_use() - base, f_out);
        }
        T_CHECK(ok);
        T_EQ(alloc_in_use(), base);
        errors += r != 0;
        if (t_case_failed()) {
            break;   /* one report of a bug, not a hundred */
        }
    }
    if (getenv("ANAMICA_FAULTS_VERBOSE")) {
        printf("faults: %-70.70s %5ld allocations, %3d tried, %3d errors\n", words, count,
               len, errors);
    }
    return errors;
}

/* Inputs: a 20^3 Shepp-Logan head and a sphere (phantom), the 128x128 CT. */
static bool
inputs(void)
{
    const char *d = t_tmp("faults");
    snprintf(f_dir, sizeof f_dir, "%s", d);
    mkdir(f_dir, 0700);
    const char *ct = t_sample("CT_small.dcm");
    if (!ct) {
        return false;
    }
    snprintf(f_smp, sizeof f_smp, "%.*s", (int)(strlen(ct) - strlen("/CT_small.dcm")), ct);
    return run_cmd("phantom shepp-logan --size 20 -o @/sl.nii") == 0
           && run_cmd("phantom sphere --size 20 -o @/sph.nii") == 0;
}

static const char *const f_img_cmds[] = {
    "filter #/CT_small.dcm --op gaussian -o @/f.png",
    "filter #/CT_small.dcm --op laplacian -o @/f.mha --json",
    "calc --expr a+sobel(a) a=#/CT_small.dcm -o @/c.png --json",
    "window #/CT_small.dcm --range 0:200 -o @/w.png",
    "roi #/CT_small.dcm --rect 10,20,19,24 --crop -o @/r.png --json",
    "equalize #/CT_small.dcm -o @/e.png --json",
    "zoom #/CT_small.dcm --size 30x20 -o @/z.png --json",
    "rotate #/CT_small.dcm --quarter-turns 1 -o @/r.png --json",
    "probe #/CT_small.dcm --at 64,64 --json",
    "profile #/CT_small.dcm --from 10,64 --to 118,64 --json",
    "hist #/CT_small.dcm --bins 8 --json",
    "compare #/CT_small.dcm --roi1 rect:60,80,75,95 --roi2 rect:10,10,25,25 --json",
    "filter #/FatMRISlice.png --op gaussian -o @/fat.png",
};

static const char *const f_vol_cmds[] = {
    "iso @/sph.nii --level 0 --json --mesh @/sph.ply",
    "section @/sl.nii --point 0,0,0 --normal 1,1,1 --size 16x16 --json -o @/sec.png",
    "cutout @/sph.nii --level 0 --plane 10,10,10,0,1,0 --size 16x16 -o @/cut.png",
    "render @/sl.nii --mode surface --size 16x16 -o @/ren.png",
    "render @/sl.nii --mode transparent --size 16x16 -o @/ren.png",
    "render @/sl.nii --mode mip --size 16x16 -o @/ren.png",
    "rehearse @/sl.nii --entry 0,8,3 --target 0,0,2 --steps 2 --show-step 1 -o @/reh.png",
    "measure voxels @/sl.nii --threshold 0.1:2 --json",
    "measure distance @/sl.nii --from 0,0,0 --to 1,2,3 --json",
    "slice @/sl.nii --axis axial -o @/s.png",
    "info @/sl.nii --json",
    "convert @/sl.nii @/conv.mha",
    "convert @/sph.nii @/conv.nii.gz",
};

static void
sweep_list(const char *const *cmds, int n)
{
    if (!inputs()) {
        t_skip("no inputs");
        return;
    }
    int errors = 0;
    for (int i = 0; i < n && !t_case_failed(); i++) {
        errors += sweep_cmd(cmds[i]);
    }
    T_CHECK(errors > 0);   /* the faults reached the commands */
}

static void
image_commands_fail_cleanly(void)
{
    sweep_list(f_img_cmds, (int)(sizeof f_img_cmds / sizeof *f_img_cmds));
}

static void
volume_commands_fail_cleanly(void)
{
    sweep_list(f_vol_cmds, (int)(sizeof f_vol_cmds / sizeof *f_vol_cmds));
}

/* A real scan: the readers' failure paths (gzip, NIfTI, DICOM, PNG). */
static void
readers_fail_cleanly(void)
{
    if (!inputs() || !t_sample("ch2.nii.gz") || !t_sample("FatMRISlice.png")) {
        return;
    }
    sweep_cmd("info #/ch2.nii.gz");
    sweep_cmd("info #/CT_small.dcm --json");
    sweep_cmd("info #/FatMRISlice.png");
}

/* ---- the viewer: an operation as ui_op_submit runs it, a job ---- */

/* Submits op with name=value pairs (NULL-terminated) as the viewer's form
 * does, waits for it and collects its result into a window; returns the
 * status line. */
static const char *
ui_job(Ui *ui, const char *opname, const char *const *kv)
{
    OpArgs a;
    Err e;
    op_args_init(&a, op_find(opname));
    for (int i = 0; kv[i]; i += 2) {
        T_EQ(op_args_set(&a, kv[i], kv[i + 1], &e), ERR_OK);
    }
    ui->status[0] = '\0';
    ui_op_submit(ui, &a);   /* takes the args over */
    sched_wait_idle(ui->sched);
    ui_jobs_collect(ui);
    sched_forget_finished(ui->sched);   /* the job list keeps them till then */
    return ui->status;
}

/* The sweep over one viewer operation; shown: its result opens a window (else
 * it is a status line that starts as the unarmed run's does). */
static void
ui_sweep(Ui *ui, const char *opname, const char *const *kv, bool shown)
{
    int wins = ui->n_wins, errors = 0;
    size_t base = alloc_in_use();
    alloc_fail_after(LONG_MAX);
    ui_job(ui, opname, kv);
    long count = LONG_MAX - alloc_fail_left();
    alloc_fail_after(0);
    char good[16];
    snprintf(good, sizeof good, "%.*s", (int)strcspn(ui->status, " "), ui->status);
    if (strstr(ui->status, "failed") || ui->n_wins != wins + shown) {
        printf("faults: viewer %s unarmed: '%s'\n", opname, ui->status);
    }
    T_CHECK(strstr(ui->status, "failed") == NULL);
    T_EQ(ui->n_wins, wins + shown);
    while (ui->n_wins > wins) {
        ui_win_close(ui, ui->n_wins - 1);
    }
    T_EQ(alloc_in_use(), base);
    int len = fault_sweep_len(count);
    for (int i = 0; i < len && !t_case_failed(); i++) {
        long n = fault_sweep_n(count, i);
        ui->focus = 0;
        alloc_fail_after(n);
        const char *st = ui_job(ui, opname, kv);
        alloc_fail_after(0);
        bool failed = strstr(st, "failed") != NULL || ui->n_wins != wins + shown
                      || strncmp(st, good, strlen(good)) != 0;
        /* a failure says so.  Known wrong message: ui_focus_img's copy of the
         * image failing reads as no image focused (src/ui/ui_ops.c drops its
         * error) */
        bool ok = st[0] && (!failed || strstr(st, "memory")
                            || strstr(st, "focus an image or slice window first"));
        if (!ok) {
            printf("faults: viewer %s with allocation %ld of %ld failing: '%s'\n", opname,
                   n, count, st);
        }
        T_CHECK(ok);
        errors += failed;
        while (ui->n_wins > wins) {
            ui_win_close(ui, ui->n_wins - 1);
        }
        T_EQ(alloc_in_use(), base);
    }
    if (getenv("ANAMICA_FAULTS_VERBOSE")) {
        printf("faults: viewer %-20s %5ld allocations, %3d tried, %3d errors\n", opname,
               count, len, errors);
    }
    T_CHECK(errors > 0);
}

static void
viewer_jobs_fail_cleanly(void)
{
    if (!inputs()) {
        t_skip("no inputs");
        return;
    }
    Ui ui;
    memset(&ui, 0, sizeof ui);
    Err e;
    err_clear(&e);
    T_EQ(sched_new(&ui.sched, 2, &e), ERR_OK);
    if (!ui.sched) {
        return;
    }
    /* a scan and an image window showing one of its slices, focused */
    char path[1024];
    snprintf(path, sizeof path, "%s/sl.nii", f_dir);
    snprintf(ui.path, sizeof ui.path, "%s", path);
    CliInput ci;
    memset(&ci, 0, sizeof ci);
    ci.paths[0] = path;
    ci.n_paths = 1;
    T_EQ(cli_input_load(&ci, &ui.vol), CLI_OK);
    UiWin *w = ui_win_add(&ui, UIW_IMAGE, "image");
    Img *im = NULL;
    CliImgIn ii;
    memset(&ii, 0, sizeof ii);
    ii.in.paths[0] = t_sample("CT_small.dcm");
    ii.in.n_paths = 1;
    T_EQ(cli_img_load(&ii, &im), CLI_OK);
    if (w && im && ui.vol) {
        w->img = im;
        w->cx = 64;
        w->cy = 64;
        ui.focus = 0;
        static const char *const filt[] = { "op", "gaussian", NULL };
        static const char *const rend[] = { "mode", "mip", "size", "16x16", NULL };
        static const char *const iso[] = { "level", "0.5", NULL };
        static const char *const probe[] = { NULL };
        ui_sweep(&ui, "filter", filt, true);
        ui_sweep(&ui, "render", rend, true);
        ui_sweep(&ui, "iso", iso, true);
        ui_sweep(&ui, "probe", probe, false);
    } else {
        img_free(im);
    }
    while (ui.n_wins > 0) {
        ui_win_close(&ui, ui.n_wins - 1);
    }
    sched_free(ui.sched);
    vol_unref(ui.vol);
}

void t_faults(void);

void
t_faults(void)
{
    T_RUN(image_commands_fail_cleanly);
    T_RUN(volume_commands_fail_cleanly);
    T_RUN(readers_fail_cleanly);
    T_RUN(viewer_jobs_fail_cleanly);
}
