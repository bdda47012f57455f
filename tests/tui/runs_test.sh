#!/bin/bash
# Runs that outlive the TUI (issue 20), the real binary in a private tmux
# server, polling the screen and the run directories (never a fixed sleep
# before a compare): an optimization started on the Optimize screen goes on
# when the tmux server is killed (SIGHUP to the TUI) and writes the files of
# `shockopt optimize` on the same case ('#' lines aside); reopened, the Runs
# screen lists it finished and l loads its front into Pareto; stopped (x)
# and resumed (r) from the Runs screen it writes the files of a run never
# stopped; a run killed with kill -9 shows stale and r recovers it; `tui
# --run DIR` on a CLI run shows its front; the header says when runs are
# going and, following a run of tens of generations a second, sends at most
# HEADER_BPS bytes a second (tmux pipe-pane over HEADER_S seconds: 10 in the
# suite, 60 on demand); a hang-up with unsaved edits leaves a recovery file
# that the next open offers and y restores; at 80 columns the Runs header
# and the run's detail wrap, never cut.  Prints TAP.
# usage: runs_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
SRC=$2
HEADER_S=${HEADER_S:-10}
HEADER_BPS=${HEADER_BPS:-1024}
. "$(dirname "$0")/lib.sh"
tui_lib_init runs
: > "$WORK/stderr.log"
RUNS=$WORK/runs
quit() { keys q; sleep 0.2; keys y; sleep 0.3; }

# the case: quasi-static, 40 x 30 (seconds), two threads
$BIN case default | sed 's/^  population = 60;/  population = 40;/; s/^  generations = 60;/  generations = 30;/; s/^  threads = 0;/  threads = 2;/; s/^  no_psd = false;/  no_psd = true;/' > "$WORK/qs.cfg"
grep -q "^  no_psd = true;" "$WORK/qs.cfg" && grep -q "^  generations = 30;" "$WORK/qs.cfg" || bad "the test case" "$(sed -n '/^optimizer/,/^}/p' "$WORK/qs.cfg")"
(cd "$WORK" && $BIN optimize -c qs.cfg --out cli 2>/dev/null) || bad "the CLI's reference run"

same_files() { # same_files A B: pareto.csv, evaluations.csv, result.cfg below their '#' lines
    local f
    for f in pareto.csv evaluations.csv result.cfg; do
        [ -s "$1/$f" ] && cmp -s <(grep -v '^#' "$1/$f") <(grep -v '^#' "$2/$f") || { echo "$f"; return 1; }
    done
}
state_of() { $BIN runs show "$1" 2>/dev/null | sed -n 's/^state: //p'; }
is_state() { [ "$(state_of "$1")" = "$2" ]; }
generation_of() { sed -n 's/^generation = \([0-9-]*\);/\1/p' "$1/progress.cfg" 2>/dev/null; }
at_generation() { local g; g=$(generation_of "$1"); [ -n "$g" ] && [ "$g" -ge "$2" ]; }
newest() { ls -dt "$RUNS"/qs-* 2>/dev/null | head -1; }
top_levels() { grep -v '^#' "$1/pareto.csv" | sed -n 2p | cut -d, -f4-9 | tr ',' ' '; }
row_has() { screen | grep "^    1 " | grep -q "$(echo $1 | sed 's/ /  */g')"; }

# ---- SIGHUP: the run goes on and writes the CLI's files
start -c qs.cfg
check "a session on the quasi-static case" "Design variables (eq. 15)" 20
keys F5 s
check "s starts the run in the runs folder" "optimization started in $RUNS/qs-" 20
d1=$(newest)
if wait_until 60 at_generation "$d1" 2 && is_state "$d1" running; then ok "the run goes (generation $(generation_of "$d1"))"; else bad "the run did not start" "$(ls -l "$d1")"; fi
pid=$(sed -n 's/^pid //p' "$d1/run.lock")
g=$(generation_of "$d1")
$T kill-server
if [ "$g" -lt 30 ] && wait_until 120 is_state "$d1" finished; then
    ok "killed with the tmux server at generation $g, the run (pid $pid) finished"
else
    bad "the run after the hang-up: $(state_of "$d1")" "$(tail -5 "$d1/run.log")"
