#pragma once
// Versioned binary map file: the camera, every parameter and option, the number format and the
// arena bytes (Gaussian records, R-tree nodes, free lists, allocator header) of a map. Loading
// gives back an identical map (byte-identical arena, same tree, same query answers).
//
// Layout (version 1), little-endian:
//   0   8  magic "GLNRMAP\0"
//   8   4  u32 version (1)
//   12  4  u32 number format (0 float32, 1 float19)
//   16  4  u32 Gaussian slot bytes    20  4  u32 node slot bytes
//   24  4  u32 parameter block bytes P
//   28  P  parameter block (intrinsics, then every GmmapParams field; docs/gmmap.md)
//   28+P 4 u32 arena bytes A (the allocator's high-water mark)
//   32+P A arena bytes [0, A)
//   ..  8  u64 FNV-1a checksum of every preceding byte
// Errors (MapFileError) name the file and the problem: missing, not a regular file, too large,
// truncated, wrong magic, other version, bad parameter, checksum mismatch, and (the checksum only
// proves the bytes are the ones written) every structural check of GaussianMap's Attach
// constructor: a tree of unique handles, records of the right kind, free lists disjoint from live
// records, Gaussians within the limits of gaussian_map.h.

#include <cstdint>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gleanmer/gmmap/errors.h"
#include "gleanmer/gmmap/gaussian_map.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

inline constexpr std::uint32_t kMapFileVersion = 1;
inline constexpr std::uint32_t kMapFileParamBlockBytes = 144;
// The largest arena a map file may hold (1 GiB; the VP's map buffers are far smaller) and so the
// largest file: readFileBytes refuses a bigger file before allocating.
inline constexpr std::uint32_t kMaxArenaBytes = 1u << 30;
inline constexpr std::uint64_t kMaxMapFileBytes =
    28ull + kMapFileParamBlockBytes + 4 + kMaxArenaBytes + 8;

// FNV-1a of the bytes: the checksum a file stores after every other byte.
std::uint64_t mapFileChecksum(std::span<const std::uint8_t> bytes);

// The file bytes for a camera, params and arena.
std::vector<std::uint8_t> encodeMapFile(const CameraIntrinsics& k, const GmmapParams& p,
                                        std::span<const std::uint8_t> arena);

struct MapFileContents {
  CameraIntrinsics intrinsics;
  GmmapParams params;
  std::vector<std::uint8_t> arena;
};
// Parses and checks file bytes; `source` names the file in error messages.
MapFileContents decodeMapFile(std::span<const std::uint8_t> bytes, const std::string& source);

std::vector<std::uint8_t> readFileBytes(const std::string& path);  // MapFileError if unreadable
// Whole or absent (gleanmer::output_file); OutputFileError naming the path if it cannot be written.
void writeFileBytes(const std::string& path, std::span<const std::uint8_t> bytes);

template <ByteStorage S>
std::vector<std::uint8_t> encodeMap(GaussianMap<S>& map) {
  RecordStore<S>& st = map.store();
  std::vector<std::uint8_t> arena(st.highWaterBytes());
  st.storage().peek(0, arena.data(), static_cast<std::uint32_t>(arena.size()));
  return encodeMapFile(map.intrinsics(), map.params(), arena);
}

template <ByteStorage S>
void saveMap(GaussianMap<S>& map, const std::string& path) {
  writeFileBytes(path, encodeMap(map));
}

// Loads file bytes into `storage` (which must be at least as large as the arena) and attaches a
// map to them. Throws MapFileError.
template <ByteStorage S>
std::unique_ptr<GaussianMap<S>> decodeMap(std::span<const std::uint8_t> bytes, S& storage,
                                          const std::string& source) {
  MapFileContents c = decodeMapFile(bytes, source);
  if (c.arena.size() > storage.capacity()) {
    throw MapFileError(source + ": the map needs " + std::to_string(c.arena.size()) +
                       " bytes, the storage holds " + std::to_string(storage.capacity()));
  }
  storage.poke(0, c.arena.data(), static_cast<std::uint32_t>(c.arena.size()));
  try {
    return std::make_unique<GaussianMap<S>>(storage, c.intrinsics, c.params,
                                            typename GaussianMap<S>::Attach{});
  } catch (const MapFileError& e) {
    throw MapFileError(source + ": " + e.what());
  }
}

template <ByteStorage S>
std::unique_ptr<GaussianMap<S>> loadMap(const std::string& path, S& storage) {
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  return decodeMap(std::span<const std::uint8_t>(bytes), storage, path);
}

}  // namespace gleanmer::gmmap
