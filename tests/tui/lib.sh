# Shared by the tmux TUI tests (tui_test.sh, tui2_test.sh, monkey.sh):
# a private tmux server (-L, -f /dev/null) with one session "so", TAP
# counters, and screen polling instead of fixed sleeps.  The TUI's runs
# (processes of their own, issue 20) go to WORK/runs (SHOCKOPT_RUNS_DIR, in
# the server's environment); those still going at the end are stopped.
# Usage: BIN=...; . "$(dirname "$0")/lib.sh"; tui_lib_init NAME
tui_lib_init() {
    WORK=$(mktemp -d "/tmp/shockopt_$1_XXXXXX")
    SOCK="shockopt-$1-$$"
    T="tmux -L $SOCK -f /dev/null"
    n=0
    fails=0
    export SHOCKOPT_RUNS_DIR="$WORK/runs"
    trap 'tui_lib_cleanup' EXIT
}
# the pids of the runs going in WORK/runs (their run.lock)
tui_lib_runs() { sed -n 's/^pid //p' "$WORK"/runs/*/run.lock 2>/dev/null; }
# helper processes a test started (a lock holder's sleep): killed at the end
# too, should the test bail out before it does (a background sleep ignores
# the runs' SIGINT)
TUI_LIB_PIDS=""
tui_lib_kill_later() { TUI_LIB_PIDS="$TUI_LIB_PIDS $1"; }
tui_lib_cleanup() {
    for p in $TUI_LIB_PIDS; do kill "$p" 2>/dev/null; done
    $T kill-server 2>/dev/null
    for p in $(tui_lib_runs); do kill -INT "$p" 2>/dev/null; done
    for _ in $(seq 100); do [ -z "$(tui_lib_runs)" ] && break; sleep 0.1; done
    rm -rf "$WORK"
}

ok() { n=$((n + 1)); in_row=0; echo "ok $n - $1"; }
# A TUI that died (a sanitizer halt, a crash at start) fails every later
# check: after TUI_BAIL failures in a row the script stops ("Bail out!")
# instead of waiting out each check's timeout (CI: 2 000 s for one script).
TUI_BAIL=${TUI_BAIL:-6}
bad() {
    n=$((n + 1)); fails=$((fails + 1)); in_row=$((${in_row:-0} + 1))
    echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done
    if [ "$in_row" -ge "$TUI_BAIL" ]; then
        echo "Bail out! $in_row checks in a row failed; the program's stderr:"
        head -40 "$WORK/stderr.log" 2>/dev/null | sed 's/^/# /'
        exit 1
    fi
}
screen() { $T capture-pane -p -t so 2>/dev/null; }
# how many times a program started by start() has exited (exit.log)
tui_exits() { local c; c=$(grep -c EXITED "$WORK/exit.log" 2>/dev/null); echo "${c:-0}"; }
# wait_for TEXT [SECONDS]: poll the screen every 50 ms.  Once the program
# has exited (or the session is gone) the screen cannot change: one last
# look decides, no waiting out the timeout.
wait_for() {
    local deadline=$(( $(date +%s%N) + ${2:-10} * 1000000000 )) out
    while [ "$(date +%s%N)" -lt $deadline ]; do
        out=$(screen) || return 1
        printf '%s\n' "$out" | grep -qF -- "$1" && return 0
        if [ "$(tui_exits)" -gt "${TUI_EXITS0:-0}" ]; then
            screen | grep -qF -- "$1"
            return
        fi
        sleep 0.05
    done
    return 1
}
# wait_until SECONDS CMD...: poll every 50 ms until CMD succeeds (a
# condition on the screen that is more than "TEXT is there", e.g. a row)
wait_until() {
    local deadline=$(( $(date +%s%N) + $1 * 1000000000 ))
    shift
    while [ "$(date +%s%N)" -lt $deadline ]; do
        "$@" && return 0
        sleep 0.05
    done
    return 1
}
check() { # check NAME TEXT [SECONDS]
    if wait_for "$2" "${3:-10}"; then ok "$1"; else bad "$1" "missing: $2" "$(screen | sed 's/^/| /')"; fi
}
keys() { $T send-keys -t so "$@"; }
# new_session COLS ROWS COMMAND: a fresh session "so" running COMMAND in WORK.
# Killing the last session ends the server: a new-session that reaches it
# while it exits fails ("server exited unexpectedly", no session: a blank
# screen), so try again.
new_session() {
    local cols=$1 rows=$2 try
    shift 2
    $T kill-session -t so 2>/dev/null
    TUI_EXITS0=$(tui_exits)
    for try in 1 2 3 4 5; do
        $T new-session -d -s so -x "$cols" -y "$rows" -c "$WORK" "$*" 2>/dev/null &&
            $T has-session -t so 2>/dev/null && return 0
        sleep 0.1
    done
    echo "# tmux: no session after 5 tries" >&2
    return 1
}
start() { # start ARGS...: a fresh 80x24 session in WORK
    new_session 80 24 "LANG=C.UTF-8 $BIN $* 2>>$WORK/stderr.log; echo EXITED \$? >> $WORK/exit.log; sleep 30"
}
