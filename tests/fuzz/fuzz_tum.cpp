// Fuzz target: the TUM RGB-D sequence reader (openTum, then every frame). The input is a folder
// as parts cut at "%%" lines (fuzz_support.h): gleanmer.json (absent when empty),
// groundtruth.txt, depth.txt, then depth images written as depth/0.png, depth/1.png, ...
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "gleanmer/scenarios/tum.h"
#include "sequence_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::scenarios;
  const auto dir = gleanmer::fuzz::freshScratchDir() / "seq";
  const auto parts = gleanmer::fuzz::splitParts(data, size, 6);
  const char* names[] = {"gleanmer.json", "groundtruth.txt", "depth.txt"};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == 0 && parts[i].empty()) continue;
    const std::string name = i < 3 ? names[i] : "depth/" + std::to_string(i - 3) + ".png";
    gleanmer::fuzz::writeFile(dir / name, parts[i]);
  }
  gleanmer::fuzz::readFirstFrames([&] { return openTum(dir.string()); }, 4);
  return 0;
}
