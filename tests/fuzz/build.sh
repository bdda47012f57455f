#!/bin/sh
# Build the libFuzzer targets with clang-14 (-fsanitize=fuzzer,address,undefined)
# straight from the sources, into OUT (default build-fuzz/ at the top).  Kept
# out of meson: the project builds with gcc and meson cannot mix compilers in
# one build.  Exit 77 (skip) when clang-14 or its libFuzzer is missing.
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$SRC/build-fuzz}
CC=${FUZZ_CC:-clang-14}
if ! command -v "$CC" >/dev/null 2>&1; then
    echo "fuzz: $CC not found: skipped" >&2
    exit 77
fi
mkdir -p "$OUT"
probe="$OUT/probe.c"
echo 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n){(void)d;(void)n;return 0;}' >"$probe"
if ! "$CC" -fsanitize=fuzzer "$probe" -o "$OUT/probe" 2>/dev/null; then
    echo "fuzz: $CC has no libFuzzer (-fsanitize=fuzzer): skipped" >&2
    exit 77
fi
rm -f "$probe" "$OUT/probe"

# the built-in case, as meson's embed step makes it
"$CC" -O1 -o "$OUT/embed" "$SRC/src/embed.c"
"$OUT/embed" shockopt_default_case "$SRC/share/cases/paper.cfg" "$OUT/default_case.c"

# -Wno-pass-failed: model/cvode_kernels.c's unroll pragma is meant for the
# rig's 11 states; clang says it could not unroll the any-n copy of a loop
FLAGS="-std=c17 -D_DEFAULT_SOURCE -DSHOCKOPT_VERSION=\"fuzz\" -g -O1 -fno-omit-frame-pointer
 -Wno-pass-failed -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
 -I$SRC/base -I$SRC/model -I$SRC/opt -I$SRC/study -I$OUT"
# study/build_id.h, as meson's vcs_tag makes it (the fuzzers never greet a rank)
sed 's/@VCS_TAG@/fuzz/' "$SRC/study/build_id.h.in" >"$OUT/build_id.h"
# base/numfmt's table of powers of ten, as meson's numfmt_pow10 step makes it
python3 "$SRC/base/numfmt_pow10.py" "$OUT/numfmt_pow10.c"
BASE="$(ls "$SRC"/base/*.c) $OUT/numfmt_pow10.c"
MODEL=$(ls "$SRC"/model/*.c)
# opt/mpi_pool.c, mpi_batch.c, mpi_serve.c and mpi_fault.c are the MPI build's backend:
# the targets take the one-rank one
OPT=$(ls "$SRC"/opt/*.c | grep -v '/mpi_\(pool\|batch\|serve\|fault\)\.c$')
STUDY="$(ls "$SRC"/study/*.c) $OUT/default_case.c"
LIBS="-lconfig -lgsl -lgslcblas -lsundials_cvode -lsundials_nvecserial -lfftw3_threads -lfftw3 -lpthread -lm"

# Each source is compiled once per build (no reuse: a changed header would
# leave a stale object) (-fsanitize=fuzzer-no-link: instrumented, no
# main) into OUT/obj, two at a time, and the targets are linked from those
# objects: building every target from the sources compiled the model and the
# study three times (CI: 340 s for the fuzz test, most of it this build).
OBJ="$OUT/obj"
mkdir -p "$OBJ"
CFLAGS_NOLINK=$(echo "$FLAGS" | sed 's/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,/')
export CC CFLAGS_NOLINK OBJ
# shellcheck disable=SC2086
# model/cvode_kernels.c at -O0: its kernels inlined for the rig's length
# took clang 97 s at -O1 with the fuzzer's and ASan's instrumentation (0.3 s
# at -O0; every other file under 1.3 s) and the fuzzers never run the rig's
# hot loop: the fuzz test had been 154 s of the suite's critical path.
printf '%s\n' $BASE $MODEL $OPT $STUDY | xargs -P 2 -I{} sh -c '
    case "{}" in *model/cvode_kernels.c) opt=-O0 ;; *) opt= ;; esac
    exec $CC $CFLAGS_NOLINK $opt -c "{}" -o "$OBJ/$(echo "{}" | tr / _).o"'
objs() { for f in "$@"; do echo "$OBJ/$(echo "$f" | tr / _).o"; done; }
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_csv_table" "$SRC/tests/fuzz/fuzz_csv_table.c" $(objs $BASE) -lm
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_case_load" "$SRC/tests/fuzz/fuzz_case_load.c" $(objs $BASE $MODEL $OPT $STUDY) $LIBS
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_dp_pareto" "$SRC/tests/fuzz/fuzz_dp_pareto.c" $(objs $BASE $MODEL $OPT $STUDY) $LIBS
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_checkpoint" "$SRC/tests/fuzz/fuzz_checkpoint.c" $(objs $BASE $OPT) -lconfig -lgsl -lgslcblas -lpthread -lm
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_case_stack" "$SRC/tests/fuzz/fuzz_case_stack.c" $(objs $BASE $MODEL $OPT $STUDY) $LIBS
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_runs" "$SRC/tests/fuzz/fuzz_runs.c" $(objs $BASE $MODEL $OPT $STUDY) $LIBS
# shellcheck disable=SC2086
"$CC" $FLAGS -o "$OUT/fuzz_cvp" "$SRC/tests/fuzz/fuzz_cvp.c" $(objs $BASE $MODEL $OPT $STUDY) $LIBS
echo "fuzz: targets in $OUT"
