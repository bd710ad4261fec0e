#!/bin/sh
# Volume rendering against VTK's vtkFixedPointVolumeRayCastMapper (CPU ray
# casting, offscreen under xvfb-run) on the same volume, view (az 0 el 0,
# orthographic, 512x512) and step (1 voxel): surface (skin preset), transparent
# (brain) and mip (vessels) on ch2 and the stent CT, 1 and 2 threads.
# Prints the tests/bench.sh columns (medians of warm runs, the bricks made
# once per volume apart), then cpu=MS: anamica's process CPU time per frame
# (on a shared machine the wall time includes waiting for a core).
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
for spec in "ch2@512x512 $S/ch2.nii.gz" "stent@512x512 $S/stent.nii.gz"; do
    set -- $spec
    name=$1; file=$2
    [ -f "$file" ] || { echo "  (vren bench: $file missing, skipped)"; continue; }
    for preset in skin brain vessels; do
        for th in 1 2; do
            "$B/bench_vren" "$file" "$name" "$preset" "$th" "$REPS" >> "$out" || true
            if [ $peer_ok = 1 ]; then
                xvfb-run -a "$PY" tests/bench/peer_vren.py "$file" "$name" "$preset" "$th" \
                    "$REPS" 2>/dev/null | sed 's/^/peer /' >> "$out" || true
            fi
        done
    done
done
awk '
    $1 != "peer" { key = $1 " " $2 " " $3; ms[key] = $4; cpu[key] = $5; order[++n] = key }
    $1 == "peer" && $5 != "-" { peer[$2 " " $3 " " $4] = $5 }
    $1 == "peer" && $5 == "-" { $1 = ""; skipped[++ns] = $0 }
    END {
        for (i = 1; i <= n; i++) {
            split(order[i], f, " ")
            if (order[i] in peer) {
                printf "%-16s %-28s %7s %12.1f %22s %7.2f cpu=%.1f\n", f[1], f[2], f[3],
                       ms[order[i]], "vtk=" peer[order[i]], ms[order[i]] / peer[order[i]],
                       cpu[order[i]]
            } else {
                printf "%-16s %-28s %7s %12.1f %22s %7s cpu=%.1f\n", f[1], f[2], f[3],
                       ms[order[i]], "peer-skipped", "-", cpu[order[i]]
            }
        }
        for (i = 1; i <= ns; i++) { print "  (" skipped[i] ")" }
    }' "$out"
exit 0
