// The fixed-step RK4 integrator: fourth order on a smooth motion, and the default sub-step (2 per
// 1 ms period) within a stated error of a 16-sub-step reference on the patient's sweep.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

struct SweepRun {
  std::vector<double> q_rad;
  std::vector<double> pb_kpa;
};

/// The active patient sweeping qm = 40 deg about 235 deg (clear of the stops), regulators holding
/// 10 and 0 kPa, for 3 s.
SweepRun sweep(int substeps, bool frictionless) {
  SimConfig config;
  config.integrator.substeps = substeps;
  SimulatedPlant plant(test::paperProfile(), config);
  plant.setFrictionless(frictionless);
  plant.setHuman(0, test::activePatient());
  TargetMotion target = test::paperPatientInChargeTarget();
  target.sweep.qm_rad = core::degToRad(40.0);
  plant.setTarget(0, target);
  plant.setJointState(0, {core::degToRad(235.0), 0.0, 10.0, 0.0});
  const core::CommandFrame cmd = test::setpointCommand(10.0, 0.0);
  SweepRun r;
  core::SensorFrame f;
  for (int k = 0; k < 3000; ++k) {
    plant.write(cmd);
    plant.read(f);
    r.q_rad.push_back(f.truth[0].q_rad);
    r.pb_kpa.push_back(f.truth[0].pb_kpa);
  }
  return r;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(Integrator, IsFourthOrderOnASmoothMotion) {
  // Frictionless, so every force is smooth in the state: halving h must cut the error ~16x.
  const SweepRun ref = sweep(32, true);
  const double e2 = maxDifference(sweep(2, true).q_rad, ref.q_rad);
  const double e4 = maxDifference(sweep(4, true).q_rad, ref.q_rad);
  std::cout << "frictionless sweep: max |dq| " << e2 << " rad (h = 0.5 ms), " << e4
            << " rad (0.25 ms), ratio " << e2 / e4 << "\n";
  EXPECT_GT(e2 / e4, 10.0);
  EXPECT_LT(e2, 1e-6);
}

TEST(Integrator, DefaultSubstepIsAccurateOnThePatientsSweep) {
  // With friction and C switching (regularised, C1 at best) the order drops, the error stays small:
  // 1e-5 rad is 0.0006 deg, well below the 17-bit encoder's 4.8e-5 rad; 0.05 kPa below the pressure
  // sensor's 0.25 kPa resolution.
  const SweepRun ref = sweep(16, false);
  const SweepRun r = sweep(SimConfig{}.integrator.substeps, false);
  const double dq = maxDifference(r.q_rad, ref.q_rad);
  const double dp = maxDifference(r.pb_kpa, ref.pb_kpa);
  std::cout << "sweep with friction, default sub-step vs 16: max |dq| " << dq << " rad, max |dpb| "
            << dp << " kPa\n";
  EXPECT_LT(dq, 1e-5);
  EXPECT_LT(dp, 0.05);
}

}  // namespace
}  // namespace hybridarm::device
