#!/bin/sh
# Installs the test dependencies through apt-get when any is missing:
# cmocka (unit tests), libpng (PNG output), OSMesa (OpenGL reference renderer).
set -e
missing=""
for p in libcmocka-dev libpng-dev libosmesa6-dev pkg-config; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "installing:$missing"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >/dev/null
