#!/bin/bash
# End-to-end tests of the TUI (second file: issue 9's multi-fidelity front,
# settings saved with the case, export headers, path completion, prompt
# history): the real binary in a private tmux server, polling the screen.
# Prints TAP.  usage: tui2_test.sh SHOCKOPT_BINARY SOURCE_DIR
set -u
BIN=$1
SRC=$2
. "$(dirname "$0")/lib.sh"
tui_lib_init tui2
quit() { keys q; sleep 0.2; keys y; sleep 0.3; }
: > "$WORK/stderr.log"

# issue 9 in the TUI: after the last generation the front's contenders are
# re-run at the long record, as `shockopt optimize` does, and the Pareto
# screen shows the long-record eps_PSD, the CLI's pareto.csv values
$BIN case default | sed 's/long_record_s = 32.0;/long_record_s = 8.0;/; s/population = 60;/population = 40;/; s/generations = 60;/generations = 10;/; s/^  seed = 1;$/  seed = 3;/' > "$WORK/mf.cfg"
sed -n '/^optimizer/,/}/p' "$WORK/mf.cfg" | grep -q "seed = 3;" || bad "the test case has optimizer.seed 3" "$(grep -n seed "$WORK/mf.cfg")"
$BIN optimize -c "$WORK/mf.cfg" --out "$WORK/cli-run" 2>/dev/null
cli_top=$(grep -v '^#' "$WORK/cli-run/pareto.csv" | sed -n 2p)
cli_levels=$(echo "$cli_top" | cut -d, -f4-9 | tr ',' ' ')
cli_psd=$(echo "$cli_top" | cut -d, -f17)
cli_rec=$(echo "$cli_top" | cut -d, -f23)
[ "$cli_rec" = 8 ] && ok "the CLI's front is from the 8 s record" || bad "CLI pareto.csv psd_record_s '$cli_rec'" "$cli_top"
start -c mf.cfg
check "a case with long_record_s = 8 opens" "eps_PSD = 0.1" 20
keys F5 s
check "the run ends with the long-record re-evaluation" "refined: " 120
# (the refine's note can show a moment before the Run line says how the run
# ended: wait for that too, as the clean clone's CI under load showed)
check "Optimize says how the run ended" "Run: generation limit after generation 10" 30
# at 80 columns Optimize's Run line wraps, never cut: the refine's words to
# their end ("... on the front")
whole_screen() { screen | tr '\n' ' ' | tr -s ' '; }
if whole_screen | grep -qE "Run: generation limit after generation 10, [0-9]+ unique evaluations; refined: [0-9]+ of [0-9]+ feasible re-run at 8 s, [0-9]+ on the front generation 10"; then
    ok "Optimize's Run line whole (wrapped)"
else
    bad "Optimize's Run line" "$(screen | sed -n 10,14p)"
fi
keys F6
check "Pareto says the front's eps_PSD is the long record's" "eps_PSD at the 8 s record: the front re-evaluated" 10
if whole_screen | grep -qE "eps_PSD at the 8 s record: the front re-evaluated \([0-9]+ feasible screened at 2 s\)"; then
    ok "that line whole at 80 columns"
else
    bad "Pareto's record line" "$(screen | grep -A1 'eps_PSD at the 8 s record')"
fi
row=$(screen | grep "^    1 ")
tui_psd=$(echo "$row" | awk '{print $11}')
want=$(printf '%.4g' "$cli_psd")
if echo "$row" | grep -q "$(echo $cli_levels | sed 's/ /  */g')" && [ "$tui_psd" = "$want" ]; then
    ok "first row: the CLI's top design [$cli_levels] with its 8 s eps_PSD $want"
else
    bad "the TUI's first row differs from the CLI's pareto.csv" "tui: $row" "cli: $cli_levels eps_psd $want"
