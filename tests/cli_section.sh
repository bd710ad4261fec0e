#!/bin/sh
# Command-line tests of `anamica section` and `anamica cutout`.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
S=samples
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-section.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_section: $*"; }
expect() {
    want=$1; shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq "$want" ]; then
        ok
    else
        bad "$* -> exit $got, want $want: $(head -c 300 "$T/err")"
    fi
}
has() {
    if grep -q -- "$2" "$1"; then ok; else bad "$1 lacks '$2': $(head -c 300 "$1")"; fi
}

expect 0 "$A" section --help
has "$T/out" "usage: anamica section IN"
for f in --point --normal --angles --size --spacing --curve --axis --index --points --depth \
    --surface --az --el --window --json --repeat --threads; do
    has "$T/out" "$f "
done
expect 0 "$A" cutout --help
has "$T/out" "usage: anamica cutout IN"
for f in --level --point --normal --plane --box --template --az --el --size --window \
    --spacing --json --threads; do
    has "$T/out" "$f "
done
# the ramp phantom (11^3, 2 mm; written without a matrix: the cube [0, 20]^3): z = 3
expect 0 "$A" phantom ramp --size 11 --spacing 2 -o "$T/ramp.nii"
expect 0 "$A" section "$T/ramp.nii" --point 0,0,3 --normal 0,0,1 --json -o "$T/ax.png"
has "$T/out" '"width": 11, "height": 11, "spacing": \[2, 2\]'
has "$T/out" '"corners": \[\[20, 20, 3\], \[0, 20, 3\], \[0, 0, 3\], \[20, 0, 3\]\]'
has "$T/out" '"edges": "RLAP"'
expect 0 "$A" section "$T/ramp.nii" --point 0,0,0 --normal 1,1,1 --spacing 0.5 --size 64x48 --json \
    -o "$T/obl.mha"
has "$T/out" '"width": 64, "height": 48, "spacing": \[0.5, 0.5\]'
# the 1993 angles: 0,0,0,0 faces the viewer (coronal)
expect 0 "$A" section "$T/ramp.nii" --point 0,0,0 --angles 0,0,0,0 --json -o "$T/cor.png"
has "$T/out" '"normal": \[0, 1, 0\]'
# failures: a plane that misses, a zero normal, usage errors
expect 1 "$A" section "$T/ramp.nii" --point 0,0,50 --normal 0,0,1 -o "$T/x.png"
has "$T/err" "misses the volume"
expect 1 "$A" section "$T/ramp.nii" --point 0,0,0 --normal 0,0,0 -o "$T/x.png"
has "$T/err" "zero length"
expect 2 "$A" section "$T/ramp.nii" --point 0,0,0 -o "$T/x.png"
expect 2 "$A" section "$T/ramp.nii" --point 0,0,0 --normal 0,0,1 --spacing 0 -o "$T/x.png"
# curved: two points on the middle axial slice: a straight 10 mm segment
expect 0 "$A" section "$T/ramp.nii" --curve --axis axial --index 5 --points "1,1;6,1" --json \
    -o "$T/c.png" --surface "$T/c3.png" --size 64x64
has "$T/out" '"width": 6, "height": 11,'
has "$T/out" '"length_mm": 10,'
has "$T/out" '"sweep": \[0, 0, 1\]'
expect 1 "$A" section "$T/ramp.nii" --curve --points "1,1" -o "$T/c.png"
has "$T/err" "at least 2"
expect 2 "$A" section "$T/ramp.nii" --curve --points "1,1;x" -o "$T/c.png"
head -c 4 "$T/c3.png" | grep -q PNG && ok || bad "surface PNG"
# the viewer's op section_curve: the same section (section --curve is its old spelling)
expect 0 "$A" section_curve "$T/ramp.nii" --axis axial --index 5 --points "1,1;6,1" --json \
    -o "$T/c2.png"
has "$T/out" '"width": 6, "height": 11,'
has "$T/out" '"length_mm": 10,'
expect 0 "$A" section_curve --help
for f in --size --spacing --axis --index --points --depth --surface --az --el; do
    has "$T/out" "$f "
done
grep -q -- "--normal" "$T/out" && bad "section_curve --help has --normal" || ok
expect 2 "$A" section_curve "$T/ramp.nii" --points "1,1;6,1" --normal 0,0,1 -o "$T/x.png"
has "$T/err" "normal"
# cut-outs of a sphere
expect 0 "$A" phantom sphere --size 24 -o "$T/sph.nii"
expect 0 "$A" cutout "$T/sph.nii" --level 0 --plane 12,12,12,0,1,0 --az 40 --el 20 --size 64x64 \
    -o "$T/cut.png"
expect 0 "$A" cutout "$T/sph.nii" --level 0 --box 12:30,12:30,12:30 --size 64x64 -o "$T/box.png"
expect 0 "$A" cutout "$T/sph.nii" --level 0 --plane 12,12,12,0,0,1 --template --size 64x64 \
    -o "$T/tpl.png"
expect 2 "$A" cutout "$T/sph.nii" --level 0 -o "$T/x.png"
expect 2 "$A" cutout "$T/sph.nii" --level 0 --box 1:0,0:1,0:1 -o "$T/x.png"
expect 1 "$A" cutout "$T/sph.nii" --level 100 --plane 0,0,0,0,1,0 -o "$T/x.png"
has "$T/err" "empty surface"
# no level: the default rule (src/alg iso_level_auto), the viewer's too; a point and the
# default normal 0,1,0 (the viewer takes the point from its crosshair)
expect 0 "$A" cutout "$T/sph.nii" --point 12,12,12 --size 64x64 --json -o "$T/def.png"
has "$T/out" '"width": 64, "height": 64'
has "$T/out" '"level": -2.5577'
# values beyond a field's range, and usage errors, name the option
expect 2 "$A" cutout "$T/sph.nii" --point 12,12,12 --el 91 -o "$T/x.png"
has "$T/err" "el"
expect 2 "$A" cutout "$T/sph.nii" --point 12,12,12 --size 0x9 -o "$T/x.png"
has "$T/err" "size"
expect 2 "$A" cutout "$T/sph.nii" --point 12,12,12 --window 5:1 -o "$T/x.png"
has "$T/err" "window"
expect 2 "$A" cutout "$T/sph.nii" --plane 1,2,3 -o "$T/x.png"
has "$T/err" "plane"
expect 2 "$A" cutout "$T/sph.nii" --box 12:30,12:30,12:30 --template -o "$T/x.png"
has "$T/err" "template"
expect 2 "$A" section "$T/ramp.nii" --point 0,0,0 --angles 0,0,0,400 -o "$T/x.png"
has "$T/err" "angles"
expect 2 "$A" section "$T/ramp.nii" --curve --points "1,1;6,1" --depth 20000 -o "$T/x.png"
has "$T/err" "depth"
expect 2 "$A" section "$T/ramp.nii" --curve --points "1,1;6,1" --index 70000 -o "$T/x.png"
has "$T/err" "index"
expect 2 "$A" section "$T/ramp.nii" --point 0,0,0 --normal 0,0,1 --points "1,1;6,1" -o "$T/x.png"
has "$T/err" "need --curve"
expect 2 "$A" section "$T/ramp.nii" --point 0,0,0 --normal 0,0,1 --window 1:1 -o "$T/x.png"
has "$T/err" "window"
if [ -f "$S/ch2.nii.gz" ]; then
    expect 0 "$A" section "$S/ch2.nii.gz" --point 0,0,10 --normal 0.3,0.5,1 --json -o "$T/ch2.png"
    has "$T/out" '"width": 219, "height": 240'
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
