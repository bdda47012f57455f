#!/bin/sh
# Run every fuzz target for a bounded time on its committed seed corpus
# (tests/fuzz/corpus/NAME/).  Short in the suite (--seconds 15, the default),
# long on demand: tests/fuzz/run.sh --seconds 600 [NAME ...], or to a count
# of executions: tests/fuzz/run.sh --runs 1000000 [NAME ...] (each target
# until it has run that many inputs; --seconds then bounds each, 0: none).
# New inputs go to a scratch corpus (the committed one is only read); a crash
# leaves crash-* in OUT and fails the run: copy it into corpus/NAME/ as a
# regression input once fixed.  Exit 77 (skip) without clang-14's libFuzzer.
set -u
SRC=$(cd "$(dirname "$0")/../.." && pwd)
SECONDS_EACH=15
RUNS=
OUT=${FUZZ_OUT:-$SRC/build-fuzz}
while [ $# -gt 0 ]; do
    case "$1" in
    --seconds) SECONDS_EACH=$2; SECONDS_SET=1; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    *) break ;;
    esac
done
TARGETS=${*:-"case_load csv_table dp_pareto checkpoint case_stack runs cvp"}
# --runs: the count decides (no time bound unless --seconds was given too)
if [ -n "$RUNS" ] && [ -z "${SECONDS_SET:-}" ]; then
    SECONDS_EACH=0
fi
mkdir -p "$OUT"
sh "$SRC/tests/fuzz/build.sh" "$OUT" >"$OUT/build.log" 2>&1
rc=$?
if [ $rc -eq 77 ]; then
    cat "$OUT/build.log" >&2
    exit 77
elif [ $rc -ne 0 ]; then
    cat "$OUT/build.log" >&2
    exit 1
fi
export LSAN_OPTIONS="suppressions=$SRC/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in $TARGETS; do
    work="$OUT/work_$t"
    mkdir -p "$work"
    rm -f "$OUT"/crash-* "$OUT"/leak-* "$OUT"/timeout-* "$OUT"/oom-*
    echo "fuzz_$t: ${RUNS:+$RUNS executions, }${SECONDS_EACH} s (0: no limit)"
    # first replay every committed input (regressions), then fuzz
    if ! "$OUT/fuzz_$t" -runs=0 "$SRC/tests/fuzz/corpus/$t" >"$OUT/$t.replay.log" 2>&1; then
        tail -30 "$OUT/$t.replay.log"
        status=1
        continue
    fi
    if ! (cd "$OUT" && "./fuzz_$t" -max_total_time="$SECONDS_EACH" ${RUNS:+-runs=$RUNS} \
        -max_len=65536 -timeout=20 \
        -rss_limit_mb=2048 -print_final_stats=1 "$work" "$SRC/tests/fuzz/corpus/$t" \
        >"$OUT/$t.log" 2>&1); then
        tail -40 "$OUT/$t.log"
        status=1
    fi
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$OUT/$t.log" | tr '\n' ' '
    echo
done
exit $status
