#include "golden_map.h"

#include <chrono>

#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/gmmap/param_overrides.h"
#include "gleanmer/gmmap/errors.h"

namespace gleanmer::python {

namespace gm = gleanmer::gmmap;
namespace gs = gleanmer::scenarios;
using Clock = std::chrono::steady_clock;

namespace {

void applyOptions(const GoldenOptions& o, gm::GmmapParams& p) {
  gm::applyOverrides(
      {o.free_bases, o.free_bases_rays, o.slope, o.slope_lag, o.number_format, o.query_batch}, p);
}

}  // namespace

GoldenMap::GoldenMap(const GoldenOptions& options)
    : options_(options),
      source_(gs::describeSource(options.source)),
      storage_(options.capacity_kb * 1024u) {
  const std::unique_ptr<gs::FrameSource> src = gs::openSource(options_.source);
  gm::GmmapParams p = src->params();
  applyOptions(options_, p);
  map_ = std::make_unique<gm::HostMap>(storage_, src->intrinsics(), p);
  gm::HostMapBuilder builder(*map_);
  for (int i = 0; i < src->frameCount(); ++i) {
    if (integrateFrame(builder, *src, i)) ++frames_done_;
  }
}

bool GoldenMap::integrateFrame(gm::HostMapBuilder& builder, const gs::FrameSource& src, int i) {
  const gs::Frame f = src.frame(i);
  if (!gm::hasValidPixel(f.depth, map_->params().max_depth)) return true;
  const Clock::time_point t0 = Clock::now();
  try {
    builder.integrate(f.depth, f.pose);
  } catch (const gm::InputError& e) {
    if (!options_.skip_bad_frames) throw gm::InputError("frame " + std::to_string(i) + ": " + e.what());
    ++frames_skipped_;
    return false;
  } catch (const gm::BufferFullError& e) {
    throw gm::BufferFullError("frame " + std::to_string(i) + ": " + e.what(), e.requestedBytes(),
                              e.capacityBytes());
  }
  build_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
  return true;
}

std::vector<GaussianRecord> GoldenMap::gaussians() const {
  std::vector<GaussianRecord> out;
  map_->forEachGaussian([&](gm::Handle, const gm::Box3& box, const gm::Gaussian& g) {
    out.push_back({g, box});
  });
  return out;
}

std::vector<gm::Occupancy> GoldenMap::query(std::span<const gm::Vec3> xs) {
  std::vector<gm::Occupancy> out(xs.size());
  gm::HostRegressor regressor(*map_);
  regressor.queryAll(xs, map_->params().query_batch, out);
  return out;
}

}  // namespace gleanmer::python
