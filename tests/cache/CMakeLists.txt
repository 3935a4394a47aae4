# Tests for models/cache (docs/cache.md): the cache against an independent reference model,
# hand-worked policy traces, configurations, and the storage policy bit-exact against the golden
# model's host storage.
gleanmer_add_gtest(test_cache_units
  SOURCES
    config_test.cpp
    policy_test.cpp
    reference_test.cpp
    timing_test.cpp
  LIBS gleanmer::cache)

# CachedStorage bit-exact against HostByteStorage on frames of the built-in room scenario.
gleanmer_add_gtest(test_cache_storage
  SOURCES storage_test.cpp
  LIBS gleanmer::cache gleanmer::scenarios
  TIMEOUT 300)
