// The CPU's work in the energy model: every retired instruction is charged to exactly one
// accelerator phase and its data accesses land where the bus took them. (Polling against WFI,
// which needs two SoCs and so two processes: wait_mode_energy.cmake.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "gleanmer/platform/config.h"
#include "gleanmer/platform/run_options.h"

using namespace gleanmer;
using namespace gleanmer::platform;

namespace {

RunOptions roomOptions(int frames, const std::string& out_dir) {
  RunOptions o;
  scenarios::SourceOptions s;
  s.scenario = "room";
  s.frames = frames;
  o.source = s;
  o.out_dir = out_dir;
  return o;
}

std::string outDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::uint64_t count(const nlohmann::json& activity, const std::string& component,
                    const std::string& action) {
  const auto c = activity["counts"].find(component);
  if (c == activity["counts"].end() || !c->contains(action)) return 0;
  return (*c)[action].get<std::uint64_t>();
}

std::uint64_t instructions(const nlohmann::json& activity) {
  std::uint64_t n = 0;
  if (activity["counts"].contains("cpu"))
    for (const auto& [action, v] : activity["counts"]["cpu"].items()) n += v.get<std::uint64_t>();
  return n;
}

}  // namespace

TEST(CpuEnergy, EveryRetiredInstructionIsChargedToOnePhase) {
  Config c;
  c.set("query.coordinates=64");
  const std::string dir = outDir("cpu_energy_phases");
  RunOptions o = roomOptions(2, dir);
  cpu::CpuStats stats;
  CpuPhaseActivity::Totals cons, qry;
  std::uint64_t sram_reads = 0, sram_writes = 0;
  o.after_end = [&](Soc& soc) {
    stats = soc.cpu().stats();
    cons = soc.cpuActivity()->totals(accel::AccelPhase::kConstruction);
    qry = soc.cpuActivity()->totals(accel::AccelPhase::kQuery);
    const bus::AxiRouter& r = soc.router();
    for (std::size_t t = 0; t < r.numTargets(); ++t) {
      if (r.targetName(t) != "sram") continue;
      sram_reads = r.pathStats(0, t).reads;
      sram_writes = r.pathStats(0, t).writes;
    }
  };
  RunSummary s;
  ASSERT_EQ(run(c, o, &s), 0) << s.message;
  std::uint64_t retired = 0;
  for (std::size_t k = 0; k < cpu::kInstrClassCount; ++k) {
    EXPECT_EQ(cons.per_class[k] + qry.per_class[k], stats.per_class[k]) << "class " << k;
    retired += stats.per_class[k];
  }
  EXPECT_EQ(retired, stats.instructions);
  EXPECT_EQ(cons.cycles + qry.cycles, stats.cycles);
  EXPECT_EQ(cons.sleep_cycles + qry.sleep_cycles, stats.sleep_cycles);
  // The query phase is the firmware's too: it starts the phase and collects its end.
  std::uint64_t in_query = 0;
  for (std::uint64_t n : qry.per_class) in_query += n;
  EXPECT_GT(in_query, 100u);

  const nlohmann::json ac = readJson(dir + "/activity_construction.json");
  const nlohmann::json aq = readJson(dir + "/activity_query.json");
  EXPECT_EQ(instructions(ac) + instructions(aq), stats.instructions);
  EXPECT_EQ(count(ac, "sram", "read_word") + count(aq, "sram", "read_word"), sram_reads);
  EXPECT_EQ(count(ac, "sram", "write_word") + count(aq, "sram", "write_word"), sram_writes);
  EXPECT_GT(sram_reads, 0u);
  // Awake and asleep cycles are the CPU's residency, in the phase's clock, within the phase.
  const std::uint64_t awake = ac["residency"]["cpu"]["active"].get<std::uint64_t>();
  const std::uint64_t asleep = ac["residency"]["cpu"]["idle"].get<std::uint64_t>();
  EXPECT_EQ(awake, cons.cycles - cons.sleep_cycles);  // one clock in construction
  EXPECT_EQ(asleep, cons.sleep_cycles);
  EXPECT_LE(awake + asleep, ac["elapsed_cycles"].get<std::uint64_t>());
  // The query phase runs at 250 MHz, the CPU at 125 MHz: two phase cycles per CPU cycle.
  const std::uint64_t q_awake = aq["residency"]["cpu"]["active"].get<std::uint64_t>();
  EXPECT_EQ(q_awake, 2 * (qry.cycles - qry.sleep_cycles));
}