fi
if diff=$(same_files "$WORK/cli" "$d1"); then ok "its pareto.csv, evaluations.csv, result.cfg are optimize's ('#' lines aside)"; else bad "$diff differs from optimize's" "$(diff <(grep -v '^#' "$WORK/cli/$diff") <(grep -v '^#' "$d1/$diff") | head -5)"; fi

# ---- reopened: the Runs screen lists it finished, l loads its front
start -c qs.cfg
check "the TUI again" "Design variables (eq. 15)" 20
keys J
check "the Runs screen" "Runs in $RUNS: 1, 0 running"
if screen | grep -q "^ $(basename "$d1") *finished *qs.cfg"; then ok "it lists the run finished, case qs.cfg"; else bad "the Runs screen" "$(screen | sed -n 2,6p)"; fi
# at 80 columns the header (a long runs folder) and the run's detail wrap,
# never cut: the keys' list to its end, the detail's state line to "updated"
whole_screen() { screen | tr '\n' ' ' | tr -s ' '; }
if whole_screen | grep -qF "Runs in $RUNS: 1, 0 running (Enter attach, x stop, r resume, l load, d delete)"; then
    ok "the Runs header whole"
else
    bad "the Runs header" "$(screen | sed -n 2,4p)"
fi
if whole_screen | grep -qE "optimize finished, case [^ ]*qs.cfg, host [^ ]+, pid [0-9]+, started [0-9-]+ [0-9:]+, updated [0-9:]+ progress 30/30"; then
    ok "the run's detail whole: case, host, pid, started, updated"
else
    bad "the run's detail" "$(screen | tail -10)"
fi
keys l
check "l loads its front into Pareto" "ranked by Minkowski" 10
if row_has "$(top_levels "$WORK/cli")"; then ok "Pareto's first row is optimize's top design [$(top_levels "$WORK/cli")]"; else bad "Pareto's first row" "$(screen | grep '^    1 ')" "cli: $(top_levels "$WORK/cli")"; fi

# l (and Enter) on a directory that is no run, no progress.cfg there: refused,
# naming it and what is missing, nothing shown changes (found by review: it
# attached, Pareto's front and Optimize's run gave way to an "unknown" run)
mkdir "$RUNS/junk"
echo "not a run" > "$RUNS/junk/run.log"
keys J / C-u junk Enter
check "a directory without progress.cfg on the Runs screen" "/junk: row"
# its detail lines say what is there, not an optimization's fields (it
# said "optimize ..., pid 0")
if screen | grep -qF "no progress.cfg" && ! screen | grep -qE "pid 0\b"; then ok "its detail: no progress.cfg, no pid 0"; else bad "the detail of a directory without progress.cfg" "$(screen | tail -6)"; fi
keys l
said_no_run() { whole_screen | grep -qF "$RUNS/junk has no progress.cfg: not a run, or its files are gone (nothing loaded)"; }
if wait_until 10 said_no_run; then ok "l on it is refused, naming it and progress.cfg"; else bad "l on a directory without progress.cfg" "$(screen | tail -4)"; fi
if screen | head -1 | grep -q "^ shockopt Runs "; then ok "the refusal stays on the Runs screen"; else bad "the screen after the refusal" "$(screen | head -1)"; fi
keys Enter
check "Enter on it is refused too" "(nothing loaded)"
keys F6
check "Pareto" "ranked by Minkowski" 10
if row_has "$(top_levels "$WORK/cli")"; then ok "Pareto still shows the front loaded before"; else bad "Pareto's front after the refusal" "$(screen | sed -n 2,20p)"; fi
keys F5
check "Optimize still follows the run loaded before" "run directory $d1" 10
rm -rf "$RUNS/junk"
# a run still setting up (its lock held, no progress.cfg yet) is starting,
# not "not a run" (found by review)
mkdir "$RUNS/starting"
sleep 600 >/dev/null 2>&1 </dev/null & # not on the test's output: a bail-out would leave meson waiting for it
starter=$!
tui_lib_kill_later "$starter"
printf 'pid %s\nhost %s\nboot -\nstarted %s\nproc_start 0\ncommand optimize\n' "$starter" "$(hostname)" "$(date +%s)" > "$RUNS/starting/run.lock"
keys J / C-u starting Enter
check "a run still setting up on the Runs screen" "/starting: row"
if screen | grep -qF "optimize pid $starter on host" && ! screen | grep -qE "pid 0\b"; then ok "its detail: the lock's command and pid"; else bad "the detail of a run still setting up" "$(screen | tail -6)"; fi
keys l
said_starting() { whole_screen | grep -qF "$RUNS/starting is starting (its run holds the lock, no progress.cfg yet)"; }
if wait_until 10 said_starting; then ok "l on it says it is starting"; else bad "l on a run still setting up" "$(screen | tail -4)"; fi
kill "$starter" 2>/dev/null
wait "$starter" 2>/dev/null
rm -rf "$RUNS/starting"

