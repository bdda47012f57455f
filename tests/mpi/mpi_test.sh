#!/bin/bash
# optimize and enumerate across MPI ranks (issue 11): the same files as a
# threaded run, byte for byte, for any number of ranks and threads; failed
# evaluations on a serving rank; Ctrl-C on mpirun and a resume with fewer
# ranks; a rank killed mid-run, a rank stopped (dropped, the job ends).
# Prints TAP.
# usage: mpi_test.sh SHOCKOPT_BINARY SOURCE_DIR MPI_BUILT(1|0) [BATCH_PROBE]
# env: SHOCKOPT_TEST_MPIRUN (an mpirun other than PATH's),
#      SHOCKOPT_TEST_MPI_RECOVERY=1 (on demand: also a rank killed under
#      --enable-recovery, and on Open MPI 5 under --with-ft ulfm)
set -u
BIN=$(realpath "$1")
SRC=$2
BUILT=${3:-1}
PROBE=${4:-}
n=0
fails=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
bad() {
    n=$((n + 1)); fails=$((fails + 1)); echo "not ok $n - $1"; shift
    for l in "$@"; do echo "# $l"; done
}
finish() { echo "1..$n"; [ "$fails" -eq 0 ]; exit $?; }

# SHOCKOPT_TEST_MPIRUN: another Open MPI's mpirun (with a shockopt built
# against it), e.g. /work/ompi5/bin/mpirun; default the one on PATH
MPIRUN_BIN=${SHOCKOPT_TEST_MPIRUN:-mpirun}
if ! command -v "$MPIRUN_BIN" >/dev/null 2>&1; then
    echo "ok 1 # SKIP mpirun not found (apt-get install openmpi-bin libopenmpi-dev)"
    echo "1..1"
    exit 0
