#!/bin/sh
# The turning-function metric: the O(mn log mn) event sweep against the
# O(mn(m+n)) brute force (both in anamica) for 64, 256 and 1024 vertices;
# spline area, stacked volume and loft timings on 40 contours of 32 points.
# Columns of tests/bench.sh: method input threads anamica_ms peer=peer_ms ratio
# (here the "peer" column is the brute force).
B=${1:-build}
REPS=${TURN_REPS:-7}
[ -x "$B/bench_turn" ] || { echo "bench_turn not built: skipped"; exit 0; }
"$B/bench_turn" "$REPS"
echo "peer skipped: no peer implements the turning-function metric"
