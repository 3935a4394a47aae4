# cmake -DVP=gleanmer-vp -DREF=gleanmer-ref -DSCENARIO=empty_view.json -DDIR=folder
#       -P empty_depth_frames.cmake
# A frame without a valid depth pixel is valid input that adds nothing to the map, in the VP and
# in the golden model alike: both exit 0, warn naming the frame, and save the same map.
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${VP} run --scenario ${SCENARIO} --save-map ${DIR}/vp.gmmap
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT code EQUAL 0 OR NOT "${out}${err}" MATCHES "frame 0: no valid depth pixel[^\n]*adds nothing"
   OR NOT err MATCHES "5 of 5 frames sent, 5 done")
  message(FATAL_ERROR "gleanmer-vp: exit ${code}\n${out}${err}")
endif()
execute_process(COMMAND ${REF} --scenario ${SCENARIO} --free-bases occupied-gaussians
  --free-bases-rays 7 --slope approximate --number-format float19 --save-map ${DIR}/ref.gmmap
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT code EQUAL 0 OR NOT "${out}${err}" MATCHES "frame 0: no valid depth pixel[^\n]*adds nothing"
   OR NOT "${out}${err}" MATCHES "frames +5 \\(0 skipped\\)")
  message(FATAL_ERROR "gleanmer-ref: exit ${code}\n${out}${err}")
endif()
file(SHA256 ${DIR}/vp.gmmap vp_map)
file(SHA256 ${DIR}/ref.gmmap ref_map)
if(NOT vp_map STREQUAL ref_map)
  message(FATAL_ERROR "the VP's and the golden model's maps differ: ${DIR}/vp.gmmap, ${DIR}/ref.gmmap")
endif()
