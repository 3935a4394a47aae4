#include "golden_map.h"

#include <chrono>

#include "gleanmer/gmmap/errors.h"

namespace gleanmer::python {

namespace gm = gleanmer::gmmap;
namespace gs = gleanmer::scenarios;
using Clock = std::chrono::steady_clock;

namespace {

// Whether the decoder keeps some pixel of `depth` (gleanmer-ref's rule: a frame without one is
// valid input that adds nothing).
bool hasValidPixel(const gm::RawDepthImage& depth, float max_depth) {
  if (!(depth.scale > 0.0f)) return true;
  for (const std::uint16_t u : depth.units) {
    const float d = static_cast<float>(u) / depth.scale;
    if (d > 0.0f && d <= max_depth) return true;
  }
  return false;
}

void applyOptions(const GoldenOptions& o, gm::GmmapParams& p) {
  if (!o.free_bases.empty()) p.free_bases = gm::freeBasesMethodFromString(o.free_bases);
  if (o.free_bases_rays > 0) p.free_bases_rays = o.free_bases_rays;
  if (!o.slope.empty()) p.slope = gm::slopeModeFromString(o.slope);
  if (o.slope_lag > 0) p.slope_lag_pixels = o.slope_lag;
  if (!o.number_format.empty()) p.number_format = gm::numberFormatFromString(o.number_format);
  if (o.query_batch > 0) p.query_batch = o.query_batch;
  gm::validateParams(p);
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
  if (!hasValidPixel(f.depth, map_->params().max_depth)) return true;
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
