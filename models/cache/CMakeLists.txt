# gleanmer::cache: Gaussian cache model and the simulated-memory storage policy (docs/cache.md).
# Kernel-free C++20 (no SystemC): GaussianCache, BackingMemory + HostBackingMemory, CachedStorage
# (a gmmap ByteStorage policy) and the golden templates instantiated for it.
gleanmer_library(cache
  SOURCES src/cache_config.cpp src/backing_memory.cpp src/gaussian_cache.cpp src/cached_map.cpp
  PUBLIC gleanmer::gmmap gleanmer::config)
