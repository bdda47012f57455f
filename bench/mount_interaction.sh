#!/bin/bash
# How far eps_PSD of the paper case is "stacks + mounts" (issue 22 item 1):
# a model that leaves some mounts of a stack pair unsimulated has to assume
# that every pair's surface over the mount grid is the others' shifted, and
# this measures how well that holds against the differences the front is
# decided by.  On demand, not in the suite.
#   bench/mount_interaction.sh [BUILD/shockopt] [SEED...]   (default: 1)
# For each seed: the full enumeration's evaluations.csv (the 2 s screen of the
# 1 800 feasible designs), the two-way additive fit eps(P, m) = a(m) + b(P)
# (row and column means), its residual (max |.|, rms), the spread of the
# pairs' offsets b(P), each pair's best mount, and the gap from its best to
# its second-best mount (what a skipped mount would have to be told apart by).
set -eu
BIN=$(realpath "${1:-build/shockopt}")
shift || true
SEEDS=${*:-1}
WORK=$(mktemp -d /tmp/shockopt_mount_XXXXXX)
trap 'rm -rf "$WORK"' EXIT
for s in $SEEDS; do
    "$BIN" enumerate --out "$WORK/e$s" -s excitation.seed="$s" >/dev/null 2>&1
    grep -v '^#' "$WORK/e$s/evaluations.csv" | awk -F, -v seed="$s" '
        NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        $col["eps_psd"] != "" {
            p = $col["x1"] " " $col["x2"] " " $col["x3"] " " $col["x4"]
            m = $col["x5"] " " $col["x6"]
            v[p, m] = $col["eps_psd"] + 0
            if (!(p in P)) { P[p] = 1; np++ }
            if (!(m in M)) { M[m] = 1; nm++ }
            rs[p] += v[p, m]; cs[m] += v[p, m]; all += v[p, m]; n++
        }
        END {
            mean = all / n; bmin = 1e300; bmax = -1e300; rmax = 0; r2 = 0
            gmin = 1e300; gmax = 0; corner = 0
            for (p in P) {
                b = rs[p] / nm - mean
                if (b < bmin) bmin = b
                if (b > bmax) bmax = b
                best = 1e300; second = 1e300
                for (m in M) {
                    r = v[p, m] - rs[p] / nm - cs[m] / np + mean
                    if (r < 0) r = -r
                    if (r > rmax) rmax = r
                    r2 += r * r
                    if (v[p, m] < best) { second = best; best = v[p, m]; bm[p] = m }
                    else if (v[p, m] < second) second = v[p, m]
                }
                g = second - best
                if (g < gmin) gmin = g
                if (g > gmax) gmax = g
                same += bm[p] == bm[first == "" ? (first = p) : first]
            }
            printf "seed %s: %d pairs x %d mounts; additive fit residual max %.4f rms %.4f; " \
                   "pair offsets %.4f .. %.4f; best mount (x5 x6) of the first pair %s, " \
                   "the same in %d of %d pairs; best to second-best %.4f .. %.4f\n",
                   seed, np, nm, rmax, sqrt(r2 / n), bmin, bmax, bm[first], same, np, gmin, gmax
        }'
done
