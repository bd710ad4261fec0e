#!/bin/sh
# Command-line tests: run build/anamica on the samples and on bad input,
# check exit status, messages and outputs.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
S=samples
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli: $*"; }

# expect STATUS CMD...: runs CMD, checks its exit status; output in $T/out, $T/err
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
# has FILE TEXT: FILE contains TEXT
has() {
    if grep -q -- "$2" "$1"; then ok; else bad "$1 lacks '$2': $(head -c 300 "$1")"; fi
}
# png_size FILE -> "W H" from the IHDR chunk
png_size() {
    od -An -tu1 -j16 -N8 "$1" \
        | awk '{ printf "%d %d\n", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'
}

# info: every sample, with the facts from the data set's README
check_info() { # FILE DIMS SPACING TYPE
    expect 0 "$A" info "$1" --json
    has "$T/out" "\"dims\": \[$2\]"
    has "$T/out" "\"spacing\": \[$3\]"
    has "$T/out" "\"datatype\": \"$4\""
}
check_info $S/ch2.nii.gz "181, 217, 181" "1, 1, 1" uint8
check_info $S/stent.nii.gz "128, 128, 256" "1, 1, 1" int16
check_info $S/example4d.nii.gz "128, 96, 24" "2, 2, 2.199999" int16
check_info $S/small_64D.nii "10, 10, 10" "2, 2, 2" int16
check_info $S/aniso_vox.nii.gz "58, 58, 24" "4, 4, 5" int16
check_info $S/CT_small.dcm "128, 128, 1" "0.661468, 0.661468, 5" int16
check_info $S/MR_small.dcm "64, 64, 1" "0.3125, 0.3125, 0.8" int16
check_info $S/CT-MONO2-16-ankle.dcm "512, 512, 1" "1, 1, 1" int16
check_info $S/dicom_series_CT5N "16, 16, 5" "0.488281, 0.488281, 2.5" int16
check_info $S/FatMRISlice.png "256, 256, 1" "1, 1, 1" uint8
expect 0 "$A" info $S/example4d.nii.gz --json --frame 1
has "$T/out" '"frames": 2, "frame": 1'
expect 0 "$A" info $S/ch2.nii.gz
has "$T/out" "orientation: RAS"

# slice: every sample, every axis, to PNG; the PNG has the expected size
for f in ch2.nii.gz stent.nii.gz example4d.nii.gz small_64D.nii aniso_vox.nii.gz CT_small.dcm \
         MR_small.dcm CT-MONO2-16-ankle.dcm dicom_series_CT5N FatMRISlice.png; do
    for ax in axial coronal sagittal; do
        expect 0 "$A" slice "$S/$f" --axis $ax -o "$T/s.png"
        if [ "$(head -c 4 "$T/s.png" | od -An -c | tr -d ' ')" = "211PNG" ]; then
            ok
        else
            bad "$f $ax: not a PNG"
        fi
    done
