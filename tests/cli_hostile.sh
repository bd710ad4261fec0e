#!/bin/sh
# Hostile geometry past the readers (issue 14): each file in tests/data/hostile/
# (made by tests/data/hostile/make.py) once crashed or hung a command, or was
# read silently wrong.  Every command must end within 20 s with exit 1 and a
# message naming the file, never a crash (exit >= 128) or a hang (124).
# Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
H=tests/data/hostile
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-hostile.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_hostile: $*"; }

# expect STATUS CMD...: runs CMD under a 20 s limit; output in $T/out, $T/err
expect() {
    want=$1; shift
    timeout 20 "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq "$want" ]; then
        ok
    elif [ "$got" -eq 124 ]; then
        bad "$* -> hung (killed after 20 s)"
    elif [ "$got" -ge 128 ]; then
        bad "$* -> crashed (exit $got): $(head -c 300 "$T/err")"
    else
        bad "$* -> exit $got, want $want: $(head -c 300 "$T/err")"
    fi
}
# has FILE TEXT: FILE contains TEXT
has() {
    if grep -q -- "$2" "$1"; then ok; else bad "$1 lacks '$2': $(head -c 300 "$1")"; fi
}
RANGE="is out of range 1e-06 .. 1e+06"

# Spacing so large that the renderers' step arithmetic overflowed: refused
# when read, whatever the command.
for f in dcm_ps_1e200.dcm:1e+200 dcm_ps_1e308.dcm:1e+308 mha_1e200.mha:1e+200 \
         mha_1e308.mha:1e+308; do
    file=$H/${f%%:*}
    val=${f#*:}
    expect 1 "$A" render "$file" --mode mip -o "$T/r.png"
    has "$T/err" "$file: voxel spacing $val mm $RANGE"
    expect 1 "$A" render "$file" --mode surface --level 100 -o "$T/r.png"
    has "$T/err" "$file: voxel spacing $val mm $RANGE"
    expect 1 "$A" rehearse "$file" --entry 0,0,0 --target 1,1,1 --cut-size 2x2 -o "$T/r.png"
    has "$T/err" "$file: voxel spacing $val mm $RANGE"
    expect 1 "$A" info "$file"
    has "$T/err" "$file: voxel spacing $val mm"
done
# a singular TransformMatrix
expect 1 "$A" render "$H/mha_singular.mha" --mode mip -o "$T/r.png"
has "$T/err" "mha_singular.mha: .*singular"

# --spacing and --slice-spacing carry the same bounds in the table (exit 2:
# a usage error names the option before anything is read)
expect 2 "$A" render --raw 8,8,8 --type int16 --spacing 1e200,1e200,1 "$H/raw_8.raw" \
    --mode surface --level 0 -o "$T/r.png"
has "$T/err" "\-\-spacing '1e200,1e200,1': 1e+200 is out of range 1e-06 .. 1e+06 mm"
expect 2 "$A" info --raw 8,8,8 --type int16 --spacing 1e-7,1,1 "$H/raw_8.raw"
has "$T/err" "\-\-spacing"
expect 2 "$A" info --slice-spacing 1e7 samples/FatMRISlice.png
has "$T/err" "\-\-slice-spacing '1e7' is out of range: 1e-06 .. 1e+06 mm"
# the bounds themselves are voxel sizes; a renderer that cannot step through
# such a cell says so (exit 1) in bounded time
expect 0 "$A" info --raw 8,8,8 --type int16 --spacing 1e6,1e-6,1 "$H/raw_8.raw"
has "$T/out" "spacing:     1e+06 x 1e-06 x 1 mm"
expect 1 "$A" render --raw 8,8,8 --type int16 --spacing 1e6,1e-6,1 "$H/raw_8.raw" \
    --mode mip --size 16x16 -o "$T/r.png"
has "$T/err" "more than 1000000 samples"

# NIfTI pixdim with no qform or sform: negative sizes by their absolute values
# (as the standard and nibabel), with a warning on stderr and in `info`
expect 0 "$A" info "$H/nii_negative.nii"
has "$T/out" "spacing:     1 x 2 x 3 mm"
has "$T/out" "warning:     negative voxel size pixdim\[1\] = -1"
has "$T/err" "anamica: $H/nii_negative.nii: negative voxel size"
expect 0 "$A" measure distance "$H/nii_negative.nii" --from 0,0,0 --to 0,0,1
has "$T/out" "distance_mm: 3 mm"
# NaN, Inf and 0: loaded with the spacing unknown, said; measures in mm refused
for f in nan:"pixdim\[1\] = nan" inf:"pixdim\[2\] = inf" zero:"pixdim\[3\] = 0"; do
    file=$H/nii_${f%%:*}.nii
    why=${f#*:}
    expect 0 "$A" info "$file"
    has "$T/out" "spacing:     unknown ($why in the header)"
    has "$T/err" "$file: voxel size unknown ($why"
    expect 0 "$A" info "$file" --json
    has "$T/out" "\"spacing\": null, \"spacing_unknown\": \"$why in the header\""
    expect 1 "$A" measure distance "$file" --from 0,0,0 --to 1,1,1
    has "$T/err" "measure distance needs the voxel size in mm, and this volume's is unknown"
    expect 1 "$A" measure angle "$file" --at 0,0,0 --a 1,0,0 --b 0,1,1
    has "$T/err" "measure angle needs the voxel size in mm"
    expect 1 "$A" measure voxels "$file" --threshold 0:100
    has "$T/err" "measure voxels needs the voxel size in mm"
    expect 1 "$A" iso "$file" --level 50
    has "$T/err" "iso (area in mm2, volume in mm3) needs the voxel size in mm"
    # pictures need no mm: still made
    expect 0 "$A" slice "$file" -o "$T/s.png"
done

# info --json: JSON has no inf or nan; null and a field that says why
for f in mha_inf mha_nan; do
    expect 0 "$A" info "$H/$f.mha" --json
    if python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$T/out" 2>/dev/null; then
        ok
    else
        bad "info --json $f.mha is not JSON: $(head -c 300 "$T/out")"
    fi
    has "$T/out" '"range": null'
done
expect 0 "$A" info "$H/mha_inf.mha" --json
has "$T/out" '"non_finite": {"range": "-inf .. inf"}'
expect 0 "$A" info "$H/mha_nan.mha" --json
has "$T/out" '"non_finite": {"range": "no sample is a number (all NaN)"}'

# A DICOM series with uneven slices: a gap more than 10% from the median is
# refused (the first slice 200 mm from the rest was loaded at the median
# 1.25 mm, and `convert` put three slices ~200 mm from their positions)
for cmd in info "convert -o $T/u.nii" "slice -o $T/u.png"; do
    # shellcheck disable=SC2086
    expect 1 "$A" $cmd "$H/dcm_uneven"
    has "$T/err" "dcm_uneven/s0.dcm and .*dcm_uneven/s1.dcm are 200 mm apart, but the series' \
slices are 1.25 mm apart (the median gap)"
done
[ -e "$T/u.nii" ] && bad "convert wrote a volume of the refused series" || ok
# a gap 4% off: loaded at the median, said on stderr and by info
expect 0 "$A" info "$H/dcm_uneven_warn"
has "$T/err" "dcm_uneven_warn: uneven slices: .*s2.dcm and .*s3.dcm are 1.3 mm apart, loaded at \
the median 1.25 mm (slices up to 0.05 mm from their positions)"
has "$T/out" "warning:     uneven slices"
expect 0 "$A" info "$H/dcm_uneven_warn" --json
has "$T/out" '"warning": "uneven slices'
# a dimension past 2^31 is quoted as the file gives it, not as a clamped 1e9
printf 'ObjectType = Image\nNDims = 3\nDimSize = 2147483648 2 2\nElementType = MET_UCHAR\n%s\n' \
    'ElementDataFile = LOCAL' > "$T/big.mha"
expect 1 "$A" info "$T/big.mha"
has "$T/err" "x dimension 2147483648 is larger than"

echo "$pass passed, $fail failed"
