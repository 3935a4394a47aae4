// The frame cache (frame_cache.h, cached_scenario.h): hits give the rendered bytes, the key
// follows the scenario's content, damaged entries are rebuilt, concurrent processes render each
// frame once, the size cap holds, and the tools' option turns it off.

#include "gleanmer/scenarios/frame_cache.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>

#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/apps/sweep_commands.h"
#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/cached_scenario.h"
#include "gleanmer/scenarios/source_options.h"
#include "parse_source_options.h"

namespace gs = gleanmer::scenarios;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    static int n = 0;
    path = fs::temp_directory_path() /
           ("gleanmer_frame_cache_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::shared_ptr<gs::FrameCache> cacheIn(
    const fs::path& dir, std::uint64_t max_bytes = gs::FrameCache::kDefaultMaxBytes) {
  return std::make_shared<gs::FrameCache>(dir, max_bytes);
}

std::unique_ptr<gs::CachedScenario> cachedRoom(std::shared_ptr<gs::FrameCache> cache) {
  return std::make_unique<gs::CachedScenario>(gs::loadScenario("room"), std::move(cache));
}

void expectSameFrame(const gs::Frame& a, const gs::Frame& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.timestamp_s, b.timestamp_s);
  EXPECT_TRUE(a.pose.rotation == b.pose.rotation);
  EXPECT_TRUE(a.pose.translation == b.pose.translation);
  EXPECT_EQ(a.depth.width, b.depth.width);
  EXPECT_EQ(a.depth.height, b.depth.height);
  EXPECT_EQ(a.depth.scale, b.depth.scale);
  EXPECT_TRUE(a.depth.units == b.depth.units);
}

std::uint64_t entriesBytes(const fs::path& dir) {
  std::uint64_t total = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".frame") total += e.file_size();
  }
  return total;
}

nlohmann::json roomJson() {
  return nlohmann::json::parse(gs::builtinScenarioJson("room"), nullptr, true, true);
}

gs::FrameCacheKey keyOf(const nlohmann::json& j) {
  return *gs::Scenario::fromJson(j.dump(2), "test.json")->frameCacheKey();
}

gs::SourceOptions parse(std::vector<std::string> args) {
  return gleanmer::testing::parseSourceOptions(std::move(args));
}

}  // namespace

TEST(FrameCache, HitReturnsTheRenderedBytes) {
  TempDir dir;
  const auto plain = gs::loadScenario("room");
  {
    const auto first = cachedRoom(cacheIn(dir.path));
    for (int i : {0, 7, 1359})
      expectSameFrame(first->frame(i), plain->frame(i));
    EXPECT_EQ(first->framesRendered(), 3);
    EXPECT_EQ(first->framesFromCache(), 0);
  }
  const auto second = cachedRoom(cacheIn(dir.path));
  for (int i : {0, 7, 1359})
    expectSameFrame(second->frame(i), plain->frame(i));
  EXPECT_EQ(second->framesRendered(), 0);
  EXPECT_EQ(second->framesFromCache(), 3);
  EXPECT_TRUE(fs::exists(second->cache().entryPath(second->key(), 7)));
}

TEST(FrameCache, KeyFollowsTheScenarioContent) {
  const nlohmann::json room = roomJson();
  const gs::FrameCacheKey base = keyOf(room);
  // The built-in text (comments, layout) and the same content re-serialised share a key.
  EXPECT_EQ(*gs::loadScenario("room")->frameCacheKey(), base);

  nlohmann::json seed = room;
  seed["seed"] = room["seed"].get<std::uint64_t>() + 1;
  EXPECT_NE(keyOf(seed), base);

  nlohmann::json noise = room;
  noise["sensor"]["noise"]["sigma_m"] = 0.0013;
  EXPECT_NE(keyOf(noise), base);

  nlohmann::json intrinsics = room;
  intrinsics["sensor"]["fx"] = 526.0;
  EXPECT_NE(keyOf(intrinsics), base);

  // Another scenario altogether.
  EXPECT_NE(*gs::loadScenario("city")->frameCacheKey(), base);

  // Frame indices are separate entries of one key.
  const gs::FrameCache cache("/nonexistent", 1);
  EXPECT_NE(cache.entryPath(base, 1), cache.entryPath(base, 2));
  EXPECT_NE(cache.entryPath(base, 1), cache.entryPath(keyOf(seed), 1));
}

TEST(FrameCache, ScenarioBuiltInCodeHasNoKey) {
  gs::ScenarioDefinition def = gs::parseScenarioDefinition(gs::builtinScenarioJson("room"), "r");
  def.canonical_json.clear();
  auto sc = std::make_unique<gs::Scenario>(std::move(def));
  EXPECT_FALSE(sc->frameCacheKey().has_value());
  TempDir dir;
  const auto src = gs::withFrameCache(std::move(sc), cacheIn(dir.path));
  EXPECT_EQ(dynamic_cast<const gs::CachedScenario*>(src.get()), nullptr);
}