# ---- stopped from the Runs screen, resumed from it: the files of a run never stopped
keys F5 s
check "a second run" "optimization started in $RUNS/qs-" 10
wait_until 20 sh -c "[ \$(ls -d $RUNS/qs-* | wc -l) -ge 2 ]"
d2=$(newest)
wait_until 60 at_generation "$d2" 2
keys J g
check "the Runs screen lists it running" "2, 1 running"
keys x
check "x stops it" "stopping (SIGINT" 10
if wait_until 60 is_state "$d2" stopped; then ok "stopped at generation $(generation_of "$d2")"; else bad "not stopped: $(state_of "$d2")"; fi
header_quiet() { ! screen | head -1 | grep -q "optimizing"; }
wait_until 10 header_quiet || bad "the header still says it runs" "$(screen | head -1)"
keys J g r
check "r resumes it" "resuming $d2" 10
if wait_until 120 is_state "$d2" finished; then ok "the resumed run finished"; else bad "resumed: $(state_of "$d2")" "$(tail -5 "$d2/run.log")"; fi
if diff=$(same_files "$WORK/cli" "$d2"); then ok "stopped and resumed: the files of the run never stopped"; else bad "$diff differs after stop and resume"; fi
keys F5
check "Optimize says how it ended" "generation limit after generation 30" 10

# ---- kill -9: stale on the Runs screen, r recovers it
d3=$( (cd "$WORK" && $BIN optimize -c qs.cfg --detach --out "$RUNS/qs-k9" 2>/dev/null) )
wait_until 60 at_generation "$d3" 2
kill -9 "$(sed -n 's/^pid //p' "$d3/run.lock")"
keys J
wait_until 10 sh -c "$BIN runs list | grep -q '^qs-k9 *stale'"
keys J
check "a run killed with kill -9 shows stale" "qs-k9" 10
if screen | grep -q "^ qs-k9 *stale"; then ok "its row says stale"; else bad "the stale row" "$(screen | grep qs-k9)"; fi
keys g
# the first row under the table's heading (the header above it may wrap)
first=$(( $(screen | grep -n "^ name  *state" | cut -d: -f1) + 1 ))
row=$(screen | grep -n "^ qs-k9" | cut -d: -f1)
for _ in $(seq $((first + 1)) "$row"); do keys j; done
check "the detail names the dead lock's process" "is gone; r resumes it from generation" 10
keys r
if wait_until 120 is_state "$d3" finished && same_files "$WORK/cli" "$d3" >/dev/null; then ok "r recovers the stale run: the files of the run never stopped"; else bad "after r: $(state_of "$d3")" "$(tail -3 "$d3/run.log")"; fi
quit

# ---- tui --run DIR on a CLI run shows its front
start --run "$WORK/cli"
check "tui --run DIR" "attached to $WORK/cli (its case loaded)" 20
keys F6
check "its front on Pareto" "ranked by Minkowski" 10
if row_has "$(top_levels "$WORK/cli")"; then ok "the CLI run's top design is the first row"; else bad "first row" "$(screen | grep '^    1 ')"; fi
# the case came from the run's directory: ^S asks where, it does not write
# over the run's own files (found by review: result.cfg overwritten)
cp "$WORK/cli/result.cfg" "$WORK/result.before"
keys F2 j + C-s
check "^S on a run's case asks where" "the case is a run's: save it as"
keys Escape
if cmp -s "$WORK/cli/result.cfg" "$WORK/result.before"; then ok "the run's result.cfg untouched"; else bad "^S wrote into the run's directory"; fi
quit

