#!/bin/bash
# End-to-end tests of the TUI: drive the real binary in a private tmux server
# (-L, -f /dev/null, fixed size), poll the screen for text instead of sleeping.
# Prints TAP.  usage: tui_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
SRC=$2
. "$(dirname "$0")/lib.sh"
tui_lib_init tui

: > "$WORK/stderr.log"
start
check "starts on the default case (#19)" "eps_DF  = 0.0013812"
check "eps_PSD arrives from the background thread" "eps_PSD = 0.1"
check "eps_PSD carries its standard error" "eps_PSD = 0.1360 ± 0.0"
check "the critical stress against its limit (#19)" "σ 1007 MPa = 63 % of 1600"
check "the header shows the operating oil temperature" "| oil 309 K | design [3 7 3 4 1 8]"
if screen | grep -q " out)\|max, +\|min, -"; then bad "a feasible design gives no reason" "$(screen | sed 's/^/| /')"; else ok "a feasible design names no failing constraint"; fi
# y: robust yield in the background; the same figures as `shockopt robust --samples 1000`
keys y
check "y: robust yield of #19 with its worst band point" \
    "yield 87 % ± 1 %, worst: compression 0.13 m/s 11 % out"
check "the key bar fits 80 columns, Quit included" "qQuit"
keys F1
check "Help lists the key table" "help: this list (generated from the key table)"
# PgDn until "redo" shows: the table grows with every screen and key (a
# fixed count of pages broke with each one), but it must be there, within
# ten pages
if screen | grep -q "redo"; then bad "redo is on Help's first page: scrolling is not tested"; fi
for _ in 1 2 3 4 5 6 7 8 9 10; do keys NPage; wait_for "redo" 1 && break; done
check "Help scrolls to the rest of the table" "redo"
keys F2

# change the rebound disc count: x4 from 4 to 5 discs
keys j j j +
check "rebound disc count 5: force table marks out-of-band cells" "220.9!"
# the worst point as the constraint weighs it: excess over the band's width
check "rebound disc count 5: the failing band point named with its margin" \
    "rebound 0.39 m/s: 422.4 N > 411.4 N max, +2.7 % (6 out)"
check "eps_DF follows the edit" "eps_DF  = 0.29334"
check "an edit marks the robust yield stale" "yield: stale"
keys u
check "undo restores #19" "eps_DF  = 0.0013812"
keys U
check "redo" "eps_DF  = 0.29334"
keys u
wait_for "eps_DF  = 0.0013812"

# design 14 (levels 2 7 4 8 1 8, typed from x1; the cursor is on x4): infeasible,
# and the screen says why
keys k k k Enter C-u 2 Enter j j Enter C-u 4 Enter j Enter C-u 8 Enter
check "design 14: the worst band point with its margin" \
    "rebound 0.39 m/s: 801.9 N > 411.4 N max, +94.9 % (12 out)"
check "design 14: the stress within its limit" "σ 875 MPa = 55 % of 1600"
keys u u u
check "undo back to #19" "eps_DF  = 0.0013812"
# one rebound disc of 0.1 mm (x3 = 1, x4 = 1): out of band and over the stress limit
keys k Enter C-u 1 Enter j Enter C-u 1 Enter
check "thin rebound stack: the stress over its limit, to a decimal" "σ 1608 MPa = 100.5 % of 1600"
check "thin rebound stack: both failing constraints named" \
    "rebound 0.52 m/s: 125.4 N < 408.6 N min, -69.3 % (6 out); σ +0.5 % over max"
keys u u
check "undo back to #19 again" "eps_DF  = 0.0013812"

