// Parameter registry and Config: defaults, files (nested and dotted), --set overrides, errors
// naming the key and the file, printing with units.
#include "gleanmer/platform/config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace gleanmer::platform;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, DefaultsComeFromTheRegistry) {
  Config c;
  EXPECT_EQ(c.getUint("bus.width_bytes"), 8u);
  EXPECT_EQ(c.getUint("cpu.quantum_cycles"), 100000u);
  EXPECT_DOUBLE_EQ(c.getDouble("clocks.construction_hz"), 125e6);
  EXPECT_DOUBLE_EQ(c.getDouble("clocks.query_hz"), 250e6);
  EXPECT_DOUBLE_EQ(c.getDouble("clocks.construction_vdd"), 0.85);
  EXPECT_DOUBLE_EQ(c.getDouble("clocks.query_vdd"), 0.95);
  EXPECT_EQ(c.getString("bus.arbitration"), "round_robin");
  EXPECT_TRUE(c.getBool("cpu.dmi"));
  EXPECT_EQ(c.sourceOf("bus.width_bytes"), "default");
  // Every parameter has a unit column entry and a description.
  for (const auto& [key, spec] : c.registry().all())
    EXPECT_FALSE(spec.description.empty()) << key;
}

TEST(Config, LoadsNestedAndDottedJson) {
  Config c;
  const std::string path = writeTemp("cfg_ok.json", R"({
    "bus": {"width_bytes": 16, "arbitration": "qos"},
    "memories.sram.read_latency_cycles": 3,
    "clocks": {"query_hz": 200e6}
  })");
  c.loadFile(path);
  EXPECT_EQ(c.getUint("bus.width_bytes"), 16u);
  EXPECT_EQ(c.getString("bus.arbitration"), "qos");
  EXPECT_EQ(c.getUint("memories.sram.read_latency_cycles"), 3u);
  EXPECT_DOUBLE_EQ(c.getDouble("clocks.query_hz"), 200e6);
  EXPECT_EQ(c.sourceOf("bus.width_bytes"), path);
}

