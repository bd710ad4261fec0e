#!/bin/sh
# make charts: the peers' isosurface points (when /usr/bin/python3 has
# skimage / VTK), then the driver, which draws doc/charts/*.png and prints the
# tables behind them (kept in $B/charts.md; doc/accuracy.md quotes them).
B=${1:-build}
PY=/usr/bin/python3
peers="$B/charts-peers.txt"
: > "$peers"
if [ -x "$PY" ]; then
    echo "charts: timing the peers (skimage, VTK) on the isosurface phantoms"
    "$PY" tests/charts/peers.py > "$peers" 2>/dev/null || echo "charts: peers failed; skipped"
    grep '^#' "$peers" || true
else
    echo "charts: $PY not found; peer points skipped"
fi
mkdir -p doc/charts
"$B/charts_run" doc/charts "$peers" samples/ch2.nii.gz samples/FatMRISlice.png > "$B/charts.md"
rc=$?
cat "$B/charts.md"
exit $rc
