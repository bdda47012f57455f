#!/bin/bash
# A seeded monkey test of the TUI: random keys (letters, digits, cursor and
# F-keys, control keys, raw escape sequences, pastes) and random terminal
# sizes from 20x5 to 250x80 while a short optimization runs.  Checks: no
# sanitizer report, no hang (the program answers a probe every 500 keys), it
# is still running at the end and quits cleanly.  Prints TAP.
# usage: monkey.sh SHOCKOPT_BINARY [--keys N] [--seed S]
# (the suite runs 3000 keys; `--keys 50000` is the long on-demand run)
set -u
BIN=$(realpath "$1")
shift
NKEYS=3000
SEED=12
while [ $# -gt 0 ]; do
    case $1 in
    --keys) NKEYS=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    *) echo "usage: monkey.sh BIN [--keys N] [--seed S]" >&2; exit 2 ;;
    esac
done
. "$(dirname "$0")/lib.sh"
tui_lib_init monkey
# Bounded: every tmux call (a wedged server once held a CI run until meson's
# 480 s timeout, with nothing printed), and the whole key loop (LIMIT_S): a
# hang then fails here, with the screen and where it stopped.
T="timeout 15 $T"
LIMIT_S=${LIMIT_S:-150}
alive() { ! grep -q EXITED "$WORK/exit.log" 2>/dev/null; }
clean() { ! grep -qE "Sanitizer|runtime error|AddressSanitizer|LeakSanitizer" "$WORK/stderr.log"; }

: > "$WORK/stderr.log"
$T new-session -d -s so -x 80 -y 24 -c "$WORK" \
    "LANG=C.UTF-8 $BIN 2>>$WORK/stderr.log; echo EXITED \$? >> $WORK/exit.log; sleep 60"
wait_for "eps_DF  =" 20 || bad "the program did not start" "$(screen)"
# a short optimization running while the monkey types
keys F5 j Enter C-u 3 0 Enter s
wait_for "optimizing gen" 20

RANDOM=$SEED
# no quit keys (q, F10, Ctrl-C, Ctrl-Q): the program must stay to be probed
special=(Up Down Left Right Home End PPage NPage Enter Escape BSpace Tab BTab DC IC
         F1 F2 F3 F4 F5 F6 F7 F8 F9 F11 F12 C-a C-e C-u C-w C-k C-l C-s C-d C-g C-b C-f
         Space)
