/* A firmware template for the Gleanmer VP: print on the console, read the config block the VP
 * filled from the scenario, then run the frames the host sends, one at a time, by interrupt:
 * sleep in WFI until FRAME_READY, hand the pose to the accelerator, START_FRAME, sleep until
 * ACCEL_DONE (or ERROR), acknowledge it. firmware/app/frame_loop.c is the full version (two
 * frames in flight, queries, the map flush, every error path).
 *
 * Exit codes: 0 all frames done, 3 accelerator error, 5 no config block (run it with a frame
 * source, e.g. --scenario room), 6 a frame without its pose. */
#include <stdio.h>

#include "gleanmer/driver/gleanmer_driver.h"
#include "gleanmer_fw/config_block.h"

#define EV_FRAME GLEANMER_EVENT(GLEANMER_INTC_SRC_FRAME_READY)
#define EV_DONE GLEANMER_EVENT(GLEANMER_INTC_SRC_ACCEL_DONE)
#define EV_ERROR GLEANMER_EVENT(GLEANMER_INTC_SRC_ACCEL_ERROR)

typedef unsigned long ul; /* printf's %lu for uint32_t */

int main(void) {
  printf("hello from my firmware\n");
  const struct gleanmer_config_block* cfg = &gleanmer_config_block;
  if (gleanmer_config_valid(cfg) != 0) {
    printf("no config block (magic 0x%08lx): run with a frame source\n", (ul)cfg->magic);
    return 5;
  }
  printf("config block: %lux%lu pixels, %lu frames\n", (ul)cfg->width, (ul)cfg->height,
         (ul)cfg->frames);

  gleanmer_accel_reset();
  gleanmer_accel_configure(cfg);
  /* Enable the three sources at the interrupt controller (WFI wakes on them). */
  gleanmer_events_init(EV_FRAME | EV_DONE | EV_ERROR);

  uint32_t done = 0;
  uint32_t pose[GLEANMER_POSE_WORDS];
  for (;;) {
    gleanmer_wait_event(EV_FRAME);
    const uint32_t st = gleanmer_depth_status();
    if ((st & GLEANMER_DEPTH_STATUS_FRAME_VALID) == 0) {
      if (st & GLEANMER_DEPTH_STATUS_END_OF_STREAM) break;
      continue;
    }
    struct gleanmer_frame_header h;
    gleanmer_depth_header(&h);
    if ((gleanmer_pose_status() & GLEANMER_POSE_STATUS_FULL) == 0) {
      printf("frame %lu: no pose\n", (ul)h.frame_index);
      return 6;
    }
    gleanmer_pose_read(pose);
    gleanmer_accel_set_pose(pose);
    gleanmer_pose_ack();
    gleanmer_depth_ack();
    gleanmer_accel_start_frame();

    gleanmer_wait_event(EV_DONE | EV_ERROR);
    const uint32_t status = gleanmer_accel_status();
    gleanmer_accel_ack(GLEANMER_ACCEL_IRQ_DONE | GLEANMER_ACCEL_IRQ_ERROR);
    if (status & GLEANMER_ACCEL_STATUS_ERROR) {
      printf("frame %lu: accelerator error %lu (%s)\n", (ul)h.frame_index,
             (ul)gleanmer_accel_error(status),
             gleanmer_accel_error_name(gleanmer_accel_error(status)));
      return 3;
    }
    struct gleanmer_frame_counters c;
    gleanmer_accel_frame_counters(&c);
    printf("frame %lu: %lu cycles, %lu of %lu pixels valid\n", (ul)c.frame_index, (ul)c.cycles,
           (ul)c.valid, (ul)c.pixels);
    ++done;
  }
  printf("done: %lu frames\n", (ul)done);
  return 0;
}
