# Tests for scenarios (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest).
gleanmer_add_gtest(test_scenarios_geometry SOURCES geometry_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_scenario SOURCES scenario_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_json SOURCES scenario_json_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_formats SOURCES formats_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_sensor SOURCES sensor_realism_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_packet_cast SOURCES packet_cast_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_sensor_lanes SOURCES sensor_lanes_test.cpp LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_waypoints SOURCES explored_waypoints_test.cpp
  LIBS gleanmer::scenarios)
gleanmer_add_gtest(test_scenarios_frame_cache SOURCES frame_cache_test.cpp
  LIBS gleanmer::scenarios gleanmer::apps_common CLI11::CLI11)
gleanmer_add_gtest(test_scenarios_options SOURCES source_options_test.cpp
  LIBS gleanmer::scenarios gleanmer::apps_common CLI11::CLI11)

# The command-line tool: outputs of `render`, and one-line errors with a non-zero exit.
set(scene_tool $<TARGET_FILE:gleanmer-scene>)
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli)
add_test(NAME scenarios_cli.List COMMAND ${scene_tool} list)
# Bad JSON in a scenario file: a 100000-level gmmap.overrides (used to overflow the stack while
# the value was copied), a duplicate key, a number out of double range.
foreach(kind_regex IN ITEMS "deep|nested deeper than 64" "duplicate|duplicate key 'fx' in sensor"
                            "overflow|invalid JSON: byte [0-9]+: number overflow")
  string(REPLACE "|" ";" kind_regex "${kind_regex}")
  list(GET kind_regex 0 kind)
  list(GET kind_regex 1 regex)
  if(kind STREQUAL "deep")
    set(prefix "{\"gmmap\": {\"overrides\": ")
    set(suffix "}}")
  elseif(kind STREQUAL "duplicate")
    set(prefix "{\"sensor\": ")
    set(suffix "}")
  else()
    set(prefix "{\"frames\": ")
    set(suffix "}")
  endif()
  add_test(NAME scenarios_cli.BadJson_${kind}
    COMMAND ${CMAKE_COMMAND} -DKIND=${kind} -DFILE=${cli_out}/bad_${kind}.json
            "-DPREFIX=${prefix}" "-DSUFFIX=${suffix}"
            "-DCMD=${scene_tool};info;--scenario;%JSON%" -DEXPECT_CODE=120
            "-DEXPECT_OUTPUT=^gleanmer-scene: error: .*bad_${kind}.json: .*${regex}"
            -P ${PROJECT_SOURCE_DIR}/tests/config/bad_json_cli.cmake)
  set_tests_properties(scenarios_cli.BadJson_${kind} PROPERTIES TIMEOUT 120 LABELS scenarios)
endforeach()
set_tests_properties(scenarios_cli.List PROPERTIES
  PASS_REGULAR_EXPRESSION "room .*\ncity .*\nforest ")
add_test(NAME scenarios_cli.RenderRoom
  COMMAND ${CMAKE_COMMAND} -DTOOL=${scene_tool} -DOUT=${cli_out}/render_room
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_render.cmake)
add_test(NAME scenarios_cli.ExportAndReadBack
  COMMAND ${CMAKE_COMMAND} -DTOOL=${scene_tool} -DOUT=${cli_out}/export
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_export.cmake)
add_test(NAME scenarios_cli.UnknownScenarioFails
  COMMAND ${scene_tool} render --scenario no_such_scenario --out ${cli_out}/x)
set_tests_properties(scenarios_cli.UnknownScenarioFails PROPERTIES WILL_FAIL TRUE)
add_test(NAME scenarios_cli.UnknownScenarioMessage
  COMMAND ${CMAKE_COMMAND} -DTOOL=${scene_tool}
          "-DARGS=render;--scenario;no_such_scenario;--out;${cli_out}/x"
          "-DEXPECT=^gleanmer-scene: error: scenario 'no_such_scenario': neither a built-in"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_error.cmake)
add_test(NAME scenarios_cli.ExclusiveSources
  COMMAND ${CMAKE_COMMAND} -DTOOL=${scene_tool}
          "-DARGS=info;--scenario;room;--tum;${cli_out}"
          "-DEXPECT=excludes"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_error.cmake)
