#!/bin/sh
# tests/tsan.sh - the scheduler tests under ThreadSanitizer.
#   sh tests/tsan.sh [GROUP...]     (default: sched)
# Builds the library and the test runner into build-tsan with -fsanitize=thread
# (the Makefile's SAN switch is ASan/UBSan, which cannot be combined with TSan)
# and runs the groups; exits non-zero on a failed test or any TSan report.
# CFLAGS given on the make command line replace the Makefile's, so the
# standard, warnings and -pthread are repeated here.
set -e
cd "$(dirname "$0")/.."
B=build-tsan
CC=${CC:-cc}
make -s -j"$(nproc 2>/dev/null || echo 2)" BUILD=$B CC="$CC" \
    CFLAGS="-std=c11 -O1 -g -fsanitize=thread -fno-omit-frame-pointer -pthread \
-Wall -Wextra -Wno-unused-parameter" \
    LDFLAGS="-fsanitize=thread" $B/tests/run
[ $# -gt 0 ] || set -- sched
# halt_on_error: the first race fails the run; exitcode 66 marks a TSan report
TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 $TSAN_OPTIONS" \
    ./$B/tests/run "$@"
