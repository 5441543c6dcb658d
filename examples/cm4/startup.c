/* startup.c — reset, vectors, semihosting, SysTick and the stack paint of
 * the test firmware on QEMU's mps2-an386 (Cortex-M4 with FPU).  See cm4.h.
 *
 * Reset enables the FPU before any floating-point instruction (CPACR
 * grants CP10 and CP11 full access), copies .data from flash, zeroes .bss,
 * paints the stack, starts SysTick and calls main; main's return value is
 * QEMU's exit status.  A fault prints its name and exits with status 3. */
#include <stdint.h>
#include "cm4.h"

int main(void);
void Reset_Handler(void);

extern uint32_t __data_start[], __data_end[], __data_load[];
extern uint32_t __bss_start[], __bss_end[];
extern uint32_t __stack_limit[], __stack_top[];

#define REG(a) (*(volatile uint32_t *)(a))
#define CPACR REG(0xE000ED88u)
#define SYST_CSR REG(0xE000E010u)
#define SYST_RVR REG(0xE000E014u)
#define SYST_CVR REG(0xE000E018u)
#define PAINT 0xA5A5A5A5u

#define SYS_WRITE0 0x04
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void cm4_write0(const char *s)
{
    semihost(SYS_WRITE0, s);
}

void cm4_exit(int status)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)status;
    for (;;)
        semihost(SYS_EXIT_EXTENDED, block);
}

static volatile uint32_t systick_wraps;

static void SysTick_Handler(void)
{
    systick_wraps++;
}

uint64_t cm4_ticks(void)
{
    uint32_t w, v;
    do {
        w = systick_wraps;
        v = SYST_CVR;
    } while (w != systick_wraps);
    return ((uint64_t)w << 24) + (0xFFFFFFu - v);
}

/* 2 instructions an iteration (subs, bne), n iterations. */
static void spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

uint32_t cm4_calibrate(void)
{
    uint64_t t0, t1;
    t0 = cm4_ticks();
    spin(500000u);
    t1 = cm4_ticks();
    return t1 > t0 ? (uint32_t)(1000000000ull / (t1 - t0)) : 0;
}

static uint32_t *stack_pointer(void)
{
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

void cm4_stack_paint(void)
{
    uint32_t *p, *end = stack_pointer() - 16; /* below this function's frame */
    for (p = __stack_limit; p < end; p++)
        *(volatile uint32_t *)p = PAINT;
}

uint32_t cm4_stack_used(void)
{
    const uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == PAINT)
        p++;
    return (uint32_t)((const char *)__stack_top - (const char *)p);
}

uint32_t cm4_stack_size(void)
{
    return (uint32_t)((const char *)__stack_top - (const char *)__stack_limit);
}

void Reset_Handler(void)
{
    uint32_t *d, *s;
    CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (d = __data_start, s = __data_load; d < __data_end;)
        *d++ = *s++;
    for (d = __bss_start; d < __bss_end;)
        *d++ = 0;
    cm4_stack_paint();
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 7; /* enable, interrupt, processor clock */
    while (SYST_CVR == 0)
        ; /* the first tick loads RVR without counting a wrap */
    cm4_exit(main());
}

static void fault(const char *what)
{
    cm4_write0(what);
    cm4_exit(3);
}

static void NMI_Handler(void) { fault("fault: NMI\n"); }
static void HardFault_Handler(void) { fault("fault: HardFault\n"); }
static void MemManage_Handler(void) { fault("fault: MemManage\n"); }
static void BusFault_Handler(void) { fault("fault: BusFault\n"); }
static void UsageFault_Handler(void) { fault("fault: UsageFault\n"); }
static void Other_Handler(void) { fault("fault: unexpected exception\n"); }

typedef void (*handler)(void);
static const struct {
    uint32_t *sp;
    handler vec[15];
} vectors __attribute__((section(".vectors"), used)) = {
    __stack_top,
    {Reset_Handler, NMI_Handler, HardFault_Handler, MemManage_Handler, BusFault_Handler,
     UsageFault_Handler, Other_Handler, Other_Handler, Other_Handler, Other_Handler,
     Other_Handler, Other_Handler, Other_Handler, Other_Handler, SysTick_Handler},
};