TEST(FrameCache, TruncatedOrCorruptEntryIsRebuilt) {
  TempDir dir;
  const auto plain = gs::loadScenario("room");
  const gs::Frame expected = plain->frame(3);
  const auto src = cachedRoom(cacheIn(dir.path));
  src->frame(3);
  src->flush();
  const fs::path entry = src->cache().entryPath(src->key(), 3);
  const auto size = fs::file_size(entry);

  // Truncated: a miss (the entry is removed), then rendered and stored again.
  fs::resize_file(entry, size / 2);
  EXPECT_FALSE(src->cache().load(src->key(), 3).has_value());
  EXPECT_FALSE(fs::exists(entry));
  expectSameFrame(src->frame(3), expected);
  src->flush();
  EXPECT_EQ(src->framesRendered(), 2);
  EXPECT_EQ(fs::file_size(entry), size);

  // One flipped bit, in the pixels or in the header's depth scale: the checksum catches it.
  for (const std::streamoff at : {static_cast<std::streamoff>(size - 10), std::streamoff{36}}) {
    {
      std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(at);
      char c = 0;
      f.get(c);
      f.seekp(at);
      f.put(static_cast<char>(c ^ 0x01));
    }
    EXPECT_FALSE(src->cache().load(src->key(), 3).has_value()) << "byte " << at;
    expectSameFrame(src->frame(3), expected);
    src->flush();
  }
  EXPECT_EQ(src->framesRendered(), 4);
  expectSameFrame(src->frame(3), expected);
  EXPECT_EQ(src->framesFromCache(), 1);
}

TEST(FrameCache, ConcurrentProcessesRenderEachFrameOnce) {
  TempDir dir;
  const auto plain = gs::loadScenario("room");
  constexpr int kFrames = 12;
  std::vector<gs::Frame> expected;
  for (int i = 0; i < kFrames; ++i)
    expected.push_back(plain->frame(i));
  // Both processes walk the same frames at once; each checks its frames and reports how many it
  // rendered (the child through a pipe).
  auto fill = [&]() -> long long {
    const auto src = cachedRoom(cacheIn(dir.path));
    for (int i = 0; i < kFrames; ++i) {
      const gs::Frame f = src->frame(i);
      if (f.depth.units != expected[static_cast<std::size_t>(i)].depth.units) return -1;
    }
    return src->framesRendered();
  };
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    const long long r = fill();
    const bool ok = ::write(fds[1], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
    ::_exit(ok ? 0 : 1);
  }
  ::close(fds[1]);
  const long long mine = fill();
  long long theirs = -2;
  ASSERT_EQ(::read(fds[0], &theirs, sizeof theirs), static_cast<ssize_t>(sizeof theirs));
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_GE(mine, 0) << "the parent got a wrong frame";
  ASSERT_GE(theirs, 0) << "the child got a wrong frame";
  EXPECT_EQ(mine + theirs, kFrames);
}

TEST(FrameCache, CapRemovesLeastRecentlyUsedEntries) {
  TempDir dir;
  const auto plain = gs::loadScenario("room");
  const gs::FrameCacheKey key = *plain->frameCacheKey();
  const gleanmer::gmmap::RawDepthImage img = plain->frame(0).depth;
  // Every entry holds the same image, so all have one size; room for three and a half.
  const gs::FrameCache probe(dir.path / "probe", gs::FrameCache::kDefaultMaxBytes);
  probe.store(key, 0, img);
  const std::uint64_t size = fs::file_size(probe.entryPath(key, 0));
  const std::uint64_t cap = 3 * size + size / 2;
  const gs::FrameCache cache(dir.path / "capped", cap);
  const auto t0 = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (int i = 0; i < 3; ++i) {
    cache.store(key, i, img);
    fs::last_write_time(cache.entryPath(key, i), t0 + std::chrono::seconds(i));
  }
  // Frame 0 is read: now it is the most recently used, and frame 1 the least.
  ASSERT_TRUE(cache.load(key, 0).has_value());
  cache.store(key, 3, img);
  EXPECT_TRUE(fs::exists(cache.entryPath(key, 0)));
  EXPECT_FALSE(fs::exists(cache.entryPath(key, 1)));
  EXPECT_TRUE(fs::exists(cache.entryPath(key, 2)));
  EXPECT_LE(entriesBytes(cache.dir()), cap);
  for (int i = 4; i < 8; ++i) {
    cache.store(key, i, img);
    EXPECT_LE(entriesBytes(cache.dir()), cap) << "after frame " << i;
  }
  for (int i = 5; i < 8; ++i)
    EXPECT_TRUE(fs::exists(cache.entryPath(key, i))) << i;
  EXPECT_LE(cache.enforceCap(), cap);
}

// Sets environment variables for one scope and restores them after.
class ScopedEnv {
 public:
  ~ScopedEnv() {
    for (const auto& [name, value] : saved_) {
      if (value) {
        ::setenv(name.c_str(), value->c_str(), 1);
      } else {
        ::unsetenv(name.c_str());
      }
    }
  }
  void set(const std::string& name, const char* value) {
    if (!saved_.count(name)) {
      const char* old = std::getenv(name.c_str());
      saved_[name] = old ? std::optional<std::string>(old) : std::nullopt;
    }
    if (value) {
      ::setenv(name.c_str(), value, 1);
    } else {
      ::unsetenv(name.c_str());
    }
  }