done
# ch2 is 1 mm isotropic: axial 181 wide (x) by 217 high (y), sagittal 217 x 181
expect 0 "$A" slice $S/ch2.nii.gz --axis axial -o "$T/ax.png"
[ "$(png_size "$T/ax.png")" = "181 217" ] && ok || bad "ch2 axial size $(png_size "$T/ax.png")"
expect 0 "$A" slice $S/ch2.nii.gz --axis sagittal -o "$T/sag.png" --json
[ "$(png_size "$T/sag.png")" = "217 181" ] && ok || bad "ch2 sagittal size $(png_size "$T/sag.png")"
has "$T/out" '"labels": {"left": "A", "right": "P", "top": "S", "bottom": "I"}'
expect 0 "$A" slice $S/ch2.nii.gz --axis axial --json -o "$T/ax.png"
has "$T/out" '"left": "R", "right": "L", "top": "A", "bottom": "P"'
expect 0 "$A" slice $S/ch2.nii.gz --axis axial --neurological --json -o "$T/ax.png"
has "$T/out" '"left": "L", "right": "R", "top": "A", "bottom": "P"'
expect 0 "$A" slice $S/ch2.nii.gz --axis coronal --json -o "$T/cor.png"
has "$T/out" '"left": "R", "right": "L", "top": "S", "bottom": "I"'
# aniso 4x4x5 mm: coronal slice resampled to square 4 mm pixels: 58 x 30
expect 0 "$A" slice $S/aniso_vox.nii.gz --axis coronal -o "$T/an.png"
[ "$(png_size "$T/an.png")" = "58 30" ] && ok || bad "aniso coronal size $(png_size "$T/an.png")"
expect 0 "$A" slice $S/aniso_vox.nii.gz --axis coronal --native -o "$T/an.png"
[ "$(png_size "$T/an.png")" = "58 24" ] && ok || bad "aniso native size $(png_size "$T/an.png")"
# the PNG carries the command line that made it
if grep -a -q "anamica slice" "$T/an.png"; then ok; else bad "no command line in PNG tEXt"; fi

# sixel output decodes to the size of the PNG of the same image
expect 0 "$A" slice $S/ch2.nii.gz --axis coronal -o "$T/c.png"
expect 0 "$A" slice $S/ch2.nii.gz --axis coronal -o "$T/c.six"
expect 0 "$A" slice $S/ch2.nii.gz --axis coronal -o -
cmp -s "$T/out" "$T/c.six" && ok || bad "sixel to stdout differs from the .six file"
if command -v sixel2png >/dev/null 2>&1; then
    sixel2png -i "$T/c.six" -o "$T/c6.png" 2>/dev/null
    [ "$(png_size "$T/c6.png")" = "$(png_size "$T/c.png")" ] && ok \
        || bad "sixel decodes to $(png_size "$T/c6.png"), PNG is $(png_size "$T/c.png")"
else
    echo "SKIP cli: sixel2png not installed (libsixel-bin)"
fi
SC=../shared/tools/sixel-check
if [ -x "$SC" ]; then
    expect 0 "$SC" "$T/c.six"
    has "$T/out" "width=$(png_size "$T/c.png" | cut -d' ' -f1)"
    has "$T/out" "height=$(png_size "$T/c.png" | cut -d' ' -f2)"
else
    echo "SKIP cli: $SC not available"
fi

# values: a 2-D result written as a volume keeps its floats
expect 0 "$A" slice $S/stent.nii.gz --axis axial --index 100 -o "$T/st.mha"
expect 0 "$A" info "$T/st.mha" --json
has "$T/out" '"dims": \[128, 128, 1\]'
has "$T/out" '"datatype": "float32"'

# convert round trip: NIfTI -> MetaImage -> NIfTI gives the same slices
expect 0 "$A" convert $S/ch2.nii.gz "$T/ch2.mha"
expect 0 "$A" convert "$T/ch2.mha" "$T/ch2b.nii.gz"
for ax in axial coronal sagittal; do
    "$A" slice $S/ch2.nii.gz --axis $ax -o "$T/a.mha" 2>/dev/null
    "$A" slice "$T/ch2b.nii.gz" --axis $ax -o "$T/b.mha" 2>/dev/null
    cmp -s "$T/a.mha" "$T/b.mha" && ok || bad "convert round trip changes the $ax slice"
done
expect 0 "$A" info "$T/ch2.mha" --json
has "$T/out" '"orientation": "RAS"'
expect 0 "$A" convert $S/dicom_series_CT5N "$T/ct5.nii"
expect 0 "$A" info "$T/ct5.nii" --json
has "$T/out" '"dims": \[16, 16, 5\]'

