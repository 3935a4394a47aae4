# gleanmer_accel: the accelerator (DESIGN.md section 4): the register block at
# GLEANMER_ACCEL_BASE (top page + one page per engine), the engine framework (Engine base with
# its register page, clock domain and busy/stall accounting; StreamFifo between engines), the
# engines (depth decoder, SS, SF, FGBG, fusion, Gaussian management = R-tree engine + Gaussian
# cache over AXI, regression; docs/accelerator.md), their kernel-free cost models
# (cost_model.h) and the RowSink test sink.
# The arithmetic is the golden model's (gleanmer::gmmap).
# EngineResidency and the cost models are kernel-free: their own library (gleanmer::accel_core),
# so that their tests link without SystemC.
add_library(gleanmer_accel_core src/engine_residency.cpp src/cost_model.cpp)
target_include_directories(gleanmer_accel_core PUBLIC include)
target_link_libraries(gleanmer_accel_core PUBLIC gleanmer::gmmap gleanmer::config PRIVATE gleanmer_warnings)
add_library(gleanmer::accel_core ALIAS gleanmer_accel_core)

add_library(gleanmer_accel
  src/accelerator_config.cpp
  src/register_block.cpp
  src/engine.cpp
  src/depth_decoder_engine.cpp
  src/row_sink.cpp
  src/frame_config.cpp
  src/axi_backing_memory.cpp
  src/ss_engine.cpp
  src/sf_engine.cpp
  src/fgbg_engine.cpp
  src/fusion_engine.cpp
  src/gaussian_management_engine.cpp
  src/regression_engine.cpp
  src/accelerator.cpp
)
target_include_directories(gleanmer_accel PUBLIC include)
target_link_libraries(gleanmer_accel PUBLIC gleanmer::accel_core gleanmer::bus gleanmer::io
  gleanmer::gmmap gleanmer::cache gleanmer::memory_map PRIVATE gleanmer_warnings)
add_library(gleanmer::accel ALIAS gleanmer_accel)
