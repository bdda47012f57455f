#!/bin/bash
# bench_vs.sh BASE_BUILD NEW_BUILD [PAIRS] — README's "Measured" rows of
# issue 22, the two builds side by side: each measurement runs A (BASE) and B
# (NEW) in turn, PAIRS times (default 5), and prints the medians and the
# median of the B/A ratios pair by pair (a shared machine drifts: the ratio
# of neighbouring runs holds where absolute times do not).  On demand, not in
# the suite.  E.g., against the commit the issue started from:
#   git worktree add /tmp/base 22a51fa && (cd /tmp/base && meson setup build
#     --buildtype=release && ninja -C build)
#   bash bench/bench_vs.sh /tmp/base/build build 5
# Measured:
#   psd_ms   ms CPU per simulated second of eps_PSD of #19 at a 32 s record
#            (bench/bench_psd's "long record" row: the design's run alone)
#   psd      the whole `psd` process of #19 at a 32 s record, CPU s
#   nopsd    `enumerate --no-psd` (250 000 designs, 2 threads), wall s
#   enum     the whole `enumerate` (screen at 2 s, contenders at 32 s), wall s
#            and simulated seconds from its run.log (ONLY=enum to run it alone:
#            ~30-100 s a run), the fronts compared
#   eval     bench/bench_eval 3000: cached evaluation of #19, miss and hit, us
#   opt      bench/bench_opt: NSGA-II ZDT1 pop 100 x 200 gens and DTLZ2 pop
#            100 x 300 gens, CPU s in the run, final-population HV compared
#   robust   bench/bench_robust 5: `robust` 10 000 samples of #19 (CPU s),
#            the per-stack yield from a fresh cache (CPU s) and a warm one (us)
#   stack    bench/bench_stack 100: set-up, lift, evaluation of the three
#            rebound stacks (one diameter, tapered, crossover)
# and only when named in ONLY (each run is long):
#   min_yield       sh bench/bench_min_yield.sh BIN 0.8 1000 (`enumerate
#                   --no-psd`, one thread), user s with and without, the extra
#   min_yield_enum  the whole `enumerate --threads 2` with and without
#                   --set optimizer.min_yield=0.8, user s (~1 min a run), rig
#                   runs and fronts compared
#   damper_opt      bench/bench_damper_opt --exact EXACT: wall s to 99 % of the
#                   exact HV, 1 and 2 threads; EXACT (env) a pareto.csv of the
#                   whole `enumerate` at NSGA-II's record (long_record_s = 0:
#                   against a front at 32 s the HV is 0 %), else made once
#                   here so with NEW's shockopt (~1 min); DOPT_ARGS (env) more
#                   arguments, e.g. "--gens 200"
# env: ONLY="psd_ms psd nopsd enum eval opt robust stack" (the default)
set -u
A=$(realpath "$1")
B=$(realpath "$2")
PAIRS=${3:-5}
ONLY=${ONLY:-psd_ms psd nopsd enum eval opt robust stack}
EXACT=${EXACT:-}
DOPT_ARGS=${DOPT_ARGS:-}
WORK=$(mktemp -d /tmp/shockopt_bench_vs_XXXXXX)
trap 'rm -rf "$WORK"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
# time_of FILE CMD...: CPU (user + sys), wall and user seconds of CMD appended
# to FILE
time_of() {
    local f=$1
    shift
    /usr/bin/time -f "%U %S %e" -o "$WORK/t" "$@" >/dev/null 2>"$WORK/err" ||
        { echo "bench_vs: failed: $*: $(tail -2 "$WORK/err")" >&2; exit 1; }
    awk '{printf "%.3f %.3f %.3f\n", $1 + $2, $3, $1}' "$WORK/t" >>"$f"
}
# run_out FILE CMD...: CMD's standard output to FILE (fails the script if CMD does)
run_out() {
    local f=$1
    shift
    "$@" >"$f" 2>"$WORK/err" || { echo "bench_vs: failed: $*: $(tail -2 "$WORK/err")" >&2; exit 1; }
}
# pick FILE PATTERN: the number after PATTERN (a sed regex) in FILE, twice (the
# "CPU wall" layout report reads)
pick() { sed -n "s/.*$2 *\([0-9.e+-]*\).*/\1 \1/p" "$1" | head -1; }
# rigs DIR: designs of DIR/evaluations.csv with an eps_PSD (the rig runs; the
# header is the first line after the # comments)
rigs() {
    awk -F, '/^#/ { next } !n++ { for (i = 1; i <= NF; i++) h[$i] = i; next }
        h["eps_psd"] && $h["eps_psd"] != "" { r++ } END { print r + 0 }' "$1/evaluations.csv"
}
front() { grep -v '^#' "$1" | tail -n +2 | wc -l; }
# report NAME FIELD UNIT: medians of field (1 CPU, 2 wall, 3 user) of A and B, and of B/A
report() {
    local a b r
    [ -s "$WORK/$1.A" ] && [ -s "$WORK/$1.B" ] || { echo "$1: no figures"; return; }
    a=$(cut -d' ' -f"$2" "$WORK/$1.A" | median)
    b=$(cut -d' ' -f"$2" "$WORK/$1.B" | median)
    r=$(paste -d' ' <(cut -d' ' -f"$2" "$WORK/$1.A") <(cut -d' ' -f"$2" "$WORK/$1.B") |
        awk '{print $2 / $1}' | median)
    printf '%-8s A %10.3f %s   B %10.3f %s   B/A %.3f (median of %d pairs)\n' "$1" "$a" "$3" "$b" "$3" "$r" "$PAIRS"
}
# same A B: "same" if the two files are equal, else both
same() { cmp -s "$1" "$2" && echo "same: $(tr '\n' ' ' <"$1")" || echo "A: $(tr '\n' ' ' <"$1"); B: $(tr '\n' ' ' <"$2")"; }