# ---- runs going: said in the header; attached, followed to the end
# (no stall stop: it must still go when attached; its generations are memo
# hits soon, milliseconds each, and its files are not written after each one)
long=$( (cd "$WORK" && $BIN optimize -c qs.cfg --gens 1000000 --set optimizer.stall_generations=1000000 --detach --out "$RUNS/long" 2>/dev/null) )
start -c qs.cfg
check "opened while a run goes: the header says so" "1 run going (J)" 20
keys J g
check "the long run on the Runs screen" "long " 10
# not followed, no key pressed: its row still moves (found by review: it
# stood still until the count of runs going changed)
long_row() { screen | grep "^ long "; }
row0=$(long_row)
row_moved() { [ -n "$row0" ] && [ "$(long_row)" != "$row0" ]; }
if wait_until 10 row_moved; then ok "an unfollowed run's row moves by itself ($(long_row | tr -s ' '))"; else bad "the Runs row stood still" "$row0"; fi
keys Enter
check "Enter attaches it" "optimizing gen" 10
$BIN runs stop "$long" 2>/dev/null
check "Optimize follows it to its end" "cancelled after generation" 30
quit

# ---- a start the run's process refuses (the rig loop unstable: K_dp = 0):
# the reason whole, kept in m, the front shown before left, no directory left
# behind (found by review: "optimization started", the reason cut at 256
# bytes, the front wiped, an "unknown" run on Runs)
$BIN case default | sed 's/^  dp_feedback_per_Pa = 1e-8; .*/  dp_feedback_per_Pa = 0.0;/' > "$WORK/unstable.cfg"
grep -q "^  dp_feedback_per_Pa = 0.0;" "$WORK/unstable.cfg" || bad "the unstable case" "$(grep dp_feedback "$WORK/unstable.cfg")"
start -c unstable.cfg
keys F5 s
check "a refused start says so" "optimization not started: shockopt optimize:" 60
keys m
check "the reason whole in m" "(rig.dp_feedback_per_Pa 0 /Pa" 10
keys Escape
if ls -d "$RUNS"/unstable-* >/dev/null 2>&1; then bad "a refused start left a directory" "$(ls "$RUNS")"; else ok "no directory left by the refused start"; fi
quit

# ---- the header's bytes: a run whose generations come tens of times a second
# (memo hits; here a stand-in: a live process's lock and progress.cfg
# replaced by this script) followed on the Design screen for HEADER_S s
fake=$RUNS/fast
mkdir -p "$fake"
sleep 600 >/dev/null 2>&1 </dev/null & # not on the test's output: a bail-out would leave meson waiting for it
holder=$!
tui_lib_kill_later "$holder"
printf 'pid %s\nhost %s\nboot -\nstarted %s\nproc_start 0\ncommand optimize\n' "$holder" "$(hostname)" "$(date +%s)" > "$fake/run.lock"
progress() { # progress GENERATION: progress.cfg replaced (rename) as a run does it
    printf 'kind = "optimize";\nstate = "running";\nstop = "running";\ncase = "";\nhost = "h";\npid = %s;\nstarted = 1L;\nupdated = 1L;\ngeneration = %s;\ngenerations = 1000000;\nevaluations = %sL;\nunique = 900L;\nobjectives = 2;\nfront = 0;\n' "$holder" "$1" "$((40 * $1))" > "$fake/progress.tmp"
    mv -f "$fake/progress.tmp" "$fake/progress.cfg"
}
progress 0
( g=0; while [ -d "$fake" ]; do g=$((g + 1)); progress $g; sleep 0.002; done ) &
writer=$!
start --run "$fake"
check "the stand-in run is followed" "optimizing gen" 20
g0=$(generation_of "$fake")
: > "$WORK/pane.bytes"
$T pipe-pane -o -t so "cat >> $WORK/pane.bytes"
sleep "$HEADER_S" # the measurement window
$T pipe-pane -t so
g1=$(generation_of "$fake")
kill "$writer" "$holder" 2>/dev/null
wait "$writer" "$holder" 2>/dev/null
bytes=$(wc -c < "$WORK/pane.bytes")
rate=$((bytes / HEADER_S))
gps=$(((g1 - g0) / HEADER_S))
if [ "$rate" -le "$HEADER_BPS" ] && [ "$gps" -ge 20 ] && grep -q "optimizing gen" "$WORK/pane.bytes"; then
    ok "$gps generations a second followed: the terminal got $bytes bytes in $HEADER_S s ($rate B/s <= $HEADER_BPS)"
