// Fuzz target: the PNG readers (readPng16 for depth images, readPngRgb8 for previews). An image
// that reads gives w x h pixels.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/png_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::scenarios;
  const auto path = gleanmer::fuzz::scratchDir() / "fuzz.png";
  gleanmer::fuzz::writeFile(path, {data, size});
  try {
    int w = 0, h = 0;
    const auto px = readPng16(path.string(), w, h);
    if (w <= 0 || h <= 0 || px.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
      std::abort();
  } catch (const InputError&) {
  }
  try {
    int w = 0, h = 0;
    const auto rgb = readPngRgb8(path.string(), w, h);
    if (w <= 0 || h <= 0 ||
        rgb.size() != 3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
      std::abort();
  } catch (const InputError&) {
  }
  return 0;
}