# bands: rebound row 1, max = 199 N -> #19's 199.5 N becomes out of band.
# A max below the nominal 200 N is refused (issue 23: min/max edits keep the
# nominal, eps_DF's target), so the nominal goes first: 189.5 (min and max
# keep their -+10 %), min 180, max 199 — the band [180, 199] N as before
keys F3
check "Bands screen" "tol %"
keys l l l Enter
check "band cell editor opens" "rebound row 1 max N: 220"
keys BSpace BSpace BSpace 1 9 9 Enter
check "a max below the nominal is refused" "refused: rebound band row 1: max 199 N below the nominal 200 N"
keys h Enter 1 8 9 . 5 Enter
check "the nominal moves min and max with it" "rebound row 1 updated: 170.55 / 189.5 / 208.45 N"
keys h Enter 1 8 0 Enter
check "min 180 keeps the nominal" "rebound row 1 min 180 N: nominal 189.5 N kept"
keys l l Enter 1 9 9 Enter
check "edited band point becomes out of band" "199!"
keys l Escape
keys h h h h j Enter BSpace BSpace BSpace BSpace 0 . 1 Enter
check "refused band input gets a message" "refused: rebound band row 2: velocities must increase"
keys Escape
keys a
check "a adds a band row" "rebound       7"
keys d
check "d deletes it again" "row deleted"
if screen | grep -q "rebound       7"; then bad "row still there"; else ok "the band has 6 rows again"; fi

# issue 12's crash: B, j x11, a, u, a (or d): undo left the cursor past the
# last row and add/delete moved a negative size (ASan report, corrupt band)
asan_clean() { ! grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; }
keys g
sleep 0.3
before=$(screen | sed -n '3,16p')
keys B j j j j j j j j j j j a
check "reproducer: a after the last row adds compression row 7" "compression   7"
keys u
wait_for "undo done" 5
after=$(screen | sed -n '3,16p')
if [ "$before" = "$after" ]; then ok "the band is unchanged after undo"; else bad "band differs after undo" "$before" "---" "$after"; fi
keys a
check "a after undo adds a row again (cursor clamped to the last row)" "compression   7"
keys u
wait_for "undo done" 5
keys d
check "d after undo deletes the last row" "row deleted"
keys u F1
check "the program still answers after the reproducer" "Keys (screen-specific"
if asan_clean; then ok "no sanitizer report from the reproducer"; else bad "sanitizer report" "$(head -30 "$WORK/stderr.log")"; fi
keys F3 g
band_as_before() { [ "$(screen | sed -n '3,16p')" = "$before" ]; }
wait_until 5 band_as_before
after=$(screen | sed -n '3,16p')
if [ "$before" = "$after" ]; then ok "the band is as before the reproducer after undo"; else bad "band differs" "$before" "---" "$after"; fi

# a band taller than the screen scrolls with the cursor (80x24: 18 lines)
keys a a a a a a a a
check "eight rows added: rebound has 14 rows" "row added"
keys G
check "G: the last row is visible" "compression   6"
check "rows above are marked" "more above"
keys g
check "g: back to the first row, rows below are marked" "more below"
keys j j j j j j j j j j j j j
check "row 14 is visible with the cursor on it" "rebound      14"
keys Enter
check "the editor opens on row 14" "rebound row 14 velocity m/s"
keys Escape u u u u u u u u
wait_for "undo done" 5
# polled: the band fits once the last undo's frame is drawn (before the undos
# the view was scrolled to row 14, "more above")
band_fits() { ! screen | grep -qE "more (below|above)" && screen | grep -q "compression   6"; }
wait_until 5 band_fits
if screen | grep -qE "more (below|above)"; then bad "still scrolled after undoing the rows"; else ok "undo of the added rows: the band fits again"; fi

# model parameters: a refused value names the allowed range
keys F4
check "Model screen" "bulk_modulus_Pa"
keys Enter BSpace BSpace BSpace BSpace BSpace BSpace BSpace BSpace BSpace BSpace - 1 Enter
check "invalid model value refused with its range" "allowed [1e+07, 1e+11] Pa"

