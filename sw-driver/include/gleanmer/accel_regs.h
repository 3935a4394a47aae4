/* Accelerator register block at GLEANMER_ACCEL_BASE (64 KB): a top page (page 0) and one 4 KB
 * page per engine (docs/architecture.md "Accelerator engines"). The single source of truth for
 * firmware (C, RV32) and the models (models/accel); docs/registers.md documents every define (a
 * test checks the values). All registers are 32-bit; floats are IEEE float32 bit patterns. An
 * access to a page or offset without a register answers SLVERR.
 *
 * Also the firmware config block (struct gleanmer_config_block) that the VP fills from the
 * scenario before reset. */
#ifndef GLEANMER_ACCEL_REGS_H
#define GLEANMER_ACCEL_REGS_H

#include <stdint.h>

#include "gleanmer/memory_map.h"

/* ---- Pages ---------------------------------------------------------------------------------- */
#define GLEANMER_ACCEL_PAGE_TOP 0u
#define GLEANMER_ACCEL_PAGE_DECODER 1u    /* depth decoder */
#define GLEANMER_ACCEL_PAGE_SS 2u         /* scanline segmentation */
#define GLEANMER_ACCEL_PAGE_SF 3u         /* segment fusion (+ occupied Gaussians) */
#define GLEANMER_ACCEL_PAGE_FGBG 4u       /* free Gaussian bases */
#define GLEANMER_ACCEL_PAGE_FUSION 5u     /* fusion engine (free space, map fusion math) */
#define GLEANMER_ACCEL_PAGE_GMGMT 6u      /* Gaussian management: R-tree engine + cache */
#define GLEANMER_ACCEL_PAGE_REGRESSION 7u /* regression unit (queries) */
#define GLEANMER_ACCEL_NUM_PAGES 16u
#define GLEANMER_ACCEL_PAGE_ADDR(page) (GLEANMER_ACCEL_BASE + (page)*GLEANMER_ACCEL_PAGE_SIZE)

/* ---- Top page ------------------------------------------------------------------------------- */
#define GLEANMER_ACCEL_ID 0x000u          /* R: GLEANMER_ACCEL_ID_VALUE */
#define GLEANMER_ACCEL_VERSION 0x004u     /* R: major << 16 | minor */
#define GLEANMER_ACCEL_CONTROL 0x008u     /* W: START_FRAME / START_QUERY / RESET */
#define GLEANMER_ACCEL_STATUS 0x00Cu      /* R: BUSY, DONE, ERROR; code 15:8; engine page 23:16 */
#define GLEANMER_ACCEL_IRQ_ENABLE 0x010u  /* RW: DONE, ERROR */
#define GLEANMER_ACCEL_IRQ_STATUS 0x014u  /* R; W1C: DONE, ERROR */
#define GLEANMER_ACCEL_ERROR_INFO 0x018u  /* R: detail of the error (row, register offset) */
#define GLEANMER_ACCEL_FRAME_INDEX 0x01Cu /* R: stream index of the last frame started */
#define GLEANMER_ACCEL_FRAMES_DONE 0x020u /* R: frames completed since reset */
#define GLEANMER_ACCEL_OPTIONS 0x024u     /* R: the chip's build options (OPTIONS_* bits) */
#define GLEANMER_ACCEL_PHASE 0x028u       /* R: 0 construction (125 MHz corner), 1 query */

#define GLEANMER_ACCEL_OPTIONS_FLOAT19 0x1u     /* Gaussian records in the 19-bit format */
#define GLEANMER_ACCEL_OPTIONS_FGBG_GAUSS 0x2u  /* free bases from occupied Gaussians */
#define GLEANMER_ACCEL_OPTIONS_SLOPE_APPROX 0x4u /* SS slope approximation (no interleave) */
#define GLEANMER_ACCEL_OPTIONS_CACHE 0x8u       /* a Gaussian cache is present */