fi
rundir=$(ls -d "$WORK"/shockopt-tui-* 2>/dev/null | head -1)
auto=$(grep -v '^#' "$rundir/pareto.csv" 2>/dev/null | sed -n 2p | cut -d, -f17,23)
if [ "$auto" = "$cli_psd,8" ]; then ok "the autosaved pareto.csv has the CLI's eps_PSD and psd_record_s 8"; else bad "autosaved front: '$auto'" "cli: $cli_psd,8"; fi
# the TUI's files carry the CLI's '#' header lines (study/records: one writer)
digest() { sed -n 's/^# case: .*, digest \([0-9a-f]*\)$/\1/p' "$1"; }
cli_digest=$(digest "$WORK/cli-run/pareto.csv")
if head -1 "$rundir/pareto.csv" | grep -q "^# shockopt .* tui optimize$" && [ -n "$cli_digest" ] &&
    [ "$(digest "$rundir/pareto.csv")" = "$cli_digest" ] &&
    [ "$(grep '^# settings\|^# seed' "$rundir/pareto.csv")" = "$(grep '^# settings\|^# seed' "$WORK/cli-run/pareto.csv")" ]; then
    ok "the autosaved pareto.csv: '# shockopt', the case digest $cli_digest, optimize's seed and settings lines"
else
    bad "autosaved header differs from optimize's" "$(head -5 "$rundir/pareto.csv")" "---" "$(head -5 "$WORK/cli-run/pareto.csv")"
fi
keys E Enter
check "E exports curves.csv and pareto.csv" "wrote ./curves.csv and pareto.csv"
for f in curves.csv pareto.csv; do
    if head -1 "$WORK/$f" | grep -q "^# shockopt .* tui export$" && [ "$(digest "$WORK/$f")" = "$cli_digest" ]; then
        ok "exported $f starts with '# shockopt' and names the case digest"
    else
        bad "exported $f header" "$(head -5 "$WORK/$f")"
    fi
done
if grep -q "^# design: \[3 7 3 4 1 8\]$" "$WORK/curves.csv" && grep -qx "velocity_m_per_s,force_N,dp_bar,dp_junction_bar,lift_mm,stress_MPa,flow_l_per_min,p_rebound_bar,p_compression_bar" "$WORK/curves.csv"; then
    ok "curves.csv names the design, then its column header"
else
    bad "curves.csv header" "$(head -6 "$WORK/curves.csv")"
fi
quit

# a refine stopped with x keeps the short-record front and says so
$BIN case default | sed 's/population = 60;/population = 40;/; s/generations = 60;/generations = 6;/; s/long_record_s = 32.0;/long_record_s = 200.0;/' > "$WORK/slow.cfg"
start -c slow.cfg
check "a case with a 200 s long record opens" "eps_PSD = 0.1" 20
keys F5 s
check "the refine shows its progress" "REFINING" 120
check "the header shows it too" "refining " 5
keys x
check "x stops the refine, the short front is kept" "refine cancelled: the 2 s front is kept" 60
keys F6
check "Pareto: the 2 s record's values" "eps_PSD at the 2 s record (short: not re-evaluated; refine cancelled" 10
quit

# (400 s: a refine long enough to stop with x, each contender's run short
# enough that x's cancel, between runs, comes soon under ASan too: 1000 s
# made the test 88 s there)
# a run of another case followed through its refine: the REFINING line's
# records are the run's case's (400 s, not this case's 32 s) and its elapsed
# time goes on (found by review: both the TUI's case's, the time standing still)
# (the population and generations on the run's command line: they are in no
# case file, and the run's column shows them from its progress.cfg, found by
# review: it showed the run's case file's 60 and 60)
$BIN case default | sed 's/long_record_s = 32.0;/long_record_s = 400.0;/' > "$WORK/other.cfg"
$BIN case default > "$WORK/mine.cfg"
(cd "$WORK" && $BIN optimize -c other.cfg --pop 40 --gens 6 --detach --out "$WORK/other-run" >/dev/null 2>&1) || bad "the other case's run did not start"
start -c mine.cfg --run "$WORK/other-run"
check "a TUI of another case follows its run" "attached to $WORK/other-run" 20
keys F5
check "the run's refine on Optimize" "REFINING" 60
# the settings block: this case's (which Enter edits) and the run's own
# (found by review: only this case's, shown as if they were the run's)
if screen | grep -q "NSGA-II settings: this case's (Enter edits) *the run's (its own case)" &&
    screen | grep -qE "^   population   60 +40 *$" && screen | grep -qE "^   generations  60 +6 *$" &&
    screen | grep -qE "^   refine       contenders to 32 s +contenders to 400 s *$"; then
    ok "Optimize shows the run's settings (population 40, generations 6, refine to 400 s) beside this case's"
