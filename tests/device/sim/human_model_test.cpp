#include "device/sim/human_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

TEST(TargetMotion, SweepRateIsTheExactDerivativeOfEquation6) {
  const TargetMotion t = test::paperPatientInChargeTarget();
  for (const double time : {0.5, 1.0, 2.5, 4.0, 5.9}) {
    const double h = 1e-6;
    const double numeric = (t.at(time + h).q_rad - t.at(time - h).q_rad) / (2 * h);
    EXPECT_NEAR(t.at(time).qd_rad_s, numeric, 1e-6) << time;
    // ... and the angle is (6) as core::HarmonicSweep prints it.
    EXPECT_DOUBLE_EQ(t.at(time).q_rad, t.sweep.at(time).q_rad);
  }
  // With omega = t the rate is qm cos(t^2) 2t: at t = 2, 0.9599311 * -0.6536436 * 4 = -2.5098113
  // rad/s, twice what (7) prints (qm omega cos(omega t) = -1.2549057).
  EXPECT_NEAR(t.at(2.0).qd_rad_s, -2.5098113, 1e-6);
  EXPECT_NEAR(t.sweep.at(2.0).qd_rad_s, -1.2549057, 1e-6);
}

TEST(TargetMotion, TrajectoryIsTheControllersReferenceFromItsStart) {
  TargetMotion t;
  t.kind = TargetKind::kTrajectory;
  t.trajectory = core::minimumJerkMove(3.5, 4.5, 1.0, 1.0);
  t.start_s = 2.0;
  // Before the start: the move's first point, at rest.
  EXPECT_DOUBLE_EQ(t.at(1.0).q_rad, 3.5);
  EXPECT_EQ(t.at(1.0).qd_rad_s, 0.0);
  for (const double time : {2.0, 2.4, 2.9, 5.0}) {
    const core::TrajectorySample r = core::evaluateTrajectory(t.trajectory, time - 2.0);
    EXPECT_DOUBLE_EQ(t.at(time).q_rad, r.q_rad) << time;
    EXPECT_DOUBLE_EQ(t.at(time).qd_rad_s, r.qd_rad_s) << time;
  }
}

TEST(HumanModel, ActivePatientIsABoundedPdOnTheTarget) {
  HumanModel h;
  HumanParams p = test::activePatient();
  p.passive_viscosity_nms_per_rad = 0.0;
  h.configure(p, 1e-3);
  const TargetPoint target{1.0, 0.5};
  // 300 * (1.0 - 0.99) + 9 * (0.5 - 0.2) = 3 + 2.7 = 5.7 N m
  EXPECT_NEAR(h.torqueNm(0.99, 0.2, target), 5.7, 1e-12);
  EXPECT_DOUBLE_EQ(h.torqueNm(0.0, 0.0, target), 30.0);  // saturated
  EXPECT_DOUBLE_EQ(h.torqueNm(2.0, 0.0, target), -30.0);
}

TEST(HumanModel, PassiveArmOnlyDamps) {
  HumanModel h;
  HumanParams p;
  p.mode = HumanMode::kPassiveArm;
  p.passive_viscosity_nms_per_rad = 0.1;
  h.configure(p, 1e-3);
  EXPECT_DOUBLE_EQ(h.torqueNm(1.0, 2.0, {5.0, 0.0}), -0.2);
  p.mode = HumanMode::kAbsent;
  h.configure(p, 1e-3);
  EXPECT_DOUBLE_EQ(h.torqueNm(1.0, 2.0, {5.0, 0.0}), 0.0);
}

TEST(HumanModel, ReactionDelayFeedsBackTheStateOfDelayPeriodsAgo) {
  HumanModel h;
  HumanParams p = test::activePatient();
  p.passive_viscosity_nms_per_rad = 0.0;
  p.damping_nms_per_rad = 0.0;
  p.reaction_delay_s = 0.003;  // 3 periods of 1 ms
  h.configure(p, 1e-3);
  EXPECT_EQ(h.delayPeriods(), 3u);
  h.reset(0.0, 0.0);
  for (int k = 1; k <= 5; ++k) h.record(0.01 * k, 0.0);  // q = 0.01 .. 0.05
  // Newest is 0.05; three periods before it, 0.02: 300 * (0.1 - 0.02) = 24 N m, whatever q now is.
  EXPECT_NEAR(h.torqueNm(0.05, 0.0, {0.1, 0.0}), 24.0, 1e-12);
}

TEST(HumanModel, RejectsNegativeGains) {
  HumanModel h;
  HumanParams p = test::activePatient();
  p.stiffness_nm_per_rad = -1.0;
  try {
    h.configure(p, 1e-3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stiffness_nm_per_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hybridarm::device
