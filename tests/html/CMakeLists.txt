# report.html of `gleanmer-vp run --scenario room --frames 2` opened in headless Chromium
# (report_html_test.py): no console errors, the charts render, the numbers are report.json's.
# Skipped (exit 77) when Chromium is not installed. `ctest -L html` runs it.
find_program(GLEANMER_PYTHON3 python3)
get_property(gleanmer_html_fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
if(NOT GLEANMER_PYTHON3 OR NOT TARGET gleanmer-vp OR NOT gleanmer_html_fw_dir
   OR NOT TARGET gleanmer_firmware)
  return()
endif()
add_test(NAME html.ReportOpensInChromium
  COMMAND ${GLEANMER_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report_html_test.py
    $<TARGET_FILE:gleanmer-vp> ${CMAKE_CURRENT_BINARY_DIR}/report_html)
set_tests_properties(html.ReportOpensInChromium PROPERTIES
  LABELS html TIMEOUT 300 SKIP_RETURN_CODE 77)
gleanmer_isolate_frame_cache()
