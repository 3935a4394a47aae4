/* Gleanmer C driver API for firmware: the interrupt controller, events, the IO streams (depth
 * input, pose mailbox) and the accelerator, without register offsets in application code. The
 * register maps are intc_regs.h, io_regs.h and accel_regs.h; the implementations are
 * sw-driver/src/{intc,io,accel}.c (compiled into every firmware program that uses the driver).
 *
 * Event model: firmware enables the interrupt controller sources it wants and the machine
 * external interrupt (mie.MEIE) with global interrupts left off (mstatus.MIE = 0), then sleeps in
 * WFI; the CPU wakes when a source is pending (WFI ignores mstatus.MIE), and
 * gleanmer_wait_event() claims and completes every pending source and remembers it, so an event
 * that arrives while the firmware waits for another one is not lost. */
#ifndef GLEANMER_DRIVER_GLEANMER_DRIVER_H
#define GLEANMER_DRIVER_GLEANMER_DRIVER_H

#include <stdint.h>

#include "gleanmer/accel_regs.h"
#include "gleanmer/intc_regs.h"
#include "gleanmer/io_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GLEANMER_EVENT(source) (1u << (source)) /* event mask bit of an intc source id */

/* ---- Interrupt controller and events ----------------------------------------------------------
 */
/* Enables the sources in `mask` (GLEANMER_EVENT bits) and mie.MEIE; mstatus.MIE is unchanged. */
void gleanmer_events_init(uint32_t mask);
/* Sleeps (WFI) until one of the sources in `mask` has fired; returns its id (the lowest id if
 * several) and forgets it. Other fired sources stay remembered for later calls. */
uint32_t gleanmer_wait_event(uint32_t mask);
/* poll != 0: gleanmer_wait_event claims in a loop instead of sleeping (the CPU stays awake);
 * 0 (the default): it sleeps in WFI between claims. */
void gleanmer_set_event_polling(int poll);
/* Non-blocking: claims what is pending; returns and forgets the lowest fired id in `mask`, or 0. */
uint32_t gleanmer_poll_event(uint32_t mask);
uint32_t gleanmer_intc_claim(void);
void gleanmer_intc_complete(uint32_t id);

/* ---- Depth input and pose mailbox -------------------------------------------------------------
 */
struct gleanmer_frame_header {
  uint32_t frame_index;
  uint32_t width;
  uint32_t height;
  uint32_t payload_bytes;
};
uint32_t gleanmer_depth_status(void);
void gleanmer_depth_header(struct gleanmer_frame_header* header);
uint32_t gleanmer_depth_received_bytes(void);
uint32_t gleanmer_depth_error_frame(void);
uint32_t gleanmer_depth_error_info(void);
void gleanmer_depth_ack(void); /* the header was taken: the host may send the next frame */

uint32_t gleanmer_pose_status(void);
uint32_t gleanmer_pose_frame(void);
void gleanmer_pose_read(uint32_t words[GLEANMER_POSE_WORDS]);
void gleanmer_pose_ack(void);

/* IO error code of a STATUS value (GLEANMER_IO_ERR_*), and its name. */
static inline uint32_t gleanmer_io_error(uint32_t status) {
  return (status >> GLEANMER_IO_STATUS_ERROR_SHIFT) & GLEANMER_IO_STATUS_ERROR_MASK;
}
const char* gleanmer_io_error_name(uint32_t code);

/* ---- Accelerator ------------------------------------------------------------------------------
 */
struct gleanmer_frame_counters {
  uint32_t frame_index;
  uint32_t cycles; /* construction cycles from START_FRAME to DONE */
  uint32_t pixels;
  uint32_t valid;
  uint32_t no_return;
  uint32_t too_far;
  uint32_t rows;
  uint32_t stall_in;
  uint32_t stall_out;
};
uint32_t gleanmer_accel_id(void);
uint32_t gleanmer_accel_version(void);
/* Clears status, counters and engine FIFOs; 0 on success, -1 if the accelerator is busy. */
int gleanmer_accel_reset(void);
/* Intrinsics, depth scale, max depth and thresholds from the config block; enables the done and
 * error interrupts of the accelerator. */
void gleanmer_accel_configure(const struct gleanmer_config_block* config);
void gleanmer_accel_set_pose(const uint32_t words[GLEANMER_ACCEL_POSE_WORDS]);
void gleanmer_accel_start_frame(void);
uint32_t gleanmer_accel_status(void);
uint32_t gleanmer_accel_error_info(void);
void gleanmer_accel_frame_counters(struct gleanmer_frame_counters* counters);
void gleanmer_accel_ack(uint32_t irq_bits); /* clears GLEANMER_ACCEL_IRQ_* bits of IRQ_STATUS */
uint32_t gleanmer_accel_irq_status(void);   /* the GLEANMER_ACCEL_IRQ_* bits raised, not acked */
/* Frames committed to the map since RESET (FRAMES_DONE). With frames in flight at once
 * (STATUS.READY after a START_FRAME) two may end between two looks at DONE. */
uint32_t gleanmer_accel_frames_done(void);

/* ---- Map and queries ------------------------------------------------------------------------- */
struct gleanmer_map_info {
  uint32_t occupied;     /* occupied Gaussians in the map */
  uint32_t free;         /* free Gaussians */
  uint32_t high_water;   /* arena bytes in the global buffer (up to the allocator's mark) */
  uint32_t live_bytes;   /* bytes of live records + header */
  uint32_t capacity;     /* global buffer bytes the map may use */
  uint32_t cache_hits;   /* cache line accesses that hit (low 32 bits) */
  uint32_t cache_misses; /* ... that missed */
};
struct gleanmer_query_counters {
  uint32_t done;    /* coordinates answered */
  uint32_t batches; /* R-tree searches */
  uint32_t evals;   /* Gaussian evaluations */
  uint32_t cycles;  /* query-corner cycles of the phase */
};
void gleanmer_accel_map_info(struct gleanmer_map_info* info);
/* Writes the Gaussian cache back to the global buffer (completion: DONE or ERROR interrupt), so
 * the CPU reads the map at GLEANMER_GLB_BASE. */
void gleanmer_accel_flush(void);
/* Coordinates per regression batch (1..GLEANMER_REGRESSION_MAX_BATCH); 0 on success. */
int gleanmer_accel_set_query_batch(uint32_t batch);
uint32_t gleanmer_accel_query_batch(void);
/* Asks the host for the query stream (query input page) and starts the regression unit for
 * `count` coordinates (completion: DONE or ERROR interrupt). */
void gleanmer_accel_start_query(uint32_t count);
void gleanmer_accel_query_counters(struct gleanmer_query_counters* counters);

static inline uint32_t gleanmer_accel_error(uint32_t status) {
  return (status >> GLEANMER_ACCEL_STATUS_ERROR_SHIFT) & GLEANMER_ACCEL_STATUS_ERROR_MASK;
}
static inline uint32_t gleanmer_accel_error_page(uint32_t status) {
  return (status >> GLEANMER_ACCEL_STATUS_PAGE_SHIFT) & GLEANMER_ACCEL_STATUS_PAGE_MASK;
}
const char* gleanmer_accel_error_name(uint32_t code);

/* Checks magic, version and size of a config block: 0 if usable. */
int gleanmer_config_valid(const struct gleanmer_config_block* config);

#ifdef __cplusplus
}
#endif

#endif /* GLEANMER_DRIVER_GLEANMER_DRIVER_H */
