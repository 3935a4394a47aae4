// Fuzz target: the TartanAir sequence reader (openTartanAir, then every frame). The input is a
// folder as parts cut at "%%" lines (fuzz_support.h): gleanmer.json (absent when empty),
// pose_left.txt, then depth arrays written as depth_left/000000_left_depth.npy, 000001, ...
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fuzz_support.h"
#include "gleanmer/scenarios/tartanair.h"
#include "sequence_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::scenarios;
  const auto dir = gleanmer::fuzz::freshScratchDir() / "seq";
  const auto parts = gleanmer::fuzz::splitParts(data, size, 5);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == 0 && parts[i].empty()) continue;
    std::string name;
    if (i == 0) {
      name = "gleanmer.json";
    } else if (i == 1) {
      name = "pose_left.txt";
    } else {
      char buf[64];
      std::snprintf(buf, sizeof buf, "depth_left/%06zu_left_depth.npy", i - 2);
      name = buf;
    }
    gleanmer::fuzz::writeFile(dir / name, parts[i]);
  }
  gleanmer::fuzz::readFirstFrames([&] { return openTartanAir(dir.string()); }, 3);
  return 0;
}
