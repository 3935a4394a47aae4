# cmake -DVP=gleanmer-vp -DREF=gleanmer-ref -DSEQUENCE=tum-fr1-rpy-subset -DDIR=folder
#       -P tum_subset_run.cmake
# The real TUM subset through `gleanmer-vp run --tum` (every frame done, report figures in range,
# a non-empty map) and through gleanmer-ref with the chip's options: the same map file. Then the
# VP again with one frame in flight (accel.frame_pipeline_depth=1, the default is 2): the same
# map, every frame done, and a lower frame rate (no fusion under the next frame's pixels).
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${VP} run --tum ${SEQUENCE} --out ${DIR}/vp --save-map ${DIR}/vp.gmmap
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT code EQUAL 0 OR NOT err MATCHES ": 15 of 15 frames sent, 15 done")
  message(FATAL_ERROR "gleanmer-vp: exit ${code}\n${out}${err}")
endif()
file(READ ${DIR}/vp/report.json report)
string(JSON frames GET "${report}" throughput frames)
string(JSON fps GET "${report}" throughput fps)
string(JSON cps GET "${report}" throughput cps)
string(JSON occupied GET "${report}" map gaussians_occupied)
string(JSON free GET "${report}" map gaussians_free)
string(JSON construction_mw GET "${report}" power construction average_mw)
string(JSON accel_mm2 GET "${report}" area accelerator_mm2)
# Bounds an order of magnitude around what a Kinect v1 office view gives (a few hundred fps on the
# chip, some tens of Gaussians from 15 frames): they fail on a run that did nothing or diverged.
foreach(check "frames;15;15" "fps;10;100000" "cps;1000;1000000000" "occupied;10;10000"
              "free;1;10000" "construction_mw;0.1;1000" "accel_mm2;0.01;100")
  list(GET check 0 name)
  list(GET check 1 lo)
  list(GET check 2 hi)
  set(value ${${name}})
  # if(LESS/GREATER) compares as floating-point numbers.
  if(value LESS lo OR value GREATER hi)
    message(FATAL_ERROR "report.json: ${name} = ${value}, outside [${lo}, ${hi}]")
  endif()
endforeach()
execute_process(COMMAND ${REF} --tum ${SEQUENCE} --free-bases occupied-gaussians
  --free-bases-rays 7 --slope approximate --number-format float19 --save-map ${DIR}/ref.gmmap
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT code EQUAL 0 OR NOT "${out}${err}" MATCHES "frames +15 \\(0 skipped\\)")
  message(FATAL_ERROR "gleanmer-ref: exit ${code}\n${out}${err}")
endif()
file(SHA256 ${DIR}/vp.gmmap vp_map)
file(SHA256 ${DIR}/ref.gmmap ref_map)
if(NOT vp_map STREQUAL ref_map)
  message(FATAL_ERROR "the VP's and the golden model's maps of the TUM subset differ: "
                      "${DIR}/vp.gmmap, ${DIR}/ref.gmmap")
endif()
execute_process(COMMAND ${VP} run --tum ${SEQUENCE} --out ${DIR}/vp2 --save-map ${DIR}/vp2.gmmap
  --set accel.frame_pipeline_depth=1
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT code EQUAL 0 OR NOT err MATCHES ": 15 of 15 frames sent, 15 done")
  message(FATAL_ERROR "gleanmer-vp, one frame in flight: exit ${code}\n${out}${err}")
endif()
file(SHA256 ${DIR}/vp2.gmmap vp2_map)
if(NOT vp2_map STREQUAL vp_map)
  message(FATAL_ERROR "one frame in flight changed the map: ${DIR}/vp2.gmmap, ${DIR}/vp.gmmap")
endif()
file(READ ${DIR}/vp2/report.json report2)
string(JSON fps2 GET "${report2}" throughput fps)
if(NOT fps GREATER fps2)
  message(FATAL_ERROR "two frames in flight: ${fps} fps, not above one frame in flight's ${fps2}")
endif()
