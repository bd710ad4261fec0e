#!/bin/sh
# run.sh SECONDS [TARGET...] - builds the libFuzzer targets into build-fuzz/
# with clang (library compiled with -fsanitize=fuzzer-no-link,address,undefined)
# and runs each for SECONDS seconds on its corpus in tests/fuzz/corpus/TARGET/
# (new inputs go to build-fuzz/corpus/TARGET/, the seeds are never modified).
# Prints per target: executions, coverage (libFuzzer's cov:), crashes.
# Crashing inputs are kept in build-fuzz/crashes/.  FUZZ_JOBS=N runs N
# targets at once (default 2).  Exit status 1 when any target crashed.
set -u
SECS=${1:-60}
[ $# -gt 0 ] && shift
TARGETS=${*:-"nii mha dcm png npy raw menu calc contour pipeline"}
CC=${FUZZ_CC:-clang}
B=build-fuzz
JOBS=${FUZZ_JOBS:-2}
PKGS="libpng zlib libsixel"   # libsixel: src/show (fuzz_pipeline)
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
CFLAGS="-std=c11 -O1 -g -fno-omit-frame-pointer -pthread -D_POSIX_C_SOURCE=200809L \
-D_DEFAULT_SOURCE $(pkg-config --cflags $PKGS 2>/dev/null) -Isrc -Itests/fuzz -I$B/ops"
WARN="-Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wwrite-strings \
-Wno-unused-parameter"
LIBS="$(pkg-config --libs $PKGS 2>/dev/null) -lm -pthread"

command -v "$CC" >/dev/null || { echo "fuzz: $CC not found (libFuzzer needs clang)"; exit 1; }
mkdir -p $B/obj $B/crashes $B/log || exit 1

# The operation registry (as the Makefile makes it): the OP_DECLARE lines,
# replaced only when they change so that op_table.o is rebuilt then alone.
mkdir -p $B/ops || exit 1
sed -n 's/^OP_\(DECLARE\|ACTION\|ACTION_F\)(\([a-z_0-9]*\)[,)].*$/OP_ENTRY(\2)/p' \
    src/ops/op_*.c >$B/ops/ops.inc.tmp || exit 1
cmp -s $B/ops/ops.inc.tmp $B/ops/ops.inc && rm -f $B/ops/ops.inc.tmp \
    || mv $B/ops/ops.inc.tmp $B/ops/ops.inc

# The library: what the readers, parsers and the operations need (core, io,
# alg, script; ops and show for fuzz_pipeline; job/ui are not reached).
# Rebuilt when a source is newer than its object.
for s in src/core/*.c src/io/*.c src/alg/*.c src/script/*.c src/ops/*.c src/show/*.c; do
    o=$B/obj/$(echo "$s" | tr / _ | sed 's/\.c$/.o/')
    if [ ! -f "$o" ] || [ "$s" -nt "$o" ] || [ -n "$(find src -name '*.h' -newer "$o")" ] \
        || [ $B/ops/ops.inc -nt "$o" ]; then
        echo "$s $o"
    fi
done | xargs -r -P "$(nproc)" -n 2 sh -c \
    "$CC $CFLAGS -fsanitize=fuzzer-no-link $SAN -c \$0 -o \$1 || exit 255" || exit 1
rm -f $B/libanamica_fuzz.a
ar rcs $B/libanamica_fuzz.a $B/obj/*.o || exit 1

for t in $TARGETS; do
    $CC $CFLAGS $WARN -fsanitize=fuzzer $SAN -o $B/fuzz_$t tests/fuzz/fuzz_$t.c \
        $B/libanamica_fuzz.a $LIBS || { echo "fuzz: building fuzz_$t failed"; exit 1; }
done

maxlen() {
    case $1 in
        dcm) echo 16384 ;;
        nii|mha|png|npy) echo 8192 ;;
        raw) echo 2048 ;;
        menu|calc|contour|pipeline) echo 4096 ;;
    esac
}

run_one() {
    t=$1
    mkdir -p $B/corpus/$t $B/crashes/$t
    ./$B/fuzz_$t -max_total_time="$SECS" -max_len="$(maxlen $t)" -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=$B/crashes/$t/ \
        $B/corpus/$t tests/fuzz/corpus/$t >$B/log/$t.log 2>&1
    echo $? >$B/log/$t.rc
}

set -- $TARGETS
while [ $# -gt 0 ]; do
    pids=""
    i=0
    while [ $# -gt 0 ] && [ $i -lt "$JOBS" ]; do
        run_one "$1" &
        pids="$pids $!"
        shift
        i=$((i + 1))
    done
    for p in $pids; do
        wait "$p"
    done
done

bad=0
printf '%-6s %12s %8s %8s %s\n' target executions cov ft crashes
for t in $TARGETS; do
    l=$B/log/$t.log
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$l" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$l" | tail -1 | cut -d' ' -f2)
    ft=$(grep -o 'ft: [0-9]*' "$l" | tail -1 | cut -d' ' -f2)
    nc=$(find $B/crashes/$t -type f | wc -l)
    rc=$(cat $B/log/$t.rc)
    [ "$rc" != 0 ] && bad=1
    printf '%-6s %12s %8s %8s %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" \
        "$nc$([ "$rc" != 0 ] && echo " (rc $rc, see $l)")"
done
exit $bad
