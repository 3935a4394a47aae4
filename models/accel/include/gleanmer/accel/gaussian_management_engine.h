#pragma once
// GaussianManagementEngine: the R-tree engine and the Gaussian cache in front of the global
// buffer (docs/architecture.md "Accelerator engines"; register page GLEANMER_ACCEL_PAGE_GMGMT). The
// only engine that touches the map: it owns the map's RecordStore over cache::CachedStorage, whose
// backing memory (AxiBackingMemory) issues AXI bursts from this engine's initiator socket (bus
// master "gm") to the GlobalBuffer. Jobs come through one FIFO:
//   kFuse  (fusion engine): gmmap::MapBuilder::fuseLocal of a frame's local Gaussians (transform,
//          local R-trees, global search, Hellinger passes, commit) in a RecordStore transaction;
//          a map that does not fit raises BUFFER_FULL and the frame is rolled back byte for byte.
//   kQuery (regression unit): gmmap::Regressor::queryBatch of one batch (one R-tree search of the
//          batch box, every Gaussian fetched once).
//   kFlush (firmware command): every dirty cache line written back (the CPU then sees the map
//          over the bus at GLEANMER_GLB_BASE).
// The map is created with the first frame's parameters (after reset) and discarded by RESET.
//
// Timing: the engine's local time is the cache's cycle accumulator (each access's latency as the
// cache returns it: hit latency, and fills/write-backs as AXI bursts whose b_transport delay,
// contention included, becomes cycles); the R-tree compute (query_cost_model.h rtreeCycles: box-
// test lanes per node visit, volume unit, node writes, results) is added; the thread waits until
// start + compute + memory. Requester ids (cache counters): fusion engine (construction),
// regression unit (queries), firmware (flush).
#include <cstdint>
#include <memory>
#include <systemc>

#include "gleanmer/accel/axi_backing_memory.h"
#include "gleanmer/accel/cost_model.h"
#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/accel/query_cost_model.h"
#include "gleanmer/cache/cache_config.h"
#include "gleanmer/cache/cached_map.h"
#include "gleanmer/cache/gaussian_cache.h"

namespace gleanmer::accel {

struct GaussianManagementConfig {
  cache::CacheConfig cache;
  RtreeCostParams rtree;
  FusionCostParams fusion;  // the fusion math of fuseLocal (reported to the fusion engine)
  std::uint64_t glb_base = 0x10000000;       // bus address of the global buffer
  std::uint32_t capacity_bytes = 512 * 1024;  // global buffer bytes the map may use
  std::uint32_t bus_width_bytes = 8;          // the bus beat (single-beat uncached accesses)
};

// Work of one phase (construction or query), for the run summary and the energy model.
struct GmPhaseTotals {
  gmmap::RTreeCounters rtree;         // every tree (local and global)
  gmmap::StorageCounters storage;     // record-store accesses
  std::uint64_t rtree_cycles = 0;     // compute
  std::uint64_t memory_cycles = 0;    // cache + bus
  std::uint64_t jobs = 0;
};

class GaussianManagementEngine : public Engine {
 public:
  SC_HAS_PROCESS(GaussianManagementEngine);
  GaussianManagementEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                           AccelRegisterBlock* regs, const GaussianManagementConfig& config,
                           GmJobFifo& jobs);
  ~GaussianManagementEngine() override;

  AxiBackingMemory& memory() { return *memory_; }  // bind memory().socket to the bus
  cache::GaussianCache& cache() { return *cache_; }
  const cache::GaussianCache& cache() const { return *cache_; }
  cache::CachedStorage& storage() { return *storage_; }
  bool hasMap() const { return map_ != nullptr; }
  cache::CachedMap& map() { return *map_; }  // only if hasMap()
  const GaussianManagementConfig& config() const { return config_; }
  // RESET: drops the map and the cache contents (the buffer keeps its bytes).
  void discardMap();
  std::uint64_t flushes() const { return flushes_; }

  const GmPhaseTotals& construction() const { return construction_; }
  const GmPhaseTotals& query() const { return query_; }

 private:
  void run();
  void fuse(GmJob& job, cache::Cycles& acc);
  void queryBatch(GmJob& job, cache::Cycles& acc);

  GaussianManagementConfig config_;
  GmJobFifo& jobs_;
  std::unique_ptr<AxiBackingMemory> memory_;
  std::unique_ptr<cache::GaussianCache> cache_;
  std::unique_ptr<cache::CachedStorage> storage_;
  std::unique_ptr<cache::CachedMap> map_;
  std::unique_ptr<cache::CachedMapBuilder> builder_;
  std::unique_ptr<cache::CachedRegressor> regressor_;
  std::uint64_t flushes_ = 0;
  GmPhaseTotals construction_;
  GmPhaseTotals query_;
};

}  // namespace gleanmer::accel
