#pragma once
// The differential run: images of random programs (random_program.h) on the Hart and on QEMU
// (model_runs.h), their dumped lines compared word by word; for the first mismatches, the program
// is re-run alone with per-instruction traces on both models and the first instruction after
// which their registers differ is reported.

#include <cstdint>
#include <ostream>
#include <string>

#include "model_runs.h"

namespace gleanmer::cpu::differential {

struct DiffOptions {
  std::uint64_t seed = 1;
  std::uint64_t first = 0;        // first program index
  std::uint64_t count = 500;      // programs
  std::uint64_t per_image = 250;  // programs per QEMU start
  std::string qemu = "qemu-system-riscv32";
  std::string workdir;  // ELF files and traces
  InjectedFault fault = InjectedFault::kNone;
  unsigned traces = 3;    // mismatching programs re-run with traces
  unsigned reports = 20;  // mismatching programs reported
};

struct DiffResult {
  std::uint64_t programs = 0;  // compared
  std::uint64_t mismatches = 0;
  std::uint64_t images = 0;
  std::string error;  // a model failed to run an image
};

DiffResult runDifferential(const DiffOptions& options, std::ostream& report);

}  // namespace gleanmer::cpu::differential
