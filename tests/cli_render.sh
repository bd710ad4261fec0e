#!/bin/sh
# Command-line tests of `anamica render`.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-render.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_render: $*"; }
expect() {
    want=$1; shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else bad "$* -> exit $got, want $want: $(head -c 300 "$T/err")"; fi
}
has() {
    if grep -q -- "$2" "$1"; then ok; else bad "$1 lacks '$2': $(head -c 300 "$1")"; fi
}
expect 0 "$A" render --help
has "$T/out" "usage: anamica render FILE --mode surface|transparent|mip"
expect 0 "$A" phantom sphere --size 32 -o "$T/sph.nii"
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --size 40x30 --json --repeat 3 -o "$T/s.png"
has "$T/out" '"w": 40, "h": 30'
has "$T/out" '"repeat": 3'
expect 0 "$A" render "$T/sph.nii" --mode mip --size 33x33 --depth "$T/d.png" -o "$T/m.png"
[ -s "$T/m.png" ] && [ -s "$T/d.png" ] && ok || bad "mip outputs missing"
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --cut 0:15,0:31,0:31 --az 30 \
    --perspective -o "$T/c.png"
expect 0 "$A" render "$T/sph.nii" --rehearse --level 0 --mode surface --entry 0,-15,0 \
    --target 0,0,0 --cut-size 6x6 --steps 3 --size 24x24 -o "$T/r"
has "$T/out" 'step 3 depth 15.00 mm'
has "$T/out" 'path length 15.00 mm'
[ -s "$T/r_001.png" ] && [ -s "$T/r_003.png" ] && ok || bad "rehearsal frames missing"
# errors
expect 2 "$A" render "$T/sph.nii" -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --mode fog -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --mode mip --cut 3:1,0:1,0:1 -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --preset liver -o "$T/x.png"
expect 1 "$A" render "$T/sph.nii" --rehearse --entry 0,0,0 --target 0,0,0 --cut-size 2x2 -o "$T/r"
expect 1 "$A" render "$T/sph.nii" --rehearse --entry 0,0,0 --target 0,0,900 --cut-size 2x2 -o "$T/r"
# `anamica rehearse` is render --rehearse under its own name
expect 0 "$A" rehearse samples/ch2.nii.gz --entry 0,80,30 --target 0,0,20 --rect 30,30 --steps 2 -o "$T/reh"
[ -s "$T/reh_001.png" ] && [ -s "$T/reh_002.png" ] && ok || bad "rehearse frames missing"
has "$T/out" "step 2 depth"
expect 2 "$A" rehearse samples/ch2.nii.gz --entry 0,80,30 --target 0,0,20 --rect 30,30 -o "$T/r.apng"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