# phantoms and their exact answers
expect 0 "$A" phantom sphere --size 32 -o "$T/sph.nii.gz" --json
has "$T/out" '"radius_mm": \[11.2,'
expect 0 "$A" info "$T/sph.nii.gz" --json
has "$T/out" '"dims": \[32, 32, 32\]'
expect 0 "$A" phantom shepp-logan --size 48 -o "$T/sl.mha"
expect 2 "$A" phantom cube -o "$T/x.nii"

# slice, info and phantom from the operation table: --help names every field, and
# a value beyond a field's range exits 2 naming the option
expect 0 "$A" slice --help
for o in axis index neurological radiological zoom native output window no-labels json; do
    has "$T/out" "--$o"
done
expect 0 "$A" phantom --help
for o in size spacing output json; do has "$T/out" "--$o"; done
expect 0 "$A" info --help
for o in frame raw json; do has "$T/out" "--$o"; done
expect 2 "$A" slice $S/ch2.nii.gz --zoom 65 -o "$T/x.png"
has "$T/err" "--zoom '65' is out of range"
expect 2 "$A" slice $S/ch2.nii.gz --index 70000 -o "$T/x.png"
has "$T/err" "--index"
expect 2 "$A" phantom sphere --size 1 -o "$T/x.nii"
has "$T/err" "--size '1' is out of range: 2 .. 1024"
expect 2 "$A" phantom sphere --spacing 0 -o "$T/x.nii"
has "$T/err" "--spacing"
expect 2 "$A" info $S/ch2.nii.gz --frame 1000001
has "$T/err" "--frame"

# errors: one line naming the file, exit 1; usage errors exit 2
expect 1 "$A" info "$T/does-not-exist.nii"
has "$T/err" "does-not-exist.nii"
[ "$(wc -l < "$T/err")" -eq 1 ] && ok || bad "error message is not one line"
printf 'hello, this is not a scan\n' > "$T/junk.bin"
expect 1 "$A" info "$T/junk.bin"
has "$T/err" "junk.bin: unknown file format"
head -c 20000 $S/CT_small.dcm > "$T/trunc.dcm"
expect 1 "$A" info "$T/trunc.dcm"
has "$T/err" "trunc.dcm"
expect 2 "$A" slice $S/ch2.nii.gz --axis oblique -o "$T/x.png"
expect 2 "$A" slice $S/ch2.nii.gz --window 5:1 -o "$T/x.png"
expect 2 "$A" frobnicate
expect 2 "$A" info
expect 0 "$A" --help
expect 0 "$A" slice --help
has "$T/out" "radiological"
# a failed command leaves an existing output untouched
echo "precious" > "$T/keep.png"
expect 1 "$A" slice $S/ch2.nii.gz --index 999 -o "$T/keep.png"
has "$T/err" "out of range"
[ "$(cat "$T/keep.png")" = "precious" ] && ok || bad "failed slice overwrote its output"
expect 1 "$A" info $S/example4d.nii.gz --frame 5
has "$T/err" "frame"
# raw data through flags
expect 0 "$A" convert $S/small_64D.nii "$T/s64.nii"
expect 0 "$A" info "$T/s64.nii" --raw 10,10,10 --type int16 --skip 352 --spacing 2,2,2 --json
has "$T/out" '"spacing": \[2, 2, 2\]'
expect 1 "$A" info "$T/s64.nii" --raw 100,100,100 --type int16
has "$T/err" "s64.nii"
# every scan in the developers' data set, when it is here
D=../shared/data
if [ -d "$D" ]; then
    for f in "$D"/*; do
        case "$f" in *README.md|*SHA256SUMS) continue ;; esac
        expect 0 "$A" info "$f"
        for ax in axial coronal sagittal; do
            expect 0 "$A" slice "$f" --axis $ax -o "$T/d.png"
        done
    done
else
    echo "SKIP cli: $D not available"
fi
ls "$T" | grep -q tmp && bad "temporary files left behind: $(ls "$T" | grep tmp)" || ok

echo "$pass passed, $fail failed"
