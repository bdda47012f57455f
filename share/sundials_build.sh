#!/bin/sh
# sundials_build.sh [DEST] — CVODE and the serial vector of the SUNDIALS
# release the system ships (libsundials-dev), rebuilt from Debian's source
# package with optimization, static and position-independent, into
# DEST/prefix (default build-deps/sundials).  Called by share/bootstrap.sh;
# prints the prefix on stdout when it is there (built now, or before for the
# same package version), else says why on stderr and exits 1: bootstrap then
# builds against the system library, which gives the same numbers, slower.
#
# Why (issue 22 item 3): Debian 12's libsundials_cvode 6.4.1 is compiled
# without optimization — its debian/rules passes -DCMAKE_C_FLAGS=-fcommon,
# which replaces the -O2 of dpkg-buildflags — and CVODE's own code was 26 % of
# an eps_PSD run.  The same release built here with CMake's Release flags
# (-O3, no -march: the same IEEE operations in the same order, so the same
# bits; tests/check_sundials_opt.sh compares outputs with the system build)
# and linked statically (no PLT call for each vector operation) costs
# 0.7x the CPU per simulated second (README, "Performance").
set -eu
DEST=${1:-build-deps/sundials}
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
say() { printf 'sundials_build: %s\n' "$*" >&2; }

ver=$(dpkg-query -W -f='${Version}' libsundials-dev 2>/dev/null) ||
    { say "libsundials-dev is not installed"; exit 1; }
stamp="$DEST/prefix/shockopt-stamp"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$ver" ]; then
    echo "$DEST/prefix"
    exit 0
fi
rm -rf "$DEST"
mkdir -p "$DEST/src"

# Debian's source package of the installed version exactly (its headers are
# the ones the system library was built from).  apt-get source needs a
# deb-src line: a stock Debian 12 has none; when there is none, one for the
# release's own suites is added (and kept) in
# /etc/apt/sources.list.d/shockopt-deb-src.sources and the fetch tried again.
fetch() { (cd "$DEST/src" && apt-get source "sundials=${ver}" >"../source.log" 2>&1); }
if ! fetch; then
    if grep -rqsE '^(deb-src|Types:.*deb-src)' /etc/apt/sources.list /etc/apt/sources.list.d/; then
        tail -5 "$DEST/source.log" >&2
        say "apt-get source sundials=$ver failed (with a deb-src line there)"
        exit 1
    fi
    codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
    [ -n "$codename" ] || { say "no VERSION_CODENAME in /etc/os-release"; exit 1; }
    say "adding Debian's source index for $codename (deb-src)"
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s %s-updates\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
        "$codename" "$codename" | $SUDO tee /etc/apt/sources.list.d/shockopt-deb-src.sources >/dev/null
    $SUDO apt-get update -qq >&2 || { say "apt-get update failed"; exit 1; }
    fetch || { tail -5 "$DEST/source.log" >&2; say "apt-get source sundials=$ver failed"; exit 1; }
fi
top=$(find "$DEST/src" -mindepth 1 -maxdepth 1 -type d -name 'sundials-*' | head -1)
[ -f "$top/CMakeLists.txt" ] || { say "no unpacked source in $DEST/src"; exit 1; }

# only what CVODE needs: no Fortran, no MPI, no examples, no tests
if ! cmake -S "$top" -B "$DEST/build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$(cd "$DEST" && pwd)/prefix" -DBUILD_SHARED_LIBS=OFF \
    -DBUILD_STATIC_LIBS=ON -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DBUILD_CVODE=ON \
    -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
    -DBUILD_NVECTOR_MANYVECTOR=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DENABLE_MPI=OFF \
    -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF \
    -DBUILD_TESTING=OFF >"$DEST/cmake.log" 2>&1; then
    tail -20 "$DEST/cmake.log" >&2
    say "CMake configure of SUNDIALS $ver failed"
    exit 1
fi
if ! { cmake --build "$DEST/build" -j "$(nproc)" && cmake --install "$DEST/build"; } \
    >"$DEST/build.log" 2>&1; then
    tail -20 "$DEST/build.log" >&2
    say "SUNDIALS $ver build failed"
    exit 1
fi
# the stamp last: a build cut short is redone next time
echo "$ver" >"$stamp"
rm -rf "$DEST/build" "$DEST/src"
echo "$DEST/prefix"
