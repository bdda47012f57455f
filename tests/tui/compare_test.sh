#!/bin/bash
# End-to-end tests of issue 23 in the TUI at 80x24: prompts that open with
# their value selected (the first character typed replaces it, editing keys
# keep it), band edits of min or max that keep the nominal (eq. 11's target)
# and round-trip asymmetric bands through the case file; the reference kept
# on save and picked with C; the plots (also at 200x50): the reference's own
# glyph, the stress plot to eq. 14's 2.5 m/s, F - F_ref.  The real binary in
# a private tmux server, polling the screen.  Prints TAP.
# usage: compare_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
SRC=$2
. "$(dirname "$0")/lib.sh"
tui_lib_init compare
: > "$WORK/stderr.log"
quit() { keys q; sleep 0.2; keys y; sleep 0.3; }
# the screen with its attributes (reverse video is ESC[7m)
screen_e() { $T capture-pane -p -e -t so 2>/dev/null; }
# selected TEXT: TEXT is drawn reversed on the screen
selected() { screen_e | grep -qF -- "$(printf '\033[7m')$1"; }

# ---- prompts: the value is selected, typing replaces it
$BIN case default > "$WORK/p.cfg"
start -c p.cfg
check "a session for the prompts" "eps_PSD = 0.1" 20
keys F5
check "Optimize screen" "NSGA-II settings"
keys j Enter
check "the generations prompt opens with the case's value" "generations: 60"
if wait_until 5 selected 60; then ok "the value is drawn selected (reversed)"; else bad "60 not reversed" "$(screen_e | tail -3 | cat -v)"; fi
keys 3 0 0
check "the first character typed replaces the value" "generations: 300"
if screen | grep -q "generations: 60300"; then bad "typed text appended to the value" "$(screen | tail -3)"; else ok "not appended (60300)"; fi
if selected 300; then bad "the typed text is still drawn selected"; else ok "typed text is not selected"; fi
keys Enter
check "generations set to 300" "generations  300"
keys Enter Left 5 Enter
check "Left keeps the value for editing: 30|0 + 5" "generations  3050"
keys Enter End 0 Enter
check "End keeps it: 3050 + 0" "generations  30500"
keys Enter Home BSpace Delete 4 Enter
check "Home, Delete keep it: 4 for the first digit" "generations  40500"
keys Enter BSpace BSpace BSpace 2 Enter
check "Backspace keeps it: 40500 - 3 digits + 2" "generations  402"
keys Enter 7 Escape
check "Esc after typing cancels" "cancelled"
check "the value is unchanged" "generations  402"
keys Enter Enter
check "Enter alone accepts the value as it is: no edit" "unchanged"
check "and keeps it" "generations  402"
# a second / search is the new text, not the last one with it appended
keys F4 / gas_pressure Enter
check "/ finds gas_pressure on the Model list" "/gas_pressure: row"
keys / record Enter
check "a second / searches the text typed alone" "/record: row"
if screen | grep -q "gas_pressurerecord"; then bad "the second search appended" "$(screen | tail -3)"; else ok "no gas_pressurerecord"; fi
keys / Enter
check "/ Enter searches the last text again" "/record: row"
quit

# ---- band edits keep the nominal (eq. 11's target); asymmetric bands round-trip
$BIN case default > "$WORK/b.cfg"
start -c b.cfg
check "a session for the band edits" "eps_PSD = 0.1" 20
keys F3
check "Bands screen" "tol %"
row1() { screen | grep "^ rebound  *1 "; }
keys l l l Enter
check "the max prompt opens with 220 selected" "rebound row 1 max N: 220"
keys 2 3 0 Enter
check "max 230: the nominal is kept and the new tolerance said" \
    "rebound row 1 max 230 N: nominal 200 N kept, tolerance -10.0/+15.0 %"
