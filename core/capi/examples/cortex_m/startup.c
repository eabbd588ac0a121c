/* The smallest Cortex-M start-up for QEMU's MPS2 boards (mps2-an385: Cortex-M3,
 * mps2-an386: Cortex-M4F): the vector table, a reset handler that initialises .data and .bss,
 * enables the FPU when the code is compiled for one, and calls main(); every exception prints
 * HARDFAULT and exits with failure. Symbols come from link.ld. */
#include <stdint.h>

#include "../conformance_io.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

/* CPACR of the System Control Block: bits 20–23 grant full access to CP10/CP11 (the FPU). */
#define CPACR (*(volatile uint32_t *)0xE000ED88u)
#define CPACR_CP10_CP11_FULL (0xFu << 20)

void reset_handler(void) {
    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
#if defined(__ARM_FP)
    CPACR |= CPACR_CP10_CP11_FULL;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    io_exit(main() == 0);
}

static void fault_handler(void) {
    io_write("HARDFAULT\n");
    io_exit(0);
}

/* The initial stack pointer, then the handlers of the 15 system exceptions (reset first;
 * reserved entries 0). */
struct vector_table {
    const uint32_t *initial_stack_pointer;
    void (*handlers[15])(void);
};

__attribute__((section(".vector_table"), used)) static const struct vector_table vector_table = {
    &_estack,
    {reset_handler, fault_handler, fault_handler, fault_handler, fault_handler, fault_handler, 0, 0,
     0, 0, fault_handler, fault_handler, 0, fault_handler, fault_handler},
};
