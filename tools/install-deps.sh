#!/bin/sh
# Installs the test dependencies through apt-get when any is missing:
# cmocka (unit tests), libpng (PNG output), OSMesa (OpenGL reference
# renderer), g++ and groff-base (the test that a C++ program links the
# installed library, and the one that renders the man page); then the ARM
# cross compiler and qemu-system-arm, for the test that boots the firmware
# on an emulated Cortex-M4.  Those two are
# optional: when they cannot be installed the suite runs without that test,
# and says so.
set -e
missing=""
for p in libcmocka-dev libpng-dev libosmesa6-dev pkg-config g++ groff-base; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
    echo "installing:$missing"
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >/dev/null
fi
sh tools/install-arm-toolchain.sh "${1:-arm-none-eabi-gcc}" qemu ||
    echo "could not install the ARM toolchain or qemu-system-arm: the emulated check will be skipped"
