#!/bin/sh
# Boots a Cortex-M4F firmware on QEMU's mps2-an386 board and writes what it
# prints through semihosting (SYS_WRITE0) to OUT.  -icount shift=0 makes
# virtual time count instructions (1 ns each), which is what the firmware's
# SysTick measures; QEMU counts instructions, not cycles.  The exit status
# is the firmware's (SYS_EXIT_EXTENDED), or 124 when it runs for more than
# QEMU_TIMEOUT seconds (default 120).
#   usage: tools/qemu-run.sh ELF OUT
elf=$1 out=$2
rm -f "$out"
exec timeout "${QEMU_TIMEOUT:-120}" qemu-system-arm -M mps2-an386 -nographic -monitor none \
    -serial null -icount shift=0 \
    -semihosting-config enable=on,target=native,chardev=semihost \
    -chardev file,id=semihost,path="$out" -kernel "$elf"