# the signed eps_DF (eq. 11) measures from min and max: its target is the
# middle, which an asymmetric band moves off the nominal (found by review)
check "an asymmetric band: where eq. 11 aims is said" "aims at 205"
if row1 | grep -q " 180  *200  *230 -10.0/+15.0 "; then ok "the row: 180 / 200 / 230, -10.0/+15.0 %"; else bad "row 1 after max 230" "$(row1)"; fi
keys h h Enter 2 0 5 Enter
check "a min above the nominal is refused, not a moved nominal" \
    "refused: rebound band row 1: min 205 N above the nominal 200 N"
keys C-s
check "Ctrl-S saves the case" "saved b.cfg"
if grep -q "velocity_m_per_s = 0.13; min_N = 180.0; *nominal_N = 200.0; *max_N = 230.0;" "$WORK/b.cfg"; then
    ok "the file has 180 / 200 / 230"
else
    bad "saved band row" "$(grep -m1 "velocity_m_per_s = 0.13" "$WORK/b.cfg")"
fi
if $BIN case check "$WORK/b.cfg" >/dev/null 2>&1; then ok "the saved case checks"; else bad "case check b.cfg" "$($BIN case check "$WORK/b.cfg" 2>&1)"; fi
quit
start -c b.cfg
check "the saved case reopens" "eps_PSD = 0.1" 20
keys F3
check "Bands screen of the reopened case" "tol %"
if wait_until 5 sh -c "$T capture-pane -p -t so | grep -q '^ rebound  *1 .* 180  *200  *230 -10.0/+15.0 '"; then
    ok "the asymmetric band round-trips: 180 / 200 / 230, -10.0/+15.0 %"
else
    bad "reopened row 1" "$(row1)"
fi
keys l l l l Enter
check "the tol prompt holds both sides" "rebound row 1 tol %: -10/+15"
keys Enter
check "Enter keeps the asymmetric band" "rebound row 1 updated: 180 / 200 / 230 N, tolerance -10.0/+15.0 %"
keys h h Enter 2 1 0 Enter
check "nominal 210: each side keeps its per cent" "rebound row 1 updated: 189 / 210 / 241.5 N, tolerance -10.0/+15.0 %"
keys l l Enter - 8 / + 1 2 Enter
check "tol -8/+12: an asymmetric band typed" "rebound row 1 updated: 193.2 / 210 / 235.2 N, tolerance -8.0/+12.0 %"
keys Enter 5 Enter
check "tol 5: symmetric again" "rebound row 1 updated: 199.5 / 210 / 220.5 N, tolerance ±5.0 %"
keys Enter x Enter
check "a tolerance that is not one is refused" "refused: rebound band row 1: 'x' is not a tolerance"
quit

# ---- the reference: saving keeps it; C picks the design compared with,
# for the session or (y) as the case's reference_design
$BIN case default > "$WORK/r.cfg"
refline() { grep -o '^reference_design = "[^"]*";' "$WORK/r.cfg"; }
start -c r.cfg
check "a session for the reference" "eps_PSD = 0.1" 20
check "Design says what Δ ref is against" "Δ ref: against 19 (the case's reference_design"
keys j j j +
check "x4 = 5 discs" "design [3 7 3 5 1 8]"
check "Δ ref against #19: +21.4 N at 0.13 m/s" "+21.4"
keys C-s
check "Ctrl-S saves" "saved r.cfg"
if [ "$(refline)" = 'reference_design = "19";' ]; then ok "saving keeps reference_design 19"; else bad "reference_design after save" "$(refline)"; fi
if grep -q '{ name = "edited"; levels = \[3, 7, 3, 5, 1, 8\]; note = "saved from the TUI"; }' "$WORK/r.cfg"; then
    ok "the design on screen is kept as \"edited\""
else
    bad "no edited design" "$(grep -n edited "$WORK/r.cfg")"
