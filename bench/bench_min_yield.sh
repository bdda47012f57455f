#!/bin/sh
# bench_min_yield: the cost of optimizer.min_yield inside `shockopt enumerate`
# on the built-in (paper) case: the quasi-static enumeration (--no-psd, where
# the yield is all the extra work: 100 distinct stacks x yield_samples
# samples, cached) with and without the constraint, on one thread; with
# "psd" as 4th argument the whole enumeration with eps_PSD (then the
# constraint saves the rig runs of the designs short of the yield).  Prints
# each run's user CPU and wall seconds, the front sizes and the rig runs.
#   sh bench/bench_min_yield.sh [SHOCKOPT] [MIN_YIELD] [YIELD_SAMPLES] [psd]
set -eu
BIN=${1:-build/shockopt}
MY=${2:-0.8}
YS=${3:-1000}
NOPSD=--no-psd
[ "${4:-}" = psd ] && NOPSD=
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
run() {
    label=$1
    shift
    /usr/bin/env time -f "%U %e" -o "$TMP/t" "$BIN" enumerate $NOPSD --threads 1 \
        --out "$TMP/$label" "$@" 2>"$TMP/err" >/dev/null
    front=$(grep -v "^#" "$TMP/$label/pareto.csv" | tail -n +2 | wc -l)
    rig=$(awk -F, '/^#/ { next } !n++ { for (i = 1; i <= NF; i++) h[$i] = i; next }
        h["eps_psd"] && $h["eps_psd"] != "" { r++ } END { print r + 0 }' "$TMP/$label/evaluations.csv")
    echo "bench_min_yield: $label: user $(cut -d' ' -f1 "$TMP/t") s, wall $(cut -d' ' -f2 "$TMP/t") s, front $front, rig runs $rig"
}
run without
run with --set optimizer.min_yield="$MY" --set optimizer.yield_samples="$YS"