else
    bad "Optimize's settings block for another case's run" "$(screen | sed -n 2,10p)"
fi
refine_line() { whole_screen | grep -qE "Run: REFINING [0-9]+/[0-9]+ contenders at 400 s \(x stops: the 2 s front is kept\)"; }
if wait_until 5 refine_line; then ok "the REFINING line names the run's long record (400 s)"; else bad "the REFINING line" "$(screen | sed -n 10,13p)"; fi
elapsed_of() { screen | sed -n 's/.*, elapsed \([0-9.]*\) s,.*/\1/p' | head -1; }
e0=$(elapsed_of)
elapsed_moved() { screen | grep -q "REFINING" && [ "$(elapsed_of)" != "$e0" ]; }
if [ -n "$e0" ] && wait_until 30 elapsed_moved; then ok "elapsed goes on while it refines ($e0 s, then $(elapsed_of) s)"; else bad "elapsed stood still while refining" "$e0 s" "$(screen | sed -n 10,14p)"; fi
keys x
check "x stops the followed run's refine" "refine cancelled: the 2 s front is kept" 60
quit

# settings flow: the Optimize screen's objectives (2 or 3) is the case's
# optimizer.no_psd, saved with the case; the CLI reads it as its --no-psd default
$BIN case default > "$WORK/obj.cfg"
start -c obj.cfg
check "a case for the objectives setting opens" "eps_PSD = 0.1" 20
keys F5 j j j j Enter
check "the objectives prompt is prefilled from the case" "objectives (3 or 2): 3"
keys C-u 2 Enter
check "2 objectives on the Optimize screen" "objectives   eps_DF, eps_S (no rig)"
check "the setting is a case edit" "(modified)"
keys C-s
check "Ctrl-S saves it" "saved obj.cfg"
if grep -q "no_psd = true;" "$WORK/obj.cfg"; then ok "optimizer.no_psd = true in the saved case"; else bad "no_psd not saved" "$(grep -n no_psd "$WORK/obj.cfg")"; fi
keys u
check "undo restores 3 objectives" "objectives   eps_DF, eps_PSD, eps_S"
keys q y
sleep 0.3
start -c obj.cfg
check "the saved case reopens" "eps_DF  = 0.0013812" 20
keys F5
check "reopened: the Optimize screen has 2 objectives" "objectives   eps_DF, eps_S (no rig)"
quit
$BIN optimize -c "$WORK/obj.cfg" --pop 8 --gens 1 --out "$WORK/obj-run" 2>/dev/null
if grep -q "^# settings: .*objectives 2" "$WORK/obj-run/pareto.csv"; then ok "optimize reads optimizer.no_psd: 2 objectives"; else bad "optimize ignored no_psd" "$(head -5 "$WORK/obj-run/pareto.csv")"; fi
$BIN optimize -c "$WORK/obj.cfg" --set optimizer.no_psd=false --pop 8 --gens 1 --out "$WORK/obj-run3" 2>/dev/null
if grep -q "^# settings: .*objectives 3" "$WORK/obj-run3/pareto.csv"; then ok "--set optimizer.no_psd=false: 3 objectives"; else bad "no_psd=false ignored" "$(head -5 "$WORK/obj-run3/pareto.csv")"; fi