fi
check "after the save Δ ref is still against 19" "Δ ref: against 19"
quit
start -c r.cfg
check "the saved case reopens" "eps_PSD = 0.1" 20
check "on the design saved (edited)" "design [3 7 3 5 1 8]"
check "compared with 19 still: +21.4 N" "+21.4"
keys C
check "C: the prompt holds the design compared with" "compare with: 19"
check "and lists the case's designs" "a design of the case: 19 3 14 edited; . = the design on screen"
keys 1 4 Enter
check "C 14 asks whether it is the case's too" "comparing with 14; make it the case's reference_design too? (y = yes, n = no)"
keys n
check "n: for the session only" "comparing with 14 for this session (reference_design stays 19)"
check "Design says so" "Δ ref: against 14 (this session"
if screen | grep "^ 0.13 " | grep -q "+21.4"; then bad "Δ ref still against 19" "$(screen | grep '^ 0.13 ')"; else ok "Δ ref is against 14 now"; fi
if screen | grep -q "(modified)"; then bad "a session choice marked the case modified"; else ok "the session choice is no case edit"; fi
keys F7
check "Plots: the reference curve is 14" "reference 14" 10
keys F2 C-s
check "Ctrl-S saves again" "saved r.cfg"
if [ "$(refline)" = 'reference_design = "19";' ]; then ok "the session's reference is not saved"; else bad "reference_design saved without asking" "$(refline)"; fi
keys C 1 4 Enter
check "C 14 again" "make it the case's reference_design too?"
keys y
check "y: the case's reference_design" "reference_design = 14 (saved with the case)"
check "a case edit" "(modified)"
check "compared with the case's reference 14" "Δ ref: against 14 (the case's reference_design"
keys C-s
check "saved with it" "saved r.cfg"
if [ "$(refline)" = 'reference_design = "14";' ]; then ok "reference_design = \"14\" in the file"; else bad "reference_design not saved" "$(refline)"; fi
keys u
check "undo: reference_design 19 again" "Δ ref: against 19 (the case's reference_design"
keys C . Enter
check "C .: the design on screen" "comparing with [3 7 3 5 1 8]; make it the case's reference_design too?"
keys y
check "y pins it in the case as \"compared\"" "reference_design = compared (saved with the case)"
check "Δ ref against itself: +0.0" "Δ ref: against compared"
if screen | grep "^ 0.13 " | grep -q " +0.0  0.13 .* +0.0$"; then ok "+0.0 in both directions"; else bad "Δ ref against the pinned design" "$(screen | grep '^ 0.13 ')"; fi
keys C nonsense Enter
check "a name that is no design is refused" "'nonsense' is not a design of the case (19 3 14 edited compared;"
keys F4 G Enter
check "Model lists reference_design with its value" 'reference_design text: "compared"'
keys Enter
check "Enter on the value as shown keeps it: no edit" "unchanged"
keys Enter 9 9 Enter
check "a reference that is no design is refused by the loader's rule" \
    "reference_design: \"99\" is not a design in 'designs'"
if screen | grep -q "edited case:"; then bad "the message names a line of a text no one saw" "$(screen | tail -3)"; else ok "no 'edited case:LINE' in the message"; fi
quit

