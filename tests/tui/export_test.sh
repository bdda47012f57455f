#!/bin/bash
# The TUI's curves.csv export against `shockopt curves` (issue 19 item 5): the
# same design gives the same bytes below the '#' lines, the rest point
# included (0 N at 0 m/s, where the TUI once wrote -1.705302566e-13).  Drives
# the real binary in a private tmux server; prints TAP.
# usage: export_test.sh SHOCKOPT_BINARY
set -u
BIN=$1
. "$(dirname "$0")/lib.sh"
tui_lib_init export

# body FILE: the table below the '#' lines
body() { grep -v '^#' "$1"; }
# same_as_cli NAME DIR: DIR/curves.csv against `shockopt curves` of the design
# its '#' header names
same_as_cli() {
    local levels
    levels=$(sed -n 's/^# design: .*\[\([0-9 ]*\)\].*/\1/p' "$2/curves.csv")
    if [ -z "$levels" ]; then
        bad "$1: the export names its design" "$(head -5 "$2/curves.csv" | sed 's/^/| /')"
        return
    fi
    (cd "$WORK" && "$BIN" curves --design "$levels" >"$2/cli.csv" 2>"$2/cli.err")
    if cmp -s <(body "$2/curves.csv") <(body "$2/cli.csv"); then
        ok "$1: byte-identical to shockopt curves --design '$levels' ($(body "$2/cli.csv" | wc -l) lines)"
    else
        bad "$1: differs from shockopt curves --design '$levels'" \
            "$(diff <(body "$2/curves.csv") <(body "$2/cli.csv") | head -8)" "$(cat "$2/cli.err")"
    fi
}

start
check "starts on the default case (#19)" "eps_DF  = 0.0013812"
keys E Enter
check "E exports" "wrote ./curves.csv"
same_as_cli "the default design's export" "$WORK"
if body "$WORK/curves.csv" | grep -qx '0,0,0,0,0,0,0,30,30'; then
    ok "the rest point is 0 N at 0 m/s"
else
    bad "the rest point is 0 N at 0 m/s" "$(body "$WORK/curves.csv" | grep '^0,')"
fi

# an edited design (rebound discs 4 -> 5) into another directory
mkdir "$WORK/d2"
keys j j j +
check "the edit takes" "eps_DF  = 0.29334"
keys E C-u "d2" Enter
check "E exports the edited design" "wrote d2/curves.csv"
same_as_cli "the edited design's export" "$WORK/d2"
if cmp -s <(body "$WORK/curves.csv") <(body "$WORK/d2/curves.csv"); then
    bad "the two designs' curves differ"
else
    ok "the two designs' curves differ"
fi
# from a probe of the prompts: an empty directory name is refused (it was
# "" + "/curves.csv", the root's: it asked to overwrite /curves.csv)
keys E C-u Enter
check "an empty export directory is refused" "no directory name: not exported"
# a Design value of inf or 1e400 is no value (it took level 1): refused,
# naming the field and its values
keys F2 Enter C-u inf Enter
check "inf is refused on the Design screen" "x4 rebound disc count: 'inf' is not a number (one of 1, 2, 3"
if screen | head -1 | grep -q "design \[3 7 3 5 1 8\]"; then ok "and the design is unchanged"; else bad "the design after inf" "$(screen | head -1)"; fi
# Save onto a directory refused at once (it asked to overwrite it first)
mkdir -p "$WORK/adir"
keys S C-u adir Enter
check "Save onto a directory is refused" "adir: not a regular file: not saved"
# Open with unsaved edits asks first (it replaced them without a word)
"$BIN" case default > "$WORK/other.cfg"
keys R C-u other.cfg Enter
check "Open with unsaved edits asks" "the case has unsaved changes: open other.cfg instead"
keys n
if screen | head -1 | grep -q "design \[3 7 3 5 1 8\]"; then ok "n keeps the edits"; else bad "the design after n" "$(screen | head -1)"; fi
keys R C-u Enter
check "an empty Open name is refused" "no file name: nothing opened"
echo "1..$n"
[ "$fails" -eq 0 ]
