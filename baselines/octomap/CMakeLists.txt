# gleanmer::octomap_baseline: an OctoMap occupancy octree fed the same depth frames and poses as
# GMMap, the comparison baseline of gleanmer-ref --baseline octomap (docs/gmmap.md). OctoMap stays
# private to this library: models/gmmap and its other users never see it.
find_package(octomap 1.9 REQUIRED)
gleanmer_library(octomap_baseline NO_INSTALL
  SOURCES src/octomap_baseline.cpp
  PUBLIC gleanmer::gmmap
  PRIVATE octomap)
target_compile_definitions(gleanmer_octomap_baseline PRIVATE
  GLEANMER_OCTOMAP_VERSION="${octomap_VERSION}")
