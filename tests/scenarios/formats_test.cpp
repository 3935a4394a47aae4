// Real-data formats: PNG and NPY files, the TUM RGB-D and TartanAir layouts (round trips, the
// NED conversion, association), and every kind of bad input with its one-line error.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/npy_io.h"
#include "gleanmer/scenarios/png_io.h"
#include "gleanmer/scenarios/tartanair.h"
#include "gleanmer/scenarios/tum.h"

namespace gs = gleanmer::scenarios;
namespace fs = std::filesystem;

namespace {

class TempDir {
 public:
  TempDir() {
    static int n = 0;
    path_ = fs::temp_directory_path() /
            ("gleanmer_scen_fmt_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& rel) const { return (path_ / rel).string(); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void writeAll(const std::string& path, const std::string& data) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << data;
}

// The InputError message of f(), or "".
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const gs::InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_INPUT_ERROR(expr, needle)                                       \
  do {                                                                         \
    const std::string msg_ = errorOf([&] { (void)(expr); });                   \
    EXPECT_FALSE(msg_.empty()) << #expr << ": no InputError";                  \
    EXPECT_NE(msg_.find(needle), std::string::npos) << "message: " << msg_;    \
    EXPECT_EQ(msg_.find('\n'), std::string::npos) << "not one line: " << msg_; \
  } while (0)

void expectPoseNear(const gleanmer::gmmap::Pose& a, const gleanmer::gmmap::Pose& b, float t_tol,
                    float r_tol, const std::string& what) {
  EXPECT_LE((a.translation - b.translation).cwiseAbs().maxCoeff(), t_tol) << what;
  EXPECT_LE((a.rotation - b.rotation).cwiseAbs().maxCoeff(), r_tol) << what;
}

}  // namespace

// --- PNG -------------------------------------------------------------------------------------

TEST(Png, Gray16AndRgb8RoundTrip) {
  TempDir dir;
  std::mt19937 rng(1);
  std::vector<std::uint16_t> px(37 * 23);
  for (auto& p : px)
    p = static_cast<std::uint16_t>(rng());
  px[0] = 0;
  px[1] = 65535;
  gs::writePng16(dir / "a.png", 37, 23, px);
  int w = 0, h = 0;
  EXPECT_EQ(gs::readPng16(dir / "a.png", w, h), px);
  EXPECT_EQ(w, 37);
  EXPECT_EQ(h, 23);
  std::vector<std::uint8_t> rgb(5 * 4 * 3);
  for (auto& c : rgb)
    c = static_cast<std::uint8_t>(rng());
  gs::writePngRgb8(dir / "c.png", 5, 4, rgb);
  EXPECT_EQ(gs::readPngRgb8(dir / "c.png", w, h), rgb);
}

TEST(Png, BadFiles) {
  TempDir dir;
  int w, h;
  EXPECT_INPUT_ERROR(gs::readPng16(dir / "missing.png", w, h),
                     dir / "missing.png" + ": cannot open");
  std::vector<std::uint16_t> px(64 * 48, 1234);
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<std::uint16_t>(i * 7);
  gs::writePng16(dir / "good.png", 64, 48, px);
  const std::string good = readAll(dir / "good.png");
  writeAll(dir / "truncated.png", good.substr(0, good.size() / 2));
  EXPECT_INPUT_ERROR(gs::readPng16(dir / "truncated.png", w, h),
                     dir / "truncated.png" + ": invalid PNG");
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x5A;  // inside IDAT: CRC or zlib error
  corrupt[corrupt.size() / 2 + 1] ^= 0x33;
  writeAll(dir / "corrupt.png", corrupt);
  EXPECT_INPUT_ERROR(gs::readPng16(dir / "corrupt.png", w, h),
                     dir / "corrupt.png" + ": invalid PNG");
  writeAll(dir / "text.png", "hello, not a png");
  EXPECT_INPUT_ERROR(gs::readPng16(dir / "text.png", w, h), "not a PNG file (bad signature)");
  gs::writePngRgb8(dir / "rgb.png", 2, 2, std::vector<std::uint8_t>(12, 9));
  EXPECT_INPUT_ERROR(gs::readPng16(dir / "rgb.png", w, h),
                     "expected a 16-bit grayscale PNG, got 8-bit RGB");
  EXPECT_INPUT_ERROR(gs::writePng16(dir / "x.png", 3, 3, px), "pixel buffer holds");
  EXPECT_INPUT_ERROR(gs::writePng16(dir / "no_such_dir/x.png", 64, 48, px), "cannot write");
}

// --- NPY -------------------------------------------------------------------------------------

TEST(Npy, RoundTripAndBadFiles) {
  TempDir dir;
  std::vector<float> v(6 * 5);
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = 0.25f * static_cast<float>(i);
  gs::writeNpyFloat32(dir / "a.npy", 6, 5, v);
  int rows = 0, cols = 0;
  EXPECT_EQ(gs::readNpyFloat32(dir / "a.npy", rows, cols), v);
  EXPECT_EQ(rows, 6);
  EXPECT_EQ(cols, 5);
  const std::string good = readAll(dir / "a.npy");
  EXPECT_EQ((good.size() - v.size() * 4) % 64, 0u);  // the header is padded to 64 bytes

  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "missing.npy", rows, cols), "cannot open");
  writeAll(dir / "t.npy", good.substr(0, good.size() - 7));
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "t.npy", rows, cols),
                     dir / "t.npy" + ": truncated .npy data: expected 120 bytes");
  writeAll(dir / "o.npy", good + "xyz");
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "o.npy", rows, cols), "oversized .npy data");
  writeAll(dir / "m.npy", "\x93NUMPX" + good.substr(6));
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "m.npy", rows, cols), "not a .npy file (bad magic)");
  writeAll(dir / "h.npy", good.substr(0, 40));
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "h.npy", rows, cols), "truncated .npy header");
  std::string i4 = good;
  i4.replace(i4.find("<f4"), 3, "<i4");
  writeAll(dir / "i4.npy", i4);
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "i4.npy", rows, cols), "unsupported dtype '<i4'");
  std::string fo = good;
  fo.replace(fo.find("False"), 5, "True ");
  writeAll(dir / "fo.npy", fo);
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "fo.npy", rows, cols), "fortran_order=True");
  std::string s3 = good;
  s3.replace(s3.find("(6, 5)"), 6, "(6,5,1)");
  writeAll(dir / "s3.npy", s3);
  EXPECT_INPUT_ERROR(gs::readNpyFloat32(dir / "s3.npy", rows, cols), "unsupported .npy shape");
}

