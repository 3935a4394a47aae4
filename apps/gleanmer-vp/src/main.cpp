// gleanmer-vp: the Gleanmer virtual prototype's command line (docs/architecture.md "Entry points").
//   gleanmer-vp [--config F] [--set k=v]... --print-config
//   gleanmer-vp run (--elf FILE | --scenario NAME|FILE | --tum DIR | --tartanair DIR) [--frames N]
//                   [--elf FILE] [--config F] [--set k=v]... [--memory BASE:SIZE]...
//                   [--max-cycles N] [--max-seconds S] [--gdb PORT] [--quantum-cycles N]
//                   [--no-dmi] [--trace-bus FILE] [--trace-insn FILE [--trace-insn-window A:B]]
//                   [--vcd FILE] [--out DIR] [--fault KIND[@N]]
//                   [--log-level L]
//   gleanmer-vp sweep ...    (docs/sweeps.md: runs `gleanmer-vp run` per configuration point,
//                             locally or as a Slurm job array, then compares their reports)
//   gleanmer-vp compare REPORT... (docs/power.md: a comparison table of report.json files)
//   gleanmer-vp sensitivity ... (docs/sensitivity.md: each parameter at -50 % and +100 %, the
//                             change of the headline figures, tornado charts)
//   gleanmer-vp calibrate --spec F --out DIR, gleanmer-vp validate --out DIR
//                            (docs/calibration.md: structural fit on Room, the paper-figure table)
// With a frame source, run streams its frames into the SoC and runs the built-in frame-loop
// firmware (firmware/app/frame_loop.c) unless --elf names another one.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <systemc>

#include "calibration_commands.h"
#include "gleanmer/apps/bad_input.h"
#include "gleanmer/apps/sensitivity_command.h"
#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/apps/sweep_commands.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/exit_codes.h"
#include "gleanmer/platform/run_options.h"
#include "gleanmer/scenarios/cached_scenario.h"
#include "gleanmer/scenarios/source_options.h"

