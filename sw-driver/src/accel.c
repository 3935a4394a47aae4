/* Accelerator driver (gleanmer_driver.h). */
#include "gleanmer/driver/gleanmer_driver.h"
#include "gleanmer/driver/mmio.h"

#define TOP(reg) (GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_TOP) + (reg))
#define GM(reg) (GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_GMGMT) + (reg))
#define REG(reg) (GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_REGRESSION) + (reg))

static uint32_t float_bits(float f) {
  union {
    float f;
    uint32_t u;
  } v;
  v.f = f;
  return v.u;
}

uint32_t gleanmer_accel_id(void) {
  return gleanmer_read32(TOP(GLEANMER_ACCEL_ID));
}
uint32_t gleanmer_accel_version(void) {
  return gleanmer_read32(TOP(GLEANMER_ACCEL_VERSION));
}

int gleanmer_accel_reset(void) {
  if ((gleanmer_accel_status() & GLEANMER_ACCEL_STATUS_BUSY) != 0) return -1;
  gleanmer_write32(TOP(GLEANMER_ACCEL_CONTROL), GLEANMER_ACCEL_CONTROL_RESET);
  return 0;
}

void gleanmer_accel_configure(const struct gleanmer_config_block* c) {
  gleanmer_write32(TOP(GLEANMER_ACCEL_WIDTH), c->width);
  gleanmer_write32(TOP(GLEANMER_ACCEL_HEIGHT), c->height);
  gleanmer_write32(TOP(GLEANMER_ACCEL_FX), float_bits(c->fx));
  gleanmer_write32(TOP(GLEANMER_ACCEL_FY), float_bits(c->fy));
  gleanmer_write32(TOP(GLEANMER_ACCEL_CX), float_bits(c->cx));
  gleanmer_write32(TOP(GLEANMER_ACCEL_CY), float_bits(c->cy));
  gleanmer_write32(TOP(GLEANMER_ACCEL_DEPTH_SCALE), float_bits(c->depth_scale));
  gleanmer_write32(TOP(GLEANMER_ACCEL_MAX_DEPTH), float_bits(c->max_depth));
  for (uint32_t i = 0; i < GLEANMER_THR_COUNT; ++i)
    gleanmer_write32(TOP(GLEANMER_ACCEL_THRESHOLDS + 4 * i), c->thresholds[i]);
  if (c->query_batch != 0) gleanmer_accel_set_query_batch(c->query_batch);
  gleanmer_write32(TOP(GLEANMER_ACCEL_IRQ_ENABLE),
                   GLEANMER_ACCEL_IRQ_DONE | GLEANMER_ACCEL_IRQ_ERROR);
}

void gleanmer_accel_set_pose(const uint32_t words[GLEANMER_ACCEL_POSE_WORDS]) {
  for (uint32_t i = 0; i < GLEANMER_ACCEL_POSE_WORDS; ++i)
    gleanmer_write32(TOP(GLEANMER_ACCEL_POSE + 4 * i), words[i]);
}

void gleanmer_accel_start_frame(void) {
  gleanmer_write32(TOP(GLEANMER_ACCEL_CONTROL), GLEANMER_ACCEL_CONTROL_START_FRAME);
}

uint32_t gleanmer_accel_status(void) {
  return gleanmer_read32(TOP(GLEANMER_ACCEL_STATUS));
}
uint32_t gleanmer_accel_error_info(void) {
  return gleanmer_read32(TOP(GLEANMER_ACCEL_ERROR_INFO));
}

void gleanmer_accel_frame_counters(struct gleanmer_frame_counters* c) {
  c->frame_index = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_INDEX));
  c->cycles = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_CYCLES));
  c->pixels = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_PIXELS));
  c->valid = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_VALID));
  c->no_return = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_NO_RETURN));
  c->too_far = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_TOO_FAR));
  c->rows = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_ROWS));
  c->stall_in = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_STALL_IN));
  c->stall_out = gleanmer_read32(TOP(GLEANMER_ACCEL_FRAME_STALL_OUT));
}

void gleanmer_accel_ack(uint32_t irq_bits) {
  gleanmer_write32(TOP(GLEANMER_ACCEL_IRQ_STATUS), irq_bits);
}

