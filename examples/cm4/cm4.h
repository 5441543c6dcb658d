/* cm4.h — what the test firmware needs of a Cortex-M4 under QEMU: output
 * and exit through semihosting, an instruction clock, and the stack's
 * high-water mark.
 *
 * Semihosting (BKPT 0xAB) needs QEMU's -semihosting-config enable=on;
 * SYS_WRITE0 prints a NUL-terminated string on the host's stdout and
 * SYS_EXIT_EXTENDED ends QEMU with the given status.
 *
 * cm4_ticks() reads SysTick on the processor clock, extended past its 24
 * bits by counting wraps in the SysTick interrupt.  Under QEMU's
 * -icount shift=0 one instruction is 1 ns of virtual time, and mps2-an386's
 * 25 MHz processor clock then ticks once per 40 instructions: the firmware
 * measures the ratio itself on a loop of known length (cm4_calibrate).
 * Without -icount the ticks follow host time and mean nothing.
 *
 * The stack: cm4_stack_paint() fills the unused stack below the caller
 * with a pattern; cm4_stack_used() is the deepest the stack has reached
 * since, in bytes from the top. */
#ifndef SCANLIT_CM4_H
#define SCANLIT_CM4_H

#include <stdint.h>

void cm4_write0(const char *s);
void cm4_exit(int status);
uint64_t cm4_ticks(void);
/* Instructions a tick, times 1000 (40000 under -icount shift=0). */
uint32_t cm4_calibrate(void);
void cm4_stack_paint(void);
uint32_t cm4_stack_used(void);
uint32_t cm4_stack_size(void);

#endif
