#!/bin/bash
# Issue 23 item 1 in the TUI, at 80x24 and at 200x50: two designs pinned
# from Pareto (p) drawn on the force, PSD, stress and s-N plots, each named
# in the legend with its own glyph (^, v) in the plot; the reference's
# spectrum on the PSD plot; C changing the reference the legends name; d on
# the PSD plot (L - L_ref); b zooming the force plot to the band
# velocities; Pareto marking the case's named designs (#: 19 on the front
# in the table and the projection, 3 and 14 off it on the projection); at
# 80x24 each of a 3-objective front's three projections labels two x and y
# ticks or more, and Optimize plots the front only where it has the lines.  A tiny quasi-static front (40 x 30, under a second) and a
# 3-objective one (20 x 5) read with tui --run; the real binary in a private
# tmux server, polling the screen.  Prints TAP.
# usage: overlay_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
. "$(dirname "$0")/lib.sh"
tui_lib_init overlay
: > "$WORK/stderr.log"
quit() { keys q; sleep 0.2; keys y; sleep 0.3; }

# the front: 19 (3 7 3 4 1 8) and one more design
$BIN case default | sed 's/^  population = 60;/  population = 40;/; s/^  generations = 60;/  generations = 30;/; s/^  no_psd = false;/  no_psd = true;/' > "$WORK/qs.cfg"
(cd "$WORK" && $BIN optimize -c qs.cfg --out front 2>/dev/null) || bad "the front's run"
designs=$(grep -v '^#' "$WORK/front/pareto.csv" | tail -n +2 | wc -l)
if [ "$designs" -ge 2 ]; then ok "a front of $designs designs"; else bad "the front has $designs designs" "$(cat "$WORK/front/pareto.csv")"; fi

# plot_glyphs G LEGEND_TEXT: the cells holding G in the plot's data rows
# (below the legend row holding LEGEND_TEXT, above the x axis)
plot_glyphs() {
    screen | awk -v g="$1" -v t="$2" 'on && /\+--/ { exit } on { n += split($0, a, g) - 1 } index($0, t) { on = 1 } END { print n + 0 }'
}
# glyphs_at_least G LEGEND_TEXT N: G drawn N times or more (polled)
glyphs_at_least() { [ "$(plot_glyphs "$1" "$2")" -ge "$3" ]; }
check_glyphs() { # check_glyphs NAME G LEGEND_TEXT N [SECONDS]
    if wait_until "${5:-10}" glyphs_at_least "$2" "$3" "$4"; then
        ok "$1 ($(plot_glyphs "$2" "$3") cells)"
    else
        bad "$1: $(plot_glyphs "$2" "$3") cells of $2" "$(screen | sed 's/^/| /')"
    fi
}
# the last x tick of the plot (the row below the axis)
last_tick() { screen | awk '/^ *\+\+?-/ { getline; print $NF; exit }'; }

