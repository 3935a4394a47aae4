// Fuzz target: the NumPy .npy reader (readNpyFloat32). A file that reads gives rows x cols values.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/npy_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = gleanmer::fuzz::scratchDir() / "fuzz.npy";
  gleanmer::fuzz::writeFile(path, {data, size});
  try {
    int rows = 0, cols = 0;
    const auto v = gleanmer::scenarios::readNpyFloat32(path.string(), rows, cols);
    if (rows < 0 || cols < 0 ||
        v.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
      std::abort();
  } catch (const gleanmer::scenarios::InputError&) {
  }
  return 0;
}