# the refine setting: the Optimize screen's refine row is the case's
# optimizer.refine_race (race or contenders), saved with the case
$BIN case default > "$WORK/ref.cfg"
start -c ref.cfg
check "a case for the refine setting opens" "eps_PSD = 0.1" 20
keys F5
check "the refine row: the contenders to the long record" "refine       contenders to 32 s"
keys j j j j j Enter
check "the refine prompt is prefilled from the case" "refine (race or contenders): contenders"
keys C-u bogus Enter
check "a word that is neither is refused" "refine: race or contenders"
keys j j j j j Enter C-u race Enter
check "race on the Optimize screen" "refine       race to 32 s"
keys C-s
check "Ctrl-S saves the refine setting" "saved ref.cfg"
if grep -q "refine_race = true;" "$WORK/ref.cfg"; then ok "optimizer.refine_race = true in the saved case"; else bad "refine_race not saved" "$(grep -n refine_race "$WORK/ref.cfg")"; fi
quit

# the line editor: Tab completes paths in the file prompts, Up/Down recall
# the same prompt's earlier entries
mkdir -p "$WORK/cases/deep-directory"
$BIN case default > "$WORK/cases/deep-directory/unique-name.cfg"
cp "$WORK/cases/deep-directory/unique-name.cfg" "$WORK/cases/twin-a.cfg"
cp "$WORK/cases/deep-directory/unique-name.cfg" "$WORK/cases/twin-b.cfg"
start
check "a session for the line editor" "eps_PSD = 0.1" 20
keys R C-u "cas" Tab
check "Tab completes a directory with its /" "open case file: cases/"
keys "d" Tab
check "Tab again goes down into it" "open case file: cases/deep-directory/"
keys Tab
check "a single file is completed" "open case file: cases/deep-directory/unique-name.cfg"
keys Enter
check "the completed path opens" "opened cases/deep-directory/unique-name.cfg"
keys R C-u "cases/tw" Tab
check "several matches: the common prefix" "open case file: cases/twin-"
check "and the matches are listed" "Tab: 2 matches:"
keys "b.cfg" Enter
check "the second case opens" "opened cases/twin-b.cfg"
keys R C-u "cases/nothing" Tab
check "no match says so" "Tab: no file matches"
keys Escape
keys R C-u Up
check "Up recalls the last entry of this prompt" "open case file: cases/twin-b.cfg"
keys Up
check "Up again the one before" "open case file: cases/deep-directory/unique-name.cfg"
keys Down
check "Down goes forward" "open case file: cases/twin-b.cfg"
keys Down
if wait_for "open case file: cases/twin-b.cfg" 1; then bad "Down below the newest did not restore the typed text"; else ok "Down below the newest: the text being typed (empty) again"; fi
keys Escape
# another prompt has its own history
keys F5 Enter C-u 3 0 Enter
check "population set to 30" "population   30"
keys Enter C-u 5 0 Enter
check "population set to 50" "population   50"
keys Enter Up
check "the population prompt recalls its own last entry" "population: 50"
keys Up
check "and the one before" "population: 30"
keys Up
check "no older entry: stays" "population: 30"
keys Escape E C-u Up
check "the export prompt has its own (empty) history" "export CSV to directory:"
if screen | grep -q "export CSV to directory: .*[0-9a-z]"; then bad "export prompt recalled another prompt's entry" "$(screen | grep 'export CSV')"; else ok "no entry of another prompt"; fi
keys Escape
quit

