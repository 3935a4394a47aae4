#pragma once
// Occupancy cross-section at a height z, coloured as the paper's Fig. 9: occupied (1) red ->
// unexplored (0.5) yellow -> free (0) blue, linear in between.

#include <cstdint>
#include <string>
#include <vector>

#include "gleanmer/gmmap/host.h"

namespace gleanmer::ref {

struct Rgb {
  std::uint8_t r, g, b;
};
// p in [0, 1]: 0 blue (0,0,255), 0.5 yellow (255,255,0), 1 red (255,0,0).
Rgb occupancyColour(float p);

struct CrossSection {
  int width = 0, height = 0;
  float resolution_m = 0.05f;
  float z = 0.0f;
  gmmap::Box3 area;
  std::vector<std::uint8_t> rgb;  // row 0 = max y (north up), column 0 = min x
  std::size_t occupied_pixels = 0, free_pixels = 0, unexplored_pixels = 0;  // p>0.6 / <0.4 / else
};

// Renders the map's occupancy on the plane z over `area` (x, y), one query per pixel.
CrossSection renderCrossSection(gmmap::HostMap& map, const gmmap::Box3& area, float z,
                                float resolution_m, int batch);

}  // namespace gleanmer::ref
