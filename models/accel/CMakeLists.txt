# models/accel: the accelerator: the register block at GLEANMER_ACCEL_BASE (top page + one page
# per engine), the engine framework (Engine base with its register page, clock domain and
# busy/stall accounting; StreamFifo between engines), the engines (depth decoder, SS, SF, FGBG,
# fusion, Gaussian management = R-tree engine + Gaussian cache over AXI, regression;
# docs/accelerator.md) and the RowSink test sink. The arithmetic is the golden model's.
#   gleanmer::accel_core (kernel-free): EngineResidency and the cost models (cost_model.h,
#     query_cost_model.h), so that their tests link without SystemC.
#   gleanmer::accel: the SystemC engines and the register block.
gleanmer_library(accel_core
  SOURCES src/engine_residency.cpp src/cost_model.cpp src/arithmetic_units.cpp
    src/construction_operations.cpp src/query_cost_model.cpp
  PUBLIC gleanmer::gmmap gleanmer::config)
gleanmer_library(accel
  SOURCES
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
  PUBLIC gleanmer::accel_core gleanmer::core gleanmer::bus gleanmer::io gleanmer::gmmap
    gleanmer::cache gleanmer::memory_map)
