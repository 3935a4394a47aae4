#pragma once
// Packed byte layouts of the two record kinds in the map arena, per number format
// (docs/gmmap.md "Record formats" documents them byte by byte):
//
//   Gaussian, float32: 44 B   Gaussian, float19: 37 B (slot 40 B)
//   R-tree node, float32: 228 B   R-tree node, float19: 148 B
//
// All multi-byte fields are little-endian. Bit fields are packed LSB first: bit i of a bit
// field region is bit (i % 8) of byte (i / 8) of that region.

#include <cstdint>

#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/math3.h"
#include "gleanmer/gmmap/params.h"

namespace gleanmer::gmmap {

// 32-bit handle of a record = its byte offset in the arena. 0 is the null handle (offset 0 holds
// the arena header, so no record lives there).
using Handle = std::uint32_t;
inline constexpr Handle kNullHandle = 0;

// Guttman R-tree node capacity (docs/gmmap.md section 4).
inline constexpr int kNodeMaxEntries = 8;
inline constexpr int kNodeMinEntries = 4;

struct NodeEntry {
  Box3 box;
  Handle handle = kNullHandle;  // child node (internal node) or Gaussian record (leaf)
};

struct Node {
  int count = 0;
  int level = 0;  // 0 = leaf
  NodeEntry entries[kNodeMaxEntries];
  bool isLeaf() const { return level == 0; }
};

// Sizes in bytes.
std::uint32_t gaussianRecordBytes(NumberFormat fmt);  // packed: 44 | 37
std::uint32_t gaussianSlotBytes(NumberFormat fmt);    // allocation unit, 4-byte multiple: 44 | 40
std::uint32_t nodeRecordBytes(NumberFormat fmt);      // 228 | 148 (already 4-byte multiples)
inline constexpr std::uint32_t kMaxRecordBytes = 228;

// Encode writes exactly the slot size (padding bytes are 0); decode reads the record size.
void encodeGaussian(const Gaussian& g, NumberFormat fmt, std::uint8_t* dst);
Gaussian decodeGaussian(const std::uint8_t* src, NumberFormat fmt);
void encodeNode(const Node& n, NumberFormat fmt, std::uint8_t* dst);
Node decodeNode(const std::uint8_t* src, NumberFormat fmt);

}  // namespace gleanmer::gmmap
