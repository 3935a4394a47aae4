# gleanmer_cache: Gaussian cache model and the simulated-memory storage policy (docs/briefs/cache.md).
# Kernel-free C++20 (no SystemC): GaussianCache, BackingMemory + HostBackingMemory, CachedStorage
# (a gmmap ByteStorage policy) and the golden templates instantiated for it. docs/cache.md.
add_library(gleanmer_cache
  src/cache_config.cpp
  src/backing_memory.cpp
  src/gaussian_cache.cpp
  src/cached_map.cpp
)
target_include_directories(gleanmer_cache PUBLIC include)
target_link_libraries(gleanmer_cache PUBLIC gleanmer::gmmap gleanmer::config PRIVATE gleanmer_warnings)
add_library(gleanmer::cache ALIAS gleanmer_cache)
