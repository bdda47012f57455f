#!/bin/sh
# Install what shockopt needs on Debian 12 (only the missing packages), then
# configure and build it in ./build.  Safe to run any number of times.
# Usage: sh share/bootstrap.sh            (from the top of the work tree)
set -eu
cd "$(dirname "$0")/.."

# libcairo2-dev: the pictures (plot --format png|svg|pdf, report); poppler-utils:
# pdftotext, with which the picture tests read a PDF's text
PKGS="build-essential meson ninja-build pkg-config cmake libncurses-dev \
libsundials-dev libconfig-dev libfftw3-dev libcmocka-dev libgsl-dev tmux \
python3 valgrind libopenmpi-dev openmpi-bin \
libcairo2-dev poppler-utils"

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
if [ -n "$missing" ]; then
    echo "bootstrap: installing:$missing" >&2
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    $SUDO apt-get update -qq
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >&2
fi

# CVODE optimized from Debian's source package (share/sundials_build.sh says
# why); without it, the system library: the same numbers, slower
if sundials=$(sh share/sundials_build.sh build-deps/sundials); then
    sundials_opt="-Dcmake_prefix_path=$(pwd)/$sundials"
    echo "bootstrap: SUNDIALS: the optimized static build in $sundials" >&2
else
    sundials_opt="-Dcmake_prefix_path=[]"
    echo "bootstrap: SUNDIALS: the system library (the optimized build failed, see above)" >&2
fi
if [ ! -f build/build.ninja ]; then
    meson setup build --buildtype=release -Dwarning_level=3 "$sundials_opt" >&2
else
    meson configure build "$sundials_opt" >&2
fi
ninja -C build >&2
