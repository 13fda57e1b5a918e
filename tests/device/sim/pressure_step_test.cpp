// Issue 3, validation 3: pressure steps of the bundles. The joint is clamped at 235 deg (the bench
// fixture), so each bundle's volume is fixed at V(r 55 deg):
//   inner muscle volume pi/4 (0.016 - 2 * 0.0015)^2 * 0.390 = 5.17656e-5 m^3, tube pi/4 0.004^2 * 1
//   m = 1.25664e-5 m^3; x = 0.0315 * 55 deg = 0.0302378 m, Phi(x) = 1.59927e-3 m^3/m^2 ... Va = 2
//   * 5.17656e-5 + 1.25664e-5 + 8.61e-3 * 1.59927e-3 = 1.298673e-4 m^3 Vb = 4 * 5.17656e-5
//   + 1.25664e-5 + 17.43e-3 * 1.59927e-3 = 2.475041e-4 m^3
// Rise times are 10 % -> 90 % of the step, interpolated between the 1 ms samples. The documented
// values (docs/simulation.md) are checked to +-5 %, and all must lie in the band the paper's "slow
// pneumatic response" implies: 20 ms .. 1 s.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

enum class Bundle { kA, kB };

/// The plant with its joint clamped at 235 deg.
struct LockedPlant {
  explicit LockedPlant(SimConfig config = {}) : plant(test::paperProfile(), std::move(config)) {
    plant.setJointLocked(0, true);
  }
  SimulatedPlant plant;
};

double pressureOf(const core::SensorFrame& f, Bundle b) {
  return b == Bundle::kA ? f.truth[0].pa_kpa : f.truth[0].pb_kpa;
}

core::BundleCommand& bundleCommand(core::CommandFrame& cmd, Bundle b) {
  return b == Bundle::kA ? cmd.joints[0].bundle_a : cmd.joints[0].bundle_b;
}

/// 10-90 % time of a step from `from` to `to` [s] under `cmd`, run for up to 3 s.
double riseTime(SimulatedPlant& plant, const core::CommandFrame& cmd, Bundle b, double from,
                double to) {
  core::SensorFrame f;
  double t10 = -1.0;
  double t90 = -1.0;
  double prev_frac = 0.0;
  for (int k = 1; k <= 3000 && t90 < 0.0; ++k) {
    plant.write(cmd);
    plant.read(f);
    const double frac = (pressureOf(f, b) - from) / (to - from);
    const double t = 1e-3 * k;
    if (t10 < 0.0 && frac >= 0.1) t10 = t - 1e-3 * (frac - 0.1) / (frac - prev_frac);
    if (t90 < 0.0 && frac >= 0.9) t90 = t - 1e-3 * (frac - 0.9) / (frac - prev_frac);
    prev_frac = frac;
  }
  return t90 - t10;
}

struct StepCase {
  const char* name;
  Bundle bundle;
  int kind;  // 0 fill (inlet fully open), 1 vent (exhaust fully open), 2 regulator 0 -> 300 kPa
  double documented_s;
};

class PressureStep : public ::testing::TestWithParam<StepCase> {};

TEST_P(PressureStep, RiseTimeLiesInTheDocumentedBand) {
  const StepCase c = GetParam();
  LockedPlant locked;
  SimulatedPlant& plant = locked.plant;
  const double from = c.kind == 1 ? 600.0 : 0.0;
  const double to = c.kind == 0 ? 600.0 : (c.kind == 1 ? 0.0 : 300.0);
  plant.setJointState(0, {core::degToRad(235.0), 0.0, c.bundle == Bundle::kA ? from : 0.0,
                          c.bundle == Bundle::kB ? from : 0.0});
  core::CommandFrame cmd = test::closedCommand();
  core::BundleCommand& bc = bundleCommand(cmd, c.bundle);
  if (c.kind == 0) bc.inlet_opening = 1.0;
  if (c.kind == 1) bc.exhaust_opening = 1.0;
  if (c.kind == 2) {
    bc.mode = core::BundleCommandMode::kPressureSetpoint;
    bc.pressure_setpoint_kpa = 300.0;
  }
  const double rise = riseTime(plant, cmd, c.bundle, from, to);
  std::cout << c.name << ": 10-90 % in " << 1e3 * rise << " ms\n";
  RecordProperty("rise_time_ms", std::to_string(1e3 * rise));
  EXPECT_GT(rise, 0.020);
  EXPECT_LT(rise, 1.0);
  EXPECT_NEAR(rise, c.documented_s, 0.05 * c.documented_s);
}

