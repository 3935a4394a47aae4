/* Firmware test: fills the global buffer and runs past its end, with no trap handler. The store
 * after the last word is an access fault whose trap re-enters the start code, which overflows
 * again: the runaway detector must stop it (exit 126, mcause 7, mtval = the end of the GLB). */
#include <stdint.h>

#include "gleanmer/memory_map.h"

int main(void) {
  volatile uint32_t* p = (volatile uint32_t*)(uintptr_t)GLEANMER_GLB_BASE;
  for (uint32_t i = 0;; ++i)
    p[i] = i;
  return 0;
}
