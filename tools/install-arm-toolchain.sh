#!/bin/sh
# Installs the bare-metal ARM toolchain `make embedded` needs through apt-get
# when it is missing: gcc-arm-none-eabi (compiler, binutils) and
# libnewlib-arm-none-eabi (libc/libm for the link that measures code size);
# with `qemu`, also qemu-system-arm (the emulator `make embedded-run` and
# `make test` boot the test firmware on).
#   usage: tools/install-arm-toolchain.sh [COMPILER [qemu]]
set -e
cc=${1:-arm-none-eabi-gcc}
pkgs=""
if ! command -v "$cc" >/dev/null 2>&1 ||
   [ "$("$cc" -mcpu=cortex-m4 -mthumb -mfloat-abi=hard --specs=nano.specs -print-file-name=libc_nano.a)" = libc_nano.a ]; then
    pkgs="gcc-arm-none-eabi libnewlib-arm-none-eabi"
fi
if [ "$2" = qemu ] && ! command -v qemu-system-arm >/dev/null 2>&1; then
    pkgs="$pkgs qemu-system-arm"
fi
[ -z "$pkgs" ] && exit 0
echo "installing: $pkgs"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $pkgs >/dev/null
