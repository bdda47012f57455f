#!/bin/bash
# The Stacks screen (K, F9; issue 21 item 1: the TUI lists and edits the
# stack): a tapered rebound stack with a ring shim listed with each entry's
# stress and the critical disc, a cell edited (the ring thicker: its gap and
# the stresses follow), the design entry's variables and its removal
# refused, an entry added and undone, the loader's range applied, and the
# saved case listing the edit.  Drives the real binary in a private tmux
# server; prints TAP.
# usage: stacks_test.sh SHOCKOPT_BINARY
set -u
BIN=$1
. "$(dirname "$0")/lib.sh"
tui_lib_init stacks

# the default case with a tapered rebound stack: the design's discs at the
# seat, a 14 mm ring shim of 0.1 mm, two 24 mm discs of 0.2 mm
"$BIN" case default | awk '
    /stack = \(/ && !done { print; getline
        print "      { design = true; }, { diameter_mm = 14.0; thickness_mm = 0.1; count = 1; },"
        print "      { diameter_mm = 24.0; thickness_mm = 0.2; count = 2; }"; done = 1; next }
    { print }' >"$WORK/tap.cfg"
if "$BIN" case check "$WORK/tap.cfg" >/dev/null 2>&1; then ok "a tapered case"; else bad "a tapered case" "$("$BIN" case check "$WORK/tap.cfg" 2>&1)"; fi
row() { screen | grep -E "^ $1 +$2 " | head -1; } # row VALVE N: its line
no_row() { ! row "$1" "$2" | grep -q .; }          # no row VALVE N
row_lacks() { ! row "$1" "$2" | grep -qF -- "$3"; } # row VALVE N without TEXT

start -c tap.cfg
check "starts" "eps_PSD = 0" 30
check "Design lists the stacks" "rebound     stack (K): 4x0.2 @26.66, 1x0.1 @14 ring, 2x0.2 @24 mm"
check "and the compression's" "compression stack (K): 7x0.2 @25.04 mm"
keys K
check "K shows the Stacks screen" "shockopt Stacks"
check "the rebound ring shim listed as one" "ring 0.1 mm gap"
check "the critical disc's note whole at 80 columns (it was cut mid-word)" "neighbours leaves a gap"
if row rebound 3 | grep -qE '24 +0\.2 +2 .* 930\.9 \*$'; then ok "each entry's stress, the critical disc marked (930.9 MPa)"; else bad "rebound entry 3" "$(screen | sed 's/^/| /')"; fi
if row compression 1 | grep -qE 'design x1 x2 +875\.0 \*$'; then ok "the compression stack: its design entry, Table 9's 875 MPa"; else bad "compression entry 1" "$(row compression 1)"; fi

# the ring 0.15 mm thick: the gap and the stresses follow
keys Down Right Enter
check "Enter edits the cell, its value selected" "rebound stack entry 2 thickness mm"
keys 0.15 Enter
check "the edit is taken" "rebound stack entry 2 updated"
check "the ring's gap follows" "ring 0.15 mm gap"
wait_until 10 row_lacks rebound 3 930.9
if row rebound 3 | grep -q '930.9'; then bad "the stresses follow the edit" "$(row rebound 3)"; else ok "the stresses follow the edit ($(row rebound 3 | awk '{print $(NF-1)}') MPa)"; fi

# the design entry: its thickness and count are the design's; not removable
keys Up Enter
check "the design entry's thickness prompt" "rebound stack entry 1 thickness mm"
keys 0.3 Enter
# the message wraps at 80 columns (issue 23): its first line
check "refused: the design sets it" "refused: rebound stack entry 1: the design sets its thickness and count (x3,"
keys d
check "the design entry is not removed" "not removed"

# add after the design entry, then undo it
keys a
check "a adds an entry after the cursor" "rebound stack entry 1 has a disc entry after it"
if row rebound 4 | grep -q '24'; then ok "four rebound entries, the new one second ($(row rebound 2 | awk '{print $3, $4, $5}'))"; else bad "four entries" "$(screen | sed 's/^/| /')"; fi
keys u
wait_until 10 no_row rebound 4
if row rebound 4 | grep -q .; then bad "u undoes the add" "$(screen | sed 's/^/| /')"; else ok "u undoes the add"; fi

# the loader's range: a 500 mm disc is refused, the stack as it was
keys Down Left Enter
check "the diameter prompt" "rebound stack entry 3 diameter mm"
keys 500 Enter
check "a diameter past 400 mm is refused by the loader's rule" "diameter_mm: value 500 is out of range"
if row rebound 3 | grep -qE '^ rebound +3 +24 '; then ok "the entry as it was (24 mm)"; else bad "the entry as it was" "$(row rebound 3)"; fi

# saved: the case file lists the edit
keys S
check "S asks where" "save case as: tap.cfg"
keys Enter
check "S saves" "saved"
if grep -q 'thickness_mm = 0.15' "$WORK/tap.cfg" && "$BIN" case show "$WORK/tap.cfg" | grep -qE '^ +2 +14 +0\.15 +1 '; then
    ok "the saved case lists the ring at 0.15 mm"
else
    bad "the saved case lists the edit" "$(grep -n 'stack\|thickness_mm' "$WORK/tap.cfg" | head -8)"
fi
# Design's line follows the edit and the design's own discs (x3 one level up)
keys F2
check "Design's stack line follows the edit" "1x0.15 @14 ring"
keys j j +
check "x3 one level up: the design entry's discs 0.25 mm" "rebound     stack (K): 4x0.25 @26.66"
keys q
[ "$fails" -eq 0 ]
