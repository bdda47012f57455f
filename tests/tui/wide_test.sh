#!/bin/bash
# Issue 23 at 80x24 and at 200x50 (items 2 and 5): prompts open with the
# value selected and the first character typed replaces it; band edits of
# min or max keep the nominal and asymmetric bands round-trip; the stress
# plot reaches eq. 14's 2.5 m/s; the m log shows a long message whole
# (wrapped), Help wraps its descriptions, the status line and prompt labels
# are not cut; Design names eps_PSD's record and r runs the case's long
# record; wide terminals widen Design, Bands and Model (and the mouse reads
# the geometry drawn); at 80 columns the sensitivity table shows a tiny
# elasticity whole.  Texts wider than 80 columns wrap or shorten, never cut:
# Model's line of the selected parameter, Stacks' line, the sensitivity
# heading and note; Help's descriptions keep one column.  The real binary in a private tmux server, polling the
# screen; the case is the default with an 8 s long record (a short run).
# Prints TAP.  usage: wide_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
. "$(dirname "$0")/lib.sh"
tui_lib_init wide
: > "$WORK/stderr.log"
quit() { keys q; sleep 0.2; keys y; sleep 0.3; }
screen_e() { $T capture-pane -p -e -t so 2>/dev/null; }
selected() { screen_e | grep -qF -- "$(printf '\033[7m')$1"; }
# start_at COLS ROWS ARGS...: a fresh session of that size in WORK
start_at() {
    local c=$1 r=$2
    shift 2
    new_session "$c" "$r" "TERM=xterm-256color LANG=C.UTF-8 $BIN $* 2>>$WORK/stderr.log; echo EXITED \$? >> $WORK/exit.log; sleep 30"
}
# mouse BUTTON X Y (1-based): a press and release as SGR reports
mouse() {
    $T send-keys -t so -H $(printf '\e[<%s;%s;%sM' "$1" "$2" "$3" | od -An -tx1)
    [ "$1" = 0 ] && $T send-keys -t so -H $(printf '\e[<0;%s;%sm' "$2" "$3" | od -An -tx1)
}
# widest: the longest line on the screen (columns, UTF-8 characters)
widest() { screen | LANG=C.UTF-8 awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }'; }
# joined LINES: screen lines FROM-TO (1-based, sed ranges) as one line, runs
# of spaces one: a wrapped text reads as it was written
joined() { screen | sed -n "$1p" | tr '\n' ' ' | tr -s ' '; }
# has_joined LINES TEXT: TEXT is in those lines joined (polled with wait_until)
has_joined() { joined "$1" | grep -qF -- "$2"; }

$BIN case default | sed 's/^  long_record_s = 32.0;/  long_record_s = 8.0;/' > "$WORK/w.cfg"
grep -q "long_record_s = 8.0;" "$WORK/w.cfg" || bad "the test case has no 8 s long record"
# the CLI's eps_PSD of the design at 8 s: what r must show
cli_long=$($BIN eval -c "$WORK/w.cfg" --set excitation.long_record_s=0 --set excitation.record_s=8 2>/dev/null |
    sed -n 's/^  eps_PSD = \([0-9.]*\) .*/\1/p')
long_path="$WORK/$(printf 'a-directory-that-is-not-there-%02d/' $(seq 1 9))case.cfg"
long_msg="$long_path: cannot open: No such file or directory"

# the m log's rows of message NUM joined (wrapped rows have no number)
log_text() {
    screen | awk -v n="$1" '
        $1 == n && !on { on = 1; sub(/^ *[0-9]+ [ !] /, ""); t = $0; next }
        on && /^       [^ ]/ { sub(/^ +/, ""); t = t $0; next }
        on { exit }
        END { print t }' | tr -d ' '
}

