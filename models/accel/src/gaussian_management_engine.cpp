#include "gleanmer/accel/gaussian_management_engine.h"

#include "gleanmer/gmmap/errors.h"

namespace gleanmer::accel {

GaussianManagementEngine::GaussianManagementEngine(sc_core::sc_module_name name,
                                                   const bus::Clock& clock,
                                                   AccelRegisterBlock* regs,
                                                   const GaussianManagementConfig& config,
                                                   GmJobFifo& jobs)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_GMGMT), config_(config), jobs_(jobs) {
  memory_ = std::make_unique<AxiBackingMemory>("axi", clock, config_.glb_base,
                                               config_.capacity_bytes, config_.bus_width_bytes);
  cache_ = std::make_unique<cache::GaussianCache>(config_.cache, *memory_);
  storage_ = std::make_unique<cache::CachedStorage>(*cache_);
  setFifoProbes([this] { return jobs_.size(); }, [] { return std::size_t{0}; });
  addCounter(GLEANMER_GMGMT_OCCUPIED, "OCCUPIED",
             [this] { return map_ ? map_->occupiedCount() : std::uint64_t{0}; });
  addCounter(GLEANMER_GMGMT_FREE, "FREE",
             [this] { return map_ ? map_->freeCount() : std::uint64_t{0}; });
  addReadOnly(GLEANMER_GMGMT_HIGH_WATER, "HIGH_WATER",
              [this] { return map_ ? map_->store().highWaterBytes() : 0u; });
  addCounter(GLEANMER_GMGMT_LIVE_BYTES, "LIVE_BYTES",
             [this] { return map_ ? map_->store().liveBytes() : std::uint64_t{0}; });
  addReadOnly(GLEANMER_GMGMT_CAPACITY, "CAPACITY", [this] { return config_.capacity_bytes; });
  addReadOnly(GLEANMER_GMGMT_ROOT, "ROOT",
              [this] { return map_ ? map_->store().globalRoot() : 0u; });
  addCounter(GLEANMER_GMGMT_CACHE_HITS, "CACHE_HITS", [this] { return cache_->total().hits(); });
  addCounter(GLEANMER_GMGMT_CACHE_MISSES, "CACHE_MISSES",
             [this] { return cache_->total().misses(); });
  addReadOnly(GLEANMER_GMGMT_CACHE_KB, "CACHE_KB",
              [this] { return config_.cache.capacity_bytes / 1024u; });
  addCounter(GLEANMER_GMGMT_FLUSHES, "FLUSHES", [this] { return flushes_; });
  SC_THREAD(run);
}

GaussianManagementEngine::~GaussianManagementEngine() = default;

void GaussianManagementEngine::discardMap() {
  regressor_.reset();
  builder_.reset();
  map_.reset();
  cache_->invalidate();
}

void GaussianManagementEngine::fuse(GmJob& job, cache::Cycles& acc) {
  const FrameSetup& s = *job.setup;
  storage_->bind(cache::requester::kFusionEngine, &acc);
  try {
    if (!map_) {
      // The map's arena header is written through the cache like every other record access.
      map_ = std::make_unique<cache::CachedMap>(*storage_, s.config.intrinsics, s.params);
      builder_ = std::make_unique<cache::CachedMapBuilder>(*map_);
      regressor_ = std::make_unique<cache::CachedRegressor>(*map_);
    }
    builder_->fuseLocal(*job.local, s.pose);
  } catch (const gmmap::BufferFullError& e) {
    job.error = GLEANMER_ACCEL_ERR_BUFFER_FULL;
    job.error_info = e.requestedBytes();
  } catch (const AxiBusError& e) {
    job.error = GLEANMER_ACCEL_ERR_BUS;
    job.error_info = e.offset();
  }
  if (!builder_) {  // the map could not even be created
    map_.reset();
    return;
  }
  job.frame = builder_->lastFrame();
  job.rtree_cycles = rtreeCycles(config_.rtree, job.frame.rtree_local) +
                     rtreeCycles(config_.rtree, job.frame.rtree_global);
  job.fusion_math_cycles =
      fusionCycles(config_.fusion, job.frame.fusion_free, job.frame.fusion_occupied,
                   job.frame.hellinger, job.frame.gaussians);
  construction_.rtree += job.frame.rtree_local;
  construction_.rtree += job.frame.rtree_global;
  construction_.storage += job.frame.storage;
}

