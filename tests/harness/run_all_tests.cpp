#include "gleanmer/testing/run_all_tests.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

namespace gleanmer::testing {

int runAllTests() {
  // Frames the tests render (and the tools they start) go to the build tree's frame cache, never
  // to the user's.
  ::setenv("GLEANMER_FRAME_CACHE", GLEANMER_TEST_FRAME_CACHE, 1);
  const int rc = RUN_ALL_TESTS();
  if (GTEST_FLAG_GET(list_tests)) return rc;
  const auto* unit = ::testing::UnitTest::GetInstance();
  if (unit->test_to_run_count() == 0) {
    std::fprintf(stderr, "error: no test was run (empty suite or filter matched nothing)\n");
    return 1;
  }
  return rc;
}

}  // namespace gleanmer::testing
