/* Console and sim-control drivers (the IO page of docs/architecture.md "SoC platform"). */
#ifndef GLEANMER_DRIVER_CONSOLE_H
#define GLEANMER_DRIVER_CONSOLE_H

#include <stdint.h>

#include "gleanmer/driver/mmio.h"
#include "gleanmer/memory_map.h"

static inline void console_putc(char c) {
  gleanmer_write32(GLEANMER_CONSOLE_BASE + GLEANMER_CONSOLE_TX, (uint8_t)c);
}

static inline void console_puts(const char* s) {
  while (*s)
    console_putc(*s++);
}

/* Ends the simulation with `code` (0 = success). Does not return. */
static inline void __attribute__((noreturn)) simctrl_exit(int code) {
  gleanmer_write32(GLEANMER_SIMCTRL_BASE + GLEANMER_SIMCTRL_EXIT, (uint32_t)code);
  for (;;) {
  }
}

#endif /* GLEANMER_DRIVER_CONSOLE_H */
