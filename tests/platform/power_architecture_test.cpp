// The power model's architecture comes from the typed configuration: every knob it reports is a
// registered key holding the same value, fully associative caches resolve to one set, and the
// cross-field checks refuse bad combinations when the configuration is loaded.
#include "gleanmer/platform/power_architecture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gleanmer/platform/config.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/energy_table.h"

namespace gleanmer::platform {
namespace {

power::Architecture archOf(const std::vector<std::string>& sets) {
  Config c;
  for (const std::string& s : sets)
    c.set(s);
  return architectureOf(SocConfig::fromConfig(c));
}

std::string errorOf(const std::vector<std::string>& sets) {
  try {
    archOf(sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// Each key of Architecture::toJson() (the knobs the power model uses, as it names them in
// reports and in the area table's conditions) is a registered key whose effective value it
// reports, for the chip, the baseline and a changed configuration.
void expectKnobsAreRegisteredKeys(const std::vector<std::string>& sets) {
  Config c;
  for (const std::string& s : sets)
    c.set(s);
  const power::Architecture a = architectureOf(SocConfig::fromConfig(c));
  const nlohmann::ordered_json knobs = a.toJson();
  ASSERT_FALSE(knobs.empty());
  for (const auto& [key, value] : knobs.items()) {
    ASSERT_NE(platformRegistry().find(key), nullptr) << key << " is not a configuration key";
    const nlohmann::json& configured = c.valueOf(key);
    if (value.is_number()) {
      EXPECT_EQ(value.get<double>(), configured.get<double>()) << key;
    } else {
      EXPECT_EQ(value.get<std::string>(), configured.get<std::string>()) << key;
    }
  }
}

TEST(PowerArchitecture, EveryKnobIsARegisteredKeyWithItsConfiguredValue) {
  expectKnobsAreRegisteredKeys({});
  expectKnobsAreRegisteredKeys(
      {"accel.fgbg.method=segments", "accel.ss.slope=exact", "accel.number_format=float32"});
  expectKnobsAreRegisteredKeys({"accel.cache.size_kb=22", "accel.fgbg.rays=6",
                                "accel.ss.slope=exact", "accel.ss.exact_interleave_rows=8",
                                "power.arch.glb_banks=8", "power.arch.bus_route_mm=2.5",
                                "bus.width_bytes=16", "accel.regression.batch=8"});
}

TEST(PowerArchitecture, KnobsFollowTheConfiguration) {
  const power::Architecture d = archOf({});
  EXPECT_EQ(d.number_format, gmmap::NumberFormat::kFloat19);
  EXPECT_EQ(d.fgbg_method, power::FgbgMethod::kGaussians);
  EXPECT_EQ(d.ss_interleave_rows, 1);
  EXPECT_EQ(d.cache_kb, 44);
  EXPECT_EQ(d.cache_ways, 11);
  EXPECT_EQ(d.glb_kb, 512);
  EXPECT_EQ(d.cpu_sram_kb, 32);
  const power::Architecture a =
      archOf({"accel.number_format=float32", "accel.fgbg.method=segments", "accel.ss.slope=exact",
              "accel.ss.exact_interleave_rows=8", "accel.cache.size_kb=22",
              "accel.regression.batch=8", "bus.width_bytes=4", "accel.fgbg.rays=6",
              "power.arch.sf_max_clusters=128", "power.arch.io_fifo_entries=32"});
  EXPECT_EQ(a.number_format, gmmap::NumberFormat::kFloat32);
  EXPECT_EQ(a.fgbg_method, power::FgbgMethod::kSegments);
  EXPECT_EQ(a.ss_interleave_rows, 8);
  EXPECT_EQ(a.cache_kb, 22);
  EXPECT_EQ(a.query_batch, 8);
  EXPECT_EQ(a.bus_width_bytes, 4);
  EXPECT_EQ(a.fgbg_rays, 6);
  EXPECT_EQ(a.sf_max_clusters, 128);
  EXPECT_EQ(a.io_fifo_entries, 32);
}

TEST(PowerArchitecture, FullyAssociativeAndWideCachesAreAccepted) {
  const power::AreaModel area = power::AreaModel::load(power::defaultTablesDir() / "area.json");
  const power::Architecture fa = archOf({"accel.cache.ways=0"});
  EXPECT_EQ(fa.cache_ways, 44 * 1024 / 64);
  EXPECT_EQ(fa.cacheSets(), 1);
  EXPECT_TRUE(std::isfinite(area.evaluate(fa).total_mm2));
  const power::Architecture wide = archOf({"accel.cache.ways=88"});
  EXPECT_EQ(wide.cache_ways, 88);
  EXPECT_EQ(wide.cacheSets(), 8);
  EXPECT_TRUE(std::isfinite(area.evaluate(wide).total_mm2));
  // No cache at all: no sets, whatever the associativity.
  EXPECT_EQ(archOf({"accel.cache.size_kb=0", "accel.cache.ways=0"}).cacheSets(), 0);
}

TEST(PowerArchitecture, BadCombinationsNameTheKeysAndWhereTheyCameFrom) {
  std::string e = errorOf({"accel.cache.size_kb=8"});
  EXPECT_NE(e.find("accel.cache.size_kb = 8 (from --set)"), std::string::npos) << e;
  EXPECT_NE(e.find("accel.cache.ways = 11 (default)"), std::string::npos) << e;
  EXPECT_NE(e.find("not a multiple of line size x ways"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  e = errorOf({"accel.fgbg.rays=5"});
  EXPECT_NE(e.find("accel.fgbg.rays = 5 (from --set)"), std::string::npos) << e;
  e = errorOf(
      {"accel.cache.line_bytes=2048", "memories.glb.size_bytes=3072", "accel.cache.size_kb=0"});
  EXPECT_EQ(e, "no error");  // no cache: the line size does not constrain the global buffer
  e = errorOf({"accel.cache.line_bytes=2048", "memories.glb.size_bytes=3072",
               "accel.cache.size_kb=22", "accel.cache.ways=11"});
  EXPECT_NE(e.find("memories.glb.size_bytes = 3072 (from --set)"), std::string::npos) << e;
}

// The structural description reaches the power model: every number and flag under accel.*,
// bus.* and memories.* by key, with the effective value; nothing else.
TEST(PowerArchitecture, StructureHoldsTheEngineBusAndMemoryKeys) {
  const power::Architecture a =
      archOf({"accel.regression.batch=8", "bus.width_bytes=4", "accel.cache.write_allocate=false"});
  EXPECT_EQ(a.structure.at("accel.regression.batch"), 8);
  EXPECT_EQ(a.structure.at("bus.width_bytes"), 4);
  EXPECT_EQ(a.structure.at("accel.cache.write_allocate"), 0);
  EXPECT_EQ(a.quantity("accel.regression.batch"), 8);
  for (const auto& [key, value] : a.structure) {
    EXPECT_TRUE(key.rfind("accel.", 0) == 0 || key.rfind("bus.", 0) == 0 ||
                key.rfind("memories.", 0) == 0)
        << key;
    ASSERT_NE(platformRegistry().find(key), nullptr) << key;
  }
  EXPECT_THROW(a.quantity("accel.no_such_key"), std::out_of_range);
}

}  // namespace
}  // namespace gleanmer::platform
