/* The firmware's config block: `struct gleanmer_config_block gleanmer_config_block`, which
 * gleanmer-vp fills from the frame source (scenario, dataset) before reset.
 *
 * Firmware built with the SDK (gleanmer_add_firmware) gets the definition from the SDK's
 * config-block library: reading `gleanmer_config_block` links it. It lives in an initialised
 * section (.data), so the start code does not zero what the VP wrote (a block in .bss would be
 * wiped: the VP warns about that at load). Check it with gleanmer_config_valid() (driver) before
 * use: without a frame source (plain `gleanmer-vp run --elf`) it stays all zero. */
#ifndef GLEANMER_FW_CONFIG_BLOCK_H
#define GLEANMER_FW_CONFIG_BLOCK_H

#include "gleanmer/accel_regs.h"

extern struct gleanmer_config_block gleanmer_config_block;

#endif /* GLEANMER_FW_CONFIG_BLOCK_H */