namespace {

using namespace gleanmer::platform;
static_assert(kExitBadInput == gleanmer::apps::kExitBadInput, "one bad-input exit code");

void applyConfig(Config& config, const std::vector<std::string>& files,
                 const std::vector<std::string>& sets) {
  for (const std::string& f : files)
    config.loadFile(f);
  for (const std::string& s : sets)
    config.set(s);
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  CLI::App app{"Gleanmer VP: SystemC/TLM-2.0 virtual prototype of the Gleanmer SoC"};
  app.set_version_flag("--version", "gleanmer-vp 0.1.0");
  std::vector<std::string> config_files;
  std::vector<std::string> sets;
  bool print_config = false;
  bool print_config_json = false;
  std::string log_level = "warn";
  app.add_option("--config", config_files, "JSON configuration file (repeatable, applied in order)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", sets, "override one parameter: key=value (after --config files)");
  app.add_flag("--print-config", print_config,
               "print the effective configuration (value, unit, range, source) and exit");
  app.add_flag("--print-config-json", print_config_json,
               "print the effective configuration as JSON (a loadable --config file) and exit");
  bool print_reference = false;
  app.add_flag("--print-config-markdown", print_reference,
               "print the configuration reference (docs/configuration.md) and exit");

  CLI::App* run = app.add_subcommand(
      "run", "run firmware, or a frame source with the frame-loop firmware, on the SoC");
  RunOptions options;
  std::vector<std::string> memories;
  std::uint64_t max_cycles = 0;
  double max_seconds = 0;
  int gdb_port = 0;
  std::uint64_t quantum = 0;
  bool no_dmi = false;
  run->add_option("--elf", options.elf,
                  "RV32IMC ELF executable to run (with a frame source: instead of the built-in "
                  "frame-loop firmware)")
      ->check(CLI::ExistingFile);
  gleanmer::scenarios::SourceOptions source;
  gleanmer::apps::addSourceOptions(*run, source);
  auto* vcd_opt = run->add_option(
      "--vcd", options.vcd,
      "write a VCD waveform (CPU sleeping, interrupt lines, engine busy, FIFO levels)");
  auto* out_opt = run->add_option(
      "--out", options.out_dir,
      "write summary.json, activity_construction.json, activity_query.json and the run report "
      "(report.json, report.md, report.html, plots) into DIR");
  auto* save_map_opt =
      run->add_option("--save-map", options.save_map,
                      "save the map the accelerator built in the golden model's map file format");
  run->add_option("--stats-every", options.stats_every,
                  "with a frame source: after every N completed frames, print the frame count, "
                  "the host wall and CPU ms per frame of those N and the resident memory (MB) "
                  "on stderr")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  run->add_option("--fault", options.fault,
                  "inject a host link fault: short-payload, oversize-payload, double-pose or "
                  "stop-mid-frame, optionally @FRAME (default frame 0)");
  run->add_option("--config", config_files, "JSON configuration file (repeatable)")
      ->check(CLI::ExistingFile);
  run->add_option("--set", sets, "override one parameter: key=value");
  run->add_option("--memory", memories,
                  "add a plain memory region BASE:SIZE (e.g. 0x80000000:64K for riscv-tests)");
  auto* max_cycles_opt =
      run->add_option("--max-cycles", max_cycles,
                      "end the run after N SoC cycles (exit 121); without it runaway firmware "
                      "stops at the default budget of 100 million cycles per frame plus one "
                      "and 10000 per query coordinate (sim.budget_cycles_per_frame, "
                      "sim.budget_cycles_per_coordinate; 0 turns it off), and the CPU stops a "
                      "trap loop or trap storm at once (exit 126). A run that ends without the "
                      "firmware exiting prints its final PC as function:line and a diagnosis: "
                      "line with what each master waits for (docs/firmware.md)");
  auto* max_seconds_opt =
      run->add_option("--max-seconds", max_seconds, "end the run after S host seconds (exit 122)");
  auto* gdb_opt = run->add_option("--gdb", gdb_port,
                                  "wait for gdb on this TCP port (0 = any free port; the port is "
                                  "printed as 'gdb: listening on port N'); simulated cycles are "
                                  "the same as without gdb; hardware watchpoints, device "
                                  "registers by address, 'monitor help' lists the monitor "
                                  "commands (docs/firmware.md)")
                      ->check(CLI::Range(0, 65535));
  auto* quantum_opt = run->add_option("--quantum-cycles", quantum,
                                      "temporal decoupling quantum (cpu.quantum_cycles)")
                          ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000000}));
  run->add_flag("--no-dmi", no_dmi,
                "do not use DMI (cpu.dmi=false); same simulated cycles and bus figures");
  auto* trace_bus_opt = run->add_option("--trace-bus", options.trace_bus,
                                        "write one line per bus transaction to FILE: issue, "
                                        "grant and done cycle, master, target, address, beats, "
                                        "wait, busy, AXI response (docs/architecture.md, "
                                        "\"Bus trace\")");
  auto* trace_insn_opt = run->add_option(
      "--trace-insn", options.trace_insn,
      "write one line per executed CPU instruction to FILE: start cycle, pc, function and source "
      "line, encoding, next pc, 'trap' if it did not retire, registers it changed; the CPU then "
      "steps one instruction at a time (slower on the host, same simulated cycles)");
  std::string trace_window;
  run->add_option("--trace-insn-window", trace_window,
                  "START:END: trace only the instructions starting at CPU cycles [START, END)")
      ->needs(trace_insn_opt);
  auto* profile_opt = run->add_option(
      "--profile", options.profile,
      "write the CPU's cycles and instructions per function and per call stack to FILE (flat "
      "table, then folded stacks for flame-graph tools); they add up to the run's CPU cycles. "
      "The CPU steps one instruction at a time (slower on the host, same simulated cycles)");
  run->add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  // sweep, compare, sensitivity, calibrate and validate run from their CLI11 callbacks during
  // parse() and end it with CLI::Success or CLI::RuntimeError(code): 1 = a point failed,
  // 2 = incomplete (--resume), 120 = bad input.
  // A sweep checks every point's configuration as run would, before any point runs.
  gleanmer::apps::addSweepCommand(
      app, [](const std::vector<std::string>& files, const std::vector<std::string>& point_sets) {
        try {
          Config c;
          applyConfig(c, files, point_sets);
          return configurationProblem(c);
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
      });
  gleanmer::apps::addCompareCommand(app);
  gleanmer::apps::addSensitivityCommand(app, platformRegistry());
  gleanmer::vp::addCalibrateCommand(app);
  gleanmer::vp::addValidateCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return app.exit(e);  // a sweep/compare result code, passed through unchanged
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    Config config;
    applyConfig(config, config_files, sets);
    if (quantum_opt->count() > 0)
      config.setValue("cpu.quantum_cycles", quantum, "--quantum-cycles");
    if (no_dmi) config.setValue("cpu.dmi", false, "--no-dmi");
    if (max_cycles_opt->count() > 0) config.setValue("sim.max_cycles", max_cycles, "--max-cycles");
    if (max_seconds_opt->count() > 0) {
      config.setValue("sim.max_seconds", max_seconds, "--max-seconds");
    }
    if (print_config) {
      config.print(std::cout);
      return 0;
    }
    if (print_reference) {
      writeConfigurationReference(std::cout);
      return 0;
    }
    if (print_config_json) {
      std::cout << config.toJson().dump(2) << '\n';
      return 0;
    }
    if (!*run) {
      std::cerr << app.help();
      return kExitBadInput;
    }
    for (const std::string& m : memories)
      options.memories.push_back(parseExtraMemory(m));
    if (gdb_opt->count() > 0) options.gdb_port = gdb_port;
    if (!trace_window.empty()) {
      const auto colon = trace_window.find(':');
      std::size_t end_a = 0, end_b = 0;
      try {
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        options.trace_insn_start = std::stoull(trace_window.substr(0, colon), &end_a);
        options.trace_insn_end = std::stoull(trace_window.substr(colon + 1), &end_b);
        if (end_a != colon || end_b != trace_window.size() - colon - 1 ||
            options.trace_insn_end <= options.trace_insn_start) {
          throw std::invalid_argument("bad window");
        }
      } catch (const std::exception&) {
        std::cerr << "gleanmer-vp run: --trace-insn-window " << trace_window
                  << ": expected START:END cycles with START < END\n";
        return kExitBadInput;
      }
    }
    // --no-frame-cache also covers the scenario the run report opens again.
    if (!source.frame_cache) gleanmer::scenarios::setFrameCacheEnabled(false);
    if (!source.scenario.empty() || !source.tum_dir.empty() || !source.tartanair_dir.empty()) {
      options.source = source;
    } else if (options.elf.empty()) {
      std::cerr << "gleanmer-vp run: give --elf FILE or a frame source (--scenario, --tum, "
                   "--tartanair)\n";
      return kExitBadInput;
    }
    // Output paths are checked before the run (platform::run); an empty one here would read as
    // "not asked for".
    for (const CLI::Option* o :
         {out_opt, save_map_opt, vcd_opt, trace_bus_opt, trace_insn_opt, profile_opt}) {
      if (o->count() > 0 && o->as<std::string>().empty()) {
        std::cerr << "gleanmer-vp run: " << o->get_name() << ": the path is empty\n";
        return kExitBadInput;
      }
    }
    if (!options.fault.empty() && !options.source) {
      std::cerr << "gleanmer-vp run: --fault needs a frame source\n";
      return kExitBadInput;
    }
    const int code = gleanmer::platform::run(config, options);
    // How the frames were obtained (a sweep point's log shows whether it rendered them); the
    // frame source logs the same line itself at --log-level info.
    const gleanmer::scenarios::FrameCacheTally t = gleanmer::scenarios::frameCacheTally();
    if (t.rendered + t.from_cache > 0 && !spdlog::should_log(spdlog::level::info)) {
      std::cerr << "  frames: " << t.rendered << " rendered, " << t.from_cache
                << " from the cache (" << t.dir << ")\n";
    }
    return code;
  } catch (const gleanmer::output_file::OutputFileError& e) {
    // An output that could not be written during or after the run (disk full, I/O error).
    std::cerr << "gleanmer-vp: " << e.what() << '\n';
    return kExitFatal;
  } catch (const std::exception& e) {
    std::cerr << "gleanmer-vp: " << e.what() << '\n';
    return kExitBadInput;
  }
}

// Our own main: silence the SystemC banner (it would mix with --print-config output), then let
// SystemC elaborate and call sc_main.
int main(int argc, char* argv[]) {
  setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", /*overwrite=*/0);
  return sc_core::sc_elab_and_sim(argc, argv);
}
