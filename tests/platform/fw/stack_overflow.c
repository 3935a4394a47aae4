/* Firmware test: unbounded recursion on a stack placed at the bottom of the global buffer, so it
 * overflows into the unmapped space below it; the trap handler's own pushes fault too (the stack
 * pointer is still bad). The runaway detector must stop it (exit 126) with the handler named. */
#include <stdint.h>

#include "gleanmer/memory_map.h"

static volatile uint32_t traps;

__attribute__((interrupt("machine"), aligned(4))) void trap_handler(void) {
  /* Its prologue saves the registers it uses on the bad stack: that store faults again. */
  ++traps;
}

static int __attribute__((noinline)) recurse(int n) {
  volatile uint32_t frame[16];
  frame[0] = (uint32_t)n;
  return recurse(n + 1) + (int)frame[0];
}

int main(void) {
  __asm__ volatile("csrw mtvec, %0" ::"r"(&trap_handler));
  __asm__ volatile("mv sp, %0" ::"r"(GLEANMER_GLB_BASE + 1024u));
  return recurse(0);
}