overlay_checks() { # overlay_checks COLS ROWS
    local size=$1x$2
    new_session "$1" "$2" "LANG=C.UTF-8 $BIN tui -c qs.cfg --run $WORK/front 2>>$WORK/stderr.log; echo EXITED \$? >> $WORK/exit.log; sleep 30"
    check "$size: tui --run on the front" "attached to $WORK/front" 20
    keys F6
    check "$size: Pareto's table" "ranked by Minkowski" 10
    # row R of the table ends with mark M (a regex) and TEXT
    row_is() { screen | grep -qE "^ +$1 .*  $2 ?$3\$"; }
    check_row() { # check_row NAME R M TEXT
        if wait_until 10 row_is "$2" "$3" "$4"; then ok "$1"; else bad "$1" "$(screen | sed 's/^/| /')"; fi
    }
    check_row "$size: the table marks the case's design 19 (#, its name)" 1 '#' ' 19'
    check "$size: the projection's legend names it and 3, 14 (off the front)" "# named 19 3 14"
    check_glyphs "$size: 3 and 14 marked on the projection (19 under the selection)" '#' "# named 19 3 14" 2
    keys p
    check "$size: p pins the selected row, 19" "pinned 19 (^ on the plots; for this session)"
    local second
    second=$(screen | awk '$1 == 2 && NF >= 9 { printf "[%s %s %s %s %s %s]", $4, $5, $6, $7, $8, $9; exit }')
    keys j p
    check "$size: p on row 2 pins $second" "pinned $second (v on the plots"
    check "$size: the list of pins" "pinned:  ^ 19  v $second"
    check_row "$size: the table marks pin 19 with ^" 1 '\^' ' 19'
    check_row "$size: and pin $second with v" 2 v ''
    keys F7
    check "$size: Plots lists the pins" "pinned:  ^ 19  v $second" 10
    check "$size: force plot" "damping force vs rod velocity" 10
    check "$size: the force legend names pin 19 with ^" "⠒^ design 19"
    check "$size: and $second with v" "⠒v design $second"
    check "$size: and the reference" "⠒o reference 19"
    check_glyphs "$size: ^ on the force plot" '^' "design $second" 3
    check_glyphs "$size: v on the force plot" 'v' "design $second" 3
    keys Tab
    check "$size: PSD plot" "rod acceleration A_f vs target" 10
    check "$size: the PSD legend names the reference" "⠒o reference 19"
    check "$size: the PSD legend names the pins" "⠒v design $second"
    check_glyphs "$size: the pins' spectra drawn (v)" 'v' "design $second" 3 60
    check_glyphs "$size: the reference's spectrum drawn (o)" 'o' "design $second" 3 60
    keys d
    check "$size: d on the PSD plot: L - L_ref" "rod acceleration A_f less the reference 19's" 10
    check "$size: the reference is the zero line" "reference 19 (0)"
    keys d Tab
    check "$size: stress plot" "critical disc stress vs rod speed" 10
    check "$size: the stress legend names the pins" "⠒v design $second"
    check "$size: and the reference" "⠒o reference 19"
    check_glyphs "$size: v on the stress plot" 'v' "design $second" 3
    keys Tab
    check "$size: s-N plot" "s-N curve with the design's critical disc" 10
    check "$size: the s-N legend names pin 19" "^ design 19"
    check "$size: and $second" "v design $second"
    check_glyphs "$size: v on the s-N plot" 'v' "design $second" 1
    # the reference picker: the legends name the new one
    keys C 3 Enter n
    check "$size: C 3 for the session" "comparing with 3 for this session" 10
    check "$size: the s-N legend's reference is 3" "o reference 3"
    keys Tab Tab
    check "$size: the PSD legend's reference is 3" "⠒o reference 3" 10
    check_glyphs "$size: 3's spectrum drawn" 'o' "design $second" 3 60
    # the zoom: b on any plot shows the force plot at the band velocities
    keys b
    check "$size: b says the zoom" "force plot zoomed to the band velocities: +-1.73 m/s" 10
    check "$size: the title says it" "(compression < 0), band velocities"
    check "$size: the force legend's reference is 3 too" "⠒o reference 3"
    zoomed() { awk -v t="$(last_tick)" 'BEGIN { exit !(t > 1 && t < 1.73) }'; }
    if wait_until 5 zoomed; then ok "$size: the velocity axis ends at $(last_tick) m/s"; else bad "$size: zoomed axis" "$(screen | sed 's/^/| /')"; fi
    keys b
    check "$size: b again: all of it" "force plot: +-2 m/s (b zooms to the band)" 10
    whole() { [ "$(last_tick)" = 2 ]; }
    if wait_until 5 whole; then ok "$size: the axis ends at 2 m/s again"; else bad "$size: whole axis" "$(screen | sed 's/^/| /')"; fi
    # p on Plots pins a design of the case by name
    keys p 1 4 Enter
    check "$size: p 14 pins the case's design 14" "pinned 14 (% on the plots" 10
    check "$size: the legend names it" "design 14"
    keys F6
    check "$size: Pareto marks pin 14 off the front with its glyph" "% 14" 10
    check_glyphs "$size: % on the projection" '%' "% 14" 1
    keys x
    check "$size: x unpins" "3 pinned designs unpinned" 10
    check "$size: no pins listed" "pinned: none"
    quit
}
overlay_checks 80 24
overlay_checks 200 50

