#!/bin/bash
# End-to-end tests of the screen interface (issue 19): keys return what they
# changed and the loop draws once — a key that changes nothing draws no
# frame, a key draws one frame however much it changed; the Plots screen
# builds its plot only when what it shows changes; each screen's own
# key-bar entries and Help lines; the Bands cells under the mouse are the
# cells drawn; err_t messages on the status line.  Frames, keys and plot
# builds are counted in the program's trace (SHOCKOPT_TUI_TRACE: a line
# "key CODE reaction FLAGS" per key, "frame N CAUSE" per frame drawn,
# "plot KIND WxH" per plot built).  The real binary in a private tmux
# server, polling the screen and the trace.  Prints TAP.
# usage: screens_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
SRC=$2
. "$(dirname "$0")/lib.sh"
tui_lib_init screens
TRACE=$WORK/trace.log
: > "$WORK/stderr.log"
quit() { keys q; sleep 0.2; keys y; sleep 0.3; }
start_traced() { # start_traced COLS ARGS...: a fresh COLSx24 session with the trace
    local cols=$1
    shift
    : > "$TRACE"
    new_session "$cols" 24 "TERM=xterm-256color LANG=C.UTF-8 SHOCKOPT_TUI_TRACE=$TRACE $BIN $* 2>>$WORK/stderr.log; echo EXITED \$? >> $WORK/exit.log; sleep 30"
}
count() { grep -c -- "$1" "$TRACE"; }
frames() { count '^frame '; }
# wait_count PATTERN N [SECONDS]: until the trace has N lines matching PATTERN
wait_count() {
    local deadline=$(( $(date +%s%N) + ${3:-10} * 1000000000 ))
    while [ "$(date +%s%N)" -lt $deadline ]; do
        [ "$(count "$1")" -ge "$2" ] && return 0
        sleep 0.05
    done
    return 1
}
# wait_quiet: until the trace has had no new line for 1.5 s (no spinner
# turns, no job answers: the loop only waits)
wait_quiet() {
    local last=-1 same=0 c
    for _ in $(seq 400); do
        c=$(wc -l < "$TRACE")
        if [ "$c" = "$last" ]; then
            same=$((same + 1))
            [ $same -ge 30 ] && return 0
        else
            same=0
            last=$c
        fi
        sleep 0.05
    done
    return 1
}
# mouse BUTTON X Y (1-based): press (and for button 0 release) as SGR reports
mouse() {
    $T send-keys -t so -H $(printf '\e[<%s;%s;%sM' "$1" "$2" "$3" | od -An -tx1)
    [ "$1" = 0 ] && $T send-keys -t so -H $(printf '\e[<0;%s;%sm' "$2" "$3" | od -An -tx1)
    sleep 0.1
}