# Design: the force difference to the case's reference design (#19) at each
# band point; the force legend lists "out of band" only when a point is out
start
check "a session for the Design table and the legend" "eps_PSD = 0.1" 20
check "the force table has a column against the reference" "Δ ref"
if screen | grep "^ 0.13 " | grep -q " +0.0  0.13 .* +0.0$"; then ok "#19 itself: +0.0 against the reference in both directions"; else bad "Δ ref of #19 not +0.0" "$(screen | grep '^ 0.13 ')"; fi
keys F7
check "Plots: the force plot" "reference 19" 10
if screen | grep -q "out of band"; then bad "the legend lists out of band for #19, which is in band" "$(screen | sed -n 2,6p)"; else ok "#19 in band: no 'out of band' in the legend"; fi
keys F2 j j j +
check "x4 = 5 discs: out of band" "220.9!"
if screen | grep "^ 0.13 " | grep -q "220.9!  180.0  220.0  +21.4  0.13 .* +0.0$"; then ok "x4 = 5: rebound +21.4 N against #19 at 0.13 m/s, compression unchanged"; else bad "Δ ref of x4 = 5" "$(screen | grep '^ 0.13 ')"; fi
keys F7
check "a point out of band: the legend lists it" "! out of band" 10
wide() { screen | python3 -c 'import sys; print(" ".join(str(i) for i, r in enumerate(sys.stdin.read().split("\n")[:-2]) if len(r) >= 80))'; }
spill=$(wide)
keys F2
sleep 0.3
spill="$spill$(wide)"
if [ -z "$spill" ]; then ok "Design and Plots fit 80 columns with the new column"; else bad "spilled lines" "$spill"; fi
quit

# optimizer.yield_objective: the first objective is labelled 1-yield
$BIN case default | sed 's/yield_objective = false;/yield_objective = true;/; s/population = 60;/population = 12;/; s/generations = 60;/generations = 2;/; s/^  no_psd = false;/  no_psd = true;/' > "$WORK/yield.cfg"
start -c yield.cfg
check "a case with yield_objective opens" "eps_PSD = 0.1" 20
keys F5
check "Optimize names the objectives 1-yield, eps_S" "objectives   1-yield, eps_S (no rig)"
keys s
check "a short yield run finishes" "generation limit after generation 2" 120
check "the Optimize plot's x axis is 1-yield" "1-yield" 5
keys F6
check "Pareto's table heads the first objective 1-yield" "levels             1-yield    eps_S"
if screen | grep -q "eps_DF"; then bad "Pareto still says eps_DF" "$(screen | grep eps_DF)"; else ok "no eps_DF on the Pareto screen of a yield run"; fi
quit

# Ctrl-S with the most named designs a case holds (issue 24): the design on
# screen cannot be kept as "edited", so the save is refused with the reason
# and the file stays as it was; with one design fewer it is saved whole
full_case() { # full_case N FILE: the default case with N named designs
    local extra="" i
    for i in $(seq 4 "$1"); do extra="$extra  { name = \"d$i\"; levels = [3, 7, 3, 4, 1, 8]; },\n"; done
    $BIN case default | awk -v x="$extra" '/^designs = \($/ {print; printf "%s", x; next} {print}' > "$2"
}
full_case 32 "$WORK/full.cfg"
cp "$WORK/full.cfg" "$WORK/full.orig"
start -c full.cfg
check "a case with 32 named designs opens" "eps_PSD = 0.1" 20
keys j j j + C-s
check "Ctrl-S with 32 named designs is refused with the reason" "the most it may hold: no room" 10
if cmp -s "$WORK/full.cfg" "$WORK/full.orig"; then ok "the refused save left the file as it was"; else bad "the refused save changed full.cfg"; fi
check "the case stays modified" "(modified)" 5
quit
# undo of R (a case opened) gives back the case's file too: ^S then writes
# the case that was open to its own file, not over the file opened after
# (found by review: a.cfg got b.cfg's path, b.cfg was overwritten)
$BIN case default > "$WORK/ua.cfg"
$BIN case default | sed 's/^  bulk_modulus_Pa = 1.6e9;/  bulk_modulus_Pa = 1.7e9;/' > "$WORK/ub.cfg"
cp "$WORK/ub.cfg" "$WORK/ub.orig"
start -c ua.cfg
check "a case to undo an open over" "eps_PSD = 0.1" 20
keys R C-u "ub.cfg" Enter
check "the second case opens" "opened ub.cfg"
keys u
check "undo says whose case is back" "undo done: the case of ua.cfg again"
keys C-s
check "Ctrl-S after the undo saves the first case's file" "saved ua.cfg"
if cmp -s "$WORK/ub.cfg" "$WORK/ub.orig" && ! grep -q "bulk_modulus_Pa = 1.7e" "$WORK/ua.cfg"; then
    ok "ub.cfg untouched, ua.cfg keeps its own bulk modulus"