// --- TUM -------------------------------------------------------------------------------------

TEST(Tum, RoundTripOfRoom) {
  // Export 6 frames of room and read them back: identical 16-bit depth (lossless PNG) and poses
  // within the text format's quantisation. The writer prints translations with 6 decimals
  // (<= 0.5 um rounding) and quaternions with 9; reading converts to float32 again, so the
  // tolerance is 1e-6 m for translations and 1e-6 for rotation-matrix elements (float32
  // rounding of R -> q -> R is about 2e-7).
  TempDir dir;
  const auto room = gs::loadScenario("room");
  gs::writeTum(*room, dir.str(), 6);
  const auto back = gs::openTum(dir.str());
  ASSERT_EQ(back->frameCount(), 6);
  EXPECT_EQ(back->name(), "room");
  EXPECT_EQ(back->intrinsics().fx, room->intrinsics().fx);
  EXPECT_EQ(back->intrinsics().cy, room->intrinsics().cy);
  EXPECT_EQ(back->params().max_depth, room->params().max_depth);
  // The export names the scenario: its scene is the sequence's exact ground truth.
  ASSERT_NE(back->scene(), nullptr);
  EXPECT_EQ(back->scene()->primitiveCount(), room->scene()->primitiveCount());
  EXPECT_EQ(gs::tumSequenceScenario(dir.str()), "room");
  for (int i = 0; i < 6; ++i) {
    const gs::Frame a = room->frame(i);
    const gs::Frame b = back->frame(i);
    EXPECT_EQ(a.depth.units, b.depth.units) << "frame " << i;
    EXPECT_EQ(b.depth.scale, 5000.0f);
    EXPECT_NEAR(a.timestamp_s, b.timestamp_s, 1e-6) << "frame " << i;
    expectPoseNear(a.pose, b.pose, 1e-6f, 1e-6f, "frame " + std::to_string(i));
  }
  // The files are the documented TUM layout.
  EXPECT_TRUE(fs::exists(dir / "depth.txt"));
  EXPECT_TRUE(fs::exists(dir / "groundtruth.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "depth"), fs::directory_iterator{}), 6);
}

// One "timestamp rest..." data line of a TUM list file.
struct Stamped {
  double t;
  std::vector<std::string> fields;
};

std::vector<Stamped> readTumList(const std::string& path) {
  std::vector<Stamped> out;
  std::istringstream in(readAll(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Stamped s;
    ls >> s.t;
    std::string f;
    while (ls >> f)
      s.fields.push_back(f);
    out.push_back(s);
  }
  return out;
}

// The TUM benchmark's associate.py: every pair (a, b) with |t_a - t_b| < max_difference, taken
// greedily from the closest, each timestamp used once; the matches sorted by t_a.
std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<Stamped>& a,
                                                           const std::vector<Stamped>& b,
                                                           double max_difference) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = std::fabs(a[i].t - b[j].t);
      if (d < max_difference) candidates.emplace_back(d, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> used_a(a.size()), used_b(b.size());
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [d, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

TEST(Tum, ExportReadsAsTheBenchmarkDoes) {
  // What a TUM-benchmark tool does with the export: associate rgb.txt with depth.txt and
  // depth.txt with groundtruth.txt within 0.02 s, then open every listed image.
  TempDir dir;
  const auto room = gs::loadScenario("room");
  constexpr int kFrames = 5;
  int calls = 0;
  gs::writeTum(*room, dir.str(), kFrames, [&](int done, int total) {
    EXPECT_EQ(done, ++calls);
    EXPECT_EQ(total, kFrames);
  });
  EXPECT_EQ(calls, kFrames);
  const auto rgb = readTumList(dir / "rgb.txt");
  const auto depth = readTumList(dir / "depth.txt");
  const auto gt = readTumList(dir / "groundtruth.txt");
  ASSERT_EQ(rgb.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(depth.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(gt.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(readAll(dir / "rgb.txt").rfind("# color images\n", 0), 0u);
  const auto rgb_depth = associate(rgb, depth, 0.02);
  const auto depth_gt = associate(depth, gt, 0.02);
  ASSERT_EQ(rgb_depth.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(depth_gt.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < rgb_depth.size(); ++i) {
    EXPECT_EQ(rgb_depth[i], std::make_pair(i, i));
    EXPECT_EQ(depth_gt[i], std::make_pair(i, i));
    EXPECT_EQ(gt[i].fields.size(), 7u);
  }
  // associations.txt is associate.py's output for rgb.txt and depth.txt.
  const auto assoc = readTumList(dir / "associations.txt");
  ASSERT_EQ(assoc.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < assoc.size(); ++i) {
    ASSERT_EQ(assoc[i].fields.size(), 3u);
    EXPECT_EQ(assoc[i].t, rgb[i].t);
    EXPECT_EQ(assoc[i].fields[0], rgb[i].fields.at(0));
    EXPECT_EQ(std::stod(assoc[i].fields[1]), depth[i].t);
    EXPECT_EQ(assoc[i].fields[2], depth[i].fields.at(0));
  }
  // Every listed file is a readable PNG of the camera's size: RGB colour, 16-bit depth.
  const auto& k = room->intrinsics();
  for (int i = 0; i < kFrames; ++i) {
    int w = 0, h = 0;
    const auto colour = gs::readPngRgb8(dir / rgb[i].fields.at(0), w, h);
    EXPECT_EQ(w, k.width);
    EXPECT_EQ(h, k.height);
    EXPECT_EQ(colour.size(), static_cast<std::size_t>(w) * h * 3);
    // Not a blank image: the depth colour map has more than one colour.
    EXPECT_NE(std::count(colour.begin(), colour.end(), colour[0]),
              static_cast<std::ptrdiff_t>(colour.size()));
    gs::readPng16(dir / depth[i].fields.at(0), w, h);
    EXPECT_EQ(w, k.width);
    EXPECT_EQ(h, k.height);
  }
  // And our reader gives back the same frames.
  const auto back = gs::openTum(dir.str());
  ASSERT_EQ(back->frameCount(), kFrames);
  for (int i = 0; i < kFrames; ++i)
    EXPECT_EQ(back->frame(i).depth.units, room->frame(i).depth.units) << "frame " << i;
}

TEST(Tum, ExportOfAScenarioFileNamesItsAbsolutePath) {
  TempDir dir;
  const std::string file = dir / "my_room.json";
  writeAll(file, gs::builtinScenarioJson("room"));
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.str());
  const auto sc = gs::loadScenario("my_room.json");  // relative: the sidecar stores it absolute
  gs::writeTum(*sc, dir / "seq", 2);
  fs::current_path(cwd);
  EXPECT_EQ(gs::tumSequenceScenario(dir / "seq"), fs::path(file).lexically_normal().string());
  ASSERT_NE(gs::openTum(dir / "seq")->scene(), nullptr);
}

TEST(Tum, ExportWhoseSceneChangedHasNoExactGroundTruth) {
  // The sidecar's scene fingerprint must match the scenario as loaded now; otherwise (or if the
  // scenario no longer loads) the sequence reads without a scene, with a warning.
  TempDir dir;
  const auto room = gs::loadScenario("room");
  gs::writeTum(*room, dir.str(), 2);
  const std::string sidecar = readAll(dir / "gleanmer.json");
  std::string edited = sidecar;
  const std::string count = "\"primitives\": " + std::to_string(room->scene()->primitiveCount());
  ASSERT_NE(edited.find(count), std::string::npos) << sidecar;
  edited.replace(edited.find(count), count.size(), "\"primitives\": 3");
  writeAll(dir / "gleanmer.json", edited);
  EXPECT_EQ(gs::openTum(dir.str())->scene(), nullptr);
  edited = sidecar;
  edited.replace(edited.find("\"scenario\": \"room\""), 18, "\"scenario\": \"/no/such.json\"");
  writeAll(dir / "gleanmer.json", edited);
  EXPECT_EQ(gs::openTum(dir.str())->scene(), nullptr);
  writeAll(dir / "gleanmer.json", sidecar);
  EXPECT_NE(gs::openTum(dir.str())->scene(), nullptr);
}

TEST(Tum, DefaultsAndNearestTimestampAssociation) {
  // A hand-written sequence without gleanmer.json: the reference code's TUM defaults apply; each
  // depth frame takes the pose of nearest timestamp and frames farther than 0.02 s are skipped.
  TempDir dir;
  fs::create_directories(dir / "depth");
  std::vector<std::uint16_t> px(640 * 480, 5000);  // 1 m
  for (const char* t : {"10.000000", "10.033000", "10.500000"}) {
    gs::writePng16(dir / (std::string("depth/") + t + ".png"), 640, 480, px);
  }
  writeAll(dir / "depth.txt",
           "# depth maps\n10.000000 depth/10.000000.png\n10.033000 depth/10.033000.png\n"
           "10.500000 depth/10.500000.png\n");
  writeAll(dir / "groundtruth.txt",
           "# timestamp tx ty tz qx qy qz qw\n"
           "9.990 1 0 0 0 0 0 1\n"
           "10.004 2 0 0 0 0 0 1\n"
           "10.030 3 0 0 0 0 0.7071068 0.7071068\n"
           "10.040 4 0 0 0 0 0 1\n");
  const auto src = gs::openTum(dir.str());
  EXPECT_EQ(src->intrinsics().fx, 525.0f);
  EXPECT_EQ(src->intrinsics().cx, 319.5f);
  EXPECT_EQ(src->params().noise_floor, gleanmer::gmmap::presetByName("tum").noise_floor);
  ASSERT_EQ(src->frameCount(), 2);                      // 10.5 has no pose within 0.02 s
  EXPECT_EQ(src->frame(0).pose.translation.x(), 2.0f);  // 10.004 is nearer than 9.990
  const gs::Frame f1 = src->frame(1);
  EXPECT_EQ(f1.pose.translation.x(), 3.0f);          // 10.030 is nearer than 10.040
  EXPECT_NEAR(f1.pose.rotation(1, 0), 1.0f, 1e-6f);  // 90 degrees about z
  EXPECT_EQ(f1.depth.units[1000], 5000);
  EXPECT_EQ(gs::openTum(dir.str(), 0.0035f)->frameCount(), 1);  // 10.000 is 4 ms from a pose
}

TEST(Tum, BadInput) {
  TempDir dir;
  const auto room = gs::loadScenario("room");
  gs::writeTum(*room, dir.str(), 2);
  const std::string gt = readAll(dir / "groundtruth.txt");
  const std::string depth = readAll(dir / "depth.txt");

  EXPECT_INPUT_ERROR(gs::openTum(dir / "nothing"), "nothing: not a directory");
  fs::rename(dir / "groundtruth.txt", dir / "gt.bak");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "groundtruth.txt: cannot open");
  fs::rename(dir / "gt.bak", dir / "groundtruth.txt");
  fs::rename(dir / "depth.txt", dir / "d.bak");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "depth.txt: cannot open");
  fs::rename(dir / "d.bak", dir / "depth.txt");

  // Malformed ground truth: a missing number, a word, a non-unit quaternion (each names the line;
  // line 4 is the first data line after the three comment lines).
  const auto firstData = gt.find('\n', gt.find("# timestamp")) + 1;
  auto withLine = [&](const std::string& line) {
    std::string g = gt;
    const auto end = g.find('\n', firstData);
    g.replace(firstData, end - firstData, line);
    writeAll(dir / "groundtruth.txt", g);
  };
  withLine("0.000000 1 2 3 0 0 0");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "groundtruth.txt:4: expected 8 numbers");
  withLine("0.000000 1 2 three 0 0 0 1");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "groundtruth.txt:4: 'three' is not a number");
  withLine("0.000000 1 2 3 0 0 0 0.9");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()),
                     "groundtruth.txt:4: quaternion (qx qy qz qw) has norm 0.9");
  withLine("0.000000 1 2 3 0 0 0 nan");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "groundtruth.txt:4: non-finite pose value");
  withLine("0.000000 1 1e38 3 0 0 0 1");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()),
                     "groundtruth.txt:4: translation y = 1e+38 m is beyond 1e+06 m");
  withLine("0.000000 1 2 -1000001 0 0 0 1");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "groundtruth.txt:4: translation z = -1");
  withLine("0.000000 1 2 -1000000 0 0 0 1");  // the bound itself is allowed
  EXPECT_NO_THROW(gs::openTum(dir.str()));
  writeAll(dir / "groundtruth.txt", gt);

  // Depth timestamps must increase strictly: a duplicate or a step back names both lines (the
  // data lines of a two-frame depth.txt are 4 and 5).
  {
    const auto first = depth.find('\n', depth.find("# timestamp")) + 1;
    const auto second = depth.find('\n', first) + 1;
    const std::string line0 = depth.substr(first, second - first);
    const std::string ts0 = line0.substr(0, line0.find(' '));
    const std::string line1 = depth.substr(second, depth.find('\n', second) + 1 - second);
    const std::string file1 = line1.substr(line1.find(' '));
    writeAll(dir / "depth.txt", depth.substr(0, second) + ts0 + file1);
    EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "depth.txt:5: timestamp " + ts0 + " is not after " +
                                                   ts0 +
                                                   " at line 4 (depth timestamps must increase");
    writeAll(dir / "depth.txt", depth.substr(0, first) + line1 + line0);
    EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "depth.txt:5: timestamp " + ts0 + " is not after");
    writeAll(dir / "depth.txt", depth);
    EXPECT_NO_THROW(gs::openTum(dir.str()));
  }

  // depth.txt naming a missing image, and a malformed line.
  writeAll(dir / "depth.txt", depth + "9999999999.0 depth/none.png\n");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()),
                     "depth.txt:6: " + (dir / "depth/none.png") + ": no such file");
  writeAll(dir / "depth.txt", depth + "just-one-token\n");
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "depth.txt:6: expected 'timestamp filename'");
  writeAll(dir / "depth.txt", depth);

  // Image problems show when the frame is read: wrong size, truncated, not 16-bit.
  const auto src = gs::openTum(dir.str());
  std::string png_path;
  {
    std::istringstream lines(depth);
    std::string line;
    while (std::getline(lines, line)) {
      if (!line.empty() && line[0] != '#') {
        png_path = dir / line.substr(line.find(' ') + 1);
        break;
      }
    }
  }
  const std::string good = readAll(png_path);
  gs::writePng16(png_path, 320, 240, std::vector<std::uint16_t>(320 * 240, 1));
  EXPECT_INPUT_ERROR(src->frame(0), png_path + ": image is 320x240, expected 640x480");
  writeAll(png_path, good.substr(0, good.size() / 3));
  EXPECT_INPUT_ERROR(src->frame(0), png_path + ": invalid PNG");
  gs::writePngRgb8(png_path, 640, 480, std::vector<std::uint8_t>(640 * 480 * 3, 0));
  EXPECT_INPUT_ERROR(src->frame(0), "expected a 16-bit grayscale PNG");
  writeAll(png_path, good);
  EXPECT_NO_THROW(src->frame(0));

  // A sidecar with an unknown key is an error too.
  std::string side = readAll(dir / "gleanmer.json");
  side.insert(side.find('{') + 1, "\"colour\": 1,");
  writeAll(dir / "gleanmer.json", side);
  EXPECT_INPUT_ERROR(gs::openTum(dir.str()), "gleanmer.json: colour: unknown key");
}

