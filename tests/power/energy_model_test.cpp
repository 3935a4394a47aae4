// Energy conservation and the checks of the energy model (docs/power.md "Energy model").
#include "gleanmer/power/energy_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "chip_architecture.h"
#include "gleanmer/power/calibration.h"
#include "gleanmer/power/table_error.h"
#include "gleanmer/power/vocabulary.h"

namespace gleanmer::power {
namespace {

const EnergyTable& constructionTable() {
  static const EnergyTable t =
      loadEnergyTable(defaultCornerFile("construction"), chipArchitecture());
  return t;
}

const EnergyTable& engineGatedTable() {
  static const EnergyTable t = [] {
    Architecture a = chipArchitecture();
    a.clock_gating = ClockGating::kEngine;
    return loadEnergyTable(defaultCornerFile("construction"), a);
  }();
  return t;
}

// A construction phase touching several components, with residency.
Activity sampleActivity() {
  Activity a("construction", 400000);
  a.add(vocab::kDepthDecoderPixelDecoded, 307200);
  a.add(vocab::kDepthDecoderPointBackprojected, 250000);
  a.add(vocab::kSsPointProcessed, 250000);
  a.add(vocab::kSsAccept, 240000);
  a.add(vocab::kSsStage2Test, 200000);
  a.add(vocab::kSfMerge, 3000);
  a.add(vocab::kFusionPointEvaluation, 54 * 200);
  a.add(vocab::kCacheReadHit, 5000);
  a.add(vocab::kCacheReadWord, 20000);
  a.add(vocab::kGlbReadBeat, 4000);
  a.add(vocab::kInterconnectReadBeat, 4000);
  a.add(vocab::kCpuInstrAlu, 2000);
  a.addResidency("ss", PowerState::kActive, 300000);
  a.addResidency("fusion", PowerState::kActive, 50000);
  a.addResidency("cpu", PowerState::kActive, 3000);
  return a;
}

double sumComponents(const EnergyBreakdown& b) {
  double s = 0;
  for (const auto& [name, c] : b.components)
    s += c.totalPj();
  return s;
}

TEST(EnergyModel, ComponentEnergiesSumToTheTotal) {
  const EnergyBreakdown b = evaluateEnergy(sampleActivity(), constructionTable());
  EXPECT_GT(b.dynamic_pj, 0);
  EXPECT_GT(b.clock_pj, 0);
  EXPECT_GT(b.leakage_pj, 0);
  EXPECT_NEAR(sumComponents(b), b.totalPj(), 1e-9 * b.totalPj());
  double lines = 0;
  for (const ActionEnergyLine& l : b.actions) {
    EXPECT_DOUBLE_EQ(l.energy_pj, l.pj_each * static_cast<double>(l.count));
    lines += l.energy_pj;
  }
  EXPECT_NEAR(lines, b.dynamic_pj, 1e-9 * b.dynamic_pj);
  // Every component of the table is in the breakdown (leakage), also untouched ones.
  EXPECT_EQ(b.components.size(), constructionTable().components().size());
  EXPECT_GT(b.components.at("regression").leakage_pj, 0);
  EXPECT_EQ(b.components.at("regression").dynamic_pj, 0);
}

TEST(EnergyModel, AveragePowerIsEnergyOverSimulatedTime) {
  const EnergyBreakdown b = evaluateEnergy(sampleActivity(), constructionTable());
  EXPECT_DOUBLE_EQ(b.seconds, 400000 / 125e6);
  EXPECT_NEAR(b.averageMw(), b.totalPj() * 1e-12 / b.seconds * 1e3, 1e-12);
  double mw = 0;
  for (const auto& [name, c] : b.components)
    mw += b.componentMw(name);
  EXPECT_NEAR(mw, b.averageMw(), 1e-9);
  // The peripheral idle power is reported, not added.
  EXPECT_EQ(b.peripheral_idle_mw, 38);
}

TEST(EnergyModel, DoublingOneEntryChangesExactlyThatComponent) {
  const EnergyTable& base = constructionTable();
  EnergyTable doubled = base;
  ActionEnergy e = *base.findAction("ss", "accept");
  e.pj *= 2;
  doubled.setAction(e);
  const Activity a = sampleActivity();
  const EnergyBreakdown b0 = evaluateEnergy(a, base);
  const EnergyBreakdown b1 = evaluateEnergy(a, doubled);
  for (const auto& [name, c0] : b0.components) {
    const ComponentEnergy& c1 = b1.components.at(name);
    if (name == "ss") {
      const double accept = 240000 * base.findAction("ss", "accept")->pj;
      EXPECT_NEAR(c1.dynamic_pj - c0.dynamic_pj, accept, 1e-6 * accept);
    } else {
      EXPECT_EQ(c1.dynamic_pj, c0.dynamic_pj) << name;
    }
    EXPECT_EQ(c1.leakage_pj, c0.leakage_pj) << name;
    EXPECT_EQ(c1.clock_pj, c0.clock_pj) << name;
  }
}

TEST(EnergyModel, DoublingALeakageEntryChangesOnlyThatComponentsLeakage) {
  EnergyTable t = constructionTable();
  StateEnergy s = *t.findState("glb", PowerState::kIdle);
  s.leak_mw *= 2;
  t.setState(s);
  const EnergyBreakdown b0 = evaluateEnergy(sampleActivity(), constructionTable());
  const EnergyBreakdown b1 = evaluateEnergy(sampleActivity(), t);
  for (const auto& [name, c0] : b0.components) {
    const ComponentEnergy& c1 = b1.components.at(name);
    if (name == "glb") {
      EXPECT_NEAR(c1.leakage_pj, 2 * c0.leakage_pj, 1e-9 * c0.leakage_pj);  // glb is idle all phase
    } else {
      EXPECT_EQ(c1.leakage_pj, c0.leakage_pj) << name;
    }
    EXPECT_EQ(c1.dynamic_pj, c0.dynamic_pj);
  }
}

TEST(EnergyModel, LeakageScalesWithSimulatedTime) {
  Activity a1 = sampleActivity();
  Activity a2 = sampleActivity();
  a2.setElapsedCycles(2 * a1.elapsedCycles());
  const EnergyBreakdown b1 = evaluateEnergy(a1, constructionTable());
  const EnergyBreakdown b2 = evaluateEnergy(a2, constructionTable());
  EXPECT_NEAR(b2.leakage_pj, 2 * b1.leakage_pj, 1e-9 * b1.leakage_pj);
  EXPECT_EQ(b2.dynamic_pj, b1.dynamic_pj);
  // With engines gated, the active cycles did not change, so neither did the clock; with the
  // accelerator's clock running through the phase, twice the phase is twice its engines' clock.
  EXPECT_EQ(evaluateEnergy(a2, engineGatedTable()).clock_pj,
            evaluateEnergy(a1, engineGatedTable()).clock_pj);
  EXPECT_NEAR(b2.components.at("regression").clock_pj, 2 * b1.components.at("regression").clock_pj,
              1e-9 * b1.components.at("regression").clock_pj);
  // Leakage power is constant: total leakage mW of the table over either phase.
  double table_leak_mw = 0;
  for (const std::string& c : constructionTable().components())
    table_leak_mw += constructionTable().findState(c, PowerState::kIdle)->leak_mw;
  EXPECT_NEAR(b2.leakage_pj * 1e-12 / b2.seconds * 1e3, table_leak_mw, 1e-9);
}

TEST(EnergyModel, ClockEnergyFollowsActiveResidencyWhenEnginesAreGated) {
  Activity a = sampleActivity();
  const EnergyBreakdown b0 = evaluateEnergy(a, engineGatedTable());
  a.addResidency("ss", PowerState::kActive, 1000);
  const EnergyBreakdown b1 = evaluateEnergy(a, engineGatedTable());
  const double per_cycle =
      engineGatedTable().findState("ss", PowerState::kActive)->clock_pj_per_cycle;
  EXPECT_GT(per_cycle, 0);
  EXPECT_NEAR(b1.components.at("ss").clock_pj - b0.components.at("ss").clock_pj, 1000 * per_cycle,
              1e-9 * per_cycle * 1000);
}

// With the accelerator's clock gated only between phases (the chip's default), every engine is
// clocked for the whole phase: an engine that never works (the regression unit in construction)
// costs its clock all the same, and more busy cycles of an engine change no clock energy.
TEST(EnergyModel, AcceleratorClockRunsThroughThePhase) {
  Activity a = sampleActivity();
  const EnergyBreakdown b0 = evaluateEnergy(a, constructionTable());
  const double phase = static_cast<double>(a.elapsedCycles());
  for (const char* comp : {"ss", "regression", "rtree"}) {
    const double per_cycle =
        constructionTable().findState(comp, PowerState::kActive)->clock_pj_per_cycle;
    EXPECT_GT(per_cycle, 0) << comp;
    EXPECT_NEAR(b0.components.at(comp).clock_pj, per_cycle * phase, 1e-9 * per_cycle * phase)
        << comp;
  }
  a.addResidency("ss", PowerState::kActive, 1000);
  const EnergyBreakdown b1 = evaluateEnergy(a, constructionTable());
  EXPECT_EQ(b1.components.at("ss").clock_pj, b0.components.at("ss").clock_pj);
  // The CPU is outside the accelerator: its clock follows its own residency either way.
  EXPECT_EQ(b0.components.at("cpu").clock_pj,
            evaluateEnergy(sampleActivity(), engineGatedTable()).components.at("cpu").clock_pj);
  EXPECT_GT(b0.clock_pj, evaluateEnergy(sampleActivity(), engineGatedTable()).clock_pj);
}

TEST(EnergyModel, UnknownComponentIsAnError) {
  Activity a("construction", 100);
  a.add("ssx", "accept", 1);
  try {
    evaluateEnergy(a, constructionTable());
    FAIL() << "expected UnknownNameError";
  } catch (const UnknownNameError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown component 'ssx'"), std::string::npos) << e.what();
  }
}

TEST(EnergyModel, UnknownActionIsAnError) {
  Activity a("construction", 100);
  a.add("ss", "acept", 0);  // even with a zero count
  EXPECT_THROW(evaluateEnergy(a, constructionTable()), UnknownNameError);
  Activity r("construction", 100);
  r.addResidency("nosuch", PowerState::kActive, 1);
  EXPECT_THROW(evaluateEnergy(r, constructionTable()), UnknownNameError);
}

TEST(EnergyModel, MalformedNamesAreRejectedWhenCounting) {
  Activity a("construction");
  EXPECT_THROW(a.add("SS", "accept"), ActivityError);
  EXPECT_THROW(a.add("ss", "accept now"), ActivityError);
  EXPECT_THROW(a.add("", "accept"), ActivityError);
}

TEST(EnergyModel, WrongDomainAndExcessResidencyAreErrors) {
  Activity q("query", 100);
  EXPECT_THROW(evaluateEnergy(q, constructionTable()), ActivityError);
  Activity a("construction", 100);
  a.addResidency("ss", PowerState::kActive, 80);
  a.addResidency("ss", PowerState::kIdle, 30);
  EXPECT_THROW(evaluateEnergy(a, constructionTable()), ActivityError);
}

TEST(EnergyModel, CalibrationFactorScalesDynamicEnergyOnly) {
  const EnergyBreakdown b1 = evaluateEnergy(sampleActivity(), constructionTable(), 1.0);
  const EnergyBreakdown b2 = evaluateEnergy(sampleActivity(), constructionTable(), 1.5);
  EXPECT_NEAR(b2.dynamic_pj, 1.5 * b1.dynamic_pj, 1e-9 * b1.dynamic_pj);
  EXPECT_NEAR(b2.clock_pj, 1.5 * b1.clock_pj, 1e-9 * b1.clock_pj);
  EXPECT_EQ(b2.leakage_pj, b1.leakage_pj);
}

TEST(Calibration, FitReachesTheTargetAndIsAppliedAsAPrediction) {
  const Activity room = sampleActivity();
  const CalibrationFit f = fitCalibration(room, constructionTable(), 3.7);
  EXPECT_GT(f.factor, 0);
  EXPECT_NEAR(evaluateEnergy(room, constructionTable(), f.factor).averageMw(), 3.7, 1e-9);
  EXPECT_NEAR(f.model_mw_before, evaluateEnergy(room, constructionTable()).averageMw(), 1e-12);

  Calibration cal;
  const CalibrationEntry e = calibrate(cal, room, constructionTable(), "room", 3.7, "paper Fig. 8");
  EXPECT_EQ(cal.factor("construction"), e.factor);
  EXPECT_EQ(calibrationStatus(cal.find("construction"), "room"), "calibrated");
  EXPECT_EQ(calibrationStatus(cal.find("construction"), "city"), "predicted");
  EXPECT_EQ(calibrationStatus(cal.find("query"), "room"), "uncalibrated");
  EXPECT_EQ(cal.factor("query"), 1.0);
}

TEST(Calibration, AFactorOutsideItsPlausibleRangeIsSaid) {
  const Activity room = sampleActivity();
  const double mw = evaluateEnergy(room, constructionTable()).averageMw();
  Calibration cal;
  const CalibrationEntry inside = calibrate(cal, room, constructionTable(), "room", mw, "x");
  EXPECT_EQ(inside.provenance.find("plausible"), std::string::npos) << inside.provenance;
  const CalibrationEntry high = calibrate(cal, room, constructionTable(), "room", 5 * mw, "x");
  EXPECT_GT(high.factor, kFactorPlausibleMax);
  EXPECT_NE(high.provenance.find("outside its plausible range 0.5-2: the tables miss energy"),
            std::string::npos)
      << high.provenance;
  const CalibrationEntry low = calibrate(cal, room, constructionTable(), "room", 0.3 * mw, "x");
  EXPECT_LT(low.factor, kFactorPlausibleMin);
  EXPECT_NE(low.provenance.find("count energy twice"), std::string::npos) << low.provenance;
}

TEST(Calibration, ImpossibleTargetsAreErrors) {
  Activity idle("construction", 1000000);  // leakage only, with the engines' clocks gated
  EXPECT_THROW(fitCalibration(idle, engineGatedTable(), 3.7), std::invalid_argument);
  EXPECT_THROW(fitCalibration(sampleActivity(), constructionTable(), 1e-9), std::invalid_argument);
  Activity no_time("construction", 0);
  no_time.add(vocab::kSsAccept, 1);
  EXPECT_THROW(fitCalibration(no_time, constructionTable(), 3.7), std::invalid_argument);
}

TEST(Calibration, ShippedFileLoadsAndRoundTrips) {
  const Calibration cal = Calibration::load(defaultCalibrationFile());
  ASSERT_TRUE(cal.find("construction"));
  ASSERT_TRUE(cal.find("query"));
  EXPECT_EQ(cal.find("construction")->target_mw, 3.7);
  EXPECT_EQ(cal.find("query")->target_mw, 5.7);
  Calibration fitted = cal;
  calibrate(fitted, sampleActivity(), constructionTable(), "room", 3.7, "paper Fig. 8");
  const auto path = std::filesystem::temp_directory_path() /
                    ("gleanmer_power_calibration_rt_" + std::to_string(::getpid()) + ".json");
  fitted.save(path);
  const Calibration back = Calibration::load(path);
  EXPECT_DOUBLE_EQ(back.factor("construction"), fitted.factor("construction"));
  EXPECT_EQ(back.find("construction")->fitted_on, "room");
  std::filesystem::remove(path);
}

TEST(Activity, JsonRoundTripAndAddition) {
  const Activity a = sampleActivity();
  const Activity b = activityFromJson(toJson(a));
  EXPECT_EQ(b.counts(), a.counts());
  EXPECT_EQ(b.residencies(), a.residencies());
  EXPECT_EQ(b.elapsedCycles(), a.elapsedCycles());
  Activity sum = a;
  sum += b;
  EXPECT_EQ(sum.count(vocab::kSsAccept), 2 * a.count(vocab::kSsAccept));
  EXPECT_EQ(sum.elapsedCycles(), 2 * a.elapsedCycles());
  EXPECT_THROW(sum += Activity("query"), ActivityError);
  EXPECT_THROW(
      activityFromJson(nlohmann::json::parse(R"({"domain":"x","counts":{"ss":{"a":-1}}})")),
      ActivityError);
}

}  // namespace
}  // namespace gleanmer::power
