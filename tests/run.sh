#!/bin/sh
# The test command (README, .ci/run): installs what is missing, builds the
# release tree and an ASan+UBSan tree, runs the whole suite in both and ends
# with one line "N passed, N failed" (N counts individual test cases: every
# cmocka case plus every non-cmocka meson test, over both builds).
set -u
cd "$(dirname "$0")/.."
sh share/bootstrap.sh || { echo "0 passed, 1 failed"; exit 1; }

status=0
# The sanitizer tree at -O1 (-g kept), as ASan's documentation advises: at
# -O0 it ran the suite at twice the CPU (whole-process CPU, a 2-generation optimize:
# -O1/-O0 0.51 CPU) and CI ran out of its 90 minutes.
# It links the system SUNDIALS, not bootstrap's optimized build of the same
# release (build/ uses that): the fall-back is built and tested too.
if [ ! -f build-asan/build.ninja ]; then
    meson setup build-asan --buildtype=debug -Doptimization=1 -Dwarning_level=3 -Dwerror=true \
        -Db_sanitize=address,undefined -Db_lundef=false >&2 || status=1
fi
# Warnings are errors in CI: the release tree is rebuilt with -Werror too.
meson configure build -Dwerror=true >&2 || status=1
meson configure build-asan -Doptimization=1 >&2 || status=1
ninja -C build >&2 || status=1
ninja -C build-asan >&2 || status=1

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
meson test -C build --print-errorlogs --num-processes 2 -t 2 || status=1
meson test -C build-asan --print-errorlogs --num-processes 2 -t 4 || status=1

python3 tests/summarize.py build/meson-logs/testlog.json build-asan/meson-logs/testlog.json
rc=$?
[ $status -ne 0 ] && exit 1
exit $rc