// --- TartanAir -------------------------------------------------------------------------------

TEST(TartanAir, NedConversionMatrices) {
  const Eigen::Matrix3f m = gs::nedBodyFromOptical();
  // Optical z (forward) is body x, optical x (right) is body y, optical y (down) is body z.
  EXPECT_TRUE((m * Eigen::Vector3f::UnitZ()).isApprox(Eigen::Vector3f::UnitX()));
  EXPECT_TRUE((m * Eigen::Vector3f::UnitX()).isApprox(Eigen::Vector3f::UnitY()));
  EXPECT_TRUE((m * Eigen::Vector3f::UnitY()).isApprox(Eigen::Vector3f::UnitZ()));
  const Eigen::Matrix3f w = gs::nedFromSceneWorld();
  EXPECT_NEAR(w.determinant(), 1.0f, 1e-6f);  // a rotation, not a reflection
  EXPECT_TRUE((w * Eigen::Vector3f::UnitZ()).isApprox(-Eigen::Vector3f::UnitZ()));  // up -> -down
}

TEST(TartanAir, RoundTripOfCityWithNedConversion) {
  // Export 4 city frames, read back: identical 16-bit depth (the float32 metres written are
  // units / scale, which round back exactly), poses equal to W * T (the writer turns the z-up
  // world into NED) within the text quantisation (1e-6 m, 1e-6 per rotation element).
  TempDir dir;
  const auto city = gs::loadScenario("city");
  gs::writeTartanAir(*city, dir.str(), 4);
  EXPECT_EQ(gs::sequenceDepthScale(dir.str()), 1000.0f);
  const auto back = gs::openTartanAir(dir.str(), 1000.0f);
  ASSERT_EQ(back->frameCount(), 4);
  EXPECT_EQ(back->intrinsics().fx, 320.0f);
  const Eigen::Matrix3f w = gs::nedFromSceneWorld();
  for (int i = 0; i < 4; ++i) {
    const gs::Frame a = city->frame(i);
    const gs::Frame b = back->frame(i);
    EXPECT_EQ(a.depth.units, b.depth.units) << "frame " << i;
    EXPECT_NEAR(a.timestamp_s, b.timestamp_s, 1e-9);
    gleanmer::gmmap::Pose expect;
    expect.rotation = w * a.pose.rotation;
    expect.translation = w * a.pose.translation;
    expectPoseNear(expect, b.pose, 1e-6f, 1e-6f, "frame " + std::to_string(i));
  }
  // The file itself holds NED body poses: for frame 0 (yaw 0, pitch -5 deg, looking along +x
  // east) the body x axis (forward) in NED has a positive "down" component.
  std::ifstream poses(dir / "pose_left.txt");
  double tx, ty, tz, qx, qy, qz, qw;
  poses >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
  const Eigen::Matrix3d r = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  EXPECT_NEAR(r(2, 0), std::sin(5.0 * 3.14159265 / 180.0), 0.02);        // forward tilts down
  EXPECT_NEAR(r(1, 0), 1.0 * std::cos(5.0 * 3.14159265 / 180.0), 0.02);  // forward is east
  EXPECT_NEAR(tz, -4.0, 0.2);                                            // 4 m up is -4 m "down"
}

