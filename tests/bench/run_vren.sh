#!/bin/sh
# Volume rendering against VTK's vtkFixedPointVolumeRayCastMapper (CPU ray
# casting, offscreen under xvfb-run) on the same volume, view (az 0 el 0,
# orthographic, 512x512) and step (1 voxel): surface (skin preset), transparent
# (brain) and mip (vessels) on ch2 and the stent CT, surface and mip on the
# 256^3 Shepp-Logan phantom (made once into $B/bench-shepp256.nii), 1 and 2
# threads.
# Prints the tests/bench.sh columns (medians of warm runs, the bricks made
# once per volume apart), then cpu=MS: anamica's process CPU time per frame
# (on a shared machine the wall time includes waiting for a core), then the
# image error of each renderer's step-1 frame against its own reference of
# the same scene at step 1/VREN_REF_DIV voxel (default 16; 4 for a quick run):
# rmse= over all pixels and channels of the 8-bit image (0..255) and psnr= dB,
# anamica's, then vtk_rmse=/psnr= VTK's.  Each against its own reference: the
# transfer functions differ, so an anamica-VTK difference would measure them.
# A NAME@eqerr line follows each: the same anamica frame against VTK at its
# fastest sample distance (1, or VREN_PEER_STEPS voxels: 0.5, 0.25, 0.125)
# whose error is at most anamica's: the comparison "at equal or lower error".
# Then NAME@vtkstepS lines: VTK at sample distance S against the cheapest
# anamica step (1, or VREN_STEPS: 2, 0.5, 0.25) whose error is at most VTK's
# there (the ratio anamica / VTK at equal or lower error, both directions).
# VREN_PNG=DIR: also writes each scene's last frames, DIR/anamica-NAME-PRESET.png
# and DIR/vtk-NAME-PRESET.png.
B=${1:-build}
PY=/usr/bin/python3
REPS=${VREN_REPS:-7}
S=samples
out="$B/bench-vren.txt"
: > "$out"
peer_ok=1
if ! command -v xvfb-run > /dev/null 2>&1 || [ ! -x "$PY" ]; then
    peer_ok=0
    echo "  (vtk peer skipped: xvfb-run or $PY missing)"
fi
PIN=""
command -v taskset > /dev/null 2>&1 && PIN="taskset -c 0"
shepp="$B/bench-shepp256.nii"
if [ ! -f "$shepp" ]; then
    "$B/anamica" phantom shepp-logan --size 256 -o "$shepp" > /dev/null \
        || echo "  (vren bench: cannot make $shepp)"
fi
[ -n "$VREN_PNG" ] && mkdir -p "$VREN_PNG"
for spec in "ch2@512x512 $S/ch2.nii.gz skin brain vessels" \
            "stent@512x512 $S/stent.nii.gz skin brain vessels" \
            "shepp256@512x512 $shepp skin vessels"; do
    set -- $spec
    name=$1; file=$2
    shift 2
    [ -f "$file" ] || { echo "  (vren bench: $file missing, skipped)"; continue; }
    for preset in "$@"; do
        for th in 1 2; do
            apng=""; vpng=""
            if [ -n "$VREN_PNG" ] && [ $th = 2 ]; then
                apng="$VREN_PNG/anamica-${name%@*}-$preset.png"
                vpng="$VREN_PNG/vtk-${name%@*}-$preset.png"
            fi
            # one thread: both renderers on the same core (the cores of a
            # shared machine differ: up to 25% here)
            pin=""
            [ $th = 1 ] && [ -n "$PIN" ] && pin="$PIN"
            $pin "$B/bench_vren" "$file" "$name" "$preset" $th "$REPS" 512 $apng >> "$out" \
                || true
            if [ $peer_ok = 1 ]; then
                $pin xvfb-run -a "$PY" tests/bench/peer_vren.py "$file" "$name" "$preset" $th \
                    "$REPS" $vpng 2>/dev/null | sed 's/^/peer /' >> "$out" || true
            fi
        done
    done