checks() { # checks COLS ROWS
    local c=$1 r=$2 sz="$1x$2"
    cp "$WORK/w.cfg" "$WORK/s$c.cfg"
    start_at "$c" "$r" -c "s$c.cfg"
    check "$sz: a session" "eps_PSD = 0.1" 20
    # ---- Design: eps_PSD named with its record, r runs the long record
    if [ "$c" -ge 120 ]; then rec="(2 s record)"; else rec="(2 s)"; fi
    check "$sz: Design names eps_PSD's record $rec" "eps_PSD = 0.1360 ± 0.0069 $rec"
    check "$sz: the long record's line says r runs it" "8 s record"
    keys r
    check "$sz: r: the 8 s record in the background" "eps_PSD at the 8 s record: computing in the background"
    want=$(printf '%.4f' "$cli_long")
    check "$sz: r gives the CLI's eps_PSD at 8 s ($want)" "8 s record: $want ± 0.0040" 120
    keys +
    check "$sz: a design change makes it stale" "8 s record: stale (r again)" 20
    keys -
    # ---- wide layouts use the width; the compact one fits 80 columns
    if [ "$c" -ge 120 ]; then
        check "$sz: Design shows each variable's levels" "1 2 3 [4] 5 6 7 8 9 10"
        check "$sz: the force table's nominal and deviation" "nom. N F-nom %"
        cx=$(screen | grep "v \[m/s\]" | head -1 | LANG=C.UTF-8 awk '{ print index(substr($0, 10), "v [m/s]") + 9 }')
        if [ "$cx" -ge $((c / 2)) ]; then ok "$sz: the compression table from column $cx (half the width)"; else bad "$sz: compression table at $cx"; fi
    else
        if screen | grep -q "nom. N"; then bad "$sz: the wide columns at 80"; else ok "$sz: the compact force table"; fi
    fi
    w=$(widest)
    if [ "$c" -ge 120 ] && [ "$w" -ge 150 ]; then ok "$sz: Design uses the width ($w columns)"
    elif [ "$c" -lt 120 ] && [ "$w" -le "$c" ]; then ok "$sz: Design fits ($w columns)"
    else bad "$sz: Design's widest line $w" "$(screen | sed 's/^/| /')"; fi
    # ---- prompts: the value selected, the first character typed replaces it
    keys F5 j Enter
    check "$sz: the generations prompt opens with 60" "generations: 60"
    if wait_until 5 selected 60; then ok "$sz: 60 is selected"; else bad "$sz: 60 not reversed" "$(screen_e | tail -3 | cat -v)"; fi
    keys 3 0 0
    check "$sz: typing replaces it: 300" "generations: 300"
    if screen | grep -q "generations: 60300"; then bad "$sz: appended (60300)"; else ok "$sz: not 60300"; fi
    keys Enter
    check "$sz: generations 300" "generations  300"
    keys Enter Left 5 Enter
    check "$sz: Left keeps it for editing: 3050" "generations  3050"
    # ---- a prompt label longer than half the line wraps, not cut
    keys F2 Enter
    label="x1 compression disc thickness: value or #level 1..5"
    if wait_until 5 sh -c "$T capture-pane -p -t so | tail -4 | tr '\n' ' ' | tr -s ' ' | grep -qF '$label: 0.2'"; then
        ok "$sz: the Design prompt's label whole ($label)"
    else
        bad "$sz: the prompt label" "$(screen | tail -4)"
    fi
    keys Escape
    # ---- bands: min/max edits keep the nominal; asymmetric round-trip;
    # the mouse picks the cell drawn under it
    keys F3
    check "$sz: Bands" "tol %"
    if [ "$c" -ge 120 ]; then
        check "$sz: Bands' wide columns" "F-nom %  margin N"
        w=$(widest)
        if [ "$w" -ge 120 ]; then ok "$sz: Bands uses the width ($w columns)"; else bad "$sz: Bands $w columns"; fi
        # the cells are 16 columns wide at 200 (11 at 80): the max cell's middle
        mouse 0 $((17 + 16 * 3 + 8)) 4
    else
        mouse 0 $((17 + 11 * 3 + 5)) 4
    fi
    keys Enter
    check "$sz: the click picked the max cell drawn there" "rebound row 1 max N: 220"
    keys 2 3 0 Enter
    check "$sz: max 230 keeps the nominal, says the tolerance" \
        "rebound row 1 max 230 N: nominal 200 N kept, tolerance -10.0/+15.0 %"
    keys C-s
    check "$sz: saved" "saved s$c.cfg"
    # ---- Model: wide shows the range and the meaning
    keys F4
    if [ "$c" -ge 120 ]; then
        check "$sz: Model's range and meaning columns" "[1e+07, 1e+11] Pa      oil bulk modulus K"
    else
        check "$sz: Model" "bulk_modulus_Pa"
        if screen | sed -n '3,5p' | grep -q "oil bulk modulus K"; then bad "$sz: wide Model at 80"; else ok "$sz: the compact Model"; fi
    fi
    # the selected parameter's line under the list: the longest meaning
    # (refine_race's, four lines at 80 columns) whole, its range at the end
    keys / C-u "refine_race" Enter
    check "$sz: / finds refine_race" "refine_race: row"
    about="the refinement races the screened designs by stack pair from record_s over records 4 times longer to long_record_s"
    if wait_until 5 has_joined "$((r - 6)),$((r - 2))" "$about" && has_joined "$((r - 6)),$((r - 2))" "instead of running those within refine_margin_se at the long record allowed yes | no"; then
        ok "$sz: Model's line for refine_race whole, 'allowed yes | no' at its end"
    else
        bad "$sz: Model's refine_race line" "$(screen | tail -7)"
    fi
    w=$(widest)
    if [ "$w" -le "$c" ]; then ok "$sz: Model fits the width ($w)"; else bad "$sz: Model $w columns"; fi
    keys g
    # ---- a long message: the status line wraps, m shows it whole
    keys R
    check "$sz: the open prompt" "open case file:"
    keys C-u "$long_path" Enter
    # 330 characters: three lines at 80 columns end with the mark, two at 200 hold it
    if [ "$c" -ge 200 ]; then
        check "$sz: the status line wraps: the message's end shown" "cannot open: No such file or directory"
    else
        check "$sz: the status line wraps to three lines, then says where the rest is" "... (m: whole)"
        if screen | tail -4 | head -3 | grep -q "^/tmp/\|^$WORK" && screen | tail -4 | head -1 | grep -q "shockopt_wide"; then
            ok "$sz: the message starts on the first of the three lines"
        else
            bad "$sz: the status lines" "$(screen | tail -4)"
        fi
    fi
    keys m
    check "$sz: the m log" "The last 50 messages"
    msgno=$(screen | grep -E "^ +[0-9]+ ! .*a-directory-that" | awk '{ print $1 }' | tail -1)
    got=$(log_text "${msgno:-0}")
    if [ "$got" = "$(echo "$long_msg" | tr -d ' ')" ]; then ok "$sz: m shows the ${#long_msg}-character message whole"; else bad "$sz: the m log's message" "got: $got" "$(screen | sed 's/^/| /')"; fi
    w=$(widest)
    if [ "$w" -le "$c" ]; then ok "$sz: the log fits the width"; else bad "$sz: the log $w columns"; fi
    # ---- Help wraps its descriptions at any width
    keys F1 / "long record" Enter
    check "$sz: Help lists r" "eps_PSD at the case's long record"
    line=$(screen | grep -n "eps_PSD at the case's long record" | head -1 | cut -d: -f1)
    entry=$(screen | sed -n "${line},$((line + 1))p" | tr '\n' ' ' | tr -s ' ')
    if echo "$entry" | grep -qF "eps_PSD at the case's long record (excitation.long_record_s), in the background"; then
        ok "$sz: r's description whole"
    else
        bad "$sz: r's Help description" "$entry"
    fi
    # two rows at 80 columns (the second under the description), one at 200
    rows=1
    screen | sed -n "$((line + 1))p" | grep -qE "^ {20,}[a-z(]" && rows=2
    if [ "$rows" = "$([ "$c" -ge 120 ] && echo 1 || echo 2)" ]; then ok "$sz: it takes $rows row(s)"; else bad "$sz: r's description in $rows rows" "$(screen | sed -n "${line},$((line + 1))p")"; fi
    w=$(widest)
    if [ "$w" -le "$c" ]; then ok "$sz: Help fits the width ($w)"; else bad "$sz: Help $w columns"; fi
    # every description starts in the one column: "Right Left" of
    # "Sensitivity" (the widest keys and screen) too
    keys / C-u "the next / previous output" Enter
    check "$sz: Help lists Sensitivity's Right Left" "Right Left"
    col_of() { screen | grep -F -- "$1" | head -1 | LANG=C.UTF-8 awk -v t="$1" '{ print index($0, t) }'; }
    same_col() { [ -n "$(col_of "the next / previous output")" ] && [ "$(col_of "the next / previous output")" = "$(col_of "delete the entry (not the design's)")" ]; }
    if wait_until 5 same_col; then
        ok "$sz: Sensitivity's description in the column of the others (column $(col_of "the next / previous output"))"
    else
        bad "$sz: Help's description columns" "$(screen | grep -F -e "the next / previous output" -e "delete the entry")"
    fi
    # ---- Stacks: its line above the table whole (2.5 m/s, not "2")
    keys K
    check "$sz: Stacks" "disc stacks, seat outwards"
    if screen | sed -n 2p | grep -qE "stresses at 2\.5 m/s *$"; then ok "$sz: Stacks' stresses at 2.5 m/s whole"; else bad "$sz: Stacks' line 1" "$(screen | sed -n 2p)"; fi
    if [ "$c" -ge 120 ]; then check "$sz: with its reference at $c columns" "disc stacks, seat outwards (model.md 5.2): design"; fi
    # ---- the stress plot reaches 2.5 m/s
    keys F7 Tab Tab
    check "$sz: the stress plot" "critical disc stress vs rod speed" 10
    check "$sz: eq. 14's point" "eq. 14: 1007 MPa at 2.5 m/s"
    last_tick() { screen | grep -B1 "|v| \[m/s\]" | head -1 | awk '{print $NF}'; }
    ticks_end() { awk -v t="$(last_tick)" 'BEGIN { exit !(t >= 2.4 && t <= 2.5) }'; }
    if wait_until 5 ticks_end; then ok "$sz: the speed axis reaches 2.5 m/s (last tick $(last_tick))"; else bad "$sz: the stress axis" "$(screen | tail -5)"; fi
    quit
    # ---- the asymmetric band round-trips through the file
    start_at "$c" "$r" -c "s$c.cfg"
    check "$sz: the saved case reopens" "eps_PSD = 0.1" 20
    keys F3
    if wait_until 5 sh -c "$T capture-pane -p -t so | grep -qE '^ rebound  *1 .* 180  *200  *230  *-10.0/\+15.0 '"; then
        ok "$sz: 180 / 200 / 230, -10.0/+15.0 % after the reopen"
    else
        bad "$sz: reopened row 1" "$(screen | grep '^ rebound  *1 ')"
    fi
    quit
}

checks 80 24
checks 200 50

# ---- numbers are never cut at 80 columns: eps_DF's elasticity to the gas
# pressure (about -3.4e-10) in the sensitivity table
start_at 80 24 -c w.cfg
check "80x24: a session for the sensitivity" "eps_PSD = 0.1" 20
keys z
check "z: the sensitivity of the design" "sensitivity done" 120
el=$(screen | grep "^ gas_pressure " | awk '{print $NF}')
cli=$($BIN sensitivity -c "$WORK/w.cfg" --csv 2>/dev/null | grep "^eps_df,gas_pressure," | awk -F, '{print $NF}')
if awk -v a="$el" -v b="$cli" 'BEGIN { exit !(b != 0 && a / b > 0.95 && a / b < 1.05) }'; then
    ok "80x24: the tiny elasticity whole: $el (the CLI's $cli)"
else
    bad "80x24: elasticity '$el' against the CLI's $cli" "$(screen | grep '^ gas_pressure ')"
fi
# the note under the table whole (two lines at 80 columns), above the status line
if has_joined "18,22" "S1 Saltelli, ST Jansen, 512 base samples, seed 1; elast. d ln y/d ln p at nominal"; then
    ok "80x24: the sensitivity note whole"
else
    bad "80x24: the sensitivity note" "$(screen | sed -n 18,23p)"
fi
# the last output, a band force's: its heading wraps onto the line above
keys Left
check "80x24: Left: the last output" "compression force at"
if wait_until 5 has_joined "2,3" "(Left/Right: output 14 of 14)"; then ok "80x24: its heading whole"; else bad "80x24: the heading" "$(screen | sed -n 2,4p)"; fi
w=$(widest)
if [ "$w" -le 80 ]; then ok "80x24: Sensitivity fits the width ($w)"; else bad "80x24: Sensitivity $w columns"; fi
quit

if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; then
    bad "sanitizer report" "$(head -40 "$WORK/stderr.log")"
else
    ok "no sanitizer or leak report from these sessions"
fi
echo "1..$n"
[ $fails -eq 0 ]
