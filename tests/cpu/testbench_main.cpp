// gleanmer-cpu-tb: runs a RISC-V ELF on the CPU test bench (tests/cpu/cpu_testbench.h). It is
// the command line the CPU's own script tests use (quantum/DMI invariance, GDB); users run
// firmware with gleanmer-vp.
//
// Prints the firmware's console lines ("[fw] ..."), then "result: stop=... exit=... cycles=...
// instret=... sleep=... time_ps=...", one "dump <symbol>: <hex words>" line per --dump, and
// "host: <seconds> s, <MIPS> MIPS". Exit code: the firmware's (exit register or tohost), 120 bad
// input, 121 max cycles, 122 max seconds, 123 fatal or no exit, 124 debugger detach (the same
// as gleanmer-vp).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <systemc>
#include <vector>

#include "cpu_testbench.h"
#include "gleanmer/cpu/extra_memory.h"

namespace {

std::uint64_t parseNumber(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  std::uint64_t v = 0;
  try {
    v = std::stoull(s, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size()) throw std::invalid_argument(what + ": bad number '" + s + "'");
  return v;
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  using gleanmer::cpu::StopReason;
  CLI::App app{"Run a RISC-V ELF on the CPU test bench"};
  std::string elf;
  std::uint64_t quantum = 100000;
  bool no_dmi = false;
  std::uint64_t max_cycles = 0;
  double max_seconds = 0.0;
  int gdb_port = -1;
  std::vector<std::string> memories;
  std::vector<std::string> dumps;
  std::vector<std::string> patches;
  double cpu_hz = 125e6;
  double timebase_hz = 10e6;
  bool no_clint_link = false;
  bool quiet = false;
  std::string misaligned = "trap";
  std::uint32_t pmp_entries = gleanmer::cpu::PmpConfig{}.entries;
  std::uint32_t pmp_granularity = gleanmer::cpu::PmpConfig{}.granularity;
  app.add_option("--elf", elf, "ELF file to run")->required()->check(CLI::ExistingFile);
  app.add_option("--quantum-cycles", quantum, "temporal decoupling quantum (CPU cycles)");
  app.add_flag("--no-dmi", no_dmi, "do not use DMI");
  app.add_option("--max-cycles", max_cycles, "stop after this many CPU cycles (0 = no limit)");
  app.add_option("--max-seconds", max_seconds, "stop after this much host time (0 = no limit)");
  app.add_option("--gdb", gdb_port, "wait for gdb on this TCP port (0 = any free port)");
  app.add_option("--memory", memories,
                 "extra memory BASE:SIZE (e.g. 0x80000000:64K; at most 1 GB)");
  app.add_option("--dump", dumps, "print SYMBOL[:WORDS] words after the run");
  app.add_option("--set", patches, "write SYMBOL=VALUE (a 32-bit word) before the run");
  app.add_option("--cpu-hz", cpu_hz, "CPU and bus clock (Hz)");
  app.add_option("--timebase-hz", timebase_hz, "CLINT mtime frequency (Hz)");
  app.add_flag("--no-clint-link", no_clint_link,
               "timer interrupts through the CLINT's signal only (not quantum-exact)");
  app.add_flag("--quiet", quiet, "do not print the firmware's console lines");
  app.add_option("--misaligned", misaligned,
                 "misaligned loads/stores: trap (precise exception) or split (aligned pieces)")
      ->check(CLI::IsMember({"trap", "split"}));
  app.add_option("--pmp-entries", pmp_entries, "implemented PMP entries (0..16)");
  app.add_option("--pmp-granularity", pmp_granularity,
                 "PMP granularity G: regions of 2^(G+2) bytes (0..29)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 120;
  }

  try {
    gleanmer::cpu::testbench::TestbenchConfig cfg;
    cfg.cpu_hz = cpu_hz;
    cfg.timebase_hz = timebase_hz;
    cfg.cpu.quantum_cycles = quantum;
    cfg.cpu.dmi = !no_dmi;
    cfg.cpu.max_cycles = max_cycles;
    cfg.cpu.max_seconds = max_seconds;
    cfg.cpu.misaligned = gleanmer::cpu::parseMisalignedMode(misaligned, "--misaligned");
    cfg.cpu.pmp.entries = pmp_entries;
    cfg.cpu.pmp.granularity = pmp_granularity;
    cfg.connect_clint = !no_clint_link;
    cfg.console_sink = [quiet](const std::string& line) {
      if (!quiet) std::cout << "[fw] " << line << std::endl;
    };
    for (const std::string& m : memories) {
      // The same parser and size limit as gleanmer-vp, checked before anything is allocated.
      const gleanmer::cpu::ExtraMemory mem = gleanmer::cpu::parseExtraMemory(m);
      cfg.extra_memories.emplace_back(mem.base, mem.size);
    }
    gleanmer::cpu::testbench::Testbench tb("tb", cfg);
    const auto& image = tb.load(elf);
    for (const std::string& p : patches) {
      const auto eq = p.find('=');
      const auto addr = eq == std::string::npos ? std::nullopt : image.symbol(p.substr(0, eq));
      if (!addr)
        throw std::invalid_argument("--set " + p + ": expected SYMBOL=VALUE with a symbol of " +
                                    elf);
      const auto value = static_cast<std::uint32_t>(parseNumber(p.substr(eq + 1), "--set value"));
      tb.write(*addr, &value, 4);
    }
    if (gdb_port >= 0) {
      tb.cpu().enableGdb(gdb_port);
      std::cout << "gdb: listening on port " << tb.cpu().gdbPort() << std::endl;
    }
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO,
                                            sc_core::SC_DO_NOTHING);
    const auto start = std::chrono::steady_clock::now();
    sc_core::sc_start();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    tb.console().flush();
    std::cout << gleanmer::cpu::testbench::resultLine(tb.cpu()) << std::endl;
    for (const std::string& d : dumps) {
      const auto colon = d.find(':');
      const std::string name = d.substr(0, colon);
      const std::size_t words =
          colon == std::string::npos ? 1 : parseNumber(d.substr(colon + 1), "--dump words");
      std::cout << "dump " << name << ":";
      for (std::size_t i = 0; i < words; ++i) {
        char buf[16];
        std::snprintf(buf, sizeof(buf), " %08x", tb.readSymbolWord(name, i));
        std::cout << buf;
      }
      std::cout << std::endl;
    }
    const auto& stats = tb.cpu().stats();
    std::printf("host: %.3f s, %.1f MIPS\n", wall,
                wall > 0 ? static_cast<double>(stats.instructions) / wall / 1e6 : 0.0);
    if (tb.cpu().stopReason() == StopReason::kFatal) {
      std::cerr << "gleanmer-cpu-tb: fatal: " << tb.cpu().fatalMessage() << std::endl;
    }
    // The exit codes of gleanmer-vp (platform/include/gleanmer/platform/exit_codes.h).
    switch (tb.cpu().stopReason()) {
      case StopReason::kExitRegister:
      case StopReason::kTohost: {
        const int code = tb.cpu().exitCode();
        if (code >= 0 && code <= 119) return code;
        std::cerr << "gleanmer-cpu-tb: firmware exit code " << code << " is outside 0..119"
                  << std::endl;
        return 127;
      }
      case StopReason::kRunaway:
        std::cerr << "gleanmer-cpu-tb: runaway: " << tb.cpu().fatalMessage() << std::endl;
        return 126;
      case StopReason::kMaxCycles:
        std::cerr << "gleanmer-cpu-tb: stopped after --max-cycles " << max_cycles << std::endl;
        return 121;
      case StopReason::kMaxSeconds:
        std::cerr << "gleanmer-cpu-tb: stopped after --max-seconds " << max_seconds << std::endl;
        return 122;
      case StopReason::kGdbDetach:
        return 124;
      case StopReason::kNone:
        std::cerr << "gleanmer-cpu-tb: the simulation ran out of events"
                  << (tb.cpu().asleep() ? " (the CPU sleeps in WFI with nothing to wake it)" : "")
                  << std::endl;
        return 123;
      case StopReason::kFatal:
        return 123;
    }
    return 123;
  } catch (const std::exception& e) {
    std::cerr << "gleanmer-cpu-tb: " << e.what() << std::endl;
    return 120;
  }
}