uint32_t gleanmer_accel_irq_status(void) {
  return gleanmer_read32(TOP(GLEANMER_ACCEL_IRQ_STATUS));
}

uint32_t gleanmer_accel_frames_done(void) {
  return gleanmer_read32(TOP(GLEANMER_ACCEL_FRAMES_DONE));
}

const char* gleanmer_accel_error_name(uint32_t code) {
  switch (code) {
    case GLEANMER_ACCEL_ERR_NONE:
      return "none";
    case GLEANMER_ACCEL_ERR_BAD_CONFIG:
      return "bad configuration register";
    case GLEANMER_ACCEL_ERR_INPUT_TIMEOUT:
      return "input timeout";
    case GLEANMER_ACCEL_ERR_STREAM_ABORT:
      return "input stream aborted";
    case GLEANMER_ACCEL_ERR_ROW_MISMATCH:
      return "row does not match the configured frame";
    case GLEANMER_ACCEL_ERR_NO_ENGINE:
      return "no such engine";
    case GLEANMER_ACCEL_ERR_BUFFER_FULL:
      return "map buffer full (frame rolled back)";
    case GLEANMER_ACCEL_ERR_NO_MAP:
      return "no map to query";
    case GLEANMER_ACCEL_ERR_BUS:
      return "bus error on a map access";
    case GLEANMER_ACCEL_ERR_BAD_QUERY:
      return "query coordinate not finite";
    default:
      return "unknown";
  }
}

int gleanmer_config_valid(const struct gleanmer_config_block* c) {
  if (c->magic != GLEANMER_CONFIG_MAGIC) return -1;
  if (c->version != GLEANMER_CONFIG_VERSION) return -2;
  if (c->size != sizeof(struct gleanmer_config_block)) return -3;
  return 0;
}

void gleanmer_accel_map_info(struct gleanmer_map_info* m) {
  m->occupied = gleanmer_read32(GM(GLEANMER_GMGMT_OCCUPIED));
  m->free = gleanmer_read32(GM(GLEANMER_GMGMT_FREE));
  m->high_water = gleanmer_read32(GM(GLEANMER_GMGMT_HIGH_WATER));
  m->live_bytes = gleanmer_read32(GM(GLEANMER_GMGMT_LIVE_BYTES));
  m->capacity = gleanmer_read32(GM(GLEANMER_GMGMT_CAPACITY));
  m->cache_hits = gleanmer_read32(GM(GLEANMER_GMGMT_CACHE_HITS));
  m->cache_misses = gleanmer_read32(GM(GLEANMER_GMGMT_CACHE_MISSES));
}

void gleanmer_accel_flush(void) {
  gleanmer_write32(TOP(GLEANMER_ACCEL_CONTROL), GLEANMER_ACCEL_CONTROL_FLUSH);
}

int gleanmer_accel_set_query_batch(uint32_t batch) {
  if (batch < 1 || batch > GLEANMER_REGRESSION_MAX_BATCH) return -1;
  gleanmer_write32(REG(GLEANMER_REGRESSION_BATCH), batch);
  return 0;
}

uint32_t gleanmer_accel_query_batch(void) {
  return gleanmer_read32(REG(GLEANMER_REGRESSION_BATCH));
}

void gleanmer_accel_start_query(uint32_t count) {
  gleanmer_write32(REG(GLEANMER_REGRESSION_COUNT), count);
  gleanmer_write32(GLEANMER_QIN_BASE + GLEANMER_QIN_CONTROL, GLEANMER_QIN_CONTROL_REQUEST);
  gleanmer_write32(TOP(GLEANMER_ACCEL_CONTROL), GLEANMER_ACCEL_CONTROL_START_QUERY);
}

void gleanmer_accel_query_counters(struct gleanmer_query_counters* q) {
  q->done = gleanmer_read32(REG(GLEANMER_REGRESSION_DONE));
  q->batches = gleanmer_read32(REG(GLEANMER_REGRESSION_BATCHES));
  q->evals = gleanmer_read32(REG(GLEANMER_REGRESSION_EVALS));
  q->cycles = gleanmer_read32(REG(GLEANMER_REGRESSION_CYCLES));
}