#define GLEANMER_ACCEL_ID_VALUE 0x474C4D52u /* "GLMR" */
#define GLEANMER_ACCEL_VERSION_VALUE 0x00010000u

#define GLEANMER_ACCEL_CONTROL_START_FRAME 0x1u /* refused (SLVERR) while BUSY */
#define GLEANMER_ACCEL_CONTROL_START_QUERY 0x2u /* refused (SLVERR) while BUSY */
#define GLEANMER_ACCEL_CONTROL_RESET 0x4u /* clears status, counters, engine FIFOs and the map */
#define GLEANMER_ACCEL_CONTROL_FLUSH 0x8u /* writes the Gaussian cache back to the global buffer */

#define GLEANMER_ACCEL_STATUS_BUSY 0x1u
#define GLEANMER_ACCEL_STATUS_DONE 0x2u  /* the last frame completed */
#define GLEANMER_ACCEL_STATUS_ERROR 0x4u /* the last frame ended with an error */
#define GLEANMER_ACCEL_STATUS_READY 0x8u /* START_FRAME is taken now (a frame slot is free) */
#define GLEANMER_ACCEL_STATUS_ERROR_SHIFT 8u
#define GLEANMER_ACCEL_STATUS_ERROR_MASK 0xFFu
#define GLEANMER_ACCEL_STATUS_PAGE_SHIFT 16u
#define GLEANMER_ACCEL_STATUS_PAGE_MASK 0xFFu

#define GLEANMER_ACCEL_IRQ_DONE 0x1u  /* -> interrupt controller GLEANMER_INTC_SRC_ACCEL_DONE */
#define GLEANMER_ACCEL_IRQ_ERROR 0x2u /* -> GLEANMER_INTC_SRC_ACCEL_ERROR */

/* Error codes (STATUS bits 15:8). */
#define GLEANMER_ACCEL_ERR_NONE 0u
#define GLEANMER_ACCEL_ERR_BAD_CONFIG 1u    /* a config register out of range; info = offset */
#define GLEANMER_ACCEL_ERR_INPUT_TIMEOUT 2u /* no input for the timeout; info = row */
#define GLEANMER_ACCEL_ERR_STREAM_ABORT 3u  /* the depth input aborted the frame; info = row */
#define GLEANMER_ACCEL_ERR_ROW_MISMATCH 4u  /* row width/index differs from the config; info = row \
                                             */
#define GLEANMER_ACCEL_ERR_NO_ENGINE 5u     /* a command for an engine this model lacks */
#define GLEANMER_ACCEL_ERR_BUFFER_FULL 6u   /* the map does not fit the global buffer; the frame
                                               is rolled back; info = bytes requested */
#define GLEANMER_ACCEL_ERR_NO_MAP 7u        /* START_QUERY before any frame built a map */
#define GLEANMER_ACCEL_ERR_BUS 8u           /* an AXI error on a map access; info = offset */
#define GLEANMER_ACCEL_ERR_BAD_QUERY 9u     /* a non-finite query coordinate; info = batch */

/* Per-frame counters of the last frame (latched at DONE or ERROR). */
#define GLEANMER_ACCEL_FRAME_CYCLES 0x040u    /* construction cycles from START_FRAME to DONE */
#define GLEANMER_ACCEL_FRAME_PIXELS 0x044u    /* pixels decoded */
#define GLEANMER_ACCEL_FRAME_VALID 0x048u     /* valid pixels (points back-projected) */
#define GLEANMER_ACCEL_FRAME_NO_RETURN 0x04Cu /* pixels with depth 0 (no return) */
#define GLEANMER_ACCEL_FRAME_TOO_FAR 0x050u   /* pixels beyond MAX_DEPTH */
#define GLEANMER_ACCEL_FRAME_ROWS 0x054u      /* rows decoded */
#define GLEANMER_ACCEL_FRAME_STALL_IN 0x058u  /* decoder cycles waiting for input */
#define GLEANMER_ACCEL_FRAME_STALL_OUT 0x05Cu /* decoder cycles back-pressured by its output */

