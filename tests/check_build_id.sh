#!/bin/sh
# check_build_id.sh SRC SHOCKOPT — `shockopt --version` names the commit it
# was built from (build_id.h, meson's vcs_tag), the part of the MPI ranks'
# signature (study/run.c) that tells two builds of one version apart: in a
# git tree it is the tree's `git describe --always --dirty --abbrev=12`
# (outside one, the version).  Prints TAP.
set -u
SRC=$1 BIN=$2
line=$("$BIN" --version)
id=$(printf '%s\n' "$line" | sed -n 's/^shockopt [0-9][0-9.]* (build \([^)]*\))$/\1/p')
if [ -z "$id" ]; then
    echo "not ok 1 - --version gives 'shockopt VERSION (build ID)': got '$line'"
    echo "1..1"
    exit 1
fi
if want=$(git -C "$SRC" describe --always --dirty --abbrev=12 2>/dev/null); then
    :
else
    want=$("$BIN" --version | sed -n 's/^shockopt \([0-9.]*\) .*/\1/p') # no git: the version
fi
if [ "$id" = "$want" ]; then
    echo "ok 1 - --version's build is the source tree's ($id)"
    echo "1..1"
    exit 0
fi
echo "not ok 1 - --version's build '$id' is not the source tree's '$want' (rebuild after a change?)"
echo "1..1"
exit 1
