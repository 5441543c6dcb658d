#!/bin/sh
# Installs the bare-metal ARM toolchain `make embedded` needs through apt-get
# when it is missing: gcc-arm-none-eabi (compiler, binutils) and
# libnewlib-arm-none-eabi (libc/libm for the link that measures code size).
#   usage: tools/install-arm-toolchain.sh [COMPILER]
set -e
cc=${1:-arm-none-eabi-gcc}
if command -v "$cc" >/dev/null 2>&1 &&
   [ "$("$cc" -mcpu=cortex-m4 -mthumb -mfloat-abi=hard --specs=nano.specs -print-file-name=libc_nano.a)" != libc_nano.a ]; then
    exit 0
fi
echo "installing: gcc-arm-none-eabi libnewlib-arm-none-eabi"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq gcc-arm-none-eabi libnewlib-arm-none-eabi >/dev/null
