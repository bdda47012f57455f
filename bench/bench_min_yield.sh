#!/bin/sh
# bench_min_yield: the cost of optimizer.min_yield inside `shockopt enumerate`
# on the built-in (paper) case: the quasi-static enumeration (--no-psd, where
# the yield is all the extra work: 100 distinct stacks x yield_samples
# samples, cached) with and without the constraint, on one thread.  Prints
# each run's user CPU and wall seconds, and the front sizes.
#   sh bench/bench_min_yield.sh [SHOCKOPT] [MIN_YIELD] [YIELD_SAMPLES]
set -eu
BIN=${1:-build/shockopt}
MY=${2:-0.8}
YS=${3:-1000}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
run() {
    label=$1
    shift
    /usr/bin/env time -f "%U %e" -o "$TMP/t" "$BIN" enumerate --no-psd --threads 1 \
        --out "$TMP/$label" "$@" 2>"$TMP/err" >/dev/null
    front=$(($(wc -l <"$TMP/$label/pareto.csv") - 1))
    echo "bench_min_yield: $label: user $(cut -d' ' -f1 "$TMP/t") s, wall $(cut -d' ' -f2 "$TMP/t") s, front $front"
}
run without
run with --set optimizer.min_yield="$MY" --set optimizer.yield_samples="$YS"
