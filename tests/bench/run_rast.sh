#!/bin/sh
# Surface rasteriser against VTK (vtkRenderer, offscreen under xvfb-run; on a
# machine without a GPU that is Mesa's llvmpipe, threads from LP_NUM_THREADS):
# the same 1.3 M-triangle mesh at 800x600, the same view, 1 and 2 threads.
# Prints lines in the columns of tests/bench.sh.
B=${1:-build}
PY=/usr/bin/python3
MESH="$B/bench_rast.ply"
"$B/bench_rast" --ply "$MESH" --png "$B/bench_rast.png" --threads 1,2 > "$B/bench-rast.txt" || exit 0
peer_ok=0
if [ -x "$PY" ] && "$PY" -c "import vtk" 2>/dev/null && command -v xvfb-run >/dev/null 2>&1; then
    peer_ok=1
fi
: > "$B/bench-rast-peer.txt"
while read -r name input th ms; do
    if [ $peer_ok = 1 ]; then
        LP_NUM_THREADS=$th xvfb-run -a "$PY" tests/bench/peer_rast.py "$MESH" 800 600 "$th" 9 \
            >> "$B/bench-rast-peer.txt" 2>/dev/null
    fi
    pm=$(awk -v t="$th" '$2 == "vtk" && $3 == t && $4 != "skipped:" { print $4; exit }' "$B/bench-rast-peer.txt")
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
rm -f "$MESH"
exit 0
