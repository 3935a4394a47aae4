# A real recorded sequence through the VP and the golden model: the committed subset of TUM RGB-D
# fr1/rpy (tests/data/tum-fr1-rpy-subset) must build a non-empty map with sensible report figures,
# and the same map, byte for byte, in both.
get_property(gleanmer_real_fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
if(NOT (TARGET gleanmer-vp AND TARGET gleanmer-ref AND gleanmer_real_fw_dir
        AND TARGET gleanmer_firmware))
  return()
endif()
add_test(NAME real_sequence.TumFr1RpySubsetSameMapInVpAndGoldenModel
  COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> -DREF=$<TARGET_FILE:gleanmer-ref>
          -DSEQUENCE=${PROJECT_SOURCE_DIR}/tests/data/tum-fr1-rpy-subset
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tum_fr1_rpy_subset
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tum_subset_run.cmake)
set_tests_properties(real_sequence.TumFr1RpySubsetSameMapInVpAndGoldenModel PROPERTIES TIMEOUT 120)
