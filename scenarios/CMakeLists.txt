# gleanmer::scenarios: scene descriptions (JSON), the ray-casting depth renderer, ground truth,
# and readers/writers for the TUM RGB-D and TartanAir layouts (docs/scenarios.md). Every source
# implements the IO FrameSource interface (gleanmer::io_core). Depends on gleanmer::gmmap (input
# types and parameter presets), gleanmer::io_core and Debian libraries only.

# The built-in scenarios are the JSON files in data/, embedded into the library at build time
# (users copy and edit the files; the library never reads them from disk).
set(GLEANMER_SCENARIO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/data/room.json
  ${CMAKE_CURRENT_SOURCE_DIR}/data/city.json
  ${CMAKE_CURRENT_SOURCE_DIR}/data/forest.json)
set(embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
add_custom_command(
  OUTPUT ${embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded_cpp} "-DINPUTS=${GLEANMER_SCENARIO_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedScenarios.cmake
  DEPENDS ${GLEANMER_SCENARIO_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedScenarios.cmake
  COMMENT "Embedding built-in scenarios"
  VERBATIM)

gleanmer_library(scenarios
  SOURCES
    src/builtin_scenarios.cpp
    src/bvh.cpp
    src/cached_scenario.cpp
    src/coherent_ray_caster.cpp
    src/depth_colormap.cpp
    src/depth_renderer.cpp
    src/explored_waypoints.cpp
    src/frame_cache.cpp
    src/gmmap_params_json.cpp
    src/height_field.cpp
    src/json_reader.cpp
    src/npy_io.cpp
    src/png_io.cpp
    src/prefetch_source.cpp
    src/primitive.cpp
    src/ray_labels.cpp
    src/recorded_sequence.cpp
    src/scenario.cpp
    src/scenario_json.cpp
    src/scene.cpp
    src/sequence_sidecar.cpp
    src/source_options.cpp
    src/tartanair.cpp
    src/text_io.cpp
    src/trajectory.cpp
    src/tum.cpp
    ${embedded_cpp}
  PUBLIC gleanmer::gmmap gleanmer::io_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE gleanmer::config gleanmer::output_file PNG::PNG ZLIB::ZLIB spdlog::spdlog fmt::fmt Threads::Threads)
target_include_directories(gleanmer_scenarios PRIVATE src)
# -ffp-contract=off: no FMA contraction, so every inlined copy of the intersection code gives the
# same floats (the renderer must match Scene::castRay bit for bit). -fno-math-errno: sqrt inline.
target_compile_options(gleanmer_scenarios PRIVATE -ffp-contract=off -fno-math-errno)