else
    bad "the undo's save went to the wrong file" "$(grep -n bulk_modulus_Pa "$WORK/ua.cfg" "$WORK/ub.cfg")"
fi
quit
# an edit undone after a save-as stays with the file saved to: ^S writes
# that one, not the file the case came from (found by review of the above)
cp "$WORK/ua.cfg" "$WORK/ua.orig"
start -c ua.cfg
check "a case to save as another" "eps_PSD = 0.1" 20
keys F2 j j j +
check "an edit (x4 + 1)" "design [3 7 3 5 1 8]"
keys S C-u "uc.cfg" Enter
check "saved as uc.cfg" "saved uc.cfg"
keys u
check "the edit undone" "design [3 7 3 4 1 8]"
keys C-s
check "^S after it saves uc.cfg, the file saved to" "saved uc.cfg"
if cmp -s "$WORK/ua.cfg" "$WORK/ua.orig"; then ok "ua.cfg untouched"; else bad "^S wrote ua.cfg after a save-as and an undo"; fi
quit

# Design's Enter: the prompt holds the level's value, and accepting it keeps
# the level (found by review: x5's prefilled "1", a level number, was taken
# as the factor 1.0, level 10); #N is level N
start
check "a session for Design's prompt" "eps_PSD = 0.1" 20
keys F2 j j j j Enter
prompt_has() { $T capture-pane -p -t so | tail -4 | tr '\n' ' ' | tr -s ' ' | grep -qF "$1"; }
if wait_until 5 prompt_has "x5 top-mount force factor: value or #level 1..10: 0.1"; then
    ok "x5's prompt holds its value (the label wraps: the last lines joined)"
else
    bad "x5's prompt" "$(screen | tail -4)"
fi
keys Enter
check "accepted unchanged: x5 stays at level 1" "x5 top-mount force factor stays at level 1"
if screen | grep -q "(modified)"; then bad "an unchanged value marked the case modified"; else ok "an unchanged value is no edit"; fi
keys Enter C-u "#4" Enter
check "#4 is level 4" "x5 top-mount force factor -> level 4"
keys Enter C-u "#11" Enter
check "#11 is refused, naming the values" "#11 is neither one of its values (0.1, 0.2, 0.3"
keys j Enter C-u 1 Enter
check "x6's value 1 is its level 10" "x6 top-mount displacement -> level 10"
quit

# q still quits behind the "too small" notice; unsaved edits go to the
# recovery file as on a hang-up (found by review: no key quit there)
$BIN case default > "$WORK/small.cfg"
start -c small.cfg
check "a case to quit small" "eps_PSD = 0.1" 20
keys F2 j +
check "an unsaved edit" "(modified)"
TUI_EXITS0=$(tui_exits)
$T resize-window -t so -x 60 -y 20
check "the notice" "keys are ignored until then (q quits)"
keys q
if wait_until 10 sh -c "[ \$(grep -c EXITED '$WORK/exit.log') -gt $TUI_EXITS0 ]" && [ -s "$WORK/small.cfg.save" ]; then
    ok "q quit the too-small TUI, the edits in small.cfg.save"
else
    bad "q behind the notice" "$(ls "$WORK" | grep small)" "$(tail -3 "$WORK/stderr.log")"
