/* Frame-loop firmware with one deliberate bug each, for the VP's own fault and hang diagnosis
 * (tests/firmware/diagnosis_test.sh). The bug is chosen at build time:
 *   BUG_IRQ_MASKED      the accelerator's IRQ_ENABLE is cleared after configuration: its DONE
 *                       never reaches the interrupt controller, the CPU sleeps in WFI for ever;
 *   BUG_NO_START        START_FRAME is never written: the frame waits in the depth input;
 *   BUG_NO_ACK          the accelerator's DONE is never acknowledged (IRQ_STATUS): its line stays
 *                       high, so the next frame's end raises no new interrupt;
 *   BUG_READONLY_STORE  a store to the read-only STATUS register (SLVERR, a store access fault
 *                       the runtime's default handler reports);
 *   BUG_NARROW_STORE    a 1-byte store to IRQ_ENABLE, which takes 4-byte accesses only (SLVERR);
 *   BUG_WRITEONLY_LOAD  a load of the write-only CONTROL register (SLVERR);
 *   BUG_BSS_CONFIG      its own config block in .bss: the start code zeroes what the VP wrote
 *                       (the VP warns at load; the firmware finds no magic and exits 5). */
#include <stdio.h>

#include "gleanmer/driver/gleanmer_driver.h"
#include "gleanmer/driver/mmio.h"
#include "gleanmer_fw/config_block.h"

#ifdef BUG_BSS_CONFIG
struct gleanmer_config_block gleanmer_config_block;
#endif

#define EV_FRAME GLEANMER_EVENT(GLEANMER_INTC_SRC_FRAME_READY)
#define EV_DONE GLEANMER_EVENT(GLEANMER_INTC_SRC_ACCEL_DONE)

static void run_frame(void) {
  uint32_t pose[GLEANMER_POSE_WORDS];
  gleanmer_pose_read(pose);
  gleanmer_accel_set_pose(pose);
  gleanmer_pose_ack();
  gleanmer_depth_ack();
#ifndef BUG_NO_START
  gleanmer_accel_start_frame();
#endif
  gleanmer_wait_event(EV_DONE);
#ifndef BUG_NO_ACK
  gleanmer_accel_ack(GLEANMER_ACCEL_IRQ_DONE);
#endif
}

int main(void) {
  if (gleanmer_config_valid(&gleanmer_config_block) != 0) return 5;
  gleanmer_accel_reset();
  gleanmer_accel_configure(&gleanmer_config_block);
#ifdef BUG_IRQ_MASKED
  gleanmer_write32(GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_TOP) + GLEANMER_ACCEL_IRQ_ENABLE, 0);
#endif
#ifdef BUG_NARROW_STORE
  *(volatile uint8_t*)(GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_TOP) +
                       GLEANMER_ACCEL_IRQ_ENABLE) = 1;
#endif
#ifdef BUG_WRITEONLY_LOAD
  (void)gleanmer_read32(GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_TOP) + GLEANMER_ACCEL_CONTROL);
#endif
#ifdef BUG_READONLY_STORE
  gleanmer_write32(GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_TOP) + GLEANMER_ACCEL_STATUS, 1);
#endif
  gleanmer_events_init(EV_FRAME | EV_DONE);
  for (;;) {
    gleanmer_wait_event(EV_FRAME);
    const uint32_t st = gleanmer_depth_status();
    if ((st & GLEANMER_DEPTH_STATUS_FRAME_VALID) == 0) {
      if (st & GLEANMER_DEPTH_STATUS_END_OF_STREAM) break;
      continue;
    }
    run_frame();
  }
  printf("all frames done\n");
  return 0;
}