# a small optimization in the background
keys F5
check "Optimize screen" "NSGA-II settings"
keys Enter
check "the prompt is prefilled with the current value" "population: 60"
check "and shows the allowed range" "allowed 4..50000: population size"
keys C-u 2 0 Enter j Enter C-u 5 0 0 Enter
check "settings edited" "generations  500"
# a long run, stopped from the keyboard
keys s
check "a long run starts" "optimizing gen" 20
# quitting during a run asks, with q and Ctrl-C alike (raw mode: a key, no signal)
keys q
check "q during a run asks" "an optimization is running"
keys n
check "n stays" "not quitting"
keys C-c
check "Ctrl-C during a run asks too" "an optimization is running"
keys n
sleep 0.3
if grep -q EXITED "$WORK/exit.log" 2>/dev/null; then bad "the program exited on Ctrl-C"; else ok "Ctrl-C did not end the program"; fi
check "the run goes on after the answers" "RUNNING"
keys x
check "x stops it and keeps what was found" "cancelled after generation" 30
# the line editor: Ctrl-A/E, Left, Backspace, Ctrl-K, Ctrl-U on the prefilled value
keys Enter
check "generations prompt prefilled" "generations: 500"
keys C-a 9 C-e 1 Left Left BSpace
check "Ctrl-A, Ctrl-E, Left and Backspace edit inside the text" "generations: 9501"
keys C-k
check "Ctrl-K kills to the end" "generations: 95"
if screen | grep -q "generations: 951"; then bad "Ctrl-K left text"; else ok "nothing after the cursor is left"; fi
keys C-u 6 Enter
check "generations set to 6" "generations  6"
keys s
# (its generations may be memo hits of the run before, milliseconds each:
# the header says it optimizes or, after them, refines)
going() { screen | grep -qE "optimizing gen [0-9]|refining [0-9]+/[0-9]+"; }
if wait_until 20 going; then ok "progress advances"; else bad "progress advances" "$(screen | head -3)"; fi
# the UI never blocks: a keystroke shows while the optimizer runs
t0=$(date +%s%N)
keys F1
if wait_for "Keys (screen-specific" 5; then
    ms=$(( ($(date +%s%N) - t0) / 1000000 ))
    if [ $ms -lt 1000 ]; then ok "keystroke during optimization shows in ${ms} ms"; else bad "keystroke took ${ms} ms"; fi
else
    bad "keystroke during optimization did not show"
fi
keys F5
check "the optimization finishes" "generation limit after generation 6" 60
keys F6
check "the front appears on the Pareto screen" "   1 " 5
check "ranked table" "ranked by Minkowski c=2"
keys c
check "Minkowski c changes live" "c=inf"
keys Enter
check "Enter loads the selected Pareto design" "Pareto design #1 loaded into Design"
shown=$(screen | sed -n 's/.*eps_DF  = \([0-9.e+-]*\).*/\1/p' | head -1)

# save, then the CLI evaluates the saved file's design "edited" (the design
# on screen; issue 23: saving no longer makes it the reference_design) to the
# same objectives
keys S
check "save prompt" "save case as: shockopt-case.cfg"
keys Enter
check "saved" "saved shockopt-case.cfg"
cli=$($BIN eval -c "$WORK/shockopt-case.cfg" --design edited --no-psd --csv 2>/dev/null | sed -n 's/^objective,,,eps_df,\([^,]*\),.*/\1/p')
if [ -n "$shown" ] && [ -n "$cli" ] && awk -v a="$shown" -v b="$cli" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-4 * (b < 0 ? -b : b) + 1e-12) }'; then
    ok "eval -c of the saved file gives the screen's eps_DF ($shown vs $cli)"
else
    bad "saved file's eps_DF differs" "screen '$shown' cli '$cli'"
fi

