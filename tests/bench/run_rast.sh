#!/bin/sh
# Surface rasteriser against VTK (vtkRenderer, offscreen under xvfb-run; on a
# machine without a GPU that is Mesa's llvmpipe, threads from LP_NUM_THREADS):
# the same 1.3 M-triangle mesh at 800x600, the same view, 1 and 2 threads.
# Prints lines in the columns of tests/bench.sh.
B=${1:-build}
PY=/usr/bin/python3
MESH="$B/bench_rast.ply"
"$B/bench_rast" --ply "$MESH" --png "$B/bench_rast.png" --threads 1,2 \
    > "$B/bench-rast.txt" || exit 0
MESH2="$B/bench_rast_ch2.ply"
if [ -f samples/ch2.nii.gz ]; then
    # the real head: the skin isosurface of ch2 (1.28 M triangles)
    "$B/bench_rast" --vol samples/ch2.nii.gz --level 40.5 --ply "$MESH2" \
        --png "$B/bench_rast_ch2.png" --threads 1,2 >> "$B/bench-rast.txt" || true
fi
peer_ok=0
if [ -x "$PY" ] && "$PY" -c "import vtk" 2>/dev/null && command -v xvfb-run >/dev/null 2>&1; then
    peer_ok=1
fi
: > "$B/bench-rast-peer.txt"
while read -r name input th ms; do
    m=$MESH
    case $input in ch2*) m=$MESH2 ;; esac
    pm=""
    if [ $peer_ok = 1 ]; then
        pm=$(LP_NUM_THREADS=$th xvfb-run -a "$PY" tests/bench/peer_rast.py "$m" 800 600 "$th" 9 \
            2>/dev/null | tee -a "$B/bench-rast-peer.txt" |
            awk '$2 == "vtk" && $4 != "skipped:" { print $4; exit }')
    fi
    if [ -n "$pm" ]; then
        ratio=$(awk -v a="$ms" -v b="$pm" 'BEGIN { printf "%.3f", a / b }')
        printf '%-16s %-28s %7s %12s %22s %7s\n' "$name" "$input" "$th" "$ms" "vtk=$pm" "$ratio"
    else
        printf '%-16s %-28s %7s %12s %22s %7s\n' "$name" "$input" "$th" "$ms" "peer-skipped" "-"
    fi
done < "$B/bench-rast.txt"
if [ $peer_ok = 0 ]; then
    echo "  (vtk peer skipped: needs /usr/bin/python3 with vtk and xvfb-run)"
else
    gl=$(awk '$2 == "vtk" { print $5; exit }' "$B/bench-rast-peer.txt")
    echo "  (vtk GL renderer: ${gl:-unknown}; anamica 2-core goal: under 50 ms)"
fi
rm -f "$MESH" "$MESH2"
exit 0