done
awk '
    $1 != "peer" && NF >= 9 {
        # anamica at another step: for the comparison at equal error
        k = $1 " " $2 " " $3; na2[k]++
        ams[k, na2[k]] = $4; arm[k, na2[k]] = $7; ast[k, na2[k]] = substr($9, 6)
        next
    }
    $1 != "peer" {
        key = $1 " " $2 " " $3; ms[key] = $4; cpu[key] = $5; order[++n] = key
        err[key] = "rmse=" $7 "/psnr=" $8; armse[key] = $7
    }
    $1 == "peer" && $5 != "-" && NF >= 9 {
        # another sample distance: for the comparison at equal error
        k = $2 " " $3 " " $4; ns2[k]++
        sms[k, ns2[k]] = $5; srm[k, ns2[k]] = $7; sst[k, ns2[k]] = substr($9, 6)
        next
    }
    $1 == "peer" && $5 != "-" {
        k = $2 " " $3 " " $4; peer[k] = $5; perr[k] = "vtk_rmse=" $7 "/psnr=" $8; prm[k] = $7
        porder[++np] = k
    }
    $1 == "peer" && $5 == "-" { $1 = ""; skipped[++ns] = $0 }
    END {
        for (i = 1; i <= n; i++) {
            k = order[i]
            split(k, f, " ")
            if (k in peer) {
                printf "%-16s %-28s %7s %12.1f %22s %7.2f cpu=%.1f %s %s\n", f[1], f[2], f[3],
                       ms[k], "vtk=" peer[k], ms[k] / peer[k], cpu[k], err[k], perr[k]
                # at equal error: the fastest VTK sample distance whose error is at
                # most that of anamica (step 1 included)
                bm = ""; bs = ""; br = ""
                if (prm[k] + 0 <= armse[k] + 0) { bm = peer[k]; bs = 1; br = prm[k] }
                for (j = 1; j <= ns2[k]; j++) {
                    if (srm[k, j] + 0 <= armse[k] + 0 && (bm == "" || sms[k, j] + 0 < bm + 0)) {
                        bm = sms[k, j]; bs = sst[k, j]; br = srm[k, j]
                    }
                }
                if (bm != "") {
                    printf "%-16s %-28s %7s %12.1f %22s %7.2f " \
                           "vtk_rmse=%s at step %s (anamica %s)\n",
                           f[1] "@eqerr", f[2], f[3], ms[k], "vtk=" bm, ms[k] / bm, br, bs,
                           armse[k]
                    # each VTK sample distance against the cheapest anamica step
                    # whose error is at most the error VTK has there
                    for (j = 0; j <= ns2[k]; j++) {
                        vm = j ? sms[k, j] : peer[k]; vr = j ? srm[k, j] : prm[k]
                        vs = j ? sst[k, j] : 1
                        am = ""; as = ""; ar = ""
                        if (armse[k] + 0 <= vr + 0) { am = ms[k]; as = 1; ar = armse[k] }
                        for (i2 = 1; i2 <= na2[k]; i2++) {
                            if (arm[k, i2] + 0 <= vr + 0 && (am == "" || ams[k, i2] + 0 < am + 0)) {
                                am = ams[k, i2]; as = ast[k, i2]; ar = arm[k, i2]
                            }
                        }
                        if (am != "") {
                            printf "%-16s %-28s %7s %12.1f %22s %7.2f " \
                                   "rmse=%s at step %s, vtk_rmse=%s at step %s\n",
                                   f[1] "@vtkstep" vs, f[2], f[3], am, "vtk=" vm, am / vm, ar, as,
                                   vr, vs
                        }
                    }
                } else if (ns2[k] > 0) {
                    lo = prm[k]
                    for (j = 1; j <= ns2[k]; j++) { lo = srm[k, j] + 0 < lo + 0 ? srm[k, j] : lo }
                    printf "%-16s %-28s %7s %12.1f %22s %7s vtk_rmse never <= %s (best %s)\n",
                           f[1] "@eqerr", f[2], f[3], ms[k], "vtk=-", "-", armse[k], lo
                }
            } else {
                printf "%-16s %-28s %7s %12.1f %22s %7s cpu=%.1f %s\n", f[1], f[2], f[3],
                       ms[k], "peer-skipped", "-", cpu[k], err[k]
            }
        }
        # a scene bench_vren failed on (its error is on stderr above): VTK alone
        for (i = 1; i <= np; i++) {
            k = porder[i]
            if (!(k in ms)) {
                split(k, f, " ")
                printf "%-16s %-28s %7s %12s %22s %7s %s\n", f[1], f[2], f[3], "failed",
                       "vtk=" peer[k], "-", perr[k]
            }
        }
        for (i = 1; i <= ns; i++) { print "  (" skipped[i] ")" }
    }' "$out"
exit 0
