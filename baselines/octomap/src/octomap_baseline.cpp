#include "gleanmer/baselines/octomap_baseline.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace gleanmer::baselines {

namespace gm = gleanmer::gmmap;

struct OctomapBaseline::Impl {
  Impl(double resolution_m, const gm::CameraIntrinsics& k, float max_depth_m, std::size_t budget)
      : tree(resolution_m), intrinsics(k), max_depth(max_depth_m), max_nodes(budget) {
    // The rays of DepthDecoder, in the same float arithmetic.
    ray_x.resize(static_cast<std::size_t>(k.width));
    for (int u = 0; u < k.width; ++u)
      ray_x[static_cast<std::size_t>(u)] = (static_cast<float>(u) - k.cx) / k.fx;
  }
  octomap::OcTree tree;
  gm::CameraIntrinsics intrinsics;
  float max_depth;
  std::size_t max_nodes;
  std::vector<float> ray_x;
  octomap::Pointcloud cloud;
};

OctomapBaseline::OctomapBaseline(double resolution_m, const gm::CameraIntrinsics& k,
                                 float max_depth, std::size_t max_nodes) {
  if (!(resolution_m >= kMinOctomapResolution && resolution_m <= kMaxOctomapResolution)) {
    throw std::invalid_argument("OctoMap resolution " + std::to_string(resolution_m) +
                                " m is outside [" + std::to_string(kMinOctomapResolution) + ", " +
                                std::to_string(kMaxOctomapResolution) + "] m");
  }
  if (max_nodes == 0) throw std::invalid_argument("OctoMap node budget must be positive");
  impl_ = std::make_unique<Impl>(resolution_m, k, max_depth, max_nodes);
}

OctomapBaseline::~OctomapBaseline() = default;

std::size_t OctomapBaseline::integrate(const gm::RawDepthImage& depth, const gm::Pose& pose) {
  Impl& m = *impl_;
  const gm::CameraIntrinsics& k = m.intrinsics;
  m.cloud.clear();
  if (depth.width < 0 || depth.height < 0 ||
      depth.units.size() != static_cast<std::size_t>(depth.width) *
                                static_cast<std::size_t>(depth.height) ||
      !(depth.scale > 0.0f)) {
    throw std::invalid_argument("depth image: size or scale is inconsistent");
  }
  const int w = std::min(depth.width, k.width), h = std::min(depth.height, k.height);
  for (int v = 0; v < h; ++v) {
    const float ray_y = (static_cast<float>(v) - k.cy) / k.fy;
    for (int u = 0; u < w; ++u) {
      const float d =
          static_cast<float>(depth.units[static_cast<std::size_t>(v) *
                                             static_cast<std::size_t>(depth.width) +
                                         static_cast<std::size_t>(u)]) /
          depth.scale;
      if (!(d > 0.0f) || d > m.max_depth) continue;  // DepthDecoder's validity rule
      const Eigen::Vector3f pc(m.ray_x[static_cast<std::size_t>(u)] * d, ray_y * d, d);
      const Eigen::Vector3f pw = pose.rotation * pc + pose.translation;
      m.cloud.push_back(pw.x(), pw.y(), pw.z());
    }
  }
  if (m.cloud.size() == 0) return 0;
  const Eigen::Vector3f& o = pose.translation;
  // No max range: pixels beyond max_depth were dropped above, as GMMap drops them.
  m.tree.insertPointCloud(m.cloud, octomap::point3d(o.x(), o.y(), o.z()), -1.0, false, false);
  if (m.tree.size() > m.max_nodes) {
    throw NodeBudgetError("the OctoMap baseline at " + std::to_string(resolution()) + " m holds " +
                          std::to_string(m.tree.size()) + " nodes, beyond its budget of " +
                          std::to_string(m.max_nodes));
  }
  return m.cloud.size();
}

float OctomapBaseline::occupancy(const gm::Vec3& x) const {
  const octomap::OcTreeNode* n = impl_->tree.search(static_cast<double>(x.x),
                                                    static_cast<double>(x.y),
                                                    static_cast<double>(x.z));
  return n ? static_cast<float>(n->getOccupancy()) : 0.5f;
}

std::size_t OctomapBaseline::queryAll(std::span<const gm::Vec3> xs, std::span<float> out) const {
  const octomap::OcTree& t = impl_->tree;
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const octomap::OcTreeNode* n = t.search(static_cast<double>(xs[i].x),
                                            static_cast<double>(xs[i].y),
                                            static_cast<double>(xs[i].z));
    if (n) {
      out[i] = static_cast<float>(n->getOccupancy());
    } else {
      out[i] = 0.5f;
      ++unknown;
    }
  }
  return unknown;
}

double OctomapBaseline::resolution() const { return impl_->tree.getResolution(); }

OctomapSensorModel OctomapBaseline::sensorModel() const {
  const octomap::OcTree& t = impl_->tree;
  return {t.getProbHit(), t.getProbMiss(), t.getClampingThresMin(), t.getClampingThresMax(),
          t.getOccupancyThres()};
}

std::size_t OctomapBaseline::nodes() const { return impl_->tree.size(); }

std::size_t OctomapBaseline::leafNodes() const { return impl_->tree.getNumLeafNodes(); }

std::size_t OctomapBaseline::memoryUsageBytes() const { return impl_->tree.memoryUsage(); }

namespace {

// The headers of OctoMap's two file formats (AbstractOccupancyOcTree::writeBinaryConst and
// AbstractOcTree::write), written here because Debian's liboctomap prints progress to stderr from
// those functions (it would land in gleanmer-ref's output); writeBinaryData and writeData are
// header templates, compiled here without that debug output. The bytes are the same.
void writeFileHeader(std::ostream& s, const octomap::OcTree& t, const char* first_line) {
  s << first_line
    << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n";
  s << "id " << t.getTreeType() << std::endl;
  s << "size " << t.size() << std::endl;
  s << "res " << t.getResolution() << std::endl;
  s << "data" << std::endl;
}

}  // namespace

std::size_t OctomapBaseline::binaryFileBytes() const {
  // OcTree::writeBinary: maximum likelihood and prune (on a copy), then the binary stream.
  octomap::OcTree copy(impl_->tree);
  copy.toMaxLikelihood();
  copy.prune();
  std::ostringstream s(std::ios::binary);
  writeFileHeader(s, copy, "# Octomap OcTree binary file");
  copy.writeBinaryData(s);
  if (!s) throw std::runtime_error("OctoMap could not write its binary stream");
  return s.str().size();
}

std::size_t OctomapBaseline::fullFileBytes() const {
  std::ostringstream s(std::ios::binary);
  writeFileHeader(s, impl_->tree, "# Octomap OcTree file");
  impl_->tree.writeData(s);
  if (!s) throw std::runtime_error("OctoMap could not write its stream");
  return s.str().size();
}

std::string OctomapBaseline::octomapVersion() { return GLEANMER_OCTOMAP_VERSION; }

}  // namespace gleanmer::baselines