add_test(NAME scenarios_cli.MissingTumFolder
  COMMAND ${CMAKE_COMMAND} -DTOOL=${scene_tool}
          "-DARGS=info;--tum;${cli_out}/no_such_folder"
          "-DEXPECT=^gleanmer-scene: error: .*no_such_folder: not a directory"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_error.cmake)
# Output folders are checked before anything is rendered (here: a path below a regular file).
add_test(NAME scenarios_cli.OutputFolderRefused
  COMMAND ${CMAKE_COMMAND} -DTOOL=${scene_tool}
          "-DARGS=render;--scenario;room;--out;${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/x"
          "-DEXPECT=^gleanmer-scene: error: --out '.*/CMakeLists.txt/x': .*/CMakeLists.txt is not a folder$"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_error.cmake)
set_tests_properties(scenarios_cli.List scenarios_cli.RenderRoom scenarios_cli.ExportAndReadBack
  scenarios_cli.UnknownScenarioFails
  scenarios_cli.UnknownScenarioMessage scenarios_cli.ExclusiveSources scenarios_cli.MissingTumFolder
  scenarios_cli.OutputFolderRefused PROPERTIES TIMEOUT 120 LABELS scenarios)

# Every option of the tools' --help that takes a value shows its default (--tum and --tartanair
# are the alternatives to --scenario's default room).
set(help_exempt "--tum;--tartanair")
add_test(NAME scenarios_cli.SceneHelpShowsDefaults
  COMMAND ${CMAKE_COMMAND} "-DCMD=${scene_tool}" "-DEXEMPT=${help_exempt}" -DMIN_OPTIONS=1
          "-DEXPECT=--log-level|=warn" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_help_defaults.cmake)
foreach(sub info render export)
  add_test(NAME scenarios_cli.SceneHelpShowsDefaults_${sub}
    COMMAND ${CMAKE_COMMAND} "-DCMD=${scene_tool};${sub}" "-DEXEMPT=${help_exempt}"
            "-DEXPECT=--scenario|default: room;--frames|default: all"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_help_defaults.cmake)
  list(APPEND help_tests scenarios_cli.SceneHelpShowsDefaults_${sub})
endforeach()
set_tests_properties(scenarios_cli.SceneHelpShowsDefaults ${help_tests} PROPERTIES TIMEOUT 60
  LABELS scenarios)
if(TARGET gleanmer-ref)
  set(ref_tool $<TARGET_FILE:gleanmer-ref>)
  add_test(NAME scenarios_cli.RefHelpShowsDefaults
    COMMAND ${CMAKE_COMMAND} "-DCMD=${ref_tool}" "-DEXEMPT=${help_exempt}"
            "-DEXPECT=--free-bases|pixel-rays in every preset;--free-bases-rays|7 in every preset;\
--slope|exact in every preset;--slope-lag|4 in every preset;--number-format|float32 in every \
preset;--query-batch|16 in every preset;--capacity-kb|=65536;--queries|=200000;--log-level|=info"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_help_defaults.cmake)
  # gleanmer-ref --tum on an export of room: the exact labels of room's own geometry.
  add_test(NAME scenarios_cli.ExportOfAScenarioKeepsExactLabels
    COMMAND ${CMAKE_COMMAND} -DSCENE=${scene_tool} -DREF=${ref_tool} -DOUT=${cli_out}/labels
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_export_labels.cmake)
  set_tests_properties(scenarios_cli.RefHelpShowsDefaults
    scenarios_cli.ExportOfAScenarioKeepsExactLabels PROPERTIES TIMEOUT 120 LABELS scenarios)
endif()

# scripts/get-dataset against a local server (127.0.0.1 only): layout, checksum, resume, errors.
find_program(GLEANMER_PYTHON3 python3)
find_program(GLEANMER_CURL curl)
if(GLEANMER_PYTHON3 AND GLEANMER_CURL)
  add_test(NAME scenarios_cli.GetDataset
    COMMAND ${GLEANMER_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/get_dataset_test.py
            ${PROJECT_SOURCE_DIR}/scripts/get-dataset ${scene_tool} ${cli_out}/get_dataset)
  set_tests_properties(scenarios_cli.GetDataset PROPERTIES TIMEOUT 300 LABELS scenarios)
endif()

gleanmer_isolate_frame_cache()