# ---- the three projections of a 3-objective front at 80x24, 25 columns
# each: every axis labels two ticks or more.  The eps_DF-eps_S one grows
# its range to hold 3 and 14 (off the front): a start a hair off 0 once
# gave a long end label that left room for one tick ("2" alone), and a
# 1-2-5 step for two ticks left one ("0.0014", "0.115").
$BIN case default | sed 's/^  population = 60;/  population = 20;/; s/^  generations = 60;/  generations = 5;/; s/^  long_record_s = 32.0;/  long_record_s = 0.0;/' > "$WORK/t3.cfg"
(cd "$WORK" && $BIN optimize -c t3.cfg --out front3 2>/dev/null) || bad "the 3-objective front's run"
new_session 80 24 "LANG=C.UTF-8 $BIN tui -c t3.cfg --run $WORK/front3 2>>$WORK/stderr.log; echo EXITED \$? >> $WORK/exit.log; sleep 30"
check "80x24: tui --run on a 3-objective front" "attached to $WORK/front3" 20
keys F6
check "80x24: its projections, 3 and 14 off the front" "# named 19 3 14" 10
# the x tick labels of plot k (columns 2 + 26k on, 25 wide), as words
x_labels() { screen | awk -v k="$1" '/\+--.*\+--.*\+--/ { getline; print substr($0, 2 + k * 26, 25); exit }'; }
# the y tick labels of plot k: the numbers before its axis ('|' or '+')
y_labels() { screen | awk -v k="$1" '/\+--.*\+--.*\+--/ { exit } { s = substr($0, 2 + k * 26, 25); if (match(s, /^ *[-0-9.e]+\+/)) n++ } END { print n + 0 }'; }
for k in 0 1 2; do
    name=$(echo "eps_DF-eps_PSD eps_DF-eps_S eps_PSD-eps_S" | cut -d' ' -f$((k + 1)))
    if [ "$(x_labels $k | wc -w)" -ge 2 ] && ! x_labels $k | grep -q "e-"; then
        ok "80x24: $name: x ticks labelled:$(x_labels $k | tr -s ' ')"
    else
        bad "80x24: $name: x tick labels '$(x_labels $k)'" "$(screen | head -14 | sed 's/^/| /')"
    fi
    if [ "$(y_labels $k)" -ge 2 ]; then ok "80x24: $name: $(y_labels $k) y ticks labelled"; else bad "80x24: $name: $(y_labels $k) y tick labels" "$(screen | head -14 | sed 's/^/| /')"; fi
done
# ---- Optimize's "front so far": at 80x24 six lines are left, two data rows
# and no y tick: it says where the front is plotted instead; from 80x28 on
# (PLOT_READABLE_H, 10 lines) the plot, its y ticks and its x label
keys F5
check "80x24: Optimize says the plot needs 4 more lines" "front so far: 1 design; F6 Pareto plots it (here it needs 4 more lines)"
if screen | grep -q "eps_S *front so far"; then bad "80x24: a 6-line front plot" "$(screen | sed 's/^/| /')"; else ok "80x24: no 6-line plot"; fi
$T resize-window -t so -x 80 -y 28
check "80x28: the front plotted" "front so far  o eps_PSD low"
opt_y_ticks() { screen | grep -cE '^ *[0-9.]+\+'; }
opt_plot_whole() { [ "$(opt_y_ticks)" -ge 2 ] && screen | sed -n '25p' | grep -q "^ *eps_DF *$"; }
if wait_until 5 opt_plot_whole; then ok "80x28: $(opt_y_ticks) y ticks, eps_DF above the status line"; else bad "80x28: the front plot" "$(screen | sed 's/^/| /')"; fi
$T resize-window -t so -x 80 -y 24
quit

if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; then
    bad "sanitizer report" "$(head -40 "$WORK/stderr.log")"
else
    ok "no sanitizer or leak report from these sessions"
fi
echo "1..$n"
[ $fails -eq 0 ]
