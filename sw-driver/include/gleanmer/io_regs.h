/* External IO register pages (docs/architecture.md "SoC platform"), offsets from each page's base:
 *   depth input    GLEANMER_IO_BASE + GLEANMER_IO_DEPTH_OFFSET
 *   pose mailbox   GLEANMER_IO_BASE + GLEANMER_IO_POSE_OFFSET
 *   query input    GLEANMER_IO_BASE + GLEANMER_IO_QUERY_IN_OFFSET
 *   query output   GLEANMER_IO_BASE + GLEANMER_IO_QUERY_OUT_OFFSET
 * The host link (the testbench, models/io HostLink) streams data into these blocks; the depth
 * pixels and query coordinates go from the IO FIFOs straight to the accelerator engines, the
 * firmware sees headers, status, levels and counters. Plain C; docs/registers.md documents every
 * define (a test checks the values). All registers are 32-bit. */
#ifndef GLEANMER_IO_REGS_H
#define GLEANMER_IO_REGS_H

#include "gleanmer/memory_map.h"

#define GLEANMER_DEPTH_BASE (GLEANMER_IO_BASE + GLEANMER_IO_DEPTH_OFFSET)
#define GLEANMER_POSE_BASE (GLEANMER_IO_BASE + GLEANMER_IO_POSE_OFFSET)
#define GLEANMER_QIN_BASE (GLEANMER_IO_BASE + GLEANMER_IO_QUERY_IN_OFFSET)
#define GLEANMER_QOUT_BASE (GLEANMER_IO_BASE + GLEANMER_IO_QUERY_OUT_OFFSET)

/* ---- Error codes (STATUS bits 15:8 of every IO page) ---------------------------------------- */
#define GLEANMER_IO_ERR_NONE 0u
#define GLEANMER_IO_ERR_BAD_HEADER 1u       /* payload != width*height*2, or a size out of range */
#define GLEANMER_IO_ERR_SHORT_PAYLOAD 2u    /* next header (or end of stream) before the payload */
#define GLEANMER_IO_ERR_OVERSIZE_PAYLOAD 3u /* more pixel data than the header announced */
#define GLEANMER_IO_ERR_POSE_OVERRUN 4u     /* pose written twice without a frame in between */
#define GLEANMER_IO_ERR_BAD_BATCH 5u        /* query batch empty or larger than the maximum */

#define GLEANMER_IO_STATUS_ERROR_SHIFT 8u
#define GLEANMER_IO_STATUS_ERROR_MASK 0xFFu

/* ---- Depth input ---------------------------------------------------------------------------- */
#define GLEANMER_DEPTH_STATUS 0x00u         /* R: flags below, error code in bits 15:8 */
#define GLEANMER_DEPTH_CONTROL 0x04u        /* W: ACK / CLEAR_ERROR */
#define GLEANMER_DEPTH_FRAME_INDEX 0x08u    /* R: header of the announced frame ... */
#define GLEANMER_DEPTH_WIDTH 0x0Cu          /* R: ... pixels per row */
#define GLEANMER_DEPTH_HEIGHT 0x10u         /* R: ... rows */
#define GLEANMER_DEPTH_PAYLOAD_BYTES 0x14u  /* R: ... bytes of 16-bit pixels that follow */
#define GLEANMER_DEPTH_RECEIVED_BYTES 0x18u /* R: payload bytes of that frame received so far */
#define GLEANMER_DEPTH_FIFO_LEVEL 0x1Cu     /* R: rows waiting in the depth FIFO */
#define GLEANMER_DEPTH_FIFO_CAPACITY 0x20u  /* R: rows the depth FIFO holds */
#define GLEANMER_DEPTH_FRAMES 0x24u         /* R: frame headers received */
#define GLEANMER_DEPTH_ERROR_FRAME 0x28u    /* R: frame index of the first error */
#define GLEANMER_DEPTH_ERROR_INFO 0x2Cu     /* R: bytes received (or header value) at the error */

