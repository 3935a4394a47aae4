# Tests for models/gmmap (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest).
gleanmer_add_gtest(test_gmmap_units
  SOURCES
    float19_test.cpp
    stages_test.cpp
    free_space_fusion_test.cpp
    rtree_test.cpp
    map_test.cpp
    ss_golden_test.cpp
  LIBS gleanmer::gmmap)
# The query workloads (docs/gmmap.md section 7, decision 0024).
gleanmer_add_gtest(test_gmmap_query_workload SOURCES query_workload_test.cpp LIBS gleanmer::gmmap)

# gleanmer-ref end to end (the tool is defined before tests/ in the top-level CMakeLists.txt).
if(TARGET gleanmer-ref)
  gleanmer_add_gtest(test_gmmap_ref_cli
    SOURCES ref_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json gleanmer::scenarios
    TIMEOUT 300)
  target_compile_definitions(test_gmmap_ref_cli PRIVATE GLEANMER_REF_PATH="$<TARGET_FILE:gleanmer-ref>")
  add_dependencies(test_gmmap_ref_cli gleanmer-ref)
endif()
