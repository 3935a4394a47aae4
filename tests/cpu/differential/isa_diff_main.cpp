// gleanmer-isa-diff: the Hart against QEMU on random sandboxed RV32IMC + Zicsr programs.
//
// Generates --programs programs from --seed (--per-image per QEMU start), runs each image on
// the project's Hart and on qemu-system-riscv32 (-machine virt) and compares the registers,
// CSRs, trap record and scratch memory each program dumps. For the first mismatches it re-runs
// the program alone with per-instruction traces and prints the first diverging instruction.
// Prints one summary line "isa-diff: ... N programs, M mismatches ...". Exit code: 0 no
// mismatch, 1 mismatches, 2 a model could not run (QEMU missing, bad image).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "differential.h"

int main(int argc, char* argv[]) {
  using namespace gleanmer::cpu::differential;
  CLI::App app{"Compare the Hart with QEMU on random RV32IMC + Zicsr programs"};
  DiffOptions o;
  std::string fault = "none";
  std::string workdir;
  app.add_option("--seed", o.seed, "random seed (the programs are a function of seed and index)");
  app.add_option("--first", o.first, "index of the first program");
  app.add_option("--programs", o.count, "number of programs");
  app.add_option("--per-image", o.per_image, "programs per image (one QEMU start each)")
      ->check(CLI::Range(1, 500));  // 500 programs stay within jal range of the dump
  app.add_option("--qemu", o.qemu, "qemu-system-riscv32 executable");
  app.add_option("--workdir", workdir,
                 "folder for the images and traces (default: a temporary one)");
  app.add_option("--traces", o.traces, "mismatching programs to re-run with instruction traces");
  app.add_option("--inject-fault", fault,
                 "test only: break the Hart on purpose (mulh-sign: mulh computes mulhsu)")
      ->check(CLI::IsMember({"none", "mulh-sign"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  o.fault = fault == "mulh-sign" ? InjectedFault::kMulhSign : InjectedFault::kNone;
  bool temporary = false;
  if (workdir.empty()) {
    char tmpl[] = "/tmp/gleanmer-isa-diff-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) {
      std::perror("gleanmer-isa-diff: mkdtemp");
      return 2;
    }
    workdir = tmpl;
    temporary = true;
  }
  o.workdir = workdir;
  const auto start = std::chrono::steady_clock::now();
  DiffResult r;
  try {
    r = runDifferential(o, std::cout);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (temporary) std::filesystem::remove_all(workdir);
  std::printf(
      "isa-diff: seed %llu programs %llu..%llu: %llu programs, %llu mismatches, %llu images, "
      "%.1f s%s\n",
      static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.first),
      static_cast<unsigned long long>(o.first + o.count - 1),
      static_cast<unsigned long long>(r.programs), static_cast<unsigned long long>(r.mismatches),
      static_cast<unsigned long long>(r.images), wall,
      o.fault == InjectedFault::kNone ? "" : " (fault injected: mulh-sign)");
  if (!r.error.empty()) {
    std::cerr << "gleanmer-isa-diff: " << r.error << std::endl;
    return 2;
  }
  return r.mismatches == 0 ? 0 : 1;
}
