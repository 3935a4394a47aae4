/* Gleanmer SoC memory map: the single source of truth, included by the firmware (C, RV32) and by
 * the C++ models. docs/architecture.md "SoC platform". Plain C so both compilers read it. */
#ifndef GLEANMER_MEMORY_MAP_H
#define GLEANMER_MEMORY_MAP_H

/* ---- Regions (base, size in bytes) --------------------------------------------------------- */
#define GLEANMER_SRAM_BASE 0x00000000u /* CPU instruction/data SRAM: firmware image, stack */
#define GLEANMER_SRAM_SIZE 0x00008000u /* 32 KB */

#define GLEANMER_CLINT_BASE 0x02000000u /* mtime, mtimecmp, msip */
#define GLEANMER_CLINT_SIZE 0x00010000u /* 64 KB */

#define GLEANMER_INTC_BASE 0x0C000000u /* interrupt controller */
#define GLEANMER_INTC_SIZE 0x00001000u /* 4 KB */

#define GLEANMER_GLB_BASE 0x10000000u /* global buffer: the map */
#define GLEANMER_GLB_SIZE 0x00080000u /* 512 KB */

#define GLEANMER_ACCEL_BASE 0x20000000u /* accelerator registers: one 4 KB page per engine */
#define GLEANMER_ACCEL_SIZE 0x00010000u /* 64 KB */
#define GLEANMER_ACCEL_PAGE_SIZE 0x00001000u

#define GLEANMER_IO_BASE 0x30000000u /* external IO */
#define GLEANMER_IO_SIZE 0x00010000u /* 64 KB */
#define GLEANMER_IO_PAGE_SIZE 0x00001000u

/* ---- External IO pages (offsets from GLEANMER_IO_BASE) -------------------------------------- */
#define GLEANMER_IO_SIMCTRL_OFFSET 0x0000u /* sim control: exit code */
#define GLEANMER_IO_CONSOLE_OFFSET 0x1000u /* console: firmware output */
#define GLEANMER_IO_DEPTH_OFFSET 0x2000u   /* depth input stream */
#define GLEANMER_IO_POSE_OFFSET 0x3000u    /* pose mailbox */
#define GLEANMER_IO_QUERY_IN_OFFSET 0x4000u  /* query coordinates input stream */
#define GLEANMER_IO_QUERY_OUT_OFFSET 0x5000u /* occupancy results output stream */

#define GLEANMER_SIMCTRL_BASE (GLEANMER_IO_BASE + GLEANMER_IO_SIMCTRL_OFFSET)
#define GLEANMER_CONSOLE_BASE (GLEANMER_IO_BASE + GLEANMER_IO_CONSOLE_OFFSET)

/* Sim control registers (32-bit, offsets from GLEANMER_SIMCTRL_BASE). */
#define GLEANMER_SIMCTRL_EXIT 0x00u /* W: end the simulation with this exit code */

/* Console registers (offsets from GLEANMER_CONSOLE_BASE). */
#define GLEANMER_CONSOLE_TX 0x00u /* W: low byte is one output character */

#endif /* GLEANMER_MEMORY_MAP_H */
