# Tests for calibration: the fit, the validation table and the commands against a fake model
# (fake_model.cpp, analytic figures of its --set values); one smoke test with gleanmer-vp itself.
if(NOT TARGET gleanmer::calibration)
  return()
endif()
add_executable(calibration_fake_model fake_model.cpp)
target_link_libraries(calibration_fake_model PRIVATE nlohmann_json::nlohmann_json gleanmer_warnings)
gleanmer_add_gtest(test_calibration SOURCES calibration_test.cpp
  LIBS gleanmer::calibration gleanmer::config TIMEOUT 120)
add_dependencies(test_calibration calibration_fake_model)
target_compile_definitions(test_calibration PRIVATE
  GLEANMER_FAKE_MODEL="$<TARGET_FILE:calibration_fake_model>"
  GLEANMER_PAPER_FIGURES="${PROJECT_SOURCE_DIR}/calibration/paper_figures.json")

# The real VP: one parameter, 2 frames, a few points.
get_property(gleanmer_cal_fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
if(TARGET gleanmer-vp AND gleanmer_cal_fw_dir AND TARGET gleanmer_firmware)
  gleanmer_add_gtest(test_calibration_vp SOURCES calibration_vp_test.cpp
    LIBS gleanmer::calibration gleanmer::config TIMEOUT 120)
  add_dependencies(test_calibration_vp gleanmer-vp gleanmer_firmware)
  target_compile_definitions(test_calibration_vp PRIVATE GLEANMER_VP="$<TARGET_FILE:gleanmer-vp>")
endif()
