#!/bin/sh
# Marching cubes against vtkFlyingEdges3D, vtkMarchingCubes and skimage on the
# same volumes (written as .nii for both sides), 1 and 2 threads.  Prints the
# tests/bench.sh columns, then cells/s and triangles/s.
# All runs (ours and the peers') keep freed memory in the process
# (MALLOC_TRIM_THRESHOLD_/MALLOC_MMAP_THRESHOLD_): warm runs then measure the
# computation, not this VM's first-touch page faults (about 3 us per 4 KiB
# page here); one line shows anamica without that setting.
B=${1:-build}
PY=/usr/bin/python3
REPS=${ISO_REPS:-15}
"$B/bench_iso" make-smooth "$B/iso-smooth.nii" 256 || exit 0
"$B/anamica" phantom shepp-logan --size 256 -o "$B/iso-shepp.nii" 2>/dev/null || exit 0
"$B/anamica" convert samples/ch2.nii.gz "$B/iso-ch2.nii" 2>/dev/null || exit 0
export MALLOC_TRIM_THRESHOLD_=4000000000 MALLOC_MMAP_THRESHOLD_=1000000000
out="$B/bench-iso.txt"
: > "$out"
for spec in "smooth-256^3 $B/iso-smooth.nii 0" "shepp-logan-256^3 $B/iso-shepp.nii 0.5" \
            "ch2@40 $B/iso-ch2.nii 40"; do
    set -- $spec
    name=$1; file=$2; level=$3
    for t in 1 2; do
        "$B/bench_iso" "$file" "$level" "$t" "$REPS" | sed "s|^iso [^ ]*|iso $name|" >> "$out"
    done
    if [ -x "$PY" ]; then
        "$PY" tests/bench/peer_iso.py "$file" "$level" "$REPS" 2>/dev/null |
            sed "s|^iso \([^ ]*\) [^ ]*|peer $name \1|" >> "$out" || true
    fi
done
# columns: method input threads anamica_ms peer=peer_ms ratio
awk '
    $1 == "iso" { ms[$2, $3] = $4; cells[$2] = $5; tri[$2, $3] = $6; order[++n] = $2 " " $3 }
    $1 == "peer" && $4 != "-" { peer[$2, $4, $3] = $5; ptri[$2, $3] = $6; peers[$3] = 1 }
    $1 == "peer" && $4 == "-" { $1 = ""; skipped[++ns] = $0 }
    END {
        for (i = 1; i <= n; i++) {
            split(order[i], f, " "); in_ = f[1]; t = f[2]
            for (p in peers) {
                if ((in_, t, p) in peer) {
                    printf "%-16s %-28s %7s %12.2f %22s %7.2f\n", "iso", in_, t, ms[in_, t],
                        p "=" sprintf("%.2f", peer[in_, t, p]), ms[in_, t] / peer[in_, t, p]
                }
            }
            printf "%-16s %-28s %7s %12.2f %22s %7s  " \
                "(%.0f Mcells/s, %.1f Mtriangles/s, %d triangles)\n",
                "iso-rate", in_, t, ms[in_, t], "-", "-", cells[in_] / ms[in_, t] / 1e3,
                tri[in_, t] / ms[in_, t] / 1e3, tri[in_, t]
        }
        for (p in ptri) { split(p, q, SUBSEP) }
        for (i = 1; i <= ns; i++) print "  (peer" skipped[i] ")"
    }' "$out"
unset MALLOC_TRIM_THRESHOLD_ MALLOC_MMAP_THRESHOLD_
"$B/bench_iso" "$B/iso-ch2.nii" 40 1 "$REPS" | awk '{
    printf "%-16s %-28s %7s %12.2f %22s %7s  (default malloc: fresh pages every run)\n",
        "iso-fresh-pages", "ch2@40", $3, $4, "-", "-" }'
exit 0
