#!/bin/sh
# Volume rendering timings (columns of tests/bench.sh) through the CLI's
# --json --repeat (median seconds of the rendering alone, bricks included).
# The VTK peer (vtkFixedPointVolumeRayCastMapper) is not written yet: skipped.
B=${1:-build}
S=samples
[ -f "$S/ch2.nii.gz" ] || { echo "  (vren bench skipped: samples/ch2.nii.gz missing)"; exit 0; }
for preset in skin vessels; do
    for th in 1 2; do
        s=$("$B/anamica" render "$S/ch2.nii.gz" --preset "$preset" --size 512x512 --threads "$th" \
            --json --repeat 5 -o "$B/bench_vren.png" 2>/dev/null |
            sed -n 's/.*"seconds": \([0-9.]*\).*/\1/p')
        ms=$(awk -v s="${s:-0}" 'BEGIN { printf "%.1f", s * 1000 }')
        printf '%-16s %-28s %7s %12s %22s %7s\n' "vren-$preset" "ch2@512x512" "$th" "$ms" \
            "peer-skipped" "-"
    done
done
rm -f "$B/bench_vren.png"
echo "  (vtk vtkFixedPointVolumeRayCastMapper peer not written yet)"
exit 0