TEST(Config, UnknownKeyInFileNamesKeyAndFile) {
  Config c;
  const std::string path = writeTemp("cfg_unknown.json", R"({"bus": {"widht_bytes": 16}})");
  const std::string e = errorOf([&] { c.loadFile(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'bus.widht_bytes'"), std::string::npos) << e;
}

TEST(Config, OutOfRangeAndWrongTypeAreErrors) {
  Config c;
  const std::string path = writeTemp("cfg_range.json", R"({"bus": {"width_bytes": 128}})");
  std::string e = errorOf([&] { c.loadFile(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("'bus.width_bytes'"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range [1, 64]"), std::string::npos) << e;
  e = errorOf([&] { c.set("bus.width_bytes=12"); });
  EXPECT_NE(e.find("expected a power of two"), std::string::npos) << e;
  e = errorOf([&] { c.setValue("cpu.quantum_cycles", 1.5, "x.json"); });
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
  e = errorOf([&] { c.setValue("cpu.dmi", "yes", "x.json"); });
  EXPECT_NE(e.find("expected true or false"), std::string::npos) << e;
  e = errorOf([&] { c.set("bus.arbitration=lottery"); });
  EXPECT_NE(e.find("--set: key 'bus.arbitration' = lottery: expected one of round_robin, qos"),
            std::string::npos)
      << e;
  // The failed assignments left the values alone.
  EXPECT_EQ(c.getUint("bus.width_bytes"), 8u);
}

TEST(Config, BadJsonIsAnError) {
  Config c;
  const std::string path = writeTemp("cfg_bad.json", "{ \"bus\": ");
  const std::string e = errorOf([&] { c.loadFile(path); });
  EXPECT_NE(e.find(path + ": invalid JSON"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] { c.loadFile("/nonexistent/cfg.json"); }).find("cannot open"),
            std::string::npos);
}

TEST(Config, SetOverridesParseByType) {
  Config c;
  c.set("cpu.quantum_cycles=1000");
  c.set("cpu.reset_pc=0x80000000");
  c.set("clocks.construction_hz=100e6");
  c.set("cpu.dmi=false");
  c.set("bus.topology=crossbar");
  EXPECT_EQ(c.getUint("cpu.quantum_cycles"), 1000u);
  EXPECT_EQ(c.getUint("cpu.reset_pc"), 0x80000000u);
  EXPECT_DOUBLE_EQ(c.getDouble("clocks.construction_hz"), 100e6);
  EXPECT_FALSE(c.getBool("cpu.dmi"));
  EXPECT_EQ(c.getString("bus.topology"), "crossbar");
  EXPECT_EQ(c.sourceOf("cpu.dmi"), "--set");
  EXPECT_NE(errorOf([&] { c.set("cpu.quantum_cycles=12abc"); }).find("expected integer"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("cache.size_kb=0"); }).find("unknown key 'cache.size_kb'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("novalue"); }).find("expected key=value"), std::string::npos);
}

TEST(Config, PrintShowsValuesUnitsRangesAndSources) {
  Config c;
  c.set("bus.width_bytes=4");
  std::ostringstream os;
  c.print(os);
  const std::string out = os.str();
  EXPECT_NE(out.find("bus.width_bytes"), std::string::npos);
  EXPECT_NE(out.find("bytes"), std::string::npos);
  EXPECT_NE(out.find("[1, 64]"), std::string::npos);
  EXPECT_NE(out.find("(from --set)"), std::string::npos);
  EXPECT_NE(out.find("clocks.construction_hz"), std::string::npos);
  EXPECT_NE(out.find("125000000"), std::string::npos);
}

TEST(Config, ToJsonRoundTrips) {
  Config a;
  a.set("bus.width_bytes=32");
  a.set("clocks.query_vdd=1.0");
  Config b;
  b.loadJson(a.toJson(), "roundtrip");
  EXPECT_EQ(b.getUint("bus.width_bytes"), 32u);
  EXPECT_DOUBLE_EQ(b.getDouble("clocks.query_vdd"), 1.0);
}

TEST(ParamRegistry, AddingAParameterIsOneLineAndDuplicatesAreRejected) {
  ParamRegistry r({intParam("cache.size_kb", 44, "KB", 0, 1024, "Gaussian cache size")});
  EXPECT_THROW(r.add(intParam("cache.size_kb", 1, "KB", 0, 1, "again")), std::logic_error);
  EXPECT_THROW(r.add(intParam("cache.size_kb.x", 1, "KB", 0, 1, "clash")), std::logic_error);
  Config c(r);
  c.set("cache.size_kb=0");
  EXPECT_EQ(c.getUint("cache.size_kb"), 0u);
}

// The configurations shipped in calibration/ (the Room fit and the two corners that bound the
// cache's and batching's ratios) are points inside the declared plausible ranges: a fit or a
// bound outside them would not be the chip the ranges describe.
TEST(Config, ShippedCalibrationConfigsStayInsideThePlausibleRanges) {
  for (const char* name : {"room_fitted.json", "ceiling_cache.json", "ceiling_batch.json"}) {
    const std::string path = std::string(GLEANMER_CALIBRATION_DIR) + "/" + name;
    Config c;
    ASSERT_NO_THROW(c.loadFile(path)) << path;
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in);
    int checked = 0;
    for (const auto& [key, value] : j.items()) {
      if (key.front() == '$') continue;
      const ParamSpec* spec = platformRegistry().find(key);
      ASSERT_NE(spec, nullptr) << name << ": " << key;
      if (!value.is_number()) continue;
      ASSERT_TRUE(spec->hasPlausibleRange()) << name << ": " << key << " has no plausible range";
      EXPECT_GE(value.get<double>(), spec->plausible_min) << name << ": " << key;
      EXPECT_LE(value.get<double>(), spec->plausible_max) << name << ": " << key;
      ++checked;
    }
    EXPECT_GE(checked, 6) << name;
  }
}