# Ctrl-S saves to the case's own file at once (raw mode: no XON/XOFF freeze)
keys F2 j +
check "an edit marks the case modified" "(modified)"
keys C-s
check "Ctrl-S saves the case's file" "saved shockopt-case.cfg"
if screen | grep -q "(modified)"; then bad "still modified after Ctrl-S"; else ok "not modified after Ctrl-S"; fi
# Save over another existing file asks first; n keeps it
echo "keep me" > "$WORK/other.cfg"
keys S C-u "other.cfg" Enter
check "Save over an existing file asks" "other.cfg exists: overwrite it?"
keys n
check "n: not saved" "not done"
if [ "$(cat "$WORK/other.cfg")" = "keep me" ]; then ok "the existing file is untouched"; else bad "other.cfg was overwritten"; fi
keys S C-u "other.cfg" Enter y
check "y overwrites" "saved other.cfg"
if grep -q "keep me" "$WORK/other.cfg"; then bad "other.cfg not written"; else ok "other.cfg now holds the case"; fi
# Export twice: the second asks
keys E Enter
check "export writes the CSV files" "wrote ./curves.csv and pareto.csv"
keys E Enter
check "export over existing files asks" "already has curves.csv or pareto.csv: overwrite?"
keys y
check "y overwrites the export" "wrote ./curves.csv and pareto.csv"
# R on a directory: a message, the program stays
keys R C-u "$WORK" Enter
check "R on a directory is refused with a message" "not a regular file"
keys F1
check "the program stays after R on a directory" "Keys (screen-specific"
# a long text scrolls inside the prompt; Home shows its start
keys S C-u "a-very-long-directory-name-for-the-case/another-long-part-of-the-path/and-the-case-file-itself.cfg"
check "a long text scrolls: the cut start is marked" "save case as: <"
keys Home
check "Home shows the start, the cut end is marked" "save case as: a-very-long"
if screen | grep "save case as: a-very-long" | grep -q '>$'; then ok "the end cut is marked with >"; else bad "no > mark at the end" "$(screen | grep 'save case as')"; fi
keys Escape
# the message log keeps what the one-line status lost
keys m
check "m shows the message log" "The last 50 messages"
check "the log holds earlier messages" "saved other.cfg"
check "refusals are marked" "! $WORK: not a regular file"
keys F2 k

# resize at any moment
$T resize-window -t so -x 100 -y 30
# the key bar moves to the new last line only when the program redraws at the
# new size ("shockopt Design" alone was on the screen before the resize)
keybar_at() { [ "$(screen | grep -n 'F1?Help' | tail -1 | cut -d: -f1)" = "$1" ]; }
if wait_until 10 keybar_at 30; then ok "resize to 100x30: redrawn at the new size"; else bad "resize to 100x30: the key bar is not on line 30" "$(screen | sed 's/^/| /')"; fi
design_shown() { screen | head -1 | grep -o 'design \[[^]]*\]'; }
design_before=$(design_shown)
$T resize-window -t so -x 60 -y 20
check "below 80x24: a notice, no garbage" "terminal too small: 60x20"
# keys behind the notice act on nothing (found by review: + changed the
# design, d deleted a band row unseen)
keys + + F3 d
check "the notice says keys are ignored" "keys are ignored until then"
$T resize-window -t so -x 80 -y 24
check "and back to 80x24" "shockopt Design"
if [ -n "$design_before" ] && [ "$(design_shown)" = "$design_before" ]; then
    ok "keys typed behind the notice changed nothing ($design_before)"
else
    bad "keys acted behind the notice" "before: $design_before" "$(screen | head -3)"
fi
if screen | grep -q "terminal too small"; then bad "stale notice after resize"; else ok "no stale text after resize"; fi

# quitting with unsaved edits asks
keys j +
keys q
check "quit with unsaved edits asks" "unsaved changes: quit anyway?"
$T resize-window -t so -x 90 -y 26
sleep 0.2
$T resize-window -t so -x 80 -y 24
sleep 0.2
if screen | grep -q "not quitting"; then bad "a resize answered the quit question"; else ok "a resize is no answer to the quit question"; fi
keys s
check "s = save first opens the save prompt" "save case as:"
keys Escape
check "Esc at that prompt: the program stays" "cancelled"
keys q
check "and q asks again" "unsaved changes: quit anyway?"
keys y
if wait_for "EXITED" 1 || grep -q "EXITED 0" "$WORK/exit.log" 2>/dev/null; then :; fi
sleep 0.3
if grep -q "EXITED 0" "$WORK/exit.log" 2>/dev/null; then ok "quits cleanly"; else bad "did not quit" "$(cat "$WORK/exit.log" 2>/dev/null)"; fi

