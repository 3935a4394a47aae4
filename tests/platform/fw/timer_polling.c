/* Firmware test: a legitimate busy firmware the runaway detector must leave alone: 2000 timer
 * interrupts, each acknowledged by moving mtimecmp 50 ticks ahead (main runs between them), while
 * main polls the tick counter (a polling loop) and then sleeps in WFI until the last ones. Exits 0.
 */
#include <stdint.h>

#include "gleanmer/memory_map.h"

#define REG32(addr) (*(volatile uint32_t*)(uintptr_t)(addr))
#define CLINT_MTIMECMP_LO (GLEANMER_CLINT_BASE + 0x4000)
#define CLINT_MTIMECMP_HI (GLEANMER_CLINT_BASE + 0x4004)
#define CLINT_MTIME_LO (GLEANMER_CLINT_BASE + 0xBFF8)

static volatile uint32_t ticks;

__attribute__((interrupt("machine"), aligned(4))) void trap_handler(void) {
  ++ticks;
  REG32(CLINT_MTIMECMP_LO) = REG32(CLINT_MTIME_LO) + 50u;
}

int main(void) {
  REG32(CLINT_MTIMECMP_HI) = 0;
  REG32(CLINT_MTIMECMP_LO) = REG32(CLINT_MTIME_LO) + 50u;
  __asm__ volatile("csrw mtvec, %0" ::"r"(&trap_handler));
  __asm__ volatile("csrw mie, %0" ::"r"(1u << 7));     /* MTIE */
  __asm__ volatile("csrs mstatus, %0" ::"r"(1u << 3)); /* MIE */
  while (ticks < 1000)
    ;
  while (ticks < 2000)
    __asm__ volatile("wfi");
  __asm__ volatile("csrw mie, zero");
  return 0;
}
