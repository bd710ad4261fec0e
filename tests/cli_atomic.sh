#!/bin/sh
# "Nothing lost" (issue 9): `anamica convert` is killed (SIGKILL) at many
# points while writing a large .nii.gz / .mha over an existing file.  After
# each kill the target must be the complete old file or the complete new
# one (never partial), and the only other files left may be the writer's
# temporaries NAME.tmpXXXXXX.  Also: ANAMICA_MEM_LIMIT refuses a volume
# before allocating, is one budget for a run, and its value is checked.
# Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-atomic.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_atomic: $*"; }

if ! command -v timeout >/dev/null; then
    echo "cli_atomic: timeout(1) missing, skipped"
    echo "0 passed, 0 failed"
    exit 0
fi

# a 224^3 float32 volume (45 MB); the kill times are fractions of the time
# a whole convert takes here, so they fall inside the write on any machine
"$A" phantom shepp-logan --size 224 -o "$T/big.nii" >/dev/null 2>&1 || bad "phantom big"
"$A" phantom sphere --size 8 -o "$T/small.nii" >/dev/null 2>&1 || bad "phantom small"

for ext in nii.gz mha; do
    D="$T/out_$ext"
    mkdir -p "$D"
    # the complete new file, for comparison
    t0=$(date +%s%N)
    "$A" convert "$T/big.nii" "$T/new.$ext" >/dev/null 2>&1 || bad "convert big -> $ext"
    t1=$(date +%s%N)
    "$A" convert "$T/small.nii" "$T/old.$ext" >/dev/null 2>&1 || bad "convert small -> $ext"
    killed=0
    midwrite=0
    for f in 0.05 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 0.95 1.5; do
        d=$(awk -v a="$t0" -v b="$t1" -v f="$f" 'BEGIN { printf "%.3f", (b - a) * f / 1e9 }')
        cp "$T/old.$ext" "$D/x.$ext"
        timeout -s KILL "$d" "$A" convert "$T/big.nii" "$D/x.$ext" >/dev/null 2>&1
        rc=$?
        [ "$rc" -eq 137 ] && killed=$((killed + 1))
        if cmp -s "$D/x.$ext" "$T/old.$ext"; then
            ok
        elif cmp -s "$D/x.$ext" "$T/new.$ext"; then
            ok
        else
            bad "$ext killed after ${d}s (exit $rc): target is neither the old nor the new file"
        fi
        others=$(ls -A "$D" | grep -v "^x\.$ext\$" | grep -v "^x\.$ext\.tmp......\$")
        if [ -z "$others" ]; then ok; else bad "$ext after ${d}s: unexpected files: $others"; fi
        [ -n "${ATOMIC_DEBUG:-}" ] && echo "$ext $d rc=$rc: $(ls "$D" | tr "\n" " ")"
        ls "$D"/x."$ext".tmp?????? >/dev/null 2>&1 && midwrite=$((midwrite + 1))
        rm -f "$D"/x."$ext".tmp??????
    done
    # the kill must really have interrupted some writes, or nothing was tested
    if [ "$killed" -ge 5 ] && [ "$midwrite" -ge 1 ]; then ok; else
        bad "$ext: only $killed of 12 runs were killed, $midwrite while writing"
    fi
    # a fresh target (no old file), killed half-way: absent or complete
    d=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", (b - a) * 0.5 / 1e9 }')
    rm -f "$D/x.$ext"
    timeout -s KILL "$d" "$A" convert "$T/big.nii" "$D/x.$ext" >/dev/null 2>&1
    if [ ! -e "$D/x.$ext" ] || cmp -s "$D/x.$ext" "$T/new.$ext"; then ok; else
        bad "$ext: a killed first write left a partial target"
    fi
done

# Resource limit from the environment: ANAMICA_MEM_LIMIT=1M refuses the 45 MB
# volume before allocating, with the size it would need, and writes nothing.
ANAMICA_MEM_LIMIT=1M "$A" convert "$T/big.nii" "$T/limited.mha" >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 1 ]; then ok; else bad "ANAMICA_MEM_LIMIT=1M convert -> exit $rc, want 1"; fi
if grep -q "big.nii: 224x224x224 float32 would need 42.9 MiB, more than the 1.0 MiB" "$T/err"
then ok; else bad "ANAMICA_MEM_LIMIT message: $(head -c 300 "$T/err")"; fi
if [ ! -e "$T/limited.mha" ]; then ok; else bad "a refused convert wrote its output"; fi

# ANAMICA_MEM_LIMIT's value (issue 14): a size with K/M/G/T (powers of 1024);
# anything else is refused at start-up (exit 2, naming the variable and the
# value), never read as something else or ignored.
for v in abc 0 -5 1.5G 12MB 99999999999999999999999; do
    ANAMICA_MEM_LIMIT=$v "$A" info "$T/big.nii" >"$T/out" 2>"$T/err"
    rc=$?
    if [ "$rc" -eq 2 ] && grep -q "ANAMICA_MEM_LIMIT '$v'" "$T/err" && [ ! -s "$T/out" ]
    then ok; else bad "ANAMICA_MEM_LIMIT=$v -> exit $rc: $(head -c 200 "$T/err")"; fi
done
for v in 1T 2g 500M 4096000K; do
    if ANAMICA_MEM_LIMIT=$v "$A" info "$T/big.nii" >/dev/null 2>"$T/err"; then ok; else
        bad "ANAMICA_MEM_LIMIT=$v info failed: $(head -c 200 "$T/err")"
    fi
done
# The limit is one budget for the run: the 42.9 MiB volume fits 60M, but not
# with the mesh iso makes of it as well.
ANAMICA_MEM_LIMIT=60M "$A" iso "$T/big.nii" --json >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "would pass ANAMICA_MEM_LIMIT 60.0 MiB (in use" "$T/err"
then ok; else bad "ANAMICA_MEM_LIMIT=60M iso -> exit $rc: $(head -c 300 "$T/err")"; fi
if "$A" --help | grep -q "^take together" && "$A" --help | grep -q "powers of 1024"
then ok; else bad "--help does not describe ANAMICA_MEM_LIMIT as a budget in powers of 1024"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
