/* The Gleanmer frame loop (docs/architecture.md "Firmware"): the firmware that
 * `gleanmer-vp run --scenario` runs by default.
 *
 * Boot: check the config block the VP filled from the scenario (struct gleanmer_config_block,
 * symbol gleanmer_config_block), reset and configure the accelerator from it (intrinsics, depth
 * scale, max depth, thresholds). Then per frame: sleep (WFI; with the config block's wait_mode
 * GLEANMER_WAIT_POLL, key firmware.wait = poll, poll instead) until FRAME_READY, check the frame
 * header against the configuration, copy the pose from the mailbox into the accelerator's pose
 * registers, acknowledge header and pose (the host may send the next frame), START_FRAME; then,
 * while the accelerator has no free frame slot (STATUS.READY clear), sleep until ACCEL_DONE or
 * ACCEL_ERROR. With two frames in flight (accel.frame_pipeline_depth 2) the next frame is thus
 * started while this one is fused; with one, each frame ends before the next header is read. A
 * frame's end: read status and the per-frame counters, and print one summary line every
 * `report_every` frames. The line of frame N is printed after the next frame has been started, so
 * the console output overlaps the accelerator's work instead of delaying the next frame. The loop
 * ends at the host's end of stream, after the frames still in flight.
 *
 * Then, if the config block asks for queries: the query phase (the accelerator switches to its
 * query corner): ask the host for the coordinate stream, START_QUERY for that many coordinates,
 * sleep until DONE or ERROR, report. Finally FLUSH the Gaussian cache so the map is in the global
 * buffer for the CPU (and the host), and print the map's size. A map that outgrows the buffer ends
 * its frame with the BUFFER_FULL error (the frame is rolled back): reported, the map of the frames
 * before it flushed to the buffer and its size printed ("map kept: ..."), exit 3.
 *
 * Exit codes (sim-control EXIT): 0 all frames done; 2 IO error (depth input or pose mailbox:
 * short/oversize payload, bad header, pose overrun); 3 accelerator error status; 4 bus error
 * (load/store/fetch access fault: DECERR or SLVERR); 5 config block not filled or invalid;
 * 6 frame header or pose does not match; 7 fewer or more frames than the config block says. */
#include <stdio.h>
#include <stdlib.h>

#include "gleanmer/driver/csr.h"
#include "gleanmer/driver/gleanmer_driver.h"
#include "gleanmer/driver/mmio.h"
#include "gleanmer_fw/runtime.h"

#define EXIT_IO_ERROR 2
#define EXIT_ACCEL_ERROR 3
#define EXIT_BUS_ERROR 4
#define EXIT_BAD_CONFIG 5
#define EXIT_BAD_FRAME 6
#define EXIT_FRAME_COUNT 7

/* Filled by gleanmer-vp through the SRAM backdoor before reset. In .data (not .bss), so the
 * start code does not zero it. */
__attribute__((
    section(".data.gleanmer_config"))) struct gleanmer_config_block gleanmer_config_block;

#define EV_FRAME GLEANMER_EVENT(GLEANMER_INTC_SRC_FRAME_READY)
#define EV_DONE GLEANMER_EVENT(GLEANMER_INTC_SRC_ACCEL_DONE)
#define EV_ERROR GLEANMER_EVENT(GLEANMER_INTC_SRC_ACCEL_ERROR)
#define EV_IO GLEANMER_EVENT(GLEANMER_INTC_SRC_IO_ERROR)

typedef unsigned long ul; /* printf's %lu for uint32_t */

static void report(const struct gleanmer_frame_counters* c) {
  printf(
      "frame %lu: %lu cycles, %lu of %lu pixels valid (%lu no return, %lu too far), "
      "stall in %lu out %lu\n",
      (ul)c->frame_index, (ul)c->cycles, (ul)c->valid, (ul)c->pixels, (ul)c->no_return,
      (ul)c->too_far, (ul)c->stall_in, (ul)c->stall_out);
}

