/* Interrupt controller and event driver (gleanmer_driver.h). */
#include "gleanmer/driver/csr.h"
#include "gleanmer/driver/gleanmer_driver.h"
#include "gleanmer/driver/mmio.h"
#include "gleanmer/memory_map.h"

static volatile uint32_t fired; /* sources claimed but not yet returned to the caller */
static int polling;             /* gleanmer_set_event_polling: never sleep in WFI */

void gleanmer_set_event_polling(int poll) {
  polling = poll;
}

uint32_t gleanmer_intc_claim(void) {
  return gleanmer_read32(GLEANMER_INTC_BASE + GLEANMER_INTC_CLAIM);
}

void gleanmer_intc_complete(uint32_t id) {
  gleanmer_write32(GLEANMER_INTC_BASE + GLEANMER_INTC_CLAIM, id);
}

void gleanmer_events_init(uint32_t mask) {
  gleanmer_write32(GLEANMER_INTC_BASE + GLEANMER_INTC_ENABLE, mask);
  GLEANMER_CSR_SET(mie, GLEANMER_MIP_MEIP);
}

static void collect(void) {
  uint32_t id;
  while ((id = gleanmer_intc_claim()) != 0) {
    fired |= 1u << id;
    gleanmer_intc_complete(id);
  }
}

static uint32_t take(uint32_t mask) {
  const uint32_t hit = fired & mask;
  if (hit == 0) return 0;
  const uint32_t id = (uint32_t)__builtin_ctz(hit);
  fired &= ~(1u << id);
  return id;
}

uint32_t gleanmer_poll_event(uint32_t mask) {
  collect();
  return take(mask);
}

uint32_t gleanmer_wait_event(uint32_t mask) {
  for (;;) {
    const uint32_t id = gleanmer_poll_event(mask);
    if (id != 0) return id;
    /* A source that fires after the claim loop keeps MEIP high, so WFI returns at once. */
    if (!polling) gleanmer_wfi();
  }
}