# ---- a key that changes nothing draws nothing; a key draws one frame
start_traced 80
check "a traced session starts" "eps_PSD = 0.1360 ±" 20
wait_quiet || bad "the program never went quiet" "$(tail -5 "$TRACE")"
f0=$(frames)
k0=$(count '^key ')
# Up on the first row, Home with the force table at its top, keys no table has
for k in k g Z Q T F11 F12; do keys $k; done
if wait_count '^key ' $((k0 + 7)); then ok "seven keys that change nothing were read"; else bad "the keys did not arrive" "$(tail -8 "$TRACE")"; fi
none=$(tail -7 "$TRACE" | grep -c '^key [0-9]* reaction 0$')
if [ "$none" = 7 ]; then ok "each returned no reaction"; else bad "reactions of keys that change nothing" "$(tail -7 "$TRACE")"; fi
keys m
check "m after them shows the messages" "The last 50 messages"
wait_count '^frame ' $((f0 + 1))
f1=$(frames)
if [ "$f1" = $((f0 + 1)) ]; then ok "no frame for the seven keys, one for m ($f0 -> $f1)"; else bad "frames $f0 -> $f1 for seven no-op keys and m" "$(tail -12 "$TRACE")"; fi
keys F2
check "back on Design" "Design variables (eq. 15)"
wait_quiet
kf=$(count ' key$')
# '+' changes the design: evaluated, re-ranked, replotted, drawn once
keys +
check "+ changes the level" "x1 compression disc thickness -> level 4"
wait_quiet
if [ "$(count ' key$')" = $((kf + 1)) ]; then ok "+ (evaluate, rank, replot) draws one frame for the key"; else bad "key frames $kf -> $(count ' key$') for one +" "$(tail -12 "$TRACE")"; fi
if grep -q "^key 43 reaction 0x10$" "$TRACE"; then ok "+ returns REACT_EVAL alone (the loop adds the rest)"; else bad "the reaction of +" "$(grep '^key 43' "$TRACE")"; fi
keys u
check "undo" "undo done"
# Pareto's Enter with no front: nothing to load, nothing drawn
keys F6
check "Pareto without a front" "No front yet"
wait_quiet
f0=$(frames)
k0=$(count '^key ')
keys Enter
wait_count '^key ' $((k0 + 1))
keys F1
check "Help after Enter" "Keys (screen-specific"
if [ "$(frames)" = $((f0 + 1)) ]; then ok "Enter on an empty Pareto table draws nothing"; else bad "frames $f0 -> $(frames)" "$(tail -6 "$TRACE")"; fi

# ---- Help: each screen's own keys, named with their screen
keys / C-u "start the optimization" Enter
check "Help lists a screen's own key" "start the optimization (a process of its own"
if screen | grep "start the optimization" | grep -q "^ *s  *Optimize  *start"; then ok "with its screen's name (s Optimize)"; else bad "Optimize's s in Help" "$(screen | grep 'start the optim')"; fi
keys / C-u "add a band row" Enter
if wait_for "add a band row" 5 && screen | grep "add a band row" | grep -q "^ *a  *Bands "; then ok "a is listed under Bands"; else bad "Bands' a in Help" "$(screen | grep 'band row')"; fi
keys / C-u "Sobol" Enter
if wait_for "Sobol" 5 && screen | grep "Sobol" | grep -q "^ *z  "; then ok "z shows the Sensitivity screen (a screen's key)"; else bad "z in Help" "$(screen | grep Sobol)"; fi

# ---- Bands: the cell under the mouse is the cell drawn there
prompt_gone() { ! screen | grep -qF "$1"; }
keys F3
check "Bands" "tol %"
names=("velocity m/s" "min N" "nominal N" "max N" "tol %")
picked=""
for j in 0 1 2 3 4; do
    mouse 0 $((17 + 11 * j + 5)) 4 # column j's middle, rebound row 1 (line 3, 0-based)
    keys Enter
    if wait_for "rebound row 1 ${names[$j]}:" 5; then picked="$picked $j"; else echo "# cell $j: $(screen | tail -2 | head -1)"; fi
    keys Escape
    # the prompt gone (a "cancelled" of the previous cell may still be on
    # screen: waiting for that let the next click reach the open prompt)
    wait_until 5 prompt_gone "rebound row 1 ${names[$j]}:"
done
if [ "$picked" = " 0 1 2 3 4" ]; then ok "a click on each of the five cells edits that cell"; else bad "cells picked by the mouse:$picked"; fi
quit

