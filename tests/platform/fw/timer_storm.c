/* Firmware test: a timer interrupt handler that never moves mtimecmp, so MTIP stays pending and
 * the interrupt is taken again right after every mret, before main retires an instruction. The
 * runaway detector must stop it (exit 126, mcause 0x80000007). */
#include <stdint.h>

#include "gleanmer/memory_map.h"

#define REG32(addr) (*(volatile uint32_t*)(uintptr_t)(addr))
#define CLINT_MTIMECMP_LO (GLEANMER_CLINT_BASE + 0x4000)
#define CLINT_MTIMECMP_HI (GLEANMER_CLINT_BASE + 0x4004)

static volatile uint32_t ticks;

__attribute__((interrupt("machine"), aligned(4))) void trap_handler(void) {
  ++ticks; /* forgets to acknowledge: mtimecmp is still in the past */
}

int main(void) {
  REG32(CLINT_MTIMECMP_HI) = 0;
  REG32(CLINT_MTIMECMP_LO) = 0;
  __asm__ volatile("csrw mtvec, %0" ::"r"(&trap_handler));
  __asm__ volatile("csrw mie, %0" ::"r"(1u << 7));     /* MTIE */
  __asm__ volatile("csrs mstatus, %0" ::"r"(1u << 3)); /* MIE */
  for (;;)
    __asm__ volatile("nop");
  return 0;
}
