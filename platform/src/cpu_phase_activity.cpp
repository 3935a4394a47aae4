#include "gleanmer/platform/cpu_phase_activity.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "gleanmer/power/vocabulary.h"

namespace gleanmer::platform {

namespace {

using Totals = CpuPhaseActivity::Totals;

// a += b - base, element by element (paths grow to the longest).
void addDelta(Totals& a, const Totals& b, const Totals& base) {
  for (std::size_t c = 0; c < a.per_class.size(); ++c) a.per_class[c] += b.per_class[c] - base.per_class[c];
  a.cycles += b.cycles - base.cycles;
  a.sleep_cycles += b.sleep_cycles - base.sleep_cycles;
  if (a.paths.size() < b.paths.size()) a.paths.resize(b.paths.size());
  for (std::size_t t = 0; t < b.paths.size(); ++t) {
    const bus::PathStats z{};
    const bus::PathStats& o = t < base.paths.size() ? base.paths[t] : z;
    a.paths[t].reads += b.paths[t].reads - o.reads;
    a.paths[t].writes += b.paths[t].writes - o.writes;
    a.paths[t].read_beats += b.paths[t].read_beats - o.read_beats;
    a.paths[t].write_beats += b.paths[t].write_beats - o.write_beats;
  }
}

std::uint64_t inDomain(std::uint64_t cpu_cycles, double cpu_hz, double phase_hz) {
  return static_cast<std::uint64_t>(
      std::llround(static_cast<double>(cpu_cycles) * phase_hz / cpu_hz));
}

}  // namespace

CpuPhaseActivity::CpuPhaseActivity(const cpu::CpuCore& cpu, const bus::AxiRouter& router,
                                   std::uint32_t cpu_master, const accel::Accelerator& accel)
    : cpu_(cpu), router_(router), cpu_master_(cpu_master), accel_(accel) {}

Totals CpuPhaseActivity::snapshot() const {
  const cpu::CpuStats& s = cpu_.stats();
  Totals t;
  t.per_class = s.per_class;
  t.cycles = s.cycles;
  t.sleep_cycles = s.sleep_cycles;
  t.paths.resize(router_.numTargets());
  for (std::size_t k = 0; k < t.paths.size(); ++k) t.paths[k] = router_.pathStats(cpu_master_, k);
  return t;
}

void CpuPhaseActivity::close(accel::AccelPhase ending) {
  const Totals now = snapshot();
  addDelta(phases_[static_cast<std::size_t>(ending)], now, last_);
  last_ = now;
}

Totals CpuPhaseActivity::totals(accel::AccelPhase phase) const {
  Totals t = phases_[static_cast<std::size_t>(phase)];
  if (phase == accel_.phase()) addDelta(t, snapshot(), last_);
  return t;
}

void CpuPhaseActivity::addTo(power::Activity& a, accel::AccelPhase phase, double cpu_hz,
                             double phase_hz) const {
  namespace v = power::vocab;
  const Totals t = totals(phase);
  for (std::size_t c = 0; c < cpu::kInstrClassCount; ++c) {
    if (t.per_class[c] == 0) continue;
    a.add(v::kCpu, std::string("instr_") + cpu::instrClassName(static_cast<cpu::InstrClass>(c)),
          t.per_class[c]);
  }
  // Every data access crosses the interconnect (one address phase each: the CPU issues single
  // transfers) and lands in its target: SRAM words, global-buffer beats; the devices' registers
  // are flops, their access energy is the interconnect's.
  for (std::size_t k = 0; k < t.paths.size(); ++k) {
    const bus::PathStats& p = t.paths[k];
    if (p.reads + p.writes == 0) continue;
    a.add(v::kInterconnectBurst, p.reads + p.writes);
    a.add(v::kInterconnectReadBeat, p.read_beats);
    a.add(v::kInterconnectWriteBeat, p.write_beats);
    const std::string& target = router_.targetName(k);
    if (target == v::kSram) {
      a.add(v::kSramReadWord, p.reads);
      a.add(v::kSramWriteWord, p.writes);
    } else if (target == v::kGlb) {
      a.add(v::kGlbReadBeat, p.read_beats);
      a.add(v::kGlbWriteBeat, p.write_beats);
    }
  }
  // Residency: never longer than the phase (the two clocks' cycle counts round differently).
  const std::uint64_t elapsed = a.elapsedCycles();
  const std::uint64_t awake = std::min(inDomain(t.cycles - t.sleep_cycles, cpu_hz, phase_hz), elapsed);
  const std::uint64_t asleep = std::min(inDomain(t.sleep_cycles, cpu_hz, phase_hz), elapsed - awake);
  if (awake > 0) a.addResidency(v::kCpu, power::PowerState::kActive, awake);
  if (asleep > 0) a.addResidency(v::kCpu, power::PowerState::kIdle, asleep);
}

}  // namespace gleanmer::platform
