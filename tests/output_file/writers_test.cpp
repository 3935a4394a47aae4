#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gleanmer/gmmap/map_file.h"
#include "gleanmer/power/calibration.h"
#include "gleanmer/power/report_writer.h"
#include "gleanmer/scenarios/npy_io.h"
#include "gleanmer/scenarios/png_io.h"

namespace {

namespace fs = std::filesystem;

// One writer of each library, writing to `path`.
struct Writer {
  const char* name;
  std::function<void(const std::string&)> write;
};

std::vector<Writer> writers() {
  return {
      {"map file",
       [](const std::string& p) {
         const std::vector<std::uint8_t> bytes(200 * 1024, 7);
         gleanmer::gmmap::writeFileBytes(p, bytes);
       }},
      {"PNG",
       [](const std::string& p) {
         gleanmer::scenarios::writePngRgb8(p, 64, 48, std::vector<std::uint8_t>(64 * 48 * 3, 9));
       }},
      {"NPY",
       [](const std::string& p) {
         gleanmer::scenarios::writeNpyFloat32(p, 48, 64, std::vector<float>(64 * 48, 1.5f));
       }},
      {"report text",
       [](const std::string& p) {
         gleanmer::power::writeTextFile(p, std::string(100 * 1024, 'r'));
       }},
      {"calibration",
       [](const std::string& p) {
         gleanmer::power::Calibration c;
         c.corners["construction"].corner = "construction";
         c.save(p);
       }},
  };
}

std::string errorOf(const Writer& w, const std::string& path) {
  try {
    w.write(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OutputWriters, DevFullFailsNamingThePath) {
  for (const Writer& w : writers()) {
    const std::string e = errorOf(w, "/dev/full");
    EXPECT_NE(e.find("/dev/full: cannot write: No space left on device"), std::string::npos)
        << w.name << ": " << e;
  }
}

TEST(OutputWriters, AMissingFolderLeavesNoFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("gleanmer_writers_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const Writer& w : writers()) {
    const std::string p = (dir / "missing" / "out.bin").string();
    const std::string e = errorOf(w, p);
    EXPECT_NE(e.find(p + ": cannot write"), std::string::npos) << w.name << ": " << e;
  }
  EXPECT_TRUE(fs::is_empty(dir));
  // And the same writers do write whole files.
  for (const Writer& w : writers()) {
    const fs::path p = dir / (std::string(w.name) + ".out");
    w.write(p.string());
    EXPECT_GT(fs::file_size(p), 0u) << w.name;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 5);  // no temporaries
  fs::remove_all(dir);
}

}  // namespace
