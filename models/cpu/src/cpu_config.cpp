#include "gleanmer/cpu/cpu_config.h"

#include <cmath>
#include <stdexcept>

namespace gleanmer::cpu {

namespace {

void checkCost(const char* field, std::uint32_t value) {
  if (value < 1 || value > 1000) {
    throw std::invalid_argument(std::string("cpu.timing.") + field + " = " + std::to_string(value) +
                                ": must be 1..1000 cycles");
  }
}

}  // namespace

void CpuTiming::validate() const {
  checkCost("alu", alu);
  checkCost("branch_taken", branch_taken);
  checkCost("branch_not_taken", branch_not_taken);
  checkCost("jump", jump);
  checkCost("load", load);
  checkCost("store", store);
  checkCost("mul", mul);
  checkCost("div", div);
  checkCost("csr", csr);
  checkCost("system", system);
  if (trap_entry > 1000) {
    throw std::invalid_argument("cpu.timing.trap_entry = " + std::to_string(trap_entry) +
                                ": must be 0..1000 cycles");
  }
  if (fetch_hidden_cycles > 1000) {
    throw std::invalid_argument("cpu.timing.fetch_hidden_cycles = " +
                                std::to_string(fetch_hidden_cycles) + ": must be 0..1000 cycles");
  }
}

void CpuConfig::validate() const {
  timing.validate();
  if (quantum_cycles < 1) {
    throw std::invalid_argument("cpu.quantum_cycles = 0: the quantum must be at least 1 cycle");
  }
  if (!(max_seconds >= 0.0) || !std::isfinite(max_seconds)) {
    throw std::invalid_argument("cpu.max_seconds must be a finite number >= 0 (0 = unlimited)");
  }
  if (pmp.entries > 16) {
    throw std::invalid_argument("cpu.pmp.entries = " + std::to_string(pmp.entries) +
                                ": must be 0..16");
  }
  if (pmp.granularity > 29) {
    throw std::invalid_argument("cpu.pmp.granularity = " + std::to_string(pmp.granularity) +
                                ": must be 0..29 (regions of 2^(G+2) bytes)");
  }
  if (misaligned != MisalignedMode::kTrap && misaligned != MisalignedMode::kSplit) {
    throw std::invalid_argument("cpu.misaligned: unknown mode");
  }
  if (reset_pc & 1u) {
    throw std::invalid_argument("cpu.reset_pc must be 2-byte aligned");
  }
}

MisalignedMode parseMisalignedMode(const std::string& text, const std::string& key) {
  if (text == "trap") return MisalignedMode::kTrap;
  if (text == "split") return MisalignedMode::kSplit;
  throw std::invalid_argument(key + " = '" + text + "': must be trap or split");
}

const char* stopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kExitRegister:
      return "exit-register";
    case StopReason::kTohost:
      return "tohost";
    case StopReason::kMaxCycles:
      return "max-cycles";
    case StopReason::kMaxSeconds:
      return "max-seconds";
    case StopReason::kGdbDetach:
      return "gdb-detach";
    case StopReason::kFatal:
      return "fatal";
    case StopReason::kRunaway:
      return "runaway";
  }
  return "?";
}

const char* instrClassName(InstrClass c) {
  switch (c) {
    case InstrClass::kAlu:
      return "alu";
    case InstrClass::kBranchTaken:
      return "branch_taken";
    case InstrClass::kBranchNotTaken:
      return "branch_not_taken";
    case InstrClass::kJump:
      return "jump";
    case InstrClass::kLoad:
      return "load";
    case InstrClass::kStore:
      return "store";
    case InstrClass::kMul:
      return "mul";
    case InstrClass::kDiv:
      return "div";
    case InstrClass::kCsr:
      return "csr";
    case InstrClass::kSystem:
      return "system";
    case InstrClass::kCount:
      break;
  }
  return "?";
}

const config::Fields<CpuTiming>& CpuTiming::fields() {
  using T = CpuTiming;
  auto cycles = [](const char* key, std::uint32_t T::*m, double min, const char* doc) {
    return config::number<T>(key, m, "cycles", min, 1000, doc);
  };
  static const config::Fields<T> f = {
      cycles("alu", &T::alu, 1, "integer ALU ops, lui, auipc"),
      cycles("branch_taken", &T::branch_taken, 1, "taken conditional branch"),
      cycles("branch_not_taken", &T::branch_not_taken, 1, "not-taken branch"),
      cycles("jump", &T::jump, 1, "jal, jalr"),
      cycles("load", &T::load, 1, "load issue (+ bus latency)"),
      cycles("store", &T::store, 1, "store issue (+ bus latency)"),
      cycles("mul", &T::mul, 1, "mul, mulh*"),
      cycles("div", &T::div, 1, "div, divu, rem, remu"),
      cycles("csr", &T::csr, 1, "csr instructions"),
      cycles("system", &T::system, 1, "ecall, ebreak, mret, wfi, fence"),
      cycles("trap_entry", &T::trap_entry, 0, "extra cycles on trap entry"),
      cycles("fetch_hidden_cycles", &T::fetch_hidden_cycles, 0,
             "fetch latency hidden by the prefetch buffer"),
  };
  return f;
}

const config::Fields<PmpConfig>& PmpConfig::fields() {
  using P = PmpConfig;
  static const config::Fields<P> f = {
      config::number<P>("entries", &P::entries, "", 0, 16,
                        "implemented PMP entries (decision 0032)"),
      config::number<P>("granularity", &P::granularity, "", 0, 29,
                        "PMP granularity G: 2^(G+2)-byte regions"),
  };
  return f;
}

const config::Fields<CpuConfig>& CpuConfig::fields() {
  using C = CpuConfig;
  static const config::Fields<C> f = config::join<C>({
      {
          config::number<C>("quantum_cycles", &C::quantum_cycles, "cycles", 1, 1e9,
                            "temporal decoupling quantum"),
          config::flag<C>("dmi", &C::dmi, "use DMI where memories grant it"),
          config::number<C>("reset_pc", &C::reset_pc, "address", 0, 4294967295.0,
                            "reset PC when no ELF entry is used"),
          config::number<C>("hart_id", &C::hart_id, "", 0, 1023, "mhartid"),
          config::choice<C>(
              "misaligned", &C::misaligned,
              {{"trap", MisalignedMode::kTrap}, {"split", MisalignedMode::kSplit}},
              "misaligned loads/stores: precise trap, or aligned pieces (decision 0031)"),
      },
      config::nest<C>("pmp.", &C::pmp, PmpConfig::fields()),
      config::nest<C>("timing.", &C::timing, CpuTiming::fields()),
  });
  return f;
}

}  // namespace gleanmer::cpu
