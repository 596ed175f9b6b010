/* Start-up for ffi/c/example.c on QEMU's mps2-an386 (Cortex-M4F), with newlib's
 * semihosting library (librdimon, --specs=rdimon.specs -nostartfiles): the vector
 * table, then a reset handler that enables the FPU, copies .data, zeroes .bss, opens
 * the semihosting streams and calls main; its result is the exit status QEMU returns. */
#include <stdint.h>
#include <stdlib.h>

int main(void);
void initialise_monitor_handles(void);
void exodyn_reset(void);

extern uint32_t __stack_top, __data_start, __data_end, __data_load, __bss_start__,
    __bss_end__;
extern void (*__init_array_start[])(void), (*__init_array_end[])(void);

/* No crti/crtn (-nostartfiles): newlib's exit() calls these. */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}

/* Any fault: report it to the host and stop (status 2). */
static void fault(void)
{
    exit(2);
}

#define HANDLER(f) ((uintptr_t)(f))
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
    (uintptr_t)&__stack_top, /* the initial stack pointer */
    HANDLER(exodyn_reset),
    /* NMI, HardFault, MemManage, BusFault, UsageFault */
    HANDLER(fault), HANDLER(fault), HANDLER(fault), HANDLER(fault), HANDLER(fault),
    0, 0, 0, 0,
    /* SVCall, DebugMonitor, reserved, PendSV, SysTick */
    HANDLER(fault), HANDLER(fault), 0, HANDLER(fault), HANDLER(fault),
};

void exodyn_reset(void)
{
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
    uint32_t *dst;
    const uint32_t *src;
    void (**init)(void);
    /* Full access to coprocessors 10 and 11: the FPU. */
    *cpacr |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (src = &__data_load, dst = &__data_start; dst < &__data_end;) {
        *dst++ = *src++;
    }
    for (dst = &__bss_start__; dst < &__bss_end__;) {
        *dst++ = 0;
    }
    initialise_monitor_handles();
    for (init = __init_array_start; init < __init_array_end; init++) {
        (*init)();
    }
    exit(main());
}