/* Camera pose of the frame (camera-to-world), set by firmware before START_FRAME. */
#define GLEANMER_ACCEL_POSE 0x080u /* RW: 12 float32 words: r00..r22 (row-major), t0..t2 */
#define GLEANMER_ACCEL_POSE_WORDS 12u

/* Camera and depth configuration. */
#define GLEANMER_ACCEL_WIDTH 0x0C0u       /* RW: pixels per row, 1..GLEANMER_DEPTH_MAX_WIDTH */
#define GLEANMER_ACCEL_HEIGHT 0x0C4u      /* RW: rows, 1..GLEANMER_DEPTH_MAX_HEIGHT */
#define GLEANMER_ACCEL_FX 0x0C8u          /* RW float: focal length x (pixels), > 0 */
#define GLEANMER_ACCEL_FY 0x0CCu          /* RW float: focal length y (pixels), > 0 */
#define GLEANMER_ACCEL_CX 0x0D0u          /* RW float: principal point x (pixels) */
#define GLEANMER_ACCEL_CY 0x0D4u          /* RW float: principal point y (pixels) */
#define GLEANMER_ACCEL_DEPTH_SCALE 0x0D8u /* RW float: 16-bit depth units per metre, > 0 */
#define GLEANMER_ACCEL_MAX_DEPTH 0x0DCu   /* RW float: metres; farther pixels are invalid, > 0 */

/* Algorithm thresholds (GMMap parameters, docs/gmmap.md section 3) for the
 * SS, SF and fusion engines: GLEANMER_THR_COUNT words from GLEANMER_ACCEL_THRESHOLDS, index
 * GLEANMER_THR_*; float32 unless marked (int). Stored now, consumed by the next issue's engines. */
#define GLEANMER_ACCEL_THRESHOLDS 0x100u
#define GLEANMER_THR_ADAPTIVE_THRESH_SCALE 0u
#define GLEANMER_THR_NOISE_FLOOR 1u
#define GLEANMER_THR_NOISE_THRESH 2u
#define GLEANMER_THR_LINE_T 3u
#define GLEANMER_THR_OCC_X_T 4u        /* int, pixels */
#define GLEANMER_THR_NCHECK_T 5u       /* int, pixels */
#define GLEANMER_THR_MAX_INCOMPLETE 6u /* int */
#define GLEANMER_THR_SPARSE_T 7u       /* int */
#define GLEANMER_THR_ANGLE_T 8u
#define GLEANMER_THR_NUM_LINE_T 9u    /* int */
#define GLEANMER_THR_NUM_PIXELS_T 10u /* int */
#define GLEANMER_THR_HELL_FREE 11u
#define GLEANMER_THR_HELL_OBS_SCALE 12u
#define GLEANMER_THR_HELL_OVERSIZED 13u
#define GLEANMER_THR_HELL_MIN 14u
#define GLEANMER_THR_HELL_OCC_CAP 15u
#define GLEANMER_THR_MIN_GAU_LEN 16u
#define GLEANMER_THR_FRAME_MAX_SCALE 17u
#define GLEANMER_THR_FUSION_MAX_SCALE 18u
#define GLEANMER_THR_GAU_BD_SCALE 19u
#define GLEANMER_THR_UNEXPLORED_EVIDENCE 20u /* pi0 of the regression prior */
#define GLEANMER_THR_UNEXPLORED_VARIANCE 21u /* sigma0^2 of the regression prior */
#define GLEANMER_THR_FREE_SPACE_DIST_SCALE 22u
#define GLEANMER_THR_SLOPE_LAG 23u      /* int, pixels (slope approximation) */
#define GLEANMER_THR_FGBG_RAYS 24u      /* int: K representative rays per occupied Gaussian */
#define GLEANMER_THR_COUNT 25u

