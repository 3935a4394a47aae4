# Tests for baselines/octomap (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest).
gleanmer_add_gtest(test_octomap_baseline SOURCES octomap_baseline_test.cpp
  LIBS gleanmer::octomap_baseline)