fi
WORK=$(mktemp -d /tmp/shockopt_mpi_XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
# CI runs as root, which Open MPI refuses without these
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# ASan builds: what Open MPI's own threads leave allocated (libevent, libmpi,
# libopen-pal, ...) is suppressed by library name; the project's code stays
# checked.  For the names to be on the stacks the ranks unwind without frame
# pointers (Open MPI has none), 8 frames deep (deeper costs CPU); MPI_Init and
# MPI_Finalize themselves run with leak tracking off (opt/mpi_pool.c).
export LSAN_OPTIONS="suppressions=$SRC/tests/mpi/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
A="ASAN_OPTIONS=fast_unwind_on_malloc=0:malloc_context_size=8${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
MPIRUN="env $A $MPIRUN_BIN --oversubscribe --bind-to none"
# the major version: 4 (Debian 12's 4.1.4) or 5 (PRRTE's mpirun)
OMPI_MAJOR=$("$MPIRUN_BIN" --version 2>/dev/null | sed -n 's/.*(Open MPI) \([0-9]*\)\..*/\1/p' | head -1)
OMPI_MAJOR=${OMPI_MAJOR:-4}

if [ "$BUILT" != 1 ]; then
    # a build without MPI refuses a multi-rank launch instead of running the job N times
    $MPIRUN -n 2 "$BIN" optimize --no-psd --pop 8 --gens 1 --threads 1 --out nompi >out 2>err
    rc=$?
    if [ $rc -ne 0 ] && grep -q "built without MPI" err && [ ! -f nompi/pareto.csv ]; then
        ok "a build without MPI refuses mpirun -n 2 with a message"
    else
        bad "a build without MPI refuses mpirun -n 2 with a message" "exit $rc" "$(cat err)"
    fi
    finish
fi

same() { # same NAME DIR_A DIR_B [EXIT]: the three result files byte for byte (and exit 0)
    local name=$1 a=$2 b=$3 f diff=""
    for f in pareto.csv evaluations.csv result.cfg; do
        if [ ! -s "$a/$f" ] || ! cmp -s "$a/$f" "$b/$f"; then diff="$diff $f"; fi
    done
    if [ "${4:-0}" -ne 0 ]; then diff="$diff (exit $4)"; fi
    if [ -z "$diff" ]; then ok "$name"; else bad "$name" "differ or missing:$diff"; fi
}

# A reduced case: a 1 s screening record, the front re-run at 2 s (refine),
# no weighted-sum seeding (so the generations evaluate through the ranks)
SET="--set excitation.record_s=1.0 --set excitation.long_record_s=2.0 --set optimizer.seed_weighted_sum=false"
OPT="$SET --pop 12 --gens 3 --seed 3"

"$BIN" optimize $OPT --threads 2 --out opt_t >/dev/null 2>&1
$MPIRUN -n 3 "$BIN" optimize $OPT --threads 1 --out opt_m3 >opt_m3.out 2>opt_m3.err
same "optimize: 3 ranks x 1 thread = 2 threads (pareto.csv, evaluations.csv, result.cfg)" opt_t \
    opt_m3 $?
# optimize --race: the screen through the ranks, its records back with the
# designs (the race pairs them on rank 0), a rung between (records 1, 4, 8 s)
# and the last rung through the ranks: the by-rank count of refine's runs is
# the 4 s and the 8 s runs (a rung between left on rank 0 would not count)
RACE="--race --set excitation.long_record_s=8.0"
"$BIN" optimize $OPT $RACE --threads 2 --out orace_t >/dev/null 2>&1
$MPIRUN -n 3 "$BIN" optimize $OPT $RACE --threads 1 --out orace_m3 >/dev/null 2>&1
same "optimize --race: 3 ranks = threaded" orace_t orace_m3 $?
rungs=$(sed -n 's/^rig runs [0-9]* at 1 s, \([0-9]*\) at 4 s, \([0-9]*\) at 8 s.*/\1 \2/p' \
    orace_m3/run.log 2>/dev/null | awk '{ print $1 + $2 }')
by_rank=$(sed -n "s/^MPI: refine's rig runs by rank://p" orace_m3/run.log 2>/dev/null |
    awk '{ for (i = 1; i <= NF; i++) s += $i; print s + 0 }')
if grep -q "^refine raced [1-9]" orace_m3/run.log 2>/dev/null && [ -n "$rungs" ] &&
    [ "$rungs" -gt 0 ] && [ "$rungs" = "$by_rank" ]; then
    ok "optimize --race across ranks: the refinement raced, its 4 s and 8 s runs through the ranks ($rungs)"
else
    bad "optimize --race across ranks: the refinement raced, its 4 s and 8 s runs through the ranks" \
        "4 s + 8 s runs: ${rungs:-none}, by rank: ${by_rank:-none}" "$(grep -E 'refine|MPI' orace_m3/run.log)"
fi
$MPIRUN -n 2 "$BIN" optimize $OPT --threads 2 --out opt_m2 >/dev/null 2>&1
same "optimize: 2 ranks x 2 threads = 2 threads" opt_t opt_m2 $?

# weighted-sum seeding (the case's default) goes across the ranks too (issue
# 22 item 4): the same files, and every evaluation is some rank's, the
# seeding's 4 short runs included (they stayed on rank 0 before)
SEEDED="--set excitation.record_s=1.0 --set excitation.long_record_s=2.0 --pop 12 --gens 2 --seed 3"
"$BIN" optimize $SEEDED --threads 2 --out seed_t >/dev/null 2>&1
$MPIRUN -n 2 "$BIN" optimize $SEEDED --threads 1 --out seed_m2 >/dev/null 2>&1
same "optimize with weighted-sum seeding: 2 ranks = threaded" seed_t seed_m2 $?
across=$(sed -n 's/^MPI: .* taking part at the end, \([0-9]*\) designs evaluated across them$/\1/p' \
    seed_m2/run.log)
unique=$(sed -n 's/^stopped: .*, \([0-9]*\) unique evaluations, .*/\1/p' seed_m2/run.log)
long=$(sed -n "s/^MPI: refine's rig runs by rank: //p" seed_m2/run.log |
    awk '{ for (i = 1; i <= NF; i++) s += $i } END { print s + 0 }')
if grep -q "^weighted-sum seeding: [0-9]* designs from [1-9]" seed_m2/run.log &&
    [ -n "$across" ] && [ "$across" = "$((unique + long))" ]; then
    ok "the seeding's evaluations across the ranks ($across = $unique unique + $long refine)"
else
    bad "the seeding's evaluations across the ranks" \
        "across the ranks '${across}', unique '${unique}', refine's '${long}'" \
        "$(grep -i "seeding\|MPI\|stopped" seed_m2/run.log)"
fi

# progress (a pipe: one line per generation) and run.log: ranks, rate, busy per rank
# (the designs the quasi-static screen decides stay on rank 0: issue 22's
# cost-aware hand-out; those that need the rig go out, so ranks 1 and 2
# together have some, and every evaluation is some rank's: the unique ones
# and refine's long-record runs)
lines=$(grep -c "^gen [0-9]*, .* ev/s, .*3 ranks (3 up), busy [0-9]* [0-9]* [0-9]* %" opt_m3.err)
per_rank=$(sed -n 's/^MPI rank \([0-9]\): \([0-9]*\) designs, busy [0-9.]* % of the run$/\1 \2/p' opt_m3/run.log)
served=$(echo "$per_rank" | awk '$1 > 0 { s += $2 } END { print s + 0 }')
all=$(echo "$per_rank" | awk '{ s += $2 } END { print s + 0 }')
unique=$(sed -n 's/.*, \([0-9]*\) evaluations (\([0-9]*\) unique).*/\2/p' opt_m3.err | tail -1)
long=$(sed -n "s/^MPI: refine's rig runs by rank: //p" opt_m3/run.log |
    awk '{ for (i = 1; i <= NF; i++) s += $i } END { print s + 0 }')
unique=$((unique + long))
if [ "$lines" -eq 4 ] && [ "$(echo "$per_rank" | wc -l)" -eq 3 ] && [ "$served" -ge 1 ] &&
    [ "$all" = "$unique" ] && grep -q "^MPI: 3 ranks" opt_m3/run.log; then
    ok "progress and run.log give ranks, evaluations/s and busy per rank"
else
    bad "progress and run.log give ranks, evaluations/s and busy per rank" "$lines lines" \
        "ranks 1-2: $served designs, all ranks: $all, unique evaluations and refine's: $unique" \
        "$(cat opt_m3.err)" "$(grep MPI opt_m3/run.log)"
fi

# a rank that read another case (a node's own copy of the file, a path from
# another directory: here another --set list, mpirun's MPMD form) would mix
# another problem's evaluations into the front: the run stops at once, naming
# the rank, before anything is evaluated
$MPIRUN -n 2 "$BIN" optimize $OPT --threads 1 --out diff_m : \
    -n 1 "$BIN" optimize $OPT --threads 1 --out diff_m --set damper.gas_pressure_bar=25 \
    >diff_m.out 2>diff_m.err
rc=$?
if [ $rc -eq 2 ] && grep -q "MPI rank 2 reads another case or runs another shockopt" diff_m.err &&
    [ ! -e diff_m/evaluations.csv ] && [ ! -e diff_m/checkpoint.cfg ]; then
    ok "a rank that read another case: exit 2 naming it, nothing evaluated"
else
    bad "a rank that read another case: exit 2 naming it, nothing evaluated" "exit $rc" \
        "$(cat diff_m.err)" "$(ls diff_m 2>&1)"
fi

# ... or the same case naming a target file relative to another working
# directory, whose copy there differs (the case's digest is the same: the
# target's levels tell); with the same copy, the run goes on
mkdir -p wd1 wd2
printf 'frequency_Hz,level_dB\n0,-20\n1000,-20\n' >wd1/target.csv
printf 'frequency_Hz,level_dB\n0,-20\n1000,-19\n' >wd2/target.csv
TGT="--set objectives.psd_target=file --set objectives.psd_target_file=target.csv"
$MPIRUN -n 2 -wdir "$WORK/wd1" "$BIN" optimize $OPT $TGT --threads 1 --out "$WORK/diff_t" : \
    -n 1 -wdir "$WORK/wd2" "$BIN" optimize $OPT $TGT --threads 1 --out "$WORK/diff_t" \
    >diff_t.out 2>diff_t.err
rc=$?
$MPIRUN -n 2 -wdir "$WORK/wd1" "$BIN" optimize $OPT $TGT --threads 1 --out "$WORK/same_t" : \
    -n 1 -wdir "$WORK/wd1" "$BIN" optimize $OPT $TGT --threads 1 --out "$WORK/same_t" \
    >same_t.out 2>same_t.err
rc2=$?
if [ $rc -eq 2 ] && grep -q "MPI rank 2 reads another case" diff_t.err &&
    grep -q "MPI rank 2 reads another case" diff_t/run.log && [ ! -e diff_t/evaluations.csv ] &&
    [ $rc2 -eq 0 ] && [ -s same_t/pareto.csv ]; then
    ok "a rank whose target file differs (same case): exit 2, run.log says why; the same file runs"
else
    bad "a rank whose target file differs (same case): exit 2, run.log says why; the same file runs" \
        "exit $rc, $rc2" "$(cat diff_t.err same_t.err)" "$(ls diff_t same_t 2>&1)"
fi

# the hand-out of a screened batch on its own (tests/mpi/batch_probe.c): the
# screen feeds the other ranks as it goes, every result at its own index, a
# serving rank's out-of-memory design run on rank 0
probe() { # probe RANKS OKS NAME [ARG]: batch_probe on RANKS ranks passes its OKS checks
    $MPIRUN -n "$1" "$PROBE" ${4:-} >probe.out 2>probe.err
    local rc=$?
    if [ $rc -eq 0 ] && [ "$(grep -c "^ok " probe.out)" -eq "$2" ]; then
        ok "$3"
    else
        bad "$3" "exit $rc" "$(cat probe.out probe.err)"
    fi
}
if [ -n "$PROBE" ]; then
    for r in 2 3; do
        probe $r 5 "a screened batch on $r ranks: results and side results in place, ranks busy while rank 0 screens, out of memory there run here"
        # a serving rank signalled alone mid-chunk: what it evaluated stays
        # its own, only the rest is handed out again
        probe $r 3 "a rank signalled alone on $r ranks: its evaluated designs kept, the rest run elsewhere, once" signalled
    done
fi

# refine's long-record runs go across the ranks too (issue 22 item 4; their
# records come back with them: the files above are the threaded run's), the
# serving ranks first: the one re-evaluated design is theirs
share=$(sed -n "s/^MPI: refine's rig runs by rank: //p" opt_m3/run.log)
if [ "$(echo "$share" | awk '{ s = 0; for (i = 2; i <= NF; i++) s += $i; print (NF == 3 && s >= 1) }')" = 1 ]; then
    ok "refine's long-record runs across the ranks (by rank: $share)"
else
    bad "refine's long-record runs across the ranks" "by rank: '${share}'" "$(grep -i "refine\|MPI" opt_m3/run.log)"
fi

# enumerate: a 100-design space (the rebound stack and one top-mount factor vary)
"$BIN" case default | sed -e 's/compression_thickness_mm = \[.*\];/compression_thickness_mm = [0.20];/' \
    -e 's/compression_discs = \[.*\];/compression_discs = [7];/' \
    -e 's/top_mount_force_factor = \[.*\];/top_mount_force_factor = [0.1];/' \
    -e 's/top_mount_displacement_factor = \[.*\];/top_mount_displacement_factor = [0.1, 0.8];/' \
    -e 's/levels = \[[0-9, ]*\];/levels = [1, 1, 3, 4, 1, 2];/' \
    -e 's/record_s = 2.0;/record_s = 1.0;/' -e 's/long_record_s = 32.0;/long_record_s = 2.0;/' \
    >small.cfg
"$BIN" enumerate -c small.cfg --threads 2 --out en_t >/dev/null 2>&1
$MPIRUN -n 3 "$BIN" enumerate -c small.cfg --threads 1 --out en_m3 >/dev/null 2>en_m3.err
same "enumerate: 3 ranks = threaded" en_t en_m3 $?
if grep -q "^enumerate 100 %, .* ev/s, ETA .*100 of 100 designs.*3 ranks" en_m3.err; then
    ok "enumerate progress: percent, rate, ETA, ranks"
else
    bad "enumerate progress: percent, rate, ETA, ranks" "$(cat en_m3.err)"
fi

# enumerate --race: rung 0 through the ranks, the pairs' records simulated again
# on rank 0 (the same bits), the longer rungs on rank 0's threads
"$BIN" enumerate -c small.cfg --race --threads 2 --out race_t >/dev/null 2>&1
$MPIRUN -n 3 "$BIN" enumerate -c small.cfg --race --threads 1 --out race_m3 >/dev/null 2>&1
same "enumerate --race: 3 ranks = threaded" race_t race_m3 $?

# a solver failure injected through the case (CVODE's step limit): some designs
# fail wherever they are evaluated; the run completes with them marked failed
sed 's/max_steps = 200000;/max_steps = 3000;/' small.cfg >fail.cfg
"$BIN" enumerate -c fail.cfg --threads 2 --out fail_t >/dev/null 2>&1
$MPIRUN -n 3 "$BIN" enumerate -c fail.cfg --threads 1 --out fail_m3 >/dev/null 2>fail_m3.err
rc=$?
nfail=$(grep -c ",failed$" fail_m3/evaluations.csv 2>/dev/null)
served=$(grep -c "^MPI rank [12]: [1-9][0-9]* designs" fail_m3/run.log 2>/dev/null)
if [ $rc -eq 0 ] && [ "${nfail:-0}" -gt 0 ] && [ "$served" -eq 2 ] &&
    grep -q "100 designs evaluated" fail_m3.err; then
    ok "failed evaluations across ranks: the run completes, $nfail designs marked failed"
else
    bad "failed evaluations across ranks: the run completes, designs marked failed" "exit $rc" \
        "failed rows ${nfail:-none}, serving ranks with designs $served" "$(tail -3 fail_m3.err)"
fi
same "failed evaluations: the same files as threaded" fail_t fail_m3

# rank $2 of the job mpirun (process $1) started: its pid, or empty
rank_of() {
    local d c v=""
    for d in $(pgrep -P "$1"); do # among mpirun's children (or its daemon's)
        for c in $d $(pgrep -P "$d"); do
            tr '\0' '\n' <"/proc/$c/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && v=$c
        done
    done
    echo "$v"
}

# Ctrl-C on mpirun once a checkpoint exists (3 ranks), then --resume with 2.
# The small space is soon all in the memo: then a generation is
# under a millisecond's work (its files are not written after each one once they
# cost, study/run.c), and 3 000 of them, with no stall stop, last long enough
# to be interrupted in a release build (2.2 s on 3 ranks) without costing an
# ASan build much CPU.
LONG="-c small.cfg --set optimizer.seed_weighted_sum=false --set optimizer.stall_generations=100000 --pop 12 --gens 3000 --seed 5"
"$BIN" optimize $LONG --threads 2 --out res_t >/dev/null 2>&1
$MPIRUN -n 3 "$BIN" optimize $LONG --threads 1 --out res_m >res_1.out 2>res_1.err &
mp=$!
for _ in $(seq 300); do [ -f res_m/checkpoint.cfg ] && break; sleep 0.05; done
if [ "$OMPI_MAJOR" -ge 5 ]; then
    # Open MPI 5's mpirun kills the ranks 0.25 s after passing SIGTERM on
    # (PRRTE 3.0, fixed): too soon for rank 0 to write; SIGTERM to rank 0
    # itself stops the job cleanly (README: MPI)
    what="SIGTERM to rank 0 of mpirun -n 3"
    kill -TERM "$(rank_of $mp 0)"
else
    what="Ctrl-C on mpirun -n 3"
    kill -INT $mp
fi
wait $mp
if grep -q "cancelled after generation" res_1.err && [ -f res_m/checkpoint.cfg ] &&
    [ -f res_m/pareto.csv ]; then
    ok "$what: cancelled with a checkpoint and the results so far"
else
    bad "$what: cancelled with a checkpoint and the results so far" \
        "$(tail -4 res_1.err)" "$(ls res_m)"
fi
# no option repeated: every rank reads the run's options from its checkpoint
$MPIRUN -n 2 "$BIN" optimize --threads 1 --resume res_m >/dev/null 2>res_2.err
same "--resume with 2 ranks (options from the checkpoint) of a run cancelled with 3 = an uninterrupted threaded run" res_t \
    res_m $?

# A 3-rank run of $OPT --gens 30 into DIR whose rank 2 gets SIGNAL once the
# first checkpoint exists; TIMEOUT: SHOCKOPT_MPI_TIMEOUT_S ("": the default);
# EXTRA: more mpirun options.  Sets victim, rc, hung (yes/no: the job did
# not end within GUARD s after the signal, default 60).
# usage: fault_run DIR SIGNAL TIMEOUT [EXTRA...]
fault_run() {
    local dir=$1 sig=$2 mp guard
    export SHOCKOPT_MPI_TIMEOUT_S=$3
    shift 3
    $MPIRUN "$@" -n 3 "$BIN" optimize $OPT --gens 30 --threads 1 \
        --out "$dir" >/dev/null 2>"$dir.err" &
    mp=$!
    for _ in $(seq 300); do [ -f "$dir/checkpoint.cfg" ] && break; sleep 0.05; done
    victim=$(rank_of $mp 2)
    [ -n "$victim" ] && kill -"$sig" "$victim"
    # (the guard's sleep ends with it and holds no pipe: meson waited for a
    # leftover sleep past the script's end)
    (
        trap 'kill $s 2>/dev/null; exit 0' TERM
        sleep "${GUARD:-60}" &
        s=$!
        wait $s
        touch "$dir.hung"
        kill -9 "$victim" $mp 2>/dev/null
    ) >/dev/null 2>&1 &
    guard=$!
    wait $mp
    rc=$?
    kill $guard 2>/dev/null
    unset SHOCKOPT_MPI_TIMEOUT_S
    hung=no
    [ -e "$dir.hung" ] && hung=yes
}

# a rank killed mid-run (plain mpirun: Open MPI then ends the whole job):
# the run must end by itself, not hang, keeping the last generation's
# checkpoint, and --resume (here on threads) completes it with the same files.
# (Under the launcher's recovery option rank 0 drops the rank and re-queues
# its chunk instead: the on-demand check below.)
fault_run dead_m 9 ""
if [ -n "$victim" ] && [ $hung = no ] && [ -f dead_m/checkpoint.cfg ]; then
    ok "a rank killed mid-run: the job ends (no hang) with a checkpoint"
else
    bad "a rank killed mid-run: the job ends (no hang) with a checkpoint" \
        "victim '${victim}', hung: $hung" "$(tail -5 dead_m.err)"
fi
"$BIN" optimize $OPT --gens 30 --threads 2 --out dead_t >/dev/null 2>&1
"$BIN" optimize $OPT --gens 30 --threads 2 --resume dead_m >/dev/null 2>&1
same "... and --resume on threads gives the uninterrupted run's files" dead_t dead_m $?

# a stopped rank (kill -STOP: no failure Open MPI can see) is dropped after
# SHOCKOPT_MPI_TIMEOUT_S=2 and its chunk handed out again; once the results
# are written rank 0 ends the job with MPI_Abort (mpirun exits with rank 0's
# status, 0), where MPI_Finalize waited until the stopped rank continued
# dropped_check NAME DIR END: said, ended with exit 0, the same files; END
# "abort": rank 0 said the job ends with MPI_Abort; "finalize": it did not
# (ULFM: every dropped rank dead, so MPI_Finalize does not wait)
dropped_check() {
    local name=$1 dir=$2 said=yes
    grep -q "1 MPI rank dropped during the run .*MPI_Abort ends the job (exit status 0)" \
        "$dir.err" || said=no
    if [ -n "$victim" ] && [ $hung = no ] && [ $rc -eq 0 ] &&
        grep -q "^MPI rank 2 stopped answering" "$dir.err" &&
        { { [ "$3" = abort ] && [ $said = yes ]; } || { [ "$3" = finalize ] && [ $said = no ]; }; }; then
        ok "$name: dropped, said, the job ends (exit 0, $3)"
    else
        bad "$name: dropped, said, the job ends (exit 0, $3)" \
            "victim '${victim}', hung: $hung, exit $rc, MPI_Abort said: $said" \
            "$(tail -5 "$dir.err")"
    fi
    same "$name: the same files as threaded" dead_t "$dir"
}
# (the whole run after the signal: up to 240 s for an ASan build)
GUARD=240 fault_run stop_m STOP 2
dropped_check "a stopped rank" stop_m abort
kill -9 "$victim" 2>/dev/null

# On demand (SHOCKOPT_TEST_MPI_RECOVERY=1): a rank killed under the
# launcher's recovery option, which keeps the job going (README: MPI):
# --enable-recovery (Open MPI 4 and 5: dropped once its chunk is late, then
# MPI_Abort), and on Open MPI 5 also --with-ft ulfm (ULFM: dropped at once,
# with the default timeout; the job ends in MPI_Finalize)
if [ "${SHOCKOPT_TEST_MPI_RECOVERY:-0}" = 1 ]; then
    GUARD=240 fault_run rec_m 9 2 --enable-recovery
    dropped_check "a rank killed under mpirun --enable-recovery" rec_m abort
    if [ "$OMPI_MAJOR" -ge 5 ]; then
        GUARD=240 fault_run ulfm_m 9 "" --with-ft ulfm
        dropped_check "a rank killed under mpirun --with-ft ulfm" ulfm_m finalize
    fi
fi
finish