letters="abcdefghijklmnoprstuvwxzABCDEFGHIJKLMNOPRSTUVWXZ0123456789+-.,/?!@#\$%^&*()[]{};:'\"<>~|"
# An X10 mouse report is \e[M and three bytes, which ncurses reads blocking:
# a bare \e[M would swallow the next probe's Escape, Escape and F1's \e and
# leave "OP" as keys (a flake in CI: "1 of 6 probes unanswered").  No terminal
# sends half a report, so the monkey sends whole ones, with random bytes.
escs=($'\e[' $'\eO' $'\e[1;5A' $'\e[200~' $'\e[M' $'\e[<0;5;5M' $'\e[99~' $'\e]0;x\a' $'\e' $'\e[15;2~')
# letters drawn in this shell, not in $(...): bash reseeds RANDOM in a
# subshell, which made the keys (and so the probes' timing) differ run to run
rand_letter() { LETTER=${letters:$((RANDOM % ${#letters})):1}; }
sent=0 resizes=0 probes=0 hangs=0 pastes=0
every=$((NKEYS / 40)); [ $every -lt 1 ] && every=1
t0=$(date +%s)
while [ $sent -lt "$NKEYS" ]; do
    if [ $(( $(date +%s) - t0 )) -gt "$LIMIT_S" ]; then
        bad "the key loop took over $LIMIT_S s (key $sent of $NKEYS, probe $probes)" "$(screen | head -26)"
        break
    fi
    batch=()
    for _ in 1 2 3 4 5 6 7 8; do
        r=$((RANDOM % 100))
        if [ $r -lt 45 ]; then rand_letter; batch+=("$LETTER")
        else batch+=("${special[$((RANDOM % ${#special[@]}))]}"); fi
    done
    keys "${batch[@]}" 2>/dev/null
    sent=$((sent + 8))
    r=$((RANDOM % 100))
    if [ $r -lt 6 ]; then # a raw escape sequence
        e=${escs[$((RANDOM % ${#escs[@]}))]}
        if [ "$e" = $'\e[M' ]; then # a whole report: button, column, row bytes
            rand_letter; e+=$LETTER; rand_letter; e+=$LETTER; rand_letter; e+=$LETTER
        fi
        $T send-keys -t so -l "$e" 2>/dev/null
        sent=$((sent + 1))
    elif [ $r -lt 10 ]; then # a paste: 20..80 characters at once
        p=""
        len=$((20 + RANDOM % 60)) # drawn here: $(seq $((RANDOM ...))) drew it in a subshell
        for ((k = 0; k < len; k++)); do rand_letter; p+=$LETTER; done
        p=${p//q/}
        $T send-keys -t so -l "$p" 2>/dev/null
        sent=$((sent + ${#p}))
        pastes=$((pastes + 1))
    fi
    if [ $(( (sent / every) > resizes )) -eq 1 ]; then
        $T resize-window -t so -x $((20 + RANDOM % 231)) -y $((5 + RANDOM % 76)) 2>/dev/null
        resizes=$((resizes + 1))
    fi
    if [ $((sent / 500)) -gt $probes ]; then # the program still answers
        probes=$((probes + 1))
        $T resize-window -t so -x 80 -y 24
        sleep 0.1; keys Escape; sleep 0.1; keys Escape; sleep 0.1; keys F1
        if ! wait_for "Keys (screen-specific" 10; then
            hangs=$((hangs + 1))
            echo "# no answer at probe $probes (key $sent)"
            screen | sed 's/^/# | /' | head -26
        fi
        alive || break
    fi
done
secs=$(( $(date +%s) - t0 ))
echo "# $sent keys, $pastes pastes, $resizes resizes, $probes probes, seed $SEED, ${secs} s"
if alive; then ok "still running after $sent keys and $resizes resizes"; else bad "the program exited" "$(cat "$WORK/exit.log")" "$(head -40 "$WORK/stderr.log")"; fi
if [ $resizes -ge 30 ] || [ "$NKEYS" -lt 3000 ]; then ok "$resizes resizes (20x5 to 250x80)"; else bad "only $resizes resizes"; fi
if [ $hangs -eq 0 ]; then ok "answered all $probes probes (no hang)"; else bad "$hangs of $probes probes unanswered"; fi
# the end: it answers and quits cleanly (leaks are checked at exit under ASan)
$T resize-window -t so -x 80 -y 24
sleep 0.1; keys Escape; sleep 0.1; keys Escape; sleep 0.1; keys F1
if wait_for "Keys (screen-specific" 10; then ok "the program answers at the end"; else bad "no answer at the end" "$(screen)"; fi
keys q
sleep 0.3
keys y
# up to 30 s: under ASan on a loaded 2-core CI machine the exit (leak check
# included) took longer than the 10 s this once waited
for _ in $(seq 300); do grep -q EXITED "$WORK/exit.log" 2>/dev/null && break; sleep 0.1; done
if grep -q "EXITED 0" "$WORK/exit.log" 2>/dev/null; then ok "quits cleanly"; else bad "did not quit cleanly" "$(cat "$WORK/exit.log" 2>/dev/null)" "$(screen | head -5)"; fi
if clean; then ok "no sanitizer report"; else bad "sanitizer report" "$(grep -m1 -A30 -E 'Sanitizer|runtime error' "$WORK/stderr.log")"; fi
echo "1..$n"
[ $fails -eq 0 ]