# ---- plots: the reference's own glyph, the stress plot to 2.5 m/s, F - F_ref
plot_checks() { # plot_checks SIZE
    local size=$1
    $T resize-window -t so -x "${size%x*}" -y "${size#*x}"
    keys F7
    check "$size: the force plot" "damping force vs rod velocity" 10
    check "$size: the reference's legend sample is its line and its glyph" "⠒o reference 19"
    check "$size: the band's too" "⠒+ band min/max"
    local top=$(screen | grep -n "reference 19" | head -1 | cut -d: -f1)
    # the plot's rows: below the legend, above the message line and the key bar
    local os=$(screen | sed -n "$((top + 1)),$((${size#*x} - 2))p" | tr -cd 'o' | wc -c)
    if [ "$os" -ge 5 ]; then ok "$size: the reference curve carries o ($os)"; else bad "$size: $os o glyphs on the plot" "$(screen | sed 's/^/| /')"; fi
    keys d
    check "$size: d shows F - F_ref" "force less the reference 19's" 10
    check "$size: the reference is the zero line" "reference 19 (0)"
    keys d
    check "$size: d again: the forces" "damping force vs rod velocity" 10
    keys Tab Tab
    check "$size: the stress plot" "critical disc stress vs rod speed" 10
    check "$size: eq. 14's point in the legend" "eq. 14: 1007 MPa at 2.5 m/s"
    # the axis reaches 2.5 m/s: its last tick is 2.4 or 2.5 (1-2-5 steps), and
    # eq. 14's point at 2.5 m/s is drawn (it is off a 2 m/s axis)
    last_tick() { screen | grep -B1 "|v| \[m/s\]" | head -1 | awk '{print $NF}'; }
    ticks_end() { awk -v t="$(last_tick)" 'BEGIN { exit !(t >= 2.4 && t <= 2.5) }'; }
    if wait_until 5 ticks_end; then ok "$size: the speed axis reaches 2.5 m/s (last tick $(last_tick))"; else bad "$size: the stress axis" "$(screen | tail -5)"; fi
    local leg=$(screen | grep -n "eq. 14: " | head -1 | cut -d: -f1)
    if screen | sed -n "$((leg + 1)),\$p" | grep -q "@"; then ok "$size: eq. 14's point is on the plot"; else bad "$size: no @ on the stress plot" "$(screen | sed 's/^/| /')"; fi
    keys Tab Tab
}
start
check "a session for the plots" "eps_PSD = 0.1" 20
plot_checks 80x24
plot_checks 200x50
$T resize-window -t so -x 80 -y 24
keys C 1 4 Enter n
check "compared with 14" "comparing with 14 for this session"
keys F7
check "the force plot's reference is 14, with its glyph" "⠒o reference 14" 10
keys d
check "F - F_ref against 14" "force less the reference 14's" 10
quit

# ---- the run's status has its own place in the header: with a long screen
# name and "(modified)" it was drawn over the levels ("| desi optimizing")
$BIN case default | sed 's/^  no_psd = false;/  no_psd = true;/; s/stall_generations = 100;/stall_generations = 100000;/' > "$WORK/h.cfg"
start -c h.cfg
check "a session for the header" "design [3 7 3 4 1 8]" 20
keys F5 j Enter 1 9 9 9 9 Enter
check "an edit: (modified)" "(modified)"
keys s
check "a run is going" "optimizing gen" 20
header_ok() { screen | head -1 | grep -qE "\(modified\) \| design \[3 7 3 4 1 8\] +optimizing gen [0-9]+ . *$"; }
for k in F1 F2 F3 F4 F5 F6 F7 m z; do
    keys $k
    if wait_until 5 header_ok; then
        ok "header ($k): the levels, (modified) and the run's status each whole"
    else
        bad "header ($k) overwritten" "$(screen | head -1)"
    fi
done
keys F5 x
check "x stops the run" "cancelled after generation" 30
quit

# ---- numbers are never cut at 80 columns: the sensitivity table's
# elasticity of eps_DF to the gas pressure, -3.43e-10, was "-3.43e-1"
start
check "a session for the sensitivity table" "eps_PSD = 0.1" 20
keys z
check "z: the sensitivity of #19" "sensitivity done" 120
gas=$(screen | grep "^ gas_pressure ")
cli=$($BIN sensitivity --csv 2>/dev/null | grep "^eps_df,gas_pressure," | awk -F, '{print $NF}')
el=$(echo "$gas" | awk '{print $NF}')
if awk -v a="$el" -v b="$cli" 'BEGIN { exit !(b != 0 && a / b > 0.95 && a / b < 1.05) }'; then
    ok "the elasticity is shown whole: $el (the CLI's $cli)"
else
    bad "elasticity '$el' against the CLI's $cli" "$gas"
fi
if screen | sed -n '5,18p' | awk 'length($0) >= 80 { exit 1 }'; then ok "the table's rows fit 80 columns"; else bad "a row is cut" "$(screen | sed -n '5,18p')"; fi
if screen | grep "scatter parameter" | grep -q " elast\.$"; then ok "the heading is whole"; else bad "the heading is cut" "$(screen | grep 'scatter parameter')"; fi
quit

if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; then
    bad "sanitizer report" "$(head -40 "$WORK/stderr.log")"
else
    ok "no sanitizer or leak report from these sessions"
fi
echo "1..$n"
[ $fails -eq 0 ]