# the case files each build reads (its own defaults, the record changed)
for s in A B; do
    bin=${!s}/shockopt
    "$bin" case default | sed 's/^  record_s = 2.0;/  record_s = 32.0;/; s/^  long_record_s = 32.0;/  long_record_s = 0.0;/' \
        >"$WORK/case32.$s.cfg"
done

for what in $ONLY; do
    for i in $(seq "$PAIRS"); do
        for s in A B; do
            bld=${!s}
            case $what in
            psd_ms)
                "$bld/bench/bench_psd" 3 32 | sed -n 's/.*long record.* \([0-9.]*\) ms per simulated s.*/\1 \1/p' \
                    >>"$WORK/psd_ms.$s" ;;
            psd) time_of "$WORK/psd.$s" "$bld/shockopt" psd -c "$WORK/case32.$s.cfg" --design 3,7,3,4,1,8 ;;
            nopsd)
                rm -rf "$WORK/np"
                time_of "$WORK/nopsd.$s" "$bld/shockopt" enumerate --no-psd --threads 2 --out "$WORK/np" ;;
            enum)
                rm -rf "$WORK/en"
                time_of "$WORK/enum.$s" "$bld/shockopt" enumerate --threads 2 --out "$WORK/en"
                grep -o '[0-9.]* simulated s' "$WORK/en/run.log" | tail -1 >>"$WORK/enum_sim.$s"
                cp "$WORK/en/pareto.csv" "$WORK/enum_pareto.$s" ;;
            eval)
                run_out "$WORK/o" "$bld/bench/bench_eval" 3000
                pick "$WORK/o" 'cached, miss: *median' >>"$WORK/eval_miss.$s"
                pick "$WORK/o" 'cached, hit: *median' >>"$WORK/eval_hit.$s"
                grep checksum "$WORK/o" >"$WORK/eval_sum.$s" ;;
            opt)
                : >"$WORK/opt_hv.$s"
                for pr in "zdt1 200" "dtlz2 300"; do
                    set -- $pr
                    run_out "$WORK/o" "$bld/bench/bench_opt" "$1" --pop 100 --gens "$2"
                    pick "$WORK/o" 'wall,' >>"$WORK/opt_$1.$s"
                    pick "$WORK/o" 'final population hypervolume' | cut -d' ' -f1 >>"$WORK/opt_hv.$s"
                done ;;
            robust)
                run_out "$WORK/o" "$bld/bench/bench_robust" 5
                pick "$WORK/o" 'CPU median' >>"$WORK/robust.$s"
                pick "$WORK/o" 'fresh cache' >>"$WORK/yield_fresh.$s"
                pick "$WORK/o" 'warm' >>"$WORK/yield_warm.$s"
                grep -o 'yield [0-9.]*' "$WORK/o" >"$WORK/robust_yield.$s" ;;
            stack)
                run_out "$WORK/o" "$bld/bench/bench_stack" 100
                for k in one tapered crossover; do
                    grep "^$k" "$WORK/o" | awk -v f="$WORK/stk_$k" -v s="$s" '{for (i = 1; i < NF; i++)
                            if ($i == "set-up" || $i == "lift" || $i == "evaluation")
                                printf "%s %s\n", $(i + 1), $(i + 1) >>(f "_" $i "." s)}'
                done ;;
            min_yield)
                run_out "$WORK/o" sh "$(dirname "$0")/bench_min_yield.sh" "$bld/shockopt" 0.8 1000
                sed -n 's/.*without: user \([0-9.]*\) s.*/\1 \1/p' "$WORK/o" >"$WORK/t0"
                sed -n 's/.*with: user \([0-9.]*\) s.*/\1 \1/p' "$WORK/o" >"$WORK/t1"
                cat "$WORK/t0" >>"$WORK/my_without.$s"
                cat "$WORK/t1" >>"$WORK/my_with.$s"
                paste -d' ' "$WORK/t1" "$WORK/t0" | awk '{d = $1 - $3; print d, d}' >>"$WORK/my_extra.$s"
                sed -n 's/.*\(with[a-z]*\):.*\(front [0-9]*\), \(rig runs [0-9]*\)/\1 \2 \3/p' "$WORK/o" >"$WORK/my_fronts.$s" ;;
            min_yield_enum)
                for y in without with; do
                    set --
                    [ $y = with ] && set -- --set optimizer.min_yield=0.8
                    rm -rf "$WORK/my"
                    time_of "$WORK/mye_$y.$s" "$bld/shockopt" enumerate --threads 2 --out "$WORK/my" "$@"
                    echo "$y: front $(front "$WORK/my/pareto.csv"), rig runs $(rigs "$WORK/my")" \
                        "$(grep -o 'rig runs.*simulated s' "$WORK/my/run.log" | tail -1)" >>"$WORK/mye_out.$s"
                done
                tail -2 "$WORK/mye_out.$s" >"$WORK/mye_last.$s" ;;
            damper_opt)
                if [ -z "$EXACT" ]; then
                    rm -rf "$WORK/ex"
                    "$B/shockopt" enumerate --threads 2 --out "$WORK/ex" --set excitation.long_record_s=0 \
                        >/dev/null 2>"$WORK/err" ||
                        { echo "bench_vs: failed: enumerate for EXACT: $(tail -2 "$WORK/err")" >&2; exit 1; }
                    EXACT=$WORK/ex/pareto.csv
                fi
                # shellcheck disable=SC2086
                run_out "$WORK/o" "$bld/bench/bench_damper_opt" --exact "$EXACT" $DOPT_ARGS
                for th in "1 thread:" "2 threads:"; do
                    n=${th%% *}
                    grep "^$th" "$WORK/o" | sed -n 's/.*reached at generation .* evaluations, \([0-9.]*\) s$/\1 \1/p' \
                        >>"$WORK/dopt_99_$n.$s"
                    grep "^$th" "$WORK/o" | sed -n 's/.*unique evaluations, \([0-9.]*\) s, final.*/\1 \1/p' \
                        >>"$WORK/dopt_run_$n.$s"
                done
                sed -n 's/^\([12] threads*\): \(.* evaluations\), [0-9.]* s, \(final HV [0-9.]* %\) of exact; \(.*reached\( at generation [0-9]* after [0-9]* unique evaluations\)*\).*/\1: \2, \3, 99 % \4/p' \
                    "$WORK/o" | sed 's/99 % 99 %/99 %/' >"$WORK/dopt_gen.$s" ;;
            esac
        done
    done
    case $what in
    psd_ms) report psd_ms 1 "ms/sim s" ;;
    psd) report psd 1 "s CPU" ;;
    nopsd) report nopsd 2 "s wall" ;;
    enum)
        report enum 2 "s wall"
        report enum 1 "s CPU"
        echo "enum     simulated: A $(tail -1 "$WORK/enum_sim.A" 2>/dev/null), B $(tail -1 "$WORK/enum_sim.B" 2>/dev/null); fronts $(front "$WORK/enum_pareto.A") and $(front "$WORK/enum_pareto.B") designs, $(cmp -s <(grep -v '^#' "$WORK/enum_pareto.A" | cut -d, -f1-18) <(grep -v '^#' "$WORK/enum_pareto.B" | cut -d, -f1-18) && echo identical || echo different) in rank, score, levels, values and objectives (columns 1-18: later builds add columns)" ;;
    eval)
        report eval_miss 1 us
        report eval_hit 1 us
        echo "eval     checksums $(same "$WORK/eval_sum.A" "$WORK/eval_sum.B")" ;;
    opt)
        report opt_zdt1 1 "s CPU"
        report opt_dtlz2 1 "s CPU"
        echo "opt      final-population HV (ZDT1, DTLZ2; last pair) $(same "$WORK/opt_hv.A" "$WORK/opt_hv.B")" ;;
    robust)
        report robust 1 "s CPU"
        report yield_fresh 1 "s CPU"
        report yield_warm 1 us
        echo "robust   yields (robust; per stack) $(same "$WORK/robust_yield.A" "$WORK/robust_yield.B")" ;;
    stack)
        for k in one tapered crossover; do
            report "stk_${k}_set-up" 1 us
            report "stk_${k}_lift" 1 ns
            report "stk_${k}_evaluation" 1 us
        done ;;
    min_yield)
        report my_without 1 "s user"
        report my_with 1 "s user"
        report my_extra 1 "s user"
        echo "min_yield fronts and rig runs (last pair) $(same "$WORK/my_fronts.A" "$WORK/my_fronts.B")" ;;
    min_yield_enum)
        report mye_without 3 "s user"
        report mye_with 3 "s user"
        report mye_without 2 "s wall"
        report mye_with 2 "s wall"
        echo "min_yield_enum fronts and rig runs (last pair) $(same "$WORK/mye_last.A" "$WORK/mye_last.B")" ;;
    damper_opt)
        report dopt_99_1 1 "s wall"
        report dopt_99_2 1 "s wall"
        report dopt_run_1 1 "s wall"
        report dopt_run_2 1 "s wall"
        echo "damper_opt (last pair) $(same "$WORK/dopt_gen.A" "$WORK/dopt_gen.B"); exact front $EXACT" ;;
    esac
done