static int on_trap(struct gleanmer_trap_frame* f) {
  const char* what = f->mcause == GLEANMER_CAUSE_LOAD_ACCESS    ? "load"
                     : f->mcause == GLEANMER_CAUSE_STORE_ACCESS ? "store"
                     : f->mcause == GLEANMER_CAUSE_FETCH_ACCESS ? "fetch"
                                                                : NULL;
  if (what == NULL) return 0; /* anything else: the runtime's default report */
  printf("bus error: %s access fault at address 0x%08lx (pc 0x%08lx)\n", what, (ul)f->mtval,
         (ul)f->mepc);
  exit(EXIT_BUS_ERROR);
}

static void io_error_exit(void) {
  const uint32_t depth = gleanmer_depth_status();
  const uint32_t pose = gleanmer_pose_status();
  if (depth & GLEANMER_DEPTH_STATUS_ERROR) {
    const uint32_t code = gleanmer_io_error(depth);
    printf("frame %lu: depth input error %lu (%s), %lu bytes (header says %lu)\n",
           (ul)gleanmer_depth_error_frame(), (ul)code, gleanmer_io_error_name(code),
           (ul)gleanmer_depth_error_info(),
           (ul)(gleanmer_config_block.width * gleanmer_config_block.height * 2));
  }
  if (pose & GLEANMER_POSE_STATUS_ERROR) {
    const uint32_t code = gleanmer_io_error(pose);
    printf("frame %lu: pose mailbox error %lu (%s)\n", (ul)gleanmer_pose_frame(), (ul)code,
           gleanmer_io_error_name(code));
  }
  exit(EXIT_IO_ERROR);
}

static int io_error_pending(void) {
  return ((gleanmer_depth_status() & GLEANMER_DEPTH_STATUS_ERROR) |
          (gleanmer_pose_status() & GLEANMER_POSE_STATUS_ERROR)) != 0;
}

/* Sleeps until the accelerator's DONE or ERROR; prints the error: 0 done, -1 error. */
static int wait_accel(const char* what) {
  const uint32_t ev = gleanmer_wait_event(EV_DONE | EV_ERROR | EV_IO);
  if (ev == GLEANMER_INTC_SRC_IO_ERROR) io_error_exit();
  const uint32_t status = gleanmer_accel_status();
  gleanmer_accel_ack(GLEANMER_ACCEL_IRQ_DONE | GLEANMER_ACCEL_IRQ_ERROR);
  if (status & GLEANMER_ACCEL_STATUS_ERROR) {
    const uint32_t code = gleanmer_accel_error(status);
    printf("%s: accelerator error %lu (%s) in engine page %lu, info %lu\n", what, (ul)code,
           gleanmer_accel_error_name(code), (ul)gleanmer_accel_error_page(status),
           (ul)gleanmer_accel_error_info());
    return -1;
  }
  return 0;
}

/* FLUSH (the map's bytes into the global buffer for the CPU and the host), then the map's size:
 * 0 done, -1 the flush failed. */
static int report_map(const char* what) {
  gleanmer_accel_flush();
  if (wait_accel("cache flush") != 0) return -1;
  struct gleanmer_map_info m;
  gleanmer_accel_map_info(&m);
  printf(
      "%s: %lu occupied + %lu free Gaussians, %lu bytes in the global buffer (%lu live) of "
      "%lu\n",
      what, (ul)m.occupied, (ul)m.free, (ul)m.high_water, (ul)m.live_bytes, (ul)m.capacity);
  return 0;
}

/* Frames between START_FRAME and their end, and what the loop has seen of them. */
#define MAX_IN_FLIGHT 4u                  /* accel.frame_pipeline_depth at most */
static uint32_t in_flight[MAX_IN_FLIGHT]; /* header frame indices, by start order */
static struct {
  uint32_t started;
  uint32_t done;
  uint64_t cycles;
  uint32_t max_cycles;
  struct gleanmer_frame_counters last;
  int report_pending;
} loop;

/* The accelerator's DONE or ERROR event (or an IO error): a frame ended. 0 to go on, else the
 * exit code. An error names the frame it belongs to: the map's errors the oldest frame in flight
 * (the one being fused), the others the frame started last. */
