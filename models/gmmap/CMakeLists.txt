# gleanmer::gmmap: the golden GMMap model. Plain C++20 + Eigen, no SystemC (map files are
# written through gleanmer::output_file, which needs nothing).
# docs/gmmap.md describes the model; headers are in include/gleanmer/gmmap/.
gleanmer_library(gmmap
  SOURCES
    src/params.cpp
    src/slab_table.cpp
    src/depth_decoder.cpp
    src/scanline_segmenter.cpp
    src/segment_fusion.cpp
    src/gaussian.cpp
    src/hellinger.cpp
    src/free_space.cpp
    src/frame_processor.cpp
    src/record_codec.cpp
    src/fusion_decision.cpp
    src/map_builder.cpp
    src/map_file.cpp
    src/query_workload.cpp
    src/roc_auc.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE gleanmer::output_file)
# Bit-exact float semantics for the library and for every user that instantiates its templated
# kernels (the VP): no FMA contraction, no fast-math (docs/decisions/0005).
target_compile_options(gleanmer_gmmap PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off -fno-fast-math>)
# errno is never read: sqrt/exp need no error path (values are the same IEEE results).
target_compile_options(gleanmer_gmmap PRIVATE -fno-math-errno)
