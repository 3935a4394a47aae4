// The CPU and a second bus master contend for the global buffer: the CPU's firmware takes longer
// than alone by exactly the wait cycles the router charged it (the modelled amount). The "alone"
// figure comes from gleanmer-vp running the same ELF without the second master.
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <string>

#include "gleanmer/cpu/elf_loader.h"
#include "gleanmer/memory_map.h"
#include "gleanmer/platform/soc.h"
#include "traffic_generator.h"

using namespace gleanmer;
using namespace gleanmer::platform;

namespace {

std::uint64_t cyclesAlone() {
  const std::string cmd =
      std::string(GLEANMER_VP) + " run --elf " + GLEANMER_GLB_STREAM_ELF + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 256> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr)
    out += buf.data();
  if (pipe != nullptr) {
    EXPECT_EQ(pclose(pipe), 0) << out;
  }
  // The first "cycles N" of the run's summary (no std::regex: GCC 12 -Wmaybe-uninitialized in
  // the sanitizer build).
  for (std::size_t at = out.find("cycles "); at != std::string::npos;
       at = out.find("cycles ", at + 1)) {
    const std::size_t digits = at + 7;
    if (digits < out.size() && std::isdigit(static_cast<unsigned char>(out[digits])))
      return std::stoull(out.substr(digits));
  }
  ADD_FAILURE() << "no cycle count in\n" << out;
  return 0;
}

}  // namespace

TEST(SocContention, CpuSlowsByTheWaitCyclesTheBusCharged) {
  const std::uint64_t alone = cyclesAlone();
  ASSERT_GT(alone, 0u);

  SocConfig config = SocConfig::fromConfig(Config{});
  const cpu::ElfImage image = cpu::readElf(GLEANMER_GLB_STREAM_ELF);
  config.cpu.reset_pc = image.entry;
  // A one-cycle quantum keeps the CPU in step with the engine, so that contention is seen by
  // the master that really arrives second (with a large quantum the run-ahead CPU books its slots
  // first and only the engine waits: decision 0033). The CPU's cycles alone do not depend on it.
  config.cpu.quantum_cycles = 1;
  SocOptions options;
  options.console_sink = [](const std::string&) {};
  Soc soc("soc", config, options);
  gleanmer::testing::TrafficGenerator engine("engine", soc.socClock());
  const std::uint32_t engine_id =
      soc.connectMaster(engine.socket, bus::MasterConfig{"engine", 0, 0});
  // The engine reads 64-byte bursts from the global buffer back to back for the first 3000
  // cycles, competing with the CPU's loads on the shared read channel.
  for (int k = 0; k < 300; ++k) {
    gleanmer::testing::Transfer t;
    t.command = tlm::TLM_READ_COMMAND;
    t.address = GLEANMER_GLB_BASE + 0x40000 + 64u * static_cast<unsigned>(k % 64);
    t.data.assign(64, 0);
    bus::AxiExtension ext;
    ext.size = 8;
    t.axi = ext;
    engine.transfers.push_back(t);
  }
  std::vector<cpu::LoadTarget> targets;
  for (const Soc::MemoryView& m : soc.programMemories()) {
    bus::Sram* mem = m.memory;
    const std::uint64_t base = m.base;
    targets.push_back({m.name, base, mem->size(),
                       [mem, base](std::uint64_t a, const std::uint8_t* d, std::size_t n) {
                         mem->load(a - base, d, n);
                       }});
  }
  cpu::placeElf(image, targets);
  sc_core::sc_start();

  ASSERT_EQ(soc.cpu().stopReason(), cpu::StopReason::kExitRegister);
  EXPECT_EQ(soc.cpu().exitCode(), 0);
  const bus::BusStats& cpu_bus = soc.router().masterStats(0);
  const bus::BusStats& engine_bus = soc.router().masterStats(engine_id);
  EXPECT_GT(cpu_bus.wait_cycles, 0u);
  EXPECT_GT(engine_bus.wait_cycles, 0u);  // they slow each other
  EXPECT_EQ(soc.cpu().stats().cycles, alone + cpu_bus.wait_cycles);
  std::printf("cpu cycles alone %llu, contended %llu, cpu wait %llu, engine wait %llu\n",
              static_cast<unsigned long long>(alone),
              static_cast<unsigned long long>(soc.cpu().stats().cycles),
              static_cast<unsigned long long>(cpu_bus.wait_cycles),
              static_cast<unsigned long long>(engine_bus.wait_cycles));
}