/* ---- Every engine page: common registers (offsets from the page) ---------------------------- */
#define GLEANMER_ENGINE_ID 0x00u               /* R: GLEANMER_ENGINE_ID_TAG | page */
#define GLEANMER_ENGINE_STATUS 0x04u           /* R: BUSY, STALL_IN, STALL_OUT */
#define GLEANMER_ENGINE_BUSY_CYCLES 0x08u      /* R: cycles working (low 32 bits) */
#define GLEANMER_ENGINE_STALL_IN_CYCLES 0x0Cu  /* R: cycles waiting for input (low 32 bits) */
#define GLEANMER_ENGINE_STALL_OUT_CYCLES 0x10u /* R: cycles back-pressured (low 32 bits) */
#define GLEANMER_ENGINE_FRAMES 0x14u           /* R: frames the engine completed */
#define GLEANMER_ENGINE_IN_LEVEL 0x18u         /* R: entries in its input FIFO */
#define GLEANMER_ENGINE_OUT_LEVEL 0x1Cu        /* R: entries in its output FIFO */
#define GLEANMER_ENGINE_SPECIFIC 0x40u         /* engine-specific registers start here */

#define GLEANMER_ENGINE_ID_TAG 0x454E0000u
#define GLEANMER_ENGINE_STATUS_BUSY 0x1u
#define GLEANMER_ENGINE_STATUS_STALL_IN 0x2u
#define GLEANMER_ENGINE_STATUS_STALL_OUT 0x4u

/* Depth decoder page (GLEANMER_ACCEL_PAGE_DECODER). */
#define GLEANMER_DECODER_ROWS 0x40u   /* R: rows decoded since reset */
#define GLEANMER_DECODER_PIXELS 0x44u /* R: pixels decoded since reset (low 32 bits) */
#define GLEANMER_DECODER_VALID 0x48u  /* R: valid pixels since reset (low 32 bits) */

/* SS page (GLEANMER_ACCEL_PAGE_SS); counters since reset, low 32 bits. */
#define GLEANMER_SS_POINTS 0x40u     /* R: points segmented */
#define GLEANMER_SS_SEGMENTS 0x44u   /* R: segments emitted to SF */
#define GLEANMER_SS_INTERLEAVE 0x48u /* R: rows interleaved (4 exact slope, 1 approximation) */

/* SF page (GLEANMER_ACCEL_PAGE_SF). */
#define GLEANMER_SF_SEGMENTS 0x40u  /* R: segments fused */
#define GLEANMER_SF_CLUSTERS 0x44u  /* R: clusters kept (occupied Gaussians created) */
#define GLEANMER_SF_GAUSSIANS 0x48u /* R: occupied Gaussians created */

/* FGBG page (GLEANMER_ACCEL_PAGE_FGBG). */
#define GLEANMER_FGBG_BASES 0x40u /* R: free bases generated */
#define GLEANMER_FGBG_RAYS 0x44u  /* R: representative rays sampled (gaussians method) */
#define GLEANMER_FGBG_METHOD 0x48u /* R: 0 segments (pixel rays), 1 occupied Gaussians */

/* Fusion page (GLEANMER_ACCEL_PAGE_FUSION). */
#define GLEANMER_FUSION_LOCAL_OCC 0x40u  /* R: local occupied Gaussians of the last frame */
#define GLEANMER_FUSION_LOCAL_FREE 0x44u /* R: local free Gaussians of the last frame */
#define GLEANMER_FUSION_MERGES 0x48u     /* R: local-global merges since reset */
#define GLEANMER_FUSION_TESTS 0x4Cu      /* R: Hellinger tests since reset */