static int on_accel_event(uint32_t ev) {
  if (ev == GLEANMER_INTC_SRC_IO_ERROR) io_error_exit();
  const uint32_t status = gleanmer_accel_status();
  if (status & GLEANMER_ACCEL_STATUS_ERROR) {
    /* The accelerator's error may be the consequence of an IO error (an aborted stream). */
    if (io_error_pending()) io_error_exit();
    const uint32_t code = gleanmer_accel_error(status);
    const uint32_t page = gleanmer_accel_error_page(status);
    const uint32_t oldest = in_flight[loop.done % MAX_IN_FLIGHT];
    const uint32_t newest = in_flight[(loop.started - 1u) % MAX_IN_FLIGHT];
    const int map_error = page == GLEANMER_ACCEL_PAGE_GMGMT || page == GLEANMER_ACCEL_PAGE_FUSION;
    printf("frame %lu: accelerator error %lu (%s) in engine page %lu, info %lu\n",
           (ul)(map_error ? oldest : newest), (ul)code, gleanmer_accel_error_name(code), (ul)page,
           (ul)gleanmer_accel_error_info());
    if (code == GLEANMER_ACCEL_ERR_BUFFER_FULL) {
      /* The frame was rolled back: the map of the frames before it is intact. Write the cache
       * back so the host finds that map in the global buffer, then stop. */
      gleanmer_accel_ack(GLEANMER_ACCEL_IRQ_ERROR);
      report_map("map kept");
    }
    return EXIT_ACCEL_ERROR;
  }
  if ((gleanmer_accel_irq_status() & GLEANMER_ACCEL_IRQ_DONE) == 0) return 0; /* nothing ended */
  if (loop.report_pending) { /* the line of the frame before, not printed yet */
    report(&loop.last);
    loop.report_pending = 0;
  }
  gleanmer_accel_frame_counters(&loop.last); /* the counters of the frame that ended last */
  gleanmer_accel_ack(GLEANMER_ACCEL_IRQ_DONE);
  loop.done = gleanmer_accel_frames_done();
  loop.cycles += loop.last.cycles;
  if (loop.last.cycles > loop.max_cycles) loop.max_cycles = loop.last.cycles;
  loop.report_pending = gleanmer_config_block.report_every != 0 &&
                        loop.done % gleanmer_config_block.report_every == 0;
  return 0;
}