else
    bad "terminal output while following: $bytes bytes in $HEADER_S s ($rate B/s), $gps generations a second"
fi
rm -rf "$fake"
quit

# ---- a hang-up with unsaved edits: a recovery file, offered on the next open
start -c qs.cfg
check "a session to edit" "Design variables (eq. 15)" 20
keys j j j +
check "an unsaved edit (x4: 5 rebound discs)" "design [3 7 3 5 1 8]"
check "the case modified" "(modified)"
$T kill-server
if wait_until 10 test -s "$WORK/qs.cfg.save" && grep -q 'name = "edited"; levels = \[3, 7, 3, 5, 1, 8\]' "$WORK/qs.cfg.save"; then
    ok "SIGHUP wrote the edits to qs.cfg.save"
else
    bad "no recovery file" "$(ls -l "$WORK")" "$(tail -3 "$WORK/stderr.log")"
fi
grep -q "the unsaved edits are in qs.cfg.save (offered on the next open" "$WORK/stderr.log" && ok "and said where" || bad "stderr" "$(tail -3 "$WORK/stderr.log")"
if cmp -s <($BIN case default | sed 's/^  population = 60;/  population = 40;/; s/^  generations = 60;/  generations = 30;/; s/^  threads = 0;/  threads = 2;/; s/^  no_psd = false;/  no_psd = true;/') "$WORK/qs.cfg"; then ok "the case file itself is untouched"; else bad "qs.cfg changed"; fi
start -c qs.cfg
check "the next open offers it" "qs.cfg.save holds edits not saved when the TUI was hung up" 20
keys y
check "y restores them" "restored the unsaved edits of qs.cfg.save"
check "the edited design" "design [3 7 3 5 1 8]"
check "unsaved" "(modified)"
[ ! -e "$WORK/qs.cfg.save" ] && ok "the recovery file is gone once restored" || bad "qs.cfg.save still there"
keys u
check "u undoes the restore" "| design [3 7 3 4 1 8]"
quit

# ---- Enter on a run of another design space: its case is loaded and the
# run shown on Optimize (found by review: the load's REACT_EVAL replaced
# REACT_RANK and the screen stayed on Runs)
sed 's/top_mount_force_factor = \[0.1,/top_mount_force_factor = [0.15,/' "$WORK/qs.cfg" > "$WORK/sp.cfg"
grep -q "top_mount_force_factor = \[0.15," "$WORK/sp.cfg" || bad "the other space's case" "$(grep top_mount_force "$WORK/sp.cfg")"
(cd "$WORK" && $BIN optimize -c sp.cfg --gens 2 --out "$RUNS/sp-run" >/dev/null 2>&1) || bad "the other space's run"
start -c qs.cfg
check "a session on qs.cfg" "Design variables (eq. 15)" 20
keys J / C-u sp-run Enter
check "the other space's run on the Runs screen" "/sp-run: row"
keys Enter
check "Enter attaches it, loading its case" "(its case loaded)" 10
if screen | head -1 | grep -q "^ shockopt Optimize "; then ok "and shows it on Optimize"; else bad "the screen after attaching another space's run" "$(screen | head -1)"; fi
quit