void GaussianManagementEngine::queryBatch(GmJob& job, cache::Cycles& acc) {
  storage_->bind(cache::requester::kRegressionUnit, &acc);
  regressor_->resetCounters();
  job.answers.resize(job.coordinates.size());
  const gmmap::StorageCounters before = map_->store().counters();
  try {
    regressor_->queryBatch(job.coordinates, job.answers);
  } catch (const gmmap::InputError&) {
    job.error = GLEANMER_ACCEL_ERR_BAD_QUERY;
    job.error_info = job.id;
  } catch (const AxiBusError& e) {
    job.error = GLEANMER_ACCEL_ERR_BUS;
    job.error_info = e.offset();
  }
  job.query = regressor_->counters();
  job.query_rtree = regressor_->rtreeCounters();
  job.rtree_cycles = rtreeCycles(config_.rtree, job.query_rtree);
  query_.rtree += job.query_rtree;
  const gmmap::StorageCounters& now = map_->store().counters();
  query_.storage.gaussian_loads += now.gaussian_loads - before.gaussian_loads;
  query_.storage.node_loads += now.node_loads - before.node_loads;
  query_.storage.bytes_read += now.bytes_read - before.bytes_read;
}

void GaussianManagementEngine::run() {
  for (;;) {
    enter(EngineState::kIdle);
    GmJobPtr job = jobs_.pop();
    syncToEdge();
    job->start_time = sc_core::sc_time_stamp();
    memory_->setBase(job->start_time);
    cache::Cycles acc = 0;
    switch (job->kind) {
      case GmJob::Kind::kFuse: {
        enter(EngineState::kBusy);
        fuse(*job, acc);
        job->memory_cycles = acc;
        construction_.rtree_cycles += job->rtree_cycles;
        construction_.memory_cycles += acc;
        construction_.jobs++;
        if (job->done) job->done(job);
        const std::uint64_t map_cycles = job->rtree_cycles + acc;
        workUntil(job->start_time, map_cycles);
        // The fusion math of the step: the R-tree engine waits for it.
        if (job->error == 0) {
          enter(EngineState::kStallIn);
          const sc_core::sc_time end =
              job->start_time + clock().cycles(map_cycles + job->fusion_math_cycles);
          if (end > sc_core::sc_time_stamp()) wait(end - sc_core::sc_time_stamp());
        }
        break;
      }
      case GmJob::Kind::kQuery: {
        enter(EngineState::kBusy);
        if (!map_) {
          job->error = GLEANMER_ACCEL_ERR_NO_MAP;
        } else {
          queryBatch(*job, acc);
        }
        job->memory_cycles = acc;
        query_.rtree_cycles += job->rtree_cycles;
        query_.memory_cycles += acc;
        query_.jobs++;
        workUntil(job->start_time, job->rtree_cycles + acc);
        enter(EngineState::kStallOut);
        if (job->done) job->done(job);
        break;
      }
      case GmJob::Kind::kFlush: {
        enter(EngineState::kBusy);
        storage_->bind(cache::requester::kFirmware, &acc);
        try {
          storage_->flush();
        } catch (const AxiBusError& e) {
          job->error = GLEANMER_ACCEL_ERR_BUS;
          job->error_info = e.offset();
        }
        flushes_++;
        job->memory_cycles = acc;
        workUntil(job->start_time, acc);
        if (job->done) job->done(job);
        break;
      }
    }
    storage_->setCycleAccumulator(nullptr);
  }
}

}  // namespace gleanmer::accel
