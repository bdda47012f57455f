#!/bin/bash
# Evaluations per second of optimize on the paper case across MPI ranks
# (issue 11; README "Running on several machines").  On demand, not in the
# suite: every rank count runs the same seeded optimization (the same designs,
# the same files: checked), so the rates compare like for like.
# usage: bench/bench_mpi.sh [BUILD/shockopt] [RANKS...]   (default: 1 2)
# env: POP (40), GENS (20), THREADS per rank (1), RECORD_S (the case's 2 s),
#      WHOLE=1: the case's own weighted-sum seeding and 32 s refinement too
#      (what a run does unless told otherwise; they went across the ranks in
#      issue 22): the rate is then the whole run's, unique evaluations over
#      its wall time, mpirun's start included
set -u
BIN=$(realpath "${1:-build/shockopt}")
shift || true
RANKS=${*:-1 2}
POP=${POP:-40}
GENS=${GENS:-20}
THREADS=${THREADS:-1}
SET="--set optimizer.seed_weighted_sum=false --set excitation.long_record_s=0"
WHOLE=${WHOLE:-0}
[ "$WHOLE" = 1 ] && SET=""
[ -n "${RECORD_S:-}" ] && SET="$SET --set excitation.record_s=$RECORD_S"
# the rate of a run: the last generation's (the generations alone), or with
# WHOLE=1 the unique evaluations over the wall time T
rate_of() { # DIR T
    local last
    last=$(grep "^gen " "$1/run.log" | tail -1)
    if [ "$WHOLE" = 1 ]; then
        echo "$last" | sed -n 's/.*(\([0-9]*\) unique).*/\1/p' | awk -v t="$2" '{ printf "%.0f", $1 / t }'
    else
        echo "$last" | sed -n 's/.*, \([0-9.e+]*\) ev\/s,.*/\1/p'
    fi
}
command -v mpirun >/dev/null || { echo "bench_mpi: mpirun not found" >&2; exit 77; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
WORK=$(mktemp -d /tmp/shockopt_bench_mpi_XXXXXX)
trap 'rm -rf "$WORK"' EXIT

what="no seeding, no long record: the generations' rate"
[ "$WHOLE" = 1 ] && what="the case's seeding and refinement: the whole run's rate"
echo "paper case, optimize --pop $POP --gens $GENS --seed 1, $THREADS thread(s) per rank, $(nproc) cores ($what)"
echo
echo "| ranks | unique evaluations | wall s | evaluations/s | busy per rank % |"
echo "|---|---|---|---|---|"
# the yardstick: one process, no MPI, as many threads as the machine's cores
t0=$(date +%s.%N)
"$BIN" optimize $SET --pop "$POP" --gens "$GENS" --seed 1 --threads "$(nproc)" --out "$WORK/thr" \
    >/dev/null 2>&1 || { echo "bench_mpi: the threaded run failed" >&2; exit 1; }
t1=$(date +%s.%N)
last=$(grep "^gen " "$WORK/thr/run.log" | tail -1)
printf '| no MPI, %s threads | %s | %.1f | %s | |\n' "$(nproc)" \
    "$(echo "$last" | sed -n 's/.*(\([0-9]*\) unique).*/\1/p')" "$(echo "$t1 - $t0" | bc)" \
    "$(rate_of "$WORK/thr" "$(echo "$t1 - $t0" | bc)")"
for r in $RANKS; do
    out="$WORK/r$r"
    t0=$(date +%s.%N)
    mpirun --oversubscribe --bind-to none -n "$r" "$BIN" optimize $SET --pop "$POP" --gens "$GENS" \
        --seed 1 --threads "$THREADS" --out "$out" >/dev/null 2>"$out.err" ||
        { echo "bench_mpi: $r ranks failed: $(tail -3 "$out.err")" >&2; exit 1; }
    t1=$(date +%s.%N)
    last=$(grep "^gen " "$out/run.log" | tail -1)
    unique=$(echo "$last" | sed -n 's/.*(\([0-9]*\) unique).*/\1/p')
    rate=$(rate_of "$out" "$(echo "$t1 - $t0" | bc)")
    busy=$(sed -n 's/^MPI rank [0-9]*: [0-9]* designs, busy \([0-9.]*\) %.*/\1/p' "$out/run.log" |
        paste -sd' ')
    printf '| %s | %s | %.1f | %s | %s |\n' "$r" "$unique" "$(echo "$t1 - $t0" | bc)" "$rate" \
        "${busy:-(one rank)}"
    for f in pareto.csv evaluations.csv; do
        cmp -s "$WORK/thr/$f" "$out/$f" || echo "bench_mpi: $r ranks: $f differs" >&2
    done
done