fi
TUI_EXITS0=0
$T resize-window -t so -x 80 -y 24

# ^S over the case's file that another program wrote since it was opened
# asks first (found by review: another TUI's saved edit was overwritten)
$BIN case default > "$WORK/shared.cfg"
start -c shared.cfg
check "a case another program will write" "eps_PSD = 0.1" 20
keys j +
sleep 0.3
printf '# written by someone else\n' >> "$WORK/shared.cfg"
cp "$WORK/shared.cfg" "$WORK/shared.theirs"
keys C-s
check "Ctrl-S on a file changed on disk asks" "changed on disk since it was opened or saved here" 10
keys n
sleep 0.3
if cmp -s "$WORK/shared.cfg" "$WORK/shared.theirs"; then ok "n leaves the other program's file"; else bad "n wrote over the changed file"; fi
keys C-s
check "asked again" "changed on disk since it was opened or saved here" 10
keys y
check "y saves" "saved shared.cfg" 10
check "the first save over a file says its own comments go (as case save does)" "its own comments replaced" 5
keys j + C-s
check "saved again without a question: the file is this session's now" "saved shared.cfg" 10
if screen | grep -q "changed on disk"; then bad "asked about its own save"; else ok "no question after its own save"; fi
if screen | grep -q "comments replaced"; then bad "the comments said again"; else ok "said once a session"; fi
quit

# edits, undo and redo back to the state saved or opened: not modified,
# decided by the state, not by counting edits (found by review: "(modified)"
# stayed after u back to the file as opened, and after U back to what ^S saved)
$BIN case default > "$WORK/undo.cfg"
start -c undo.cfg
check "a case to undo on" "eps_PSD = 0.1" 20
not_modified() { screen | head -1 | grep -q "| undo.cfg | oil" && ! screen | head -1 | grep -q "(modified)"; }
keys j +
check "an edit marks it modified" "(modified)"
keys -
if wait_until 5 not_modified; then ok "+ then - back to the file's levels: not modified"; else bad "modified after + and - back to the opened state" "$(screen | head -1)"; fi
keys +
check "+ again: modified" "(modified)"
keys u
check "u undoes it" "undo done"
if wait_until 5 not_modified; then ok "u back to the file as opened: not modified"; else bad "modified after u back to the opened state" "$(screen | head -1)"; fi
keys U
check "U redoes it: modified again" "(modified)"
keys j + C-s
check "^S saves two edits" "saved undo.cfg" 10
if wait_until 5 not_modified; then ok "not modified after ^S"; else bad "modified after ^S" "$(screen | head -1)"; fi
keys u
check "u after the save: the state before it, modified" "(modified)"
keys U
check "U redoes the saved edit" "redo done"
if wait_until 5 not_modified; then ok "U back to the state ^S saved: not modified"; else bad "modified after U back to the saved state" "$(screen | head -1)"; fi
keys u u
check "u twice: back before both edits, modified (the file holds them)" "(modified)"
quit

full_case 31 "$WORK/room.cfg"
start -c room.cfg
check "a case with 31 named designs opens" "eps_PSD = 0.1" 20
keys j j j + C-s
check "Ctrl-S with 31 named designs saves" "saved room.cfg" 10
if grep -q 'name = "edited"; levels = \[3, 7, 3, 5, 1, 8\]' "$WORK/room.cfg"; then
    ok "the design on screen is saved as edited [3 7 3 5 1 8], the 32nd"
else
    bad "room.cfg lacks the edited design" "$(grep -n edited "$WORK/room.cfg")"
fi
quit

if grep -qE "Sanitizer|runtime error" "$WORK/stderr.log"; then
    bad "sanitizer report" "$(head -40 "$WORK/stderr.log")"
else
    ok "no sanitizer or leak report from these sessions"
fi
echo "1..$n"
[ $fails -eq 0 ]