#define GLEANMER_DEPTH_STATUS_FRAME_VALID 0x1u   /* a header (and its pose) is announced */
#define GLEANMER_DEPTH_STATUS_STREAMING 0x2u     /* payload of the current frame incoming */
#define GLEANMER_DEPTH_STATUS_ERROR 0x4u         /* error code in bits 15:8 */
#define GLEANMER_DEPTH_STATUS_END_OF_STREAM 0x8u /* the host has no more frames */

#define GLEANMER_DEPTH_CONTROL_ACK 0x1u         /* firmware took the header: clears FRAME_VALID */
#define GLEANMER_DEPTH_CONTROL_CLEAR_ERROR 0x2u /* clears ERROR and the error code */

#define GLEANMER_DEPTH_MAX_WIDTH 4096u
#define GLEANMER_DEPTH_MAX_HEIGHT 4096u
#define GLEANMER_DEPTH_HEADER_BYTES 16u /* frame index, width, height, payload bytes */

/* ---- Pose mailbox --------------------------------------------------------------------------- */
#define GLEANMER_POSE_STATUS 0x00u      /* R: FULL, ERROR, error code in bits 15:8 */
#define GLEANMER_POSE_CONTROL 0x04u     /* W: ACK (consume the pose) / CLEAR_ERROR */
#define GLEANMER_POSE_FRAME_INDEX 0x08u /* R: frame the pose belongs to */
#define GLEANMER_POSE_COUNT 0x0Cu       /* R: poses received */
#define GLEANMER_POSE_DATA 0x10u        /* R: 12 float32 words: R row-major r00..r22, t0..t2 */
#define GLEANMER_POSE_WORDS 12u         /* camera-to-world: p_w = R p_c + t (metres) */

#define GLEANMER_POSE_STATUS_FULL 0x1u  /* a pose waits to be consumed */
#define GLEANMER_POSE_STATUS_ERROR 0x4u /* error code in bits 15:8 */
#define GLEANMER_POSE_CONTROL_ACK 0x1u
#define GLEANMER_POSE_CONTROL_CLEAR_ERROR 0x2u

/* ---- Query input (coordinates, host -> SoC) ------------------------------------------------- */
#define GLEANMER_QIN_STATUS 0x00u        /* R: READY, ERROR, error code in bits 15:8 */
#define GLEANMER_QIN_CONTROL 0x04u       /* W: REQUEST / CLEAR_ERROR */
#define GLEANMER_QIN_FIFO_LEVEL 0x08u    /* R: batches waiting */
#define GLEANMER_QIN_FIFO_CAPACITY 0x0Cu /* R: batches the FIFO holds */
#define GLEANMER_QIN_BATCHES 0x10u       /* R: batches received */
#define GLEANMER_QIN_COORDS 0x14u        /* R: coordinates received */
#define GLEANMER_QIN_HEAD_SIZE 0x18u     /* R: coordinates in the oldest waiting batch (0 = none) */

#define GLEANMER_QIN_STATUS_READY 0x1u /* at least one batch waits */
#define GLEANMER_QIN_STATUS_ERROR 0x4u
#define GLEANMER_QIN_CONTROL_REQUEST 0x1u /* asks the host to start the query stream */
#define GLEANMER_QIN_CONTROL_CLEAR_ERROR 0x2u
#define GLEANMER_QUERY_MAX_BATCH 256u /* coordinates per batch */

/* ---- Query output (occupancy results, SoC -> host) ------------------------------------------ */
#define GLEANMER_QOUT_STATUS 0x00u        /* R: FULL */
#define GLEANMER_QOUT_FIFO_LEVEL 0x08u    /* R: result batches waiting for the link */
#define GLEANMER_QOUT_FIFO_CAPACITY 0x0Cu /* R */
#define GLEANMER_QOUT_BATCHES 0x10u       /* R: result batches sent to the host */
#define GLEANMER_QOUT_RESULTS 0x14u       /* R: results sent to the host */

#define GLEANMER_QOUT_STATUS_FULL 0x1u /* the producer (regression engine) is back-pressured */

#endif /* GLEANMER_IO_REGS_H */
