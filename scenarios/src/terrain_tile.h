#pragma once
// A terrain tile's cells and its rectangle in world x and y: what every test of a tile (the scalar
// one in scene.cpp and the lanes in terrain_packet_math.h) clips a ray to, computed once here so
// the two stay the same floats.

#include "gleanmer/scenarios/height_field.h"
#include "gleanmer/scenarios/primitive.h"

namespace gleanmer::scenarios::detail {

struct TileRect {
  int i_lo, j_lo, i_hi, j_hi;  // the tile's cells, inclusive
  float x0, y0, x1, y1;        // its rectangle
};

inline TileRect tileRect(const HeightField& f, const Primitive& tile) {
  TileRect r;
  r.i_lo = tile.cell_i;
  r.j_lo = tile.cell_j;
  r.i_hi = tile.cell_i + static_cast<int>(tile.size.x()) - 1;
  r.j_hi = tile.cell_j + static_cast<int>(tile.size.y()) - 1;
  r.x0 = f.origin.x() + f.cell * static_cast<float>(r.i_lo);
  r.y0 = f.origin.y() + f.cell * static_cast<float>(r.j_lo);
  r.x1 = f.origin.x() + f.cell * static_cast<float>(r.i_hi + 1);
  r.y1 = f.origin.y() + f.cell * static_cast<float>(r.j_hi + 1);
  return r;
}

}  // namespace gleanmer::scenarios::detail
