#!/bin/bash
# A thread that cannot start in a run the TUI starts (issue 24 item 2), the
# real binary in a private tmux server under tests/fault's shim (the N-th
# pthread_create fails with EAGAIN, counted in each process from its start):
#   - N=1, the TUI's eps_PSD worker: the TUI says why and exits 1;
#   - N=2, the TUI's follower thread (the first is its eps_PSD worker): s
#     says "cannot start the follower thread" with the reason, the run is not
#     started and nothing says it is going;
#   - N=3, the 3rd thread start of the run's own process (its thread pool;
#     the TUI starts 2): the Optimize screen says failed with the reason,
#     progress.cfg says failed with it (never finished or running), runs
#     show names it, and no front is saved (no shockopt-tui-* directory: the
#     issue's header-only pareto.csv).
# Prints TAP.  usage: fault_start_test.sh SHOCKOPT_BINARY SOURCE_DIR SHIM
set -u
BIN=$1
SRC=$2
SHIM=$3
. "$(dirname "$0")/lib.sh"
tui_lib_init faultstart
: > "$WORK/stderr.log"
RUNS=$WORK/runs
REASON="Resource temporarily unavailable"

# quasi-static, 8 x 2, two threads: a pool to start
$BIN case default | sed 's/^  population = 60;/  population = 8;/; s/^  generations = 60;/  generations = 2;/; s/^  threads = 0;/  threads = 2;/; s/^  no_psd = false;/  no_psd = true;/' > "$WORK/qs.cfg"
grep -q "^  threads = 2;" "$WORK/qs.cfg" && grep -q "^  no_psd = true;" "$WORK/qs.cfg" || bad "the test case" "$(sed -n '/^optimizer/,/^}/p' "$WORK/qs.cfg")"
state_of() { $BIN runs show "$1" 2>/dev/null | sed -n 's/^state: //p'; }
newest() { ls -dt "$RUNS"/qs-* 2>/dev/null | head -1; }
ended() { local s; s=$(state_of "$1"); [ -n "$s" ] && [ "$s" != running ] && [ "$s" != created ]; }
# start_with N ARGS...: the TUI with the N-th pthread_create failing
start_with() {
    local n=$1 keep=$BIN
    shift
    BIN="env LD_PRELOAD=$SHIM SHOCKOPT_FAULT_PTHREAD_CREATE=$n $keep"
    start "$@"
    BIN=$keep
}

# ---- the TUI's own first thread (its eps_PSD worker): it does not open,
# it says why and exits 1
start_with 1 -c qs.cfg
if wait_until 20 grep -q EXITED "$WORK/exit.log" && grep -q "EXITED 1" "$WORK/exit.log" &&
    grep -q "the eps_PSD worker thread cannot start: $REASON" "$WORK/stderr.log"; then
    ok "N=1: the worker thread cannot start: exit 1 with the reason"
else
    bad "N=1: the worker thread cannot start" "$(cat "$WORK/exit.log" 2>/dev/null)" "$(cat "$WORK/stderr.log")"
fi

# ---- the follower thread
start_with 2 -c qs.cfg
check "a session under the shim" "Design variables (eq. 15)" 20
keys F5 s
check "s: the follower cannot start, with the reason" "cannot start the follower thread: $REASON" 20
if screen | grep -q "optimization started\|Run: running\|Run: starting"; then
    bad "nothing says the run is going" "$(screen | sed 's/^/| /')"
else
    ok "nothing says the run is going"
fi
d=$(newest)
if [ -z "$d" ] || [ ! -e "$d/progress.cfg" ]; then ok "no run was started (no progress.cfg)"; else bad "a run was started" "$(ls "$d")"; fi

# ---- the run's thread pool
start_with 3 -c qs.cfg
check "the TUI again" "Design variables (eq. 15)" 20
keys F5 s
# the run's directory on the Optimize screen (the message "optimization
# started in ..." is replaced by the failure's as soon as the run fails:
# polled, it was missed when the pool failed within one poll)
check "s starts the run" "run directory $RUNS/qs-" 20
d=$(newest)
check "the Optimize screen says it failed" "Run: failed: shockopt optimize:" 60
if wait_until 30 ended "$d" && [ "$(state_of "$d")" = failed ]; then ok "runs show: failed"; else bad "runs show: $(state_of "$d")" "$(cat "$d/progress.cfg" 2>/dev/null)"; fi
if grep -q "^state = \"failed\";" "$d/progress.cfg" && grep -q "^note = \"failed: .*could not start: $REASON\";" "$d/progress.cfg"; then
    ok "progress.cfg: state failed, the note names the thread and the reason"
else
    bad "progress.cfg" "$(grep -E '^(state|note)' "$d/progress.cfg")"
fi
if $BIN runs show "$d" 2>/dev/null | grep -q "^note: failed: .*could not start: $REASON"; then ok "runs show names the reason"; else bad "runs show" "$($BIN runs show "$d" 2>&1)"; fi
check "the status line says the run failed" "optimization: failed:" 10
if ls -d "$WORK"/shockopt-tui-* >/dev/null 2>&1 || screen | grep -q "front saved"; then
    bad "no front saved for the failed run" "$(ls -d "$WORK"/shockopt-tui-* 2>/dev/null)" "$(screen | grep 'front saved')"
else
    ok "no front saved for the failed run"
fi

$T kill-server 2>/dev/null
echo "1..$n"
[ "$fails" -eq 0 ]