TEST(TartanAir, DepthScaleAndSky) {
  TempDir dir;
  fs::create_directories(dir / "depth_left");
  std::vector<float> m(480 * 640, 2.5f);
  m[0] = 0.0f;      // no return
  m[1] = 12000.0f;  // TartanAir's sky: far beyond the 16-bit range
  m[2] = 65.535f;   // the largest representable depth at 1000 units/m
  gs::writeNpyFloat32(dir / "depth_left/000000_left_depth.npy", 480, 640, m);
  writeAll(dir / "pose_left.txt", "1 2 3 0 0 0 1\n");
  const auto src = gs::openTartanAir(dir.str());
  const gs::Frame f = src->frame(0);
  EXPECT_EQ(f.depth.scale, 1000.0f);
  EXPECT_EQ(f.depth.units[0], 0);
  EXPECT_EQ(f.depth.units[1], 0);
  EXPECT_EQ(f.depth.units[2], 65535);
  EXPECT_EQ(f.depth.units[3], 2500);
  EXPECT_EQ(src->frame(0).timestamp_s, 0.0);
  // Identity NED pose: the camera looks north (world x), right is east (y), down is z.
  EXPECT_TRUE(f.pose.rotation.isApprox(gs::nedBodyFromOptical()));
  EXPECT_EQ(f.pose.translation, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(gs::openTartanAir(dir.str(), 5000.0f)->frame(0).depth.units[3], 12500);
  EXPECT_EQ(src->params().min_gau_len, gleanmer::gmmap::presetByName("soulcity").min_gau_len);
}

TEST(TartanAir, TimestampsMustIncreaseStrictly) {
  TempDir dir;
  gs::writeTartanAir(*gs::loadScenario("city"), dir.str(), 3);
  ASSERT_NO_THROW(gs::openTartanAir(dir.str()));
  std::string side = readAll(dir / "gleanmer.json");
  const auto at = side.find("\"timestamps_s\"");
  ASSERT_NE(at, std::string::npos);
  const auto open = side.find('[', at);
  const auto close = side.find(']', open);
  side.replace(open, close + 1 - open, "[0.0, 0.5, 0.5]");
  writeAll(dir / "gleanmer.json", side);
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()),
                     "gleanmer.json: timestamps_s: [2] = 0.500000 is not after [1] = 0.500000");
}

