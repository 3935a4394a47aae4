#include "cross_section.h"

#include <algorithm>
#include <cmath>

namespace gleanmer::ref {

namespace gm = gleanmer::gmmap;

Rgb occupancyColour(float p) {
  if (!(p >= 0.0f)) p = 0.0f;  // NaN -> free colour never happens for finite maps
  if (p > 1.0f) p = 1.0f;
  auto lerp = [](float a, float b, float t) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * t));
  };
  if (p <= 0.5f) {
    const float t = p / 0.5f;  // blue -> yellow
    return {lerp(0, 255, t), lerp(0, 255, t), lerp(255, 0, t)};
  }
  const float t = (p - 0.5f) / 0.5f;  // yellow -> red
  return {255, lerp(255, 0, t), 0};
}

CrossSection renderCrossSection(gm::HostMap& map, const gm::Box3& area, float z, float resolution_m,
                                int batch) {
  CrossSection cs;
  cs.resolution_m = resolution_m;
  cs.z = z;
  cs.area = area;
  cs.width = std::max(1, static_cast<int>(std::ceil((area.hi.x - area.lo.x) / resolution_m)));
  cs.height = std::max(1, static_cast<int>(std::ceil((area.hi.y - area.lo.y) / resolution_m)));
  std::vector<gm::Vec3> pts;
  pts.reserve(static_cast<std::size_t>(cs.width) * cs.height);
  for (int row = 0; row < cs.height; ++row) {
    const float y = area.hi.y - (static_cast<float>(row) + 0.5f) * resolution_m;
    for (int col = 0; col < cs.width; ++col) {
      pts.push_back({area.lo.x + (static_cast<float>(col) + 0.5f) * resolution_m, y, z});
    }
  }
  gm::HostRegressor reg(map);
  std::vector<gm::Occupancy> occ(pts.size());
  // Rows of the image are coordinates along a line: batches along a row share a search.
  reg.queryAll(pts, batch, occ);
  cs.rgb.resize(pts.size() * 3);
  for (std::size_t i = 0; i < occ.size(); ++i) {
    const float p = occ[i].occupancy;
    const Rgb c = occupancyColour(p);
    cs.rgb[3 * i] = c.r;
    cs.rgb[3 * i + 1] = c.g;
    cs.rgb[3 * i + 2] = c.b;
    if (p > 0.6f) {
      ++cs.occupied_pixels;
    } else if (p < 0.4f) {
      ++cs.free_pixels;
    } else {
      ++cs.unexplored_pixels;
    }
  }
  return cs;
}

}  // namespace gleanmer::ref