/* Gaussian management page (GLEANMER_ACCEL_PAGE_GMGMT): the map in the global buffer. */
#define GLEANMER_GMGMT_OCCUPIED 0x40u    /* R: occupied Gaussians in the map */
#define GLEANMER_GMGMT_FREE 0x44u        /* R: free Gaussians in the map */
#define GLEANMER_GMGMT_HIGH_WATER 0x48u  /* R: bytes of the arena up to its high-water mark */
#define GLEANMER_GMGMT_LIVE_BYTES 0x4Cu  /* R: bytes of live records + header */
#define GLEANMER_GMGMT_CAPACITY 0x50u    /* R: bytes of global buffer the map may use */
#define GLEANMER_GMGMT_ROOT 0x54u        /* R: global R-tree root (buffer offset) */
#define GLEANMER_GMGMT_CACHE_HITS 0x58u  /* R: cache line accesses that hit (low 32 bits) */
#define GLEANMER_GMGMT_CACHE_MISSES 0x5Cu /* R: cache line accesses that missed (low 32 bits) */
#define GLEANMER_GMGMT_CACHE_KB 0x60u    /* R: cache capacity in KB (0 = no cache) */
#define GLEANMER_GMGMT_FLUSHES 0x64u     /* R: cache flushes done */

/* Regression page (GLEANMER_ACCEL_PAGE_REGRESSION). */
#define GLEANMER_REGRESSION_BATCH 0x40u   /* RW: coordinates per batch, 1..64 (reset: config) */
#define GLEANMER_REGRESSION_COUNT 0x44u   /* RW: coordinates START_QUERY answers */
#define GLEANMER_REGRESSION_DONE 0x48u    /* R: coordinates answered in this query phase */
#define GLEANMER_REGRESSION_BATCHES 0x4Cu /* R: batches (R-tree searches) in this phase */
#define GLEANMER_REGRESSION_EVALS 0x50u   /* R: Gaussian evaluations in this phase (low 32) */
#define GLEANMER_REGRESSION_CYCLES 0x54u  /* R: query cycles of this phase (low 32 bits) */
#define GLEANMER_REGRESSION_MAX_BATCH 64u

/* ---- Firmware config block ------------------------------------------------------------------ */
/* The frame-loop firmware defines `struct gleanmer_config_block gleanmer_config_block` (in
 * .data). gleanmer-vp finds the symbol in the ELF and fills it from the scenario through the
 * SRAM backdoor before reset (docs/architecture.md); firmware checks magic, version and size. */
#define GLEANMER_CONFIG_MAGIC 0x47434647u /* "GCFG" */
#define GLEANMER_CONFIG_VERSION 3u
#define GLEANMER_CONFIG_SYMBOL "gleanmer_config_block"

struct gleanmer_config_block {
  uint32_t magic;        /* GLEANMER_CONFIG_MAGIC once filled */
  uint32_t version;      /* GLEANMER_CONFIG_VERSION */
  uint32_t size;         /* sizeof(struct gleanmer_config_block) */
  uint32_t frames;       /* frames the host sends (0 = until end of stream) */
  uint32_t report_every; /* one summary line every N frames (0 = only the final line) */
  uint32_t width;        /* -> GLEANMER_ACCEL_WIDTH */
  uint32_t height;       /* -> GLEANMER_ACCEL_HEIGHT */
  float fx, fy, cx, cy;  /* -> GLEANMER_ACCEL_FX .. CY */
  float depth_scale;     /* -> GLEANMER_ACCEL_DEPTH_SCALE */
  float max_depth;       /* -> GLEANMER_ACCEL_MAX_DEPTH */
  uint32_t thresholds[GLEANMER_THR_COUNT]; /* -> GLEANMER_ACCEL_THRESHOLDS (bit patterns) */
  uint32_t query_batch;       /* -> GLEANMER_REGRESSION_BATCH (0 = keep the reset value) */
  uint32_t query_coordinates; /* coordinates of the query phase after the frames (0 = none) */
  uint32_t wait_mode;         /* GLEANMER_WAIT_*: how the firmware waits for its events */
};

#define GLEANMER_WAIT_WFI 0u  /* sleep in WFI until an interrupt */
#define GLEANMER_WAIT_POLL 1u /* poll the interrupt controller, never sleep */

#endif /* GLEANMER_ACCEL_REGS_H */
