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
# env: ONLY="psd_ms psd nopsd enum" (the default: all)
set -u
A=$(realpath "$1")
B=$(realpath "$2")
PAIRS=${3:-5}
ONLY=${ONLY:-psd_ms psd nopsd enum}
WORK=$(mktemp -d /tmp/shockopt_bench_vs_XXXXXX)
trap 'rm -rf "$WORK"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
# time_of FILE CMD...: CPU (user + sys) and wall seconds of CMD appended to FILE
time_of() {
    local f=$1
    shift
    /usr/bin/time -f "%U %S %e" -o "$WORK/t" "$@" >/dev/null 2>"$WORK/err" ||
        { echo "bench_vs: failed: $*: $(tail -2 "$WORK/err")" >&2; exit 1; }
    awk '{printf "%.3f %.3f\n", $1 + $2, $3}' "$WORK/t" >>"$f"
}
# report NAME FIELD UNIT: medians of field (1 CPU, 2 wall) of A and B, and of B/A
report() {
    local a b r
    a=$(cut -d' ' -f"$2" "$WORK/$1.A" | median)
    b=$(cut -d' ' -f"$2" "$WORK/$1.B" | median)
    r=$(paste -d' ' <(cut -d' ' -f"$2" "$WORK/$1.A") <(cut -d' ' -f"$2" "$WORK/$1.B") |
        awk '{print $2 / $1}' | median)
    printf '%-8s A %10.3f %s   B %10.3f %s   B/A %.3f (median of %d pairs)\n' "$1" "$a" "$3" "$b" "$3" "$r" "$PAIRS"
}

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
        echo "enum     simulated: A $(tail -1 "$WORK/enum_sim.A" 2>/dev/null), B $(tail -1 "$WORK/enum_sim.B" 2>/dev/null); fronts $(grep -vc '^#' "$WORK/enum_pareto.A") and $(grep -vc '^#' "$WORK/enum_pareto.B") rows, $(cmp -s <(grep -v '^#' "$WORK/enum_pareto.A" | cut -d, -f1-18) <(grep -v '^#' "$WORK/enum_pareto.B" | cut -d, -f1-18) && echo identical || echo different) in rank, score, levels, values and objectives (columns 1-18: later builds add columns)" ;;
    esac
done
