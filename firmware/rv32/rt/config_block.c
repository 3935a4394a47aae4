/* The SDK's definition of the config block (gleanmer_fw/config_block.h). In .data, not .bss:
 * the VP writes it before reset and the start code zeroes .bss. */
#include "gleanmer_fw/config_block.h"

__attribute__((section(".data.gleanmer_config"))) struct gleanmer_config_block
    gleanmer_config_block;