# ---- the Plots screen builds its plot when what it shows changes, not per frame
$BIN case default | sed 's/population = 60;/population = 200;/; s/generations = 60;/generations = 200;/' > "$WORK/long.cfg"
start_traced 80 -c long.cfg
check "a session for the plot checks" "eps_PSD = 0.1360 ±" 20
keys F5 s
check "a long run goes" "optimizing gen" 30
keys F7
check "Plots" "damping force vs rod velocity" 10
wait_count '^plot ' 1
p0=$(count '^plot ')
f0=$(frames)
if wait_count '^frame ' $((f0 + 10)) 20; then ok "the spinner draws frames during the run ($f0 -> $(frames))"; else bad "no frames during the run" "$(tail -5 "$TRACE")"; fi
if [ "$(count '^plot ')" = "$p0" ]; then ok "no plot built for those frames ($p0 plot lines)"; else bad "plots built per frame: $p0 -> $(count '^plot ')" "$(grep '^plot' "$TRACE" | tail -5)"; fi
keys "#"
check "# turns the grid on" "·"
wait_count '^plot ' $((p0 + 1))
p1=$(count '^plot ')
if [ "$p1" = $((p0 + 1)) ]; then ok "# builds the plot once"; else bad "plots for #: $p0 -> $p1"; fi
keys Tab
check "Tab: the PSD plot" "f [Hz]"
wait_count '^plot ' $((p1 + 1))
if grep '^plot ' "$TRACE" | tail -1 | grep -q '^plot PSD 78x19$'; then ok "Tab builds the PSD plot (78x19 at 80x24)"; else bad "plot after Tab" "$(grep '^plot' "$TRACE" | tail -2)"; fi
$T resize-window -t so -x 100 -y 30
if wait_count '^plot PSD 98x25$' 1 10; then ok "a resize builds it at the new size (98x25)"; else bad "no plot at 100x30" "$(grep '^plot' "$TRACE" | tail -2)"; fi
$T resize-window -t so -x 80 -y 24
keys "#" F5 x
check "the run stops" "cancelled after generation" 60
quit

# ---- each screen's own key-bar entries, after the global ones, where they fit
start_traced 120
check "a 120-column session" "eps_PSD = 0.1360 ±" 20
bar=$(screen | tail -1)
if echo "$bar" | grep -q "qQuit yYield$"; then ok "Design's bar: qQuit, then its own yYield"; else bad "Design's bar" "$bar"; fi
keys F5
check "Optimize's bar entries" "qQuit sStart xStop"
bar=$(screen | tail -1)
x=$(( $(echo "$bar" | grep -bo "sStart" | cut -d: -f1) + 2 ))
mouse 0 "$x" 24
check "a click on sStart starts the run" "optimization started"
check "it runs" "optimizing gen" 20
# the run is a process of its own (issue 20): stop it once it has set up and
# written a generation (a stop during its start-up is another path)
run_has_gen() { screen | grep -qE "generation [1-9][0-9]*, [0-9]+ evaluations"; }
wait_until 60 run_has_gen
x=$(( $(screen | tail -1 | grep -bo "xStop" | cut -d: -f1) + 2 ))
mouse 0 "$x" 24
check "a click on xStop stops the run" "cancelled after generation" 60
keys m
check "x's message is in the log" "stopping after the designs in evaluation"
$T resize-window -t so -x 80 -y 24
if wait_for "F7LPlots uUndo SSave qQuit" 5 && [ "$(screen | tail -1 | sed 's/ *$//')" = "F1?Help F2DDesign F3BBands F4MModel F5OOpt F6PPareto F7LPlots uUndo SSave qQuit" ]; then
    ok "at 80 columns the bar ends with qQuit (no room for the screen's own)"
else
    bad "80-column bar" "$(screen | tail -1)"
fi

# ---- err_t messages on the status line
keys S C-u "no-such-dir/x.cfg" Enter
check "a failed save says why (the err_t message)" "no-such-dir/x.cfg: creating a temporary file failed: No such file or directory"
keys E C-u "no-such-dir" Enter
check "a failed export says why" "no-such-dir/curves.csv: creating a temporary file failed"
keys m
check "both are kept as refusals" "! no-such-dir/curves.csv"
quit

if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; then
    bad "sanitizer report" "$(head -40 "$WORK/stderr.log")"
else
    ok "no sanitizer or leak report from these sessions"
fi
echo "1..$n"
[ $fails -eq 0 ]
