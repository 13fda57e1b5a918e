// Issue 3, validation 2: the frictionless free swing conserves energy; with friction it only loses.
//
// "Total energy" is EnergyBreakdown::total(): kinetic (Jl + Jr n^2) q'^2 / 2, gravity potential
// M g (rho1 cos q + rho2 sin q), the muscles' passive elastic potential -k0 Phi(x) of (1)-(2), and
// the energy of the gas closed in each bundle, p V / (n - 1) + p_atm V, which along p V^n = const
// changes by -(p - p_atm) dV: exactly the work of the pressure term of (1)-(2), because the volume
// model makes dV/dx the k1 term's area. The muscles stay attached and pressurised; the valves are
// closed, the drive disabled, nobody in the exoskeleton, and the swing stays clear of the end
// stops, so nothing but the integrator can change the total.
// The drift is measured against the largest kinetic energy of the swing: the total also holds
// hundreds of joules of gas energy (its zero is arbitrary), against which 0.1 % would be no test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

struct SwingResult {
  double max_drift_j = 0.0;
  double max_kinetic_j = 0.0;
  double q_min_rad = 10.0;
  double q_max_rad = 0.0;
  double pa_min_kpa = 1e9;
  double pa_max_kpa = -1e9;
  bool touched_stop = false;
};

SwingResult swing(LoadChoice load, const JointInitialState& start, double seconds) {
  SimulatedPlant plant(test::paperProfile());
  plant.setFrictionless(true);
  plant.setLoad(0, load);
  plant.setJointState(0, start);
  const core::CommandFrame cmd = test::closedCommand();
  const double e0 = plant.energy(0).total();
  SwingResult r;
  core::SensorFrame f;
  const auto steps = static_cast<int>(std::llround(seconds / plant.periodSeconds()));
  for (int k = 0; k < steps; ++k) {
    plant.write(cmd);
    plant.read(f);
    const EnergyBreakdown e = plant.energy(0);
    r.max_drift_j = std::max(r.max_drift_j, std::abs(e.total() - e0));
    r.max_kinetic_j = std::max(r.max_kinetic_j, e.kinetic_j);
    r.q_min_rad = std::min(r.q_min_rad, f.truth[0].q_rad);
    r.q_max_rad = std::max(r.q_max_rad, f.truth[0].q_rad);
    r.pa_min_kpa = std::min(r.pa_min_kpa, f.truth[0].pa_kpa);
    r.pa_max_kpa = std::max(r.pa_max_kpa, f.truth[0].pa_kpa);
    r.touched_stop = r.touched_stop || plant.lastForces(0).end_stop_nm != 0.0;
  }
  return r;
}

void expectConserved(const SwingResult& r, const char* label) {
  const double drift = r.max_drift_j / r.max_kinetic_j;
  std::cout << label << ": 60 s swing over [" << core::radToDeg(r.q_min_rad) << ", "
            << core::radToDeg(r.q_max_rad) << "] deg, pa [" << r.pa_min_kpa << ", " << r.pa_max_kpa
            << "] kPa, max |E - E0| = " << r.max_drift_j << " J = " << drift
            << " of the peak kinetic energy " << r.max_kinetic_j << " J\n";
  EXPECT_FALSE(r.touched_stop);
  // A real swing, with the gas spring working: tens of degrees and pressures changing by kPa.
  EXPECT_GT(core::radToDeg(r.q_max_rad - r.q_min_rad), 15.0);
  EXPECT_GT(r.pa_max_kpa - r.pa_min_kpa, 5.0);
  EXPECT_LT(drift, 1.0e-3);
}

TEST(Energy, FrictionlessFreeSwingOfTheExoskeletonConservesEnergyFor60s) {
  // 235 deg, 1 rad/s, pa = 200 kPa, pb = 100 kPa: swings about the point where the bundles'
  // torque balances the exoskeleton's gravity.
  const SwingResult r =
      swing(LoadChoice::kExoskeleton, {core::degToRad(235.0), 1.0, 200.0, 100.0}, 60.0);
  RecordProperty("relative_drift_exoskeleton", std::to_string(r.max_drift_j / r.max_kinetic_j));
  expectConserved(r, "exoskeleton");
}

TEST(Energy, FrictionlessFreeSwingWithTheArmConservesEnergyFor60s) {
  // The arm's 12 N m of gravity balanced by bundle b at 400 kPa; 2 rad/s swings it over ~50 deg.
  const SwingResult r =
      swing(LoadChoice::kExoskeletonWithArm, {core::degToRad(235.0), 2.0, 100.0, 400.0}, 60.0);
  RecordProperty("relative_drift_with_arm", std::to_string(r.max_drift_j / r.max_kinetic_j));
  expectConserved(r, "exoskeleton with arm");
}

TEST(Energy, WithFrictionAndGearheadLossesEnergyOnlyDecreases) {
  // Same arm swing, friction (11) and C on: every period's energy is at most the previous one's;
  // the allowance covers rounding of a ~800 J total (1e-13 relative) and the integrator's error.
  SimulatedPlant plant(test::paperProfile());
  plant.setLoad(0, LoadChoice::kExoskeletonWithArm);
  plant.setJointState(0, {core::degToRad(235.0), 2.0, 100.0, 400.0});
  const core::CommandFrame cmd = test::closedCommand();
  double previous = plant.energy(0).total();
  const double start = previous;
  for (int k = 0; k < 10000; ++k) {
    plant.write(cmd);
    const double e = plant.energy(0).total();
    ASSERT_LE(e, previous + 1.0e-9) << "step " << k;
    previous = e;
  }
  // The swing's ~1.2 J of kinetic energy is gone after 10 s (Tc = 0.36 N m over ~1 rad per swing).
  EXPECT_LT(previous, start - 1.0);
}

}  // namespace
}  // namespace hybridarm::device