TEST(TartanAir, BadInput) {
  TempDir dir;
  fs::create_directories(dir / "depth_left");
  std::vector<float> m(480 * 640, 3.0f);
  const std::string npy = dir / "depth_left/000000_left_depth.npy";
  gs::writeNpyFloat32(npy, 480, 640, m);
  writeAll(dir / "pose_left.txt", "0 0 0 0 0 0 1\n");
  ASSERT_NO_THROW(gs::openTartanAir(dir.str())->frame(0));

  EXPECT_INPUT_ERROR(gs::openTartanAir(dir / "nope"), "nope: not a directory");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str(), 0.0f), "depth scale must be in");
  writeAll(dir / "pose_left.txt", "0 0 0 0 0 0 1\n0 0 0 0 0 0 1\n");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()),
                     dir / "depth_left/000001_left_depth.npy" + ": no such file");
  writeAll(dir / "pose_left.txt", "0 0 0 0 0 1\n");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()), "pose_left.txt:1: expected 7 numbers");
  writeAll(dir / "pose_left.txt", "0 0 0 0 0 0.5 0.5\n");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()),
                     "pose_left.txt:1: quaternion (qx qy qz qw) has norm 0.707");
  writeAll(dir / "pose_left.txt", "1e38 0 0 0 0 0 1\n");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()),
                     "pose_left.txt:1: translation x = 1e+38 m is beyond 1e+06 m");
  writeAll(dir / "pose_left.txt", "0 0 0 0 0 0 1 # comment\n");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()), "pose_left.txt:1: '#' is not a number");
  fs::remove(dir / "pose_left.txt");
  EXPECT_INPUT_ERROR(gs::openTartanAir(dir.str()), "pose_left.txt: cannot open");
  writeAll(dir / "pose_left.txt", "0 0 0 0 0 0 1\n");

  const auto src = gs::openTartanAir(dir.str());
  auto withPixel = [&](std::size_t p, float value) {
    std::vector<float> bad = m;
    bad[p] = value;
    gs::writeNpyFloat32(npy, 480, 640, bad);
  };
  withPixel(640 * 2 + 5, std::numeric_limits<float>::quiet_NaN());
  EXPECT_INPUT_ERROR(src->frame(0), npy + ": pixel (u=5, v=2): invalid depth nan");
  withPixel(7, std::numeric_limits<float>::infinity());
  EXPECT_INPUT_ERROR(src->frame(0), "pixel (u=7, v=0): invalid depth inf");
  withPixel(640 * 479 + 639, -1.0f);
  EXPECT_INPUT_ERROR(src->frame(0), "pixel (u=639, v=479): invalid depth -1");
  gs::writeNpyFloat32(npy, 240, 320, std::vector<float>(240 * 320, 1.0f));
  EXPECT_INPUT_ERROR(src->frame(0), "depth array is 240x320 (rows x cols), expected 480x640");
  const std::string good = [&] {
    gs::writeNpyFloat32(npy, 480, 640, m);
    return readAll(npy);
  }();
  writeAll(npy, good.substr(0, good.size() - 100));
  EXPECT_INPUT_ERROR(src->frame(0), npy + ": truncated .npy data");
}