int main(void) {
  gleanmer_set_trap_handler(on_trap);
  const struct gleanmer_config_block* cfg = &gleanmer_config_block;
  if (gleanmer_config_valid(cfg) != 0) {
    printf("config block not filled by the VP (magic 0x%08lx, version %lu, size %lu)\n",
           (ul)cfg->magic, (ul)cfg->version, (ul)cfg->size);
    return EXIT_BAD_CONFIG;
  }
  if (gleanmer_accel_id() != GLEANMER_ACCEL_ID_VALUE) {
    printf("no Gleanmer accelerator (id 0x%08lx)\n", (ul)gleanmer_accel_id());
    return EXIT_ACCEL_ERROR;
  }
  gleanmer_accel_reset();
  gleanmer_accel_configure(cfg);
  gleanmer_events_init(EV_FRAME | EV_DONE | EV_ERROR | EV_IO);
  gleanmer_set_event_polling(cfg->wait_mode == GLEANMER_WAIT_POLL);
  printf("frame loop: %lux%lu, %lu frames, summary every %lu\n", (ul)cfg->width, (ul)cfg->height,
         (ul)cfg->frames, (ul)cfg->report_every);

  uint32_t pose[GLEANMER_POSE_WORDS];
  for (;;) {
    /* Sleep until the next frame's header; a frame in flight may end meanwhile. */
    const uint32_t ev = gleanmer_wait_event(EV_FRAME | EV_DONE | EV_ERROR | EV_IO);
    if (ev == GLEANMER_INTC_SRC_IO_ERROR) io_error_exit();
    if (ev != GLEANMER_INTC_SRC_FRAME_READY) {
      const int rc = on_accel_event(ev);
      if (rc != 0) return rc;
      continue;
    }
    const uint32_t st = gleanmer_depth_status();
    if (st & GLEANMER_DEPTH_STATUS_ERROR) io_error_exit();
    if ((st & GLEANMER_DEPTH_STATUS_FRAME_VALID) == 0) {
      if (st & GLEANMER_DEPTH_STATUS_END_OF_STREAM) break;
      continue; /* a stale event */
    }
    struct gleanmer_frame_header h;
    gleanmer_depth_header(&h);
    if (h.width != cfg->width || h.height != cfg->height) {
      printf("frame %lu: %lux%lu pixels, the config block says %lux%lu\n", (ul)h.frame_index,
             (ul)h.width, (ul)h.height, (ul)cfg->width, (ul)cfg->height);
      return EXIT_BAD_FRAME;
    }
    const uint32_t pst = gleanmer_pose_status();
    if (pst & GLEANMER_POSE_STATUS_ERROR) io_error_exit();
    if ((pst & GLEANMER_POSE_STATUS_FULL) == 0 || gleanmer_pose_frame() != h.frame_index) {
      printf("frame %lu: no pose in the mailbox for it\n", (ul)h.frame_index);
      return EXIT_BAD_FRAME;
    }
    gleanmer_pose_read(pose);
    gleanmer_accel_set_pose(pose);
    gleanmer_pose_ack();
    gleanmer_depth_ack();
    gleanmer_accel_start_frame();
    in_flight[loop.started % MAX_IN_FLIGHT] = h.frame_index;
    loop.started++;
#ifdef GLEANMER_FRAME_LOOP_INJECT_BUS_ERROR
    /* Test build (frame_loop_bus_error.elf): a firmware bug writing a read-only register of the
     * accelerator answers SLVERR, i.e. a store access fault, in the second frame. */
    if (loop.started == 2)
      gleanmer_write32(GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_TOP) + GLEANMER_ACCEL_STATUS,
                       0);
#endif
    if (loop.report_pending) { /* the previous frame's line, while this one runs */
      report(&loop.last);
      loop.report_pending = 0;
    }
    /* With every frame slot taken (one slot: this frame), wait for a frame's end before the
     * next header; with a free slot (accel.frame_pipeline_depth 2) go on to the next frame. */
    while ((gleanmer_accel_status() & GLEANMER_ACCEL_STATUS_READY) == 0) {
      const int rc = on_accel_event(gleanmer_wait_event(EV_DONE | EV_ERROR | EV_IO));
      if (rc != 0) return rc;
    }
  }
  while (loop.done < loop.started) { /* the frames still in flight */
    const int rc = on_accel_event(gleanmer_wait_event(EV_DONE | EV_ERROR | EV_IO));
    if (rc != 0) return rc;
  }
  if (loop.report_pending) report(&loop.last);
  if (io_error_pending()) io_error_exit();
  const uint32_t frames = loop.done;
  if (cfg->frames != 0 && frames != cfg->frames) {
    printf("end of stream after %lu frames, the config block says %lu\n", (ul)frames,
           (ul)cfg->frames);
    return EXIT_FRAME_COUNT;
  }
  printf("frames done: %lu, accelerator cycles %lu (mean %lu, max %lu per frame)\n", (ul)frames,
         (ul)loop.cycles, (ul)(frames ? loop.cycles / frames : 0), (ul)loop.max_cycles);

  if (cfg->query_coordinates != 0 && frames != 0) {
    gleanmer_accel_start_query(cfg->query_coordinates);
    if (wait_accel("query phase") != 0) return EXIT_ACCEL_ERROR;
    struct gleanmer_query_counters q;
    gleanmer_accel_query_counters(&q);
    printf(
        "queries done: %lu coordinates in batches of %lu, %lu R-tree searches, %lu evaluations, "
        "%lu query cycles\n",
        (ul)q.done, (ul)gleanmer_accel_query_batch(), (ul)q.batches, (ul)q.evals, (ul)q.cycles);
  }
  if (frames != 0 && report_map("map") != 0) return EXIT_ACCEL_ERROR;
  return 0;
}
