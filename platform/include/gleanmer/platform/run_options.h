#pragma once
// Options of `gleanmer-vp run` (platform/src/main.cpp parses them, run() executes them).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/platform/config.h"
#include "gleanmer/platform/run_summary.h"
#include "gleanmer/platform/soc.h"
#include "gleanmer/scenarios/source_options.h"

namespace gleanmer::platform {

struct RunOptions {
  std::string elf;                                 // --elf FILE (with a source: overrides the
                                                   // built-in frame-loop firmware)
  std::optional<scenarios::SourceOptions> source;  // --scenario / --tum / --tartanair [--frames]
  std::string fault;                               // --fault KIND[@FRAME] (host link faults)
  std::vector<ExtraMemory> memories;               // --memory BASE:SIZE
  std::optional<std::uint64_t> max_cycles;         // --max-cycles N (overrides sim.max_cycles)
  std::optional<double> max_seconds;               // --max-seconds S (overrides sim.max_seconds)
  std::optional<int> gdb_port;                     // --gdb PORT
  std::string trace_insn;                          // --trace-insn FILE ("" = none)
  std::uint64_t trace_insn_start = 0;              // --trace-insn-window START:END (cycles)
  std::uint64_t trace_insn_end = ~std::uint64_t{0};
  std::string profile;  // --profile FILE: per-function and per-stack CPU cycles ("" = none)
  std::string trace_bus;  // --trace-bus FILE
  std::string vcd;        // --vcd FILE
  std::string out_dir;    // --out DIR: summary.json, activity_construction/query.json
  std::string save_map;   // --save-map FILE: the accelerator's map (gmmap map file format)
  // --stats-every N: after every N completed frames, one line on stderr with the host time of
  // those frames and the process's resident memory (long runs: flat memory, steady speed).
  std::uint64_t stats_every = 0;
  // Instead of `source`: a frame source object the caller owns (benchmarks, tests).
  const scenarios::FrameSource* source_object = nullptr;
  // Test seams: called with the elaborated SoC before sc_start and after the run.
  std::function<void(Soc&)> before_start;
  std::function<void(Soc&)> after_end;
};

// The built-in frame-loop firmware: next to the executable (bin/frame_loop.elf or
// ../firmware/frame_loop.elf from bin/), else the build tree's path compiled in. Throws
// ConfigError naming the places it looked.
std::string builtinFirmware();

// Builds the SoC from `config`, loads the ELF (and, with a frame source, fills the firmware's
// config block and streams the frames), runs to the end, prints the summary to stderr and fills
// `summary` if given. Returns the process exit code (exit_codes.h). Throws ConfigError /
// std::exception for bad input, which main() reports as kExitBadInput; the output paths
// (out_dir, save_map, vcd, trace_bus) are checked first, before anything is built. Every file is
// written whole or not at all: a failed write throws output_file::OutputFileError (main():
// kExitFatal), and a failed VCD or bus-trace write stops the simulation first.
int run(const Config& config, const RunOptions& options, RunSummary* summary = nullptr);

// The cross-field checks run() makes on `config` before it builds anything (SoC, cache geometry,
// workload): the first problem's message, or "" when a run would get past them.
std::string configurationProblem(const Config& config);

}  // namespace gleanmer::platform