# ---- a refined front ranked from a named design: its P0 at the front's
# 32 s record, as pareto.csv ranks it (found by review: the TUI took it at
# the 2 s record and #19 on the front was 0.001 from itself)
$BIN case default | sed -e 's/compression_thickness_mm = \[.*\];/compression_thickness_mm = [0.15, 0.20];/' \
    -e 's/compression_discs = \[.*\];/compression_discs = [4, 7];/' \
    -e 's/rebound_thickness_mm = \[.*\];/rebound_thickness_mm = [0.15, 0.20, 0.25];/' \
    -e 's/rebound_discs = \[.*\];/rebound_discs = [4, 8, 9, 10];/' \
    -e 's/top_mount_force_factor = \[.*\];/top_mount_force_factor = [0.1];/' \
    -e 's/top_mount_displacement_factor = \[.*\];/top_mount_displacement_factor = [0.8, 1.0];/' \
    -e 's/levels = \[3, 7, 3, 4, 1, 8\]/levels = [2, 2, 2, 1, 1, 1]/' \
    -e 's/levels = \[3, 7, 3, 5, 2, 8\]/levels = [2, 2, 2, 2, 1, 1]/' \
    -e 's/levels = \[2, 7, 4, 8, 1, 8\]/levels = [1, 2, 3, 2, 1, 1]/' \
    -e 's/^  reference = "utopia";/  reference = "19";/' -e 's/^  normalize = true;/  normalize = false;/' \
    -e 's/^  mount_travel_mm = 0.0;/  mount_travel_mm = 1.25;/' > "$WORK/ref.cfg"
(cd "$WORK" && $BIN enumerate -c ref.cfg --out lr >/dev/null 2>&1) || bad "the small refined enumeration"
if grep -v '^#' "$WORK/lr/pareto.csv" | grep -q '^1,1,0,2,2,2,1,1,1,'; then ok "pareto.csv: #19 first, 0 from itself"; else bad "pareto.csv's first row" "$(grep -v '^#' "$WORK/lr/pareto.csv" | sed -n 2p)"; fi
start -c ref.cfg --run lr
check "the refined run followed" "Design variables (eq. 15)" 20
keys F5 # an enumeration has no hypervolume: none, not 0 (run_progress_has_hv)
check "Optimize: the enumeration's hypervolume is none" "hypervolume -, elapsed" 10
keys F6
check "Pareto ranks from design 19" "ranked by Minkowski c=2 from design 19, not normalized" 10
if screen | grep -qE "^ +1 +1\.000 +0\.000 +2 +2 +2 +1 +1 +1 "; then ok "and #19 is 0 from itself there too"; else bad "Pareto's first row" "$(screen | grep -E '^ +1 ')"; fi
# r: from the Design screen's design (#19's levels there): its eps_PSD at
# the front's 32 s record too (found by review: the screen's own 2 s value,
# or 0 before the screen's rig run had finished)
if screen | head -1 | grep -q "design \[2 2 2 1 1 1\]"; then ok "the Design screen has #19's levels"; else bad "the Design screen's design" "$(screen | head -1)"; fi
keys r
check "r ranks from the Design screen's design" "from the Design screen's design" 10
if wait_until 10 sh -c "$T capture-pane -p -t so | grep -qE '^ +1 +1\.000 +0\.000 +2 +2 +2 +1 +1 +1 '"; then ok "and #19 is 0 from it"; else bad "Pareto's first row ranked from the Design screen's design" "$(screen | grep -E '^ +1 ')"; fi
# another design on the Design screen: Pareto ranks from it (the point is
# made again for it: the cache's key has the levels), #19 no longer 0
keys F2 j j j +
check "the Design screen's design changed" "design [2 2 2 2 1 1]" 10
keys F6
ranked_from_other() { ! screen | grep -qE '^ +[0-9]+ +[0-9.]+ +0\.000 +2 +2 +2 +1 +1 +1 ' && screen | grep -qE '^ +[0-9]+ +[0-9.]+ +[0-9.]+ +2 +2 +2 +1 +1 +1 '; }
if wait_until 10 ranked_from_other; then ok "ranked from the changed design: #19 is not 0 from it"; else bad "Pareto after the Design screen's design changed" "$(screen | grep -E '^ +[0-9]+ ' | head -5)"; fi
quit

if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log" "$RUNS"/*/run.log 2>/dev/null; then
    bad "sanitizer report" "$(grep -E -A30 'Sanitizer|runtime error' "$WORK/stderr.log" "$RUNS"/*/run.log 2>/dev/null | head -60)"
else
    ok "no sanitizer or leak report from the sessions or the runs"
fi
echo "1..$n"
[ $fails -eq 0 ]