 private:
  std::map<std::string, std::optional<std::string>> saved_;
};

TEST(FrameCache, LocationAndCapFromTheEnvironment) {
  ScopedEnv env;
  env.set("GLEANMER_FRAME_CACHE", "/some/where");
  env.set("XDG_CACHE_HOME", "/xdg");
  env.set("HOME", "/home/someone");
  EXPECT_EQ(gs::FrameCache::defaultDir(), fs::path("/some/where"));
  env.set("GLEANMER_FRAME_CACHE", nullptr);
  EXPECT_EQ(gs::FrameCache::defaultDir(), fs::path("/xdg/gleanmer-vp/frames"));
  env.set("XDG_CACHE_HOME", "relative");  // not absolute: ignored, as the XDG spec says
  EXPECT_EQ(gs::FrameCache::defaultDir(), fs::path("/home/someone/.cache/gleanmer-vp/frames"));

  env.set("GLEANMER_FRAME_CACHE_MAX_MB", "12");
  EXPECT_EQ(gs::FrameCache::defaultMaxBytes(), 12ull << 20);
  env.set("GLEANMER_FRAME_CACHE_MAX_MB", "lots");
  EXPECT_EQ(gs::FrameCache::defaultMaxBytes(), gs::FrameCache::kDefaultMaxBytes);
  env.set("GLEANMER_FRAME_CACHE_MAX_MB", nullptr);
  EXPECT_EQ(gs::FrameCache::defaultMaxBytes(), gs::FrameCache::kDefaultMaxBytes);
}

TEST(FrameCache, OpenSourceUsesItUnlessTurnedOff) {
  TempDir dir;
  ScopedEnv env;
  env.set("GLEANMER_FRAME_CACHE", dir.path.c_str());

  const gs::SourceOptions on = parse({"--scenario", "room", "--frames", "2"});
  EXPECT_TRUE(on.frame_cache);
  {
    const auto cached = gs::openSource(on);
    expectSameFrame(cached->frame(1), gs::loadScenario("room")->frame(1));
    EXPECT_NE(dynamic_cast<const gs::Scenario*>(&cached->innermost()), nullptr);
  }  // destroyed: its pending writes are done
  EXPECT_GT(entriesBytes(dir.path), 0u);

  fs::remove_all(dir.path);
  const gs::SourceOptions off = parse({"--scenario", "room", "--frames", "2", "--no-frame-cache"});
  EXPECT_FALSE(off.frame_cache);
  gs::openSource(off)->frame(1);
  EXPECT_FALSE(fs::exists(dir.path));

  // Off for the whole process: even options that ask for the cache do not get it.
  gs::setFrameCacheEnabled(false);
  gs::openSource(on)->frame(1);
  EXPECT_FALSE(fs::exists(dir.path));
  gs::setFrameCacheEnabled(true);
  gs::openSource(on)->frame(1);
  EXPECT_TRUE(fs::exists(dir.path));
}

// The cache trusts DepthRenderer::kVersion: these hashes of a few frames change whenever the
// rendered pixels do, and then kVersion must be incremented (so old entries are not read) along
// with the hashes here.
TEST(FrameCache, RendererVersionPinsThePixels) {
  struct Pin {
    const char* scenario;
    int frame;
    std::uint64_t hash;
  };
  const Pin pins[] = {
      {"room", 0, 17067027562624085942ull},   {"room", 700, 12201475203214224487ull},
      {"city", 0, 2306225991306894840ull},    {"city", 300, 9169885059783748076ull},
      {"forest", 0, 15229845550578951526ull}, {"forest", 300, 17090186896902600985ull}};
  ASSERT_EQ(gs::DepthRenderer::kVersion, 1u);
  for (const Pin& p : pins) {
    const gs::Frame f = gs::loadScenario(p.scenario)->frame(p.frame);
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::uint16_t u : f.depth.units)
      h = (h ^ u) * 0x100000001b3ull;
    EXPECT_EQ(h, p.hash) << p.scenario << " frame " << p.frame << ": the renderer's output "
                         << "changed; increment DepthRenderer::kVersion and update this hash";
  }
}

TEST(FrameCache, SweepPassesTheSwitchToEveryPoint) {
  gleanmer::apps::SweepCommandOptions o;
  o.scenario = "room";
  o.sets = {"accel.cache.size_kb=0,44"};
  o.runner = "gleanmer-vp run --scenario {scenario} --out {out}";
  o.dry_run = true;
  for (bool off : {false, true}) {
    o.no_frame_cache = off;
    std::ostringstream out, err;
    ASSERT_EQ(gleanmer::apps::runSweepCommand(o, out, err), gleanmer::apps::kCommandOk)
        << err.str();
    std::istringstream lines(out.str());
    int points = 0;
    for (std::string line; std::getline(lines, line);) {
      ++points;
      EXPECT_EQ(line.find(" --no-frame-cache") != std::string::npos, off) << line;
    }
    EXPECT_EQ(points, 2);
  }
}