# keys: the key bar shows the letters beside the F-keys within 80 columns;
# / searches a list; the mouse (SGR reports, as xterm and tmux send them)
# wheels and clicks in the lists (TERM=xterm-256color: its terminfo has the
# mouse, tmux's own entry may not)
new_session 80 24 "TERM=xterm-256color LANG=C.UTF-8 $BIN 2>>$WORK/stderr.log; sleep 30"
# the first eps_PSD of a session (the target's rig run, then the design's):
# 30 s, for a machine under load (10 s ran out at load 20-25)
check "keys session starts" "eps_PSD = 0.1" 30
check "the key bar shows letters beside the F-keys" "F1?Help F2DDesign F3BBands F4MModel F5OOpt F6PPareto F7LPlots"
bar=$(screen | tail -1)
if [ ${#bar} -lt 80 ] && echo "$bar" | grep -q "qQuit"; then ok "the key bar fits 80 columns (${#bar})"; else bad "key bar: '$bar'"; fi
# mouse BUTTON X Y (1-based): press (and for button 0 release) as SGR reports
mouse() {
    $T send-keys -t so -H $(printf '\e[<%s;%s;%sM' "$1" "$2" "$3" | od -An -tx1)
    [ "$1" = 0 ] && $T send-keys -t so -H $(printf '\e[<0;%s;%sm' "$2" "$3" | od -An -tx1)
    sleep 0.1
}
keys F4 / C-u max_stress Enter
check "/ finds a row of the Model list" "row "
keys Enter
check "the found row is selected: its editor opens" "constraints.max_stress_MPa"
keys Escape / Enter Enter
check "/ Enter again: no other row matches, the selection stays" "constraints.max_stress_MPa"
keys Escape
keys / C-u no-such-text Enter
check "/ without a match says so" "/no-such-text: not found"
keys g
wait_for "fluid              bulk_modulus_Pa" 5
mouse 0 30 8
keys Enter
check "a click selects the Model row it hits" "fluid.density_kg_per_m3"
keys Escape
if screen | grep -q "more above"; then bad "the Model list scrolled before the wheel"; else ok "the Model list starts at its top"; fi
for i in 1 2 3 4 5; do mouse 65 10 10; done
check "the wheel scrolls the Model list" "more above"
keys F3
wait_for "tol %" 5
mouse 0 30 11
keys Enter
check "a click selects a Bands cell (compression row 2, min)" "compression row 2 min N"
keys Escape F2
mouse 0 5 7
keys Enter
check "a click selects a Design variable (x4)" "x4 rebound disc count: value"
keys Escape F1 / C-u mouse Enter
check "Help lists the mouse" "wheel scrolls a list"
keys / C-u answers Enter
check "Help lists the answers to questions" "answers: y = yes"
keys / C-u kill Enter
check "Help lists the prompt keys" "^U ^K ^W kill"
keys q
sleep 0.3

# settings flow: the case's ranking settings (c = 1 from design 19) drive the
# Pareto screen, and the front is ranked exactly as `shockopt rank` ranks it
$BIN case default > "$WORK/rank.cfg"
sed -i 's/minkowski_c = 2.0;/minkowski_c = 1.0;/; s/reference = "utopia";/reference = "19";/' "$WORK/rank.cfg"
rm -rf "$WORK"/shockopt-tui-*
start -c rank.cfg
check "a case with c = 1 from design 19 opens" "eps_PSD = 0.1"
# 12 generations: the quasi-static front of two designs (the exact one,
# `enumerate --no-psd`), so that the order below is an order (4 found one)
keys F5 j Enter C-u 12 Enter j j j Enter C-u 2 Enter s
check "a short quasi-static run finishes" "generation limit after generation 12" 60
check "the finished run's front is saved in a results directory" "front saved in shockopt-tui-"
rundir=$(ls -d "$WORK"/shockopt-tui-* 2>/dev/null | head -1)
if [ -n "$rundir" ] && [ "$(grep -vc '^#' "$rundir/pareto.csv")" -gt 2 ] && [ -s "$rundir/result.cfg" ]; then
    ok "pareto.csv and result.cfg in $(basename "$rundir")"
else
    bad "no autosaved front" "$(ls -l "$WORK")"
fi
keys F6
check "Pareto ranks with the case's settings" "ranked by Minkowski c=1 from design 19"
tui_order=$(grep -v '^#' "$rundir/pareto.csv" | tail -n +2 | cut -d, -f4-9)
cli_order=$($BIN rank "$rundir/pareto.csv" -c "$WORK/rank.cfg" 2>/dev/null | grep -v '^#' | tail -n +2 | cut -d, -f4-9)
if [ -n "$tui_order" ] && [ "$tui_order" = "$cli_order" ]; then ok "the TUI's ranking is the CLI's rank (same order)"; else bad "rankings differ" "tui: $(echo $tui_order | head -c 300)" "cli: $(echo $cli_order | head -c 300)"; fi
top=$(echo "$cli_order" | head -1 | tr ',' ' ')
check "the table's first row is the CLI's first" "   1 " 5
if screen | grep "^    1 " | grep -q "$(echo $top | sed 's/ /  */g')"; then ok "first row levels $top"; else bad "first row differs from $top" "$(screen | grep '^    1 ')"; fi
keys c
check "c edits the case's Minkowski c" "c=2 from design 19"
check "and marks the case modified" "(modified)"
keys C-s
check "Ctrl-S saves it" "saved rank.cfg"
if grep -q "minkowski_c = 2" "$WORK/rank.cfg"; then ok "the ranking setting is saved with the case"; else bad "minkowski_c not saved" "$(grep minkowski "$WORK/rank.cfg")"; fi
keys q
sleep 0.3

# a rig limit is judged on the rig's run, as eval judges it (found by review:
# the Design screen said FEASIBLE from the quasi-static checks alone): #19's
# 0.99 mm travel over a 0.5 mm limit
$BIN case default | sed 's/^  mount_travel_mm = 0.0;/  mount_travel_mm = 0.5;/' > "$WORK/travel.cfg"
grep -q "^  mount_travel_mm = 0.5;" "$WORK/travel.cfg" || bad "the travel case" "$(grep mount_travel "$WORK/travel.cfg")"
start -c travel.cfg
check "a case with a 0.5 mm travel limit opens" "Design variables (eq. 15)" 20
check "#19 is infeasible once its rig run is in" "INFEASIBLE" 30
check "and says why: the travel" "mount travel 0.993 mm > 0.5 mm limit" 10
keys q
sleep 0.3

# a run that finds no feasible design says so (the stress limit below every design)
$BIN case default | sed 's/max_stress_MPa = 1600.0;/max_stress_MPa = 10.0;/' > "$WORK/infeasible.cfg"
start -c infeasible.cfg
check "an infeasible case opens" "INFEASIBLE"
keys F5 j Enter C-u 3 Enter j j j Enter C-u 2 Enter s
check "the infeasible run finishes" "generation limit after generation 3" 60
keys F6
check "Pareto: 0 feasible designs, not 'no front yet'" "0 feasible designs"
if screen | grep -q "No front yet"; then bad "still says No front yet"; else ok "no 'No front yet' after a run"; fi
keys q
sleep 0.3

# NO_COLOR: no colour escape sequences at all (reverse video stays)
colours() { $T capture-pane -e -p -t so | grep -c $'\e\[[0-9;]*\(3[0-7]\|4[0-7]\)m'; }
start
check "colour session" "eps_PSD = 0.1"
if [ "$(colours)" -gt 0 ]; then ok "colours without NO_COLOR"; else bad "no colour sequences in a colour session"; fi
keys q
sleep 0.3
new_session 80 24 "NO_COLOR=1 LANG=C.UTF-8 $BIN 2>>$WORK/stderr.log; sleep 30"
check "NO_COLOR session" "eps_PSD = 0.1" 30
keys F7
sleep 0.3
if [ "$(colours)" -eq 0 ]; then ok "NO_COLOR: no colours on Design and Plots"; else bad "NO_COLOR: colour sequences" "$($T capture-pane -e -p -t so | head -5 | cat -v)"; fi
keys q
sleep 0.3

# plots: every legend complete at 80x24 and 160x48, plots that grow with
# the terminal, the grid (#) and the P5-P95 scatter envelope (e)
start
check "plots session starts" "eps_PSD = 0.1"
legend_complete() { # legend_complete SIZE KEY NAME...: every NAME on the screen
    local size=$1 key=$2 missing=""
    shift 2
    for name in "$@"; do
        wait_for "$name" 5 || missing="$missing '$name'"
    done
    if [ -z "$missing" ]; then ok "$size $key plot: legend complete"; else bad "$size $key plot: legend lacks$missing" "$(screen | sed 's/^/| /')"; fi
}
for size in 80x24 160x48; do
    $T resize-window -t so -x "${size%x*}" -y "${size#*x}"
    keys F7
    wait_for "damping force vs rod velocity" 5
    # #19 is in band: "out of band" is listed only with a point out (tui2_test.sh)
    legend_complete $size force "F [N]" "v [m/s]" "design" "band min/max" "nominal" "reference 19"
    keys Tab
    legend_complete $size PSD "L [dB re 1 (m/s²)²/Hz]" "f [Hz]" "design" "target"
    keys Tab
    legend_complete $size stress "σ [MPa]" "|v| [m/s]" "rebound" "compression" "allowable" "endurance"
    keys Tab
    legend_complete $size s-N "log10 N [cycles]" "s-N" "endurance" "design"
    keys Tab
    # the x label sits on the line above the message line: the plot fills the height
    # (polled: after the last Tab the force plot is drawn again, and under
    # load the capture can come before the frame does)
    xlabel_row() { screen | grep -n "v \[m/s\]" | tail -1 | cut -d: -f1; }
    xlabel_at() { [ "$(xlabel_row)" = "$1" ]; }
    wait_until 5 xlabel_at $(( ${size#*x} - 3 ))
    row=$(xlabel_row)
    if [ "$row" = $(( ${size#*x} - 3 )) ]; then ok "$size: the force plot fills the terminal's height"; else bad "$size: x label on line $row" "$(screen | sed 's/^/| /')"; fi
done
keys "#"
check "# turns the grid on" "·"
keys "#"
sleep 0.2
if screen | grep -q "·"; then bad "# did not turn the grid off"; else ok "# turns the grid off again"; fi
keys e
check "e: the P5-P95 envelope of the scatter on the force plot" "P5-P95 (scatter)" 20
keys e
sleep 0.2
if screen | grep -q "P5-P95"; then bad "e did not hide the envelope"; else ok "e hides the envelope"; fi
# z: the sensitivity table of the design in the background, the same
# figures as `shockopt sensitivity --samples 512 --boot 100` (seed 1)
keys z
check "z computes the sensitivity in the background" "sensitivity done" 30
cli=$($BIN sensitivity --samples 512 --boot 100 2>/dev/null | sed -n 's/^  compression.preload *\([-0-9.]*\) .*/\1/p' | head -1)
check "the Sensitivity screen shows eps_DF's indices" "eps_DF of design [3 7 3 4 1 8]"
if [ -n "$cli" ] && screen | grep "compression.preload" | grep -q -- " $cli \["; then ok "S1 of compression.preload as the CLI's ($cli)"; else bad "sensitivity differs from the CLI ($cli)" "$(screen | grep compression.preload)"; fi
keys Right
check "Right: the next output" "critical disc stress of design"
spill=$(screen | awk -v w="$(tmux -L $SOCK display -p -t so '#{pane_width}')" 'NR < 23 && length($0) >= w')
if [ -z "$spill" ]; then ok "the Sensitivity screen fits its width"; else bad "Sensitivity lines spill" "$spill"; fi
keys F2 j j j +
check "an edit of the design (x4 = 5 discs)" "eps_DF  = 0.29"
keys Escape
wait_for "eps_DF  = 0.29" 5
keys z
check "z again recomputes it for the new design" "of design [3 7 3 5 1 8]" 30
check "and the table is current again" "sensitivity done" 30
if screen | grep -q "stale"; then bad "still marked stale"; else ok "not stale after z"; fi
keys u
check "undo on the Sensitivity screen marks the table stale" "stale: z recomputes"
$T resize-window -t so -x 80 -y 24
keys q
sleep 0.3

# --ascii: only ASCII bytes on every screen
start --ascii --mono
check "shockopt --ascii --mono starts" "eps_PSD = 0.1"
nonascii=0
for k in F2 F3 F4 F5 F6 F7 Tab Tab Tab F1; do
    keys $k
    sleep 0.3
    if screen | LC_ALL=C grep -q '[^ -~]'; then nonascii=1; echo "# non-ASCII after $k"; fi
done
if [ $nonascii -eq 0 ]; then ok "--ascii screens contain only ASCII bytes"; else bad "--ascii screens contain non-ASCII bytes"; fi
keys F7
check "--ascii plots draw with glyphs" "*"
keys q
sleep 0.5

# layout: at 80x24 and 160x48 no screen has a line that reaches the last
# column (text that would wrap onto the next line is clipped before it), the
# header with a long case path and a running optimization included
spilled() { # spilled COLS: lines (but the key bar) as long as the terminal is wide
    screen | python3 -c '
import sys
rows = sys.stdin.read().split("\n")
w = int(sys.argv[1])
bad = [i for i, r in enumerate(rows[:-2]) if len(r) >= w]
print(" ".join(map(str, bad)))' "$1"
}
LONG="$WORK/a-directory-with-a-rather-long-name/and-another-one-below-it/paper-case.cfg"
mkdir -p "$(dirname "$LONG")"
# without the long-record refine (long_record_s 0): the layout checks need a
# front with eps_PSD, not the 32 s re-runs of its contenders (under ASan those
# outlasted the wait and the long run's start met "an optimization is running")
sed 's/^\( *long_record_s = \)[0-9.]*;/\10.0;/' "$SRC/share/cases/paper.cfg" > "$LONG"
grep -q "^ *long_record_s = 0.0;" "$LONG" || bad "the layout case has no refine" "$(grep long_record "$LONG")"
start -c "$LONG"
check "a case with a long path opens" "eps_PSD = 0.1"
keys F5 j Enter C-u 1 0 Enter s
# 10 generations of the paper case with the rig: a front with ε_PSD values for
# the layout checks (40 took 166 s under ASan on a loaded machine, most of this
# script's time on CI)
check "a short run for the layout checks" "generation limit after generation 10" 180
# a run that outlasts the checks: a large population on one thread
keys k Enter C-u 1 0 0 0 Enter j j j Enter C-u 1 Enter s
check "a long run goes on during the layout checks" "optimizing gen" 90
for size in 80x24 160x48; do
    $T resize-window -t so -x "${size%x*}" -y "${size#*x}"
    sleep 0.3
    spills=""
    for k in F1 F2 F3 F4 F5 F6 F7 Tab Tab Tab m z; do
        keys $k
        sleep 0.25
        sp=$(spilled "${size%x*}")
        [ -n "$sp" ] && spills="$spills $k:[$sp]" && screen | sed 's/^/# | /' | head -30
    done
    if [ -z "$spills" ]; then ok "no spilled line on any screen at $size"; else bad "spilled lines at $size:$spills"; fi
    keys F2
    sleep 0.2
    if screen | head -1 | grep -q "optimizing gen"; then ok "header at $size: the run's progress at the right"; else bad "no progress in the header at $size" "$(screen | head -1)"; fi
    if screen | head -1 | grep -q "design \[3 7 3 4 1 8\]"; then ok "header at $size: the levels stay visible with a long path"; else bad "header lost its levels at $size" "$(screen | head -1)"; fi
done
keys F5 x
check "the long run stops" "cancelled after generation" 90
$T resize-window -t so -x 80 -y 24
keys q
sleep 0.3

# sanitizers (when the binary has them) found nothing in these sessions
if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; then
    bad "sanitizer report" "$(head -40 "$WORK/stderr.log")"
else
    ok "no sanitizer or leak report from the scripted sessions"
fi
# no ncurses outside ui/
if grep -rlE "include <n?curses" "$SRC/model" "$SRC/opt" "$SRC/src" 2>/dev/null | grep -q .; then
    bad "ncurses included outside ui/" "$(grep -rlE 'include <n?curses' "$SRC/model" "$SRC/opt" "$SRC/src")"
else
    ok "no ncurses call outside ui/"
fi
if [ $fails -ne 0 ]; then
    echo "# stderr of the sessions:"
    sed 's/^/#   /' "$WORK/stderr.log" | head -60
    echo "# exit codes: $(cat "$WORK/exit.log" 2>/dev/null | tr '\n' ' ')"
fi
echo "1..$n"
[ $fails -eq 0 ]
