#!/bin/bash
# I: the plot shown as a picture (ui/picture, the step of `shockopt plot -o`).
# On Plots the force plot as the default curves.png (PNG signature, 800x500
# in its IHDR, the bytes the status says), the stress plot as an SVG in a
# directory whose <title> and <desc> hold the plot's title and axis labels,
# the next default in that directory and format; an existing file written
# over only after a y; a name that is no picture's and a directory that is
# not there refused, saying why, no file left; a screen without a plot;
# Pareto's front.  Drives the real binary in a private tmux server; TAP.
# usage: picture_test.sh SHOCKOPT_BINARY
set -u
BIN=$(readlink -f "$1")
. "$(dirname "$0")/lib.sh"
tui_lib_init tui_picture

# png_size FILE: "W H" of a PNG (its signature and IHDR), else nothing
png_size() {
    [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || return
    [ "$(head -c 16 "$1" | tail -c 4)" = IHDR ] || return
    head -c 24 "$1" | tail -c 8 | od -An -tu1 |
        awk '{print $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'
}
# said_bytes FILE: the bytes the status line says FILE has
said_bytes() { screen | sed -n "s|.*wrote $1: [A-Z]*, 800x500 p[xt], \([0-9]*\) bytes.*|\1|p"; }
# no_file NAME PATH: nothing at PATH (nor a temporary file beside it)
no_file() {
    if [ -e "$2" ] || ls "$(dirname "$2")"/*.tmp.* >/dev/null 2>&1; then
        bad "$1" "$(ls -la "$(dirname "$2")" 2>&1)"
    else
        ok "$1"
    fi
}

start
check "starts on the default case" "eps_DF  = 0.0013812"
keys L
check "the force plot" "damping force vs rod velocity"
keys I
check "I asks for a name, the plot's by default" "write the plot as a picture: curves.png"
keys Enter
check "the status says what was written" "wrote curves.png: PNG, 800x500 px, "
size=$(png_size "$WORK/curves.png")
if [ "$size" = "800 500" ]; then
    ok "curves.png is an 800x500 PNG"
else
    bad "curves.png is an 800x500 PNG" "size: '$size'" "$(ls -la "$WORK")"
fi
bytes=$(said_bytes curves.png)
if [ -n "$bytes" ] && [ "$bytes" = "$(stat -c %s "$WORK/curves.png" 2>/dev/null)" ]; then
    ok "the status gives its bytes ($bytes)"
else
    bad "the status gives its bytes" "said '$bytes', file $(stat -c %s "$WORK/curves.png" 2>&1)"
fi

# the stress plot (Right twice) as an SVG in a directory
mkdir "$WORK/figs"
keys Right Right
check "the stress plot" "critical disc stress vs rod speed"
keys I
check "its default name" "write the plot as a picture: stress.png"
keys C-u figs/stress.svg Enter
check "the SVG is written" "wrote figs/stress.svg: SVG, 800x500 pt, "
svg="$WORK/figs/stress.svg"
# the title names the design, as `shockopt plot -o` does (the screen's
# header, which says it there, is not in the picture)
if grep -q '<title>critical disc stress vs rod speed, design 19 \[3 7 3 4 1 8\]</title>' "$svg" 2>/dev/null &&
    grep -q '^|v| \[m/s\]$' "$svg" && grep -q '^σ \[MPa\]$' "$svg"; then
    ok "its <title> and <desc> hold the plot's title, the design and axis labels"
else
    bad "its <title> and <desc>" "$(grep -o '<title>.*</title>' "$svg" 2>&1)" \
        "$(sed -n '/<desc>/,/<\/desc>/p' "$svg" 2>&1 | head -20)"
fi
# the PSD plot's picture: with the design's eps_PSD (the rig's run done)
keys Left
check "the PSD plot" "rod acceleration" 10
psd_done() { ! screen | grep -q "computing"; }
wait_until 30 psd_done
keys I C-u figs/psd.svg Enter
check "the PSD SVG is written" "wrote figs/psd.svg: SVG" 10
if grep -qE '<title>.*, design 19 \[3 7 3 4 1 8\], eps_PSD 0\.[0-9]{4}</title>' "$WORK/figs/psd.svg" 2>/dev/null; then
    ok "its title has the design and its eps_PSD"
else
    bad "the PSD picture's title" "$(grep -o '<title>.*</title>' "$WORK/figs/psd.svg" 2>&1)"
fi
keys Right # back on the stress plot
check "back on the stress plot" "critical disc stress vs rod speed"
keys Right I
check "the next default: the last picture's directory and format" \
    "write the plot as a picture: figs/sn.svg"
keys Escape

# an existing file: n keeps it, y writes over it
keys Right
check "back on the force plot" "damping force vs rod velocity"
cp "$WORK/curves.png" "$WORK/before.png"
touch -d '2001-01-01' "$WORK/curves.png"
keys I C-u curves.png Enter
check "an existing file: asked first" "curves.png exists: overwrite it? (y = yes, n = no)"
keys n
check "n: not written" "not overwritten: no picture written"
if [ "$(stat -c %Y "$WORK/curves.png")" = "$(date -d 2001-01-01 +%s)" ]; then
    ok "n left the file as it was"
else
    bad "n left the file as it was" "$(ls -la --time-style=full-iso "$WORK/curves.png")"
fi
keys I C-u curves.png Enter
check "asked again" "curves.png exists: overwrite it?"
keys y
check "y writes over it" "wrote curves.png: PNG, 800x500 px, "
if [ "$(stat -c %Y "$WORK/curves.png")" != "$(date -d 2001-01-01 +%s)" ] &&
    cmp -s "$WORK/curves.png" "$WORK/before.png"; then
    ok "the same plot, the same bytes"
else
    bad "y wrote the same plot again" "$(ls -la "$WORK")"
fi

# refusals: each says why, and no file is left
keys I C-u plot.jpg Enter
check "a name that is no picture's is refused, naming the formats" \
    "plot.jpg: .jpg pictures are not written; .png, .svg or .pdf"
no_file "no plot.jpg" "$WORK/plot.jpg"
keys I C-u nodir/curves.png Enter
check "a directory that is not there: the write's reason" \
    "nodir/curves.png: creating a temporary file failed: No such file or"
no_file "no nodir/" "$WORK/nodir"
keys D I
check "a screen without a plot says so" "Design shows no plot: nothing to write as a picture"

# Pareto: the front of a small enumeration (quasi-static, fast)
$BIN case default | sed -e 's/compression_thickness_mm = \[.*\];/compression_thickness_mm = [0.20];/' \
    -e 's/compression_discs = \[.*\];/compression_discs = [7];/' \
    -e 's/top_mount_force_factor = \[.*\];/top_mount_force_factor = [0.1];/' \
    -e 's/top_mount_displacement_factor = \[.*\];/top_mount_displacement_factor = [0.8];/' \
    -e 's/levels = \[[0-9, ]*\];/levels = [1, 1, 3, 4, 1, 1];/' \
    -e 's/^  no_psd = false;/  no_psd = true;/' >"$WORK/small.cfg"
(cd "$WORK" && $BIN enumerate -c small.cfg --out sm >/dev/null 2>&1)
start --run "$WORK/sm"
check "tui --run DIR" "attached to $WORK/sm" 20
keys F6
check "its front on Pareto" "ranked by Minkowski"
keys I
check "Pareto: front.png by default" "write the plot as a picture: front.png"
keys C-u front.svg Enter
check "the front is written" "wrote front.svg: SVG, 800x500 pt, "
if grep -q '<title>Pareto front, 2 designs</title>' "$WORK/front.svg" 2>/dev/null &&
    grep -q '^eps_DF$' "$WORK/front.svg" && grep -q '^eps_S$' "$WORK/front.svg"; then
    ok "front.svg: the front's title and axes"
else
    bad "front.svg" "$(sed -n '/<title>/,/<\/desc>/p' "$WORK/front.svg" 2>&1 | head -20)"
fi
echo "1..$n"
[ "$fails" -eq 0 ]