INSTANTIATE_TEST_SUITE_P(Bundles, PressureStep,
                         ::testing::Values(StepCase{"fill_a", Bundle::kA, 0, 0.228},
                                           StepCase{"fill_b", Bundle::kB, 0, 0.435},
                                           StepCase{"vent_a", Bundle::kA, 1, 0.391},
                                           StepCase{"vent_b", Bundle::kB, 1, 0.745},
                                           StepCase{"regulator_a", Bundle::kA, 2, 0.107},
                                           StepCase{"regulator_b", Bundle::kB, 2, 0.205}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(PressureDynamics, ChokedFillRateIsTheHandComputedOne) {
  // While p / p_supply < b = 0.3 the inlet is choked: m' = C rho0 p_s = 0.39e-8 * 1.185 * 701325
  // = 3.241173e-3 kg/s, independent of the bundle pressure, and with V fixed p' = n R T m' / V is
  // constant: 1.2 * 287.05 * 293.15 * 3.241173e-3 / Va = 2.520178e6 Pa/s -> 2.520178 kPa in the
  // first 1 ms; Vb: 1.322357 kPa.
  for (const Bundle b : {Bundle::kA, Bundle::kB}) {
    LockedPlant locked;
    SimulatedPlant& plant = locked.plant;
    core::CommandFrame cmd = test::closedCommand();
    bundleCommand(cmd, b).inlet_opening = 1.0;
    plant.write(cmd);
    core::SensorFrame f;
    plant.read(f);
    EXPECT_NEAR(pressureOf(f, b), b == Bundle::kA ? 2.520178 : 1.322357, 1e-6);
  }
}

TEST(PressureDynamics, RegulatorSettlesOnItsSetpoint) {
  LockedPlant locked;
  SimulatedPlant& plant = locked.plant;
  const core::CommandFrame cmd = test::setpointCommand(300.0, 150.0);
  core::SensorFrame f;
  for (int k = 0; k < 2000; ++k) plant.write(cmd);
  plant.read(f);
  // No leak: the node's valves close as the error vanishes, so the pressure converges on the
  // set-point itself, not on an offset.
  EXPECT_NEAR(f.truth[0].pa_kpa, 300.0, 0.01);
  EXPECT_NEAR(f.truth[0].pb_kpa, 150.0, 0.01);
}

TEST(PressureDynamics, ClosedValvesHoldPressureExactly) {
  LockedPlant locked;
  SimulatedPlant& plant = locked.plant;
  plant.setJointState(0, {core::degToRad(235.0), 0.0, 300.0, 200.0});
  const core::CommandFrame cmd = test::closedCommand();
  core::SensorFrame f;
  for (int k = 0; k < 10000; ++k) plant.write(cmd);
  plant.read(f);
  // Nothing flows and the volume does not change: p' is exactly 0, not merely small.
  EXPECT_EQ(f.truth[0].pa_kpa, 300.0);
  EXPECT_EQ(f.truth[0].pb_kpa, 200.0);
}

TEST(PressureDynamics, ClosedBundleFollowsThePolytropicLawWhileTheJointMoves) {
  // Valves closed, the arm swinging freely: p V^n stays what it was, to the integrator's accuracy.
  SimulatedPlant plant(test::paperProfile());
  plant.setLoad(0, LoadChoice::kExoskeletonWithArm);
  plant.setJointState(0, {core::degToRad(235.0), 2.0, 100.0, 400.0});
  const auto& dyn = plant.dynamics(0);
  const double n = plant.config().pneumatics.gas.polytropic_index;
  const double p_atm = plant.config().pneumatics.gas.atmospheric_pressure_kpa;
  auto invariant = [&](const core::JointTruth& t, Bundle b) {
    const double x = b == Bundle::kA ? dyn.contractionA(t.q_rad) : dyn.contractionB(t.q_rad);
    const double v = b == Bundle::kA ? dyn.bundleA().volumeM3(x) : dyn.bundleB().volumeM3(x);
    return ((b == Bundle::kA ? t.pa_kpa : t.pb_kpa) + p_atm) * std::pow(v, n);
  };
  core::SensorFrame f;
  plant.read(f);
  const double ia = invariant(f.truth[0], Bundle::kA);
  const double ib = invariant(f.truth[0], Bundle::kB);
  double pa_min = 1e9;
  double pa_max = 0.0;
  const core::CommandFrame cmd = test::closedCommand();
  for (int k = 0; k < 3000; ++k) {
    plant.write(cmd);
    plant.read(f);
    ASSERT_NEAR(invariant(f.truth[0], Bundle::kA) / ia, 1.0, 1e-9);
    ASSERT_NEAR(invariant(f.truth[0], Bundle::kB) / ib, 1.0, 1e-9);
    pa_min = std::min(pa_min, f.truth[0].pa_kpa);
    pa_max = std::max(pa_max, f.truth[0].pa_kpa);
  }
  EXPECT_GT(pa_max - pa_min, 5.0);  // the volume did change
}

TEST(PressureDynamics, ConfiguredLeakDecaysAsHandComputed) {
  // Leak C = 0.001 dm^3/(s bar) to atmosphere at 300 kPa: p_atm / p = 0.2525 < b, choked, so
  // m' = C rho0 p and p' = -(n R T C rho0 / V) p: exponential with tau = V / (n R T C rho0)
  // = 1.298673e-4 / (100978.4 * 1.185e-11) = 108.5307 s. After 10 s: 401.325 exp(-10 / 108.5307)
  // - 101.325 = 264.6744 kPa (still choked: 101.325 / 366.0 = 0.277 < 0.3).
  SimConfig config;
  config.pneumatics.leak.sonic_conductance_dm3_per_s_bar = 0.001;
  LockedPlant locked(config);
  SimulatedPlant& plant = locked.plant;
  plant.setJointState(0, {core::degToRad(235.0), 0.0, 300.0, 0.0});
  const core::CommandFrame cmd = test::closedCommand();
  for (int k = 0; k < 10000; ++k) plant.write(cmd);
  core::SensorFrame f;
  plant.read(f);
  EXPECT_NEAR(f.truth[0].pa_kpa, 264.6744, 1e-3);
}

}  // namespace
}  // namespace hybridarm::device
