# cmake -DVP=gleanmer-vp -DPAGE=docs/configuration.md -DOUT=generated.md -P configuration_page.cmake
# Fails unless the committed configuration reference equals `gleanmer-vp --print-config-markdown`.
execute_process(COMMAND ${VP} --print-config-markdown RESULT_VARIABLE code OUTPUT_FILE ${OUT}
  ERROR_VARIABLE err TIMEOUT 30)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "gleanmer-vp --print-config-markdown exited ${code}: ${err}")
endif()
file(READ ${OUT} generated)
file(READ ${PAGE} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${PAGE} differs from `gleanmer-vp --print-config-markdown` (written to "
    "${OUT}); regenerate it: gleanmer-vp --print-config-markdown > docs/configuration.md")
endif()
