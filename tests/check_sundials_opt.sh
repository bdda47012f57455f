#!/bin/sh
# check_sundials_opt.sh SRC BUILD BUILDTYPE [CMAKE_PREFIX_PATH...] — the
# release tree uses the optimized SUNDIALS that share/bootstrap.sh built
# (share/sundials_build.sh: Debian's own release, from its source package,
# with optimization, static): when SRC/build-deps/sundials/prefix holds a
# finished build, a release tree must be configured with it and its binary
# must not load libsundials at run time (a dynamic libsundials_cvode is
# Debian's unoptimized one: 1.4x the CPU of eps_PSD).  A tree configured
# without it (the ASan tree always: the fall-back, built and tested in CI too)
# must load the system's shared library.
set -u
SRC=$1 BUILD=$2 TYPE=$3
shift 3
prefix="$SRC/build-deps/sundials/prefix"
uses=0
for p in "$@"; do
    [ "$p" = "$prefix" ] && uses=1
done
if [ $uses -eq 1 ]; then
    [ -f "$prefix/shockopt-stamp" ] || { echo "FAIL: configured with $prefix, which holds no finished build"; exit 1; }
    if ldd "$BUILD/shockopt" | grep -q libsundials; then
        echo "FAIL: configured with $prefix, but shockopt loads a shared libsundials:"
        ldd "$BUILD/shockopt" | grep libsundials
        exit 1
    fi
    echo "ok: SUNDIALS $(cat "$prefix/shockopt-stamp") from $prefix, linked statically"
    exit 0
fi
if [ -f "$prefix/shockopt-stamp" ] && [ "$TYPE" = release ]; then
    echo "FAIL: bootstrap built the optimized SUNDIALS in $prefix, but this release tree ($BUILD) is not configured with it (-Dcmake_prefix_path)"
    exit 1
fi
# the system library, then (the ASan tree; a release tree where bootstrap's
# build could not be made): linked as Debian ships it, shared
if ! ldd "$BUILD/shockopt" | grep -q libsundials_cvode; then
    echo "FAIL: not configured with $prefix, yet shockopt loads no shared libsundials_cvode"
    exit 1
fi
echo "ok: the system SUNDIALS, shared ($TYPE build: $(ldd "$BUILD/shockopt" | grep -o 'libsundials_cvode[^ ]*' | head -1))"
exit 0
