/* mps2_an386.ld — the memory of QEMU's mps2-an386 board (Cortex-M4 with
 * FPU) as the test firmware uses it: code and constants from 0x00000000
 * (the board's SSRAM1, treated as flash: only the loader writes it), data,
 * zero-initialized memory and the stack in the 4 MiB from 0x20000000.
 * The vector table comes first; the stack is a region of its own, below
 * the top of RAM, so its painted words can be read back. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_BYTES = 16K;
ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH
    .ARM.exidx : { *(.ARM.exidx*) } > FLASH
    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);
    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM
    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_limit = .;
        . += STACK_BYTES;
        __stack_top = .;
    } > RAM
}
