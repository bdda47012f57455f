#!/bin/sh
# bench_rank: `shockopt rank` on a large pareto.csv (issue 15: was quadratic).
# Writes ROWS (default 1000000) rows of random designs of the built-in case's
# space with random objectives to a temp file, then times rank over it.
#   sh bench/bench_rank.sh [SHOCKOPT] [ROWS]
set -eu
BIN=${1:-build/shockopt}
ROWS=${2:-1000000}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
awk -v n="$ROWS" 'BEGIN {
    srand(15);
    print "rank,score,minkowski,x1,x2,x3,x4,x5,x6,compression_thickness_mm,compression_discs," \
          "rebound_thickness_mm,rebound_discs,top_mount_force_factor," \
          "top_mount_displacement_factor,eps_df,eps_s,band_violation,stress_excess,psd_excess";
    for (i = 1; i <= n; i++) {
        hc = int(rand() * 5) + 1; nc = int(rand() * 10) + 1;
        hr = int(rand() * 5) + 1; nr = int(rand() * 10) + 1;
        sf = int(rand() * 10) + 1; sx = int(rand() * 10) + 1;
        printf "%d,0,0,%d,%d,%d,%d,%d,%d,0,0,0,0,0,0,%.6f,%.6f,0,0,0\n", i, hc, nc, hr, nr, sf, sx,
               rand() * 10, rand() * 10;
    }
}' >"$TMP/pareto.csv"
echo "bench_rank: $ROWS rows, $(wc -c <"$TMP/pareto.csv") bytes"
start=$(date +%s.%N)
"$BIN" rank "$TMP/pareto.csv" >"$TMP/ranked.csv"
end=$(date +%s.%N)
echo "bench_rank: rank took $(echo "$end - $start" | bc) s, $(($(wc -l <"$TMP/ranked.csv") - 1)) rows out"
