# Tests for output_file: whole-or-absent files, streamed failures, the path checks.
gleanmer_add_gtest(test_output_file SOURCES output_file_test.cpp LIBS gleanmer::output_file)
# Every library's file writers go through OutputFile: to /dev/full they fail naming the path,
# into a missing folder they leave nothing.
gleanmer_add_gtest(test_output_file_writers SOURCES writers_test.cpp
  LIBS gleanmer::gmmap gleanmer::scenarios gleanmer::power)
