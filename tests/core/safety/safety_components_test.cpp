// The supervisor's parts on their own: the velocity estimate, the I^2 t budget, the safe-state
// sequence, and the watchdog's reading of the deadlines.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/safety/exchange_watchdog.h"
#include "core/safety/joint_velocity_estimator.h"
#include "core/safety/motor_thermal_budget.h"
#include "core/safety/safe_state_sequencer.h"

namespace hybridarm::core {
namespace {

constexpr double kT = 1.0e-3;

TEST(JointVelocityEstimator, ConvergesToARampsSlopeWithTheFilterLag) {
  JointVelocityEstimator v(50.0, kT);
  EXPECT_FALSE(v.valid());
  // q = 2 t: the first difference is exact, and a constant slope stays exact through the filter.
  for (int k = 0; k <= 200; ++k) v.update(4.0 + 2.0 * k * kT, 1);
  EXPECT_TRUE(v.valid());
  EXPECT_NEAR(v.velocityRadS(), 2.0, 1e-9);
}

TEST(JointVelocityEstimator, StepResponseIsFirstOrderAtTheCutoff) {
  JointVelocityEstimator v(50.0, kT);
  v.update(0.0, 1);
  v.update(0.0, 1);  // estimate 0
  // Velocity steps to 1 rad/s; after n periods the estimate is 1 - a^n, a = exp(-2 pi 50 1e-3).
  const double a = std::exp(-2.0 * std::numbers::pi * 50.0 * kT);
  double q = 0.0;
  for (int n = 1; n <= 10; ++n) {
    q += kT;
    v.update(q, 1);
    EXPECT_NEAR(v.velocityRadS(), 1.0 - std::pow(a, n), 1e-9) << n;
  }
}

TEST(JointVelocityEstimator, ALostFrameUsesTheLongerDifference) {
  JointVelocityEstimator v(50.0, kT);
  for (int k = 0; k <= 100; ++k) v.update(1.0 * k * kT, 1);
  v.update(1.0 * 102 * kT, 2);  // frame 101 lost: the difference spans 2 periods
  EXPECT_NEAR(v.velocityRadS(), 1.0, 1e-9);
  v.rebase(5.0);  // after an implausible reading: reference only, no jump into the estimate
  EXPECT_NEAR(v.velocityRadS(), 1.0, 1e-9);
}

TEST(MotorThermalBudget, PeakLastsThePeakDurationThenFoldsBackToNominal) {
  MotorThermalBudget b(0.434, 0.7865, 2.0, 0.5, kT);
  int cycles = 0;
  while (!b.foldedBack() && cycles < 10000) {
    b.account(0.7865);
    ++cycles;
  }
  // B = (0.7865^2 - 0.434^2) 2 s; at peak it fills by (0.7865^2 - 0.434^2) 1 ms per cycle: 2000.
  EXPECT_NEAR(cycles, 2000, 1);
  EXPECT_DOUBLE_EQ(b.limitNm(), 0.434);
  // At nominal it neither fills nor empties.
  for (int i = 0; i < 5000; ++i) b.account(0.434);
  EXPECT_TRUE(b.foldedBack());
  // At zero torque it empties at 0.434^2 = 0.1884 per second; half of B = 0.8605 takes 2.28 s.
  int release = 0;
  while (b.foldedBack() && release < 10000) {
    b.account(0.0);
    ++release;
  }
  const double half_budget = 0.5 * (0.7865 * 0.7865 - 0.434 * 0.434) * 2.0;
  // The fold overshoots B by at most one cycle's fill at peak, 2.3 cycles of drain at zero.
  EXPECT_NEAR(release, half_budget / (0.434 * 0.434) / kT, 4.0);
  EXPECT_DOUBLE_EQ(b.limitNm(), 0.7865);
}

TEST(MotorThermalBudget, HalfwayTorqueLastsLonger) {
  // tau = 0.6: B / (0.36 - 0.188) = 0.8594 / 0.1716 = 5.01 s.
  MotorThermalBudget b(0.434, 0.7865, 2.0, 0.5, kT);
  int cycles = 0;
  while (!b.foldedBack() && cycles < 20000) {
    b.account(0.6);
    ++cycles;
  }
  const double expected_s = (0.7865 * 0.7865 - 0.434 * 0.434) * 2.0 / (0.36 - 0.434 * 0.434);
  EXPECT_NEAR(cycles * kT, expected_s, 2e-3);
}

SafeStateParams params() {
  SafeStateParams p;
  p.brake_time_s = 0.3;
  p.brake_damping_nms_per_rad = 14.0;
  p.stopped_velocity_rad_s = 0.05;
  p.ramp_time_s = 0.2;
  p.hold_time_s = 3.0;
  p.vent_exhaust_opening = 0.05;
  return p;
}

TEST(SafeStateSequencer, RampsAtTheSlewRateThenHoldsThenVents) {
  SafeStateSequencer s(params(), 0.8, kT);
  EXPECT_NEAR(s.slewPerPeriodNm(), 0.004, 1e-15);  // 0.8 N m over 200 cycles
  s.release();
  s.engage(SafeStateGoal::kVent, 0.4, StopKind::kRamp);
  JointCommand c;
  int ramp = 0;
  while (s.phase() == SafeStatePhase::kRamp) {
    s.step(c, {});
    ++ramp;
    if (s.phase() == SafeStatePhase::kRamp) {
      EXPECT_TRUE(c.enable);
      EXPECT_NEAR(c.motor_torque_nm, 0.4 - 0.004 * ramp, 1e-9);
    }
    EXPECT_EQ(c.bundle_a.inlet_opening + c.bundle_a.exhaust_opening + c.bundle_b.inlet_opening +
                  c.bundle_b.exhaust_opening,
              0.0);
  }
  // 0.4 / 0.004 = 100 steps: 99 ramping, the 100th is the disable.
  EXPECT_EQ(ramp, 100);
  EXPECT_FALSE(c.enable);
  int hold = 0;
  while (s.phase() == SafeStatePhase::kHold) {
    s.step(c, {});
    ++hold;
  }
  EXPECT_EQ(hold, 3001);  // 3000 held cycles, then the step that opens the exhausts
  EXPECT_DOUBLE_EQ(c.bundle_a.exhaust_opening, 0.05);
  EXPECT_DOUBLE_EQ(c.bundle_b.exhaust_opening, 0.05);
  EXPECT_DOUBLE_EQ(c.bundle_a.inlet_opening, 0.0);
  // Going to Ready (hold) closes the exhausts.
  s.setGoal(SafeStateGoal::kHold);
  s.step(c, {});
  EXPECT_EQ(s.phase(), SafeStatePhase::kHold);
  EXPECT_DOUBLE_EQ(c.bundle_a.exhaust_opening, 0.0);
}

TEST(SafeStateSequencer, BrakesWhileMovingThenRampsTheBrakesLastTorque) {
  SafeStateSequencer s(params(), 0.8, kT);
  s.release();
  s.engage(SafeStateGoal::kVent, 0.5, StopKind::kBrake);
  JointCommand c;
  s.step(c, {true, false, -0.3});
  EXPECT_EQ(s.phase(), SafeStatePhase::kBrake);
  EXPECT_TRUE(c.enable);
  EXPECT_DOUBLE_EQ(c.motor_torque_nm, -0.3);  // the damper replaces the last command at once
  s.step(c, {true, false, -0.1});
  EXPECT_DOUBLE_EQ(c.motor_torque_nm, -0.1);
  s.step(c, {true, true, -0.002});  // still: the ramp takes over from -0.1
  EXPECT_EQ(s.phase(), SafeStatePhase::kRamp);
  EXPECT_NEAR(c.motor_torque_nm, -0.1 + 0.004, 1e-12);
  // At most brake_time_s of braking, then the ramp.
  s.release();
  s.engage(SafeStateGoal::kVent, 0.0, StopKind::kBrake);
  int braking = 0;
  while (s.phase() != SafeStatePhase::kRamp && braking < 1000) {
    s.step(c, {true, false, 0.2});
    ++braking;
  }
  EXPECT_EQ(braking, 301);  // 300 cycles braking, the 301st ramps
  // Without a velocity the brake cannot act: the ramp starts at once from the last torque.
  s.release();
  s.engage(SafeStateGoal::kVent, 0.4, StopKind::kBrake);
  s.step(c, {});
  EXPECT_EQ(s.phase(), SafeStatePhase::kRamp);
  EXPECT_NEAR(c.motor_torque_nm, 0.396, 1e-12);
  // A joint at rest is not braked either: the last torque may hold part of the load.
  s.release();
  s.engage(SafeStateGoal::kVent, 0.4, StopKind::kBrake);
  s.step(c, {true, true, 0.0});
  EXPECT_EQ(s.phase(), SafeStatePhase::kRamp);
  EXPECT_NEAR(c.motor_torque_nm, 0.396, 1e-12);
}

TEST(SafeStateSequencer, TheBrakeWaitsUntilTheJointHasStayedStill) {
  SafeStateParams p = params();
  p.still_time_s = 0.1;
  SafeStateSequencer s(p, 0.8, kT);
  s.release();
  s.engage(SafeStateGoal::kVent, 0.0, StopKind::kBrake);
  JointCommand c;
  s.step(c, {true, false, -0.2});
  int still = 0;
  while (s.phase() == SafeStatePhase::kBrake && still < 1000) {
    s.step(c, {true, true, -0.001});  // a turning point, or a slow creep onto the balance
    ++still;
  }
  EXPECT_EQ(still, 101);  // 100 still cycles braking, then the ramp
}

TEST(SafeStateSequencer, CutDropsTheTorqueAtOnce) {
  SafeStateSequencer s(params(), 0.8, kT);
  s.release();
  s.engage(SafeStateGoal::kVent, -0.7, StopKind::kCut);
  JointCommand c;
  c.enable = true;
  c.motor_torque_nm = -0.7;
  s.step(c, {});
  EXPECT_FALSE(c.enable);
  EXPECT_DOUBLE_EQ(c.motor_torque_nm, 0.0);
  // And during a ramp.
  s.release();
  s.engage(SafeStateGoal::kVent, 0.7, StopKind::kRamp);
  s.step(c, {});
  EXPECT_TRUE(c.enable);
  s.cutMotor();
  s.step(c, {});
  EXPECT_FALSE(c.enable);
}

CycleInput at(std::int64_t t_ns) {
  CycleInput in;
  in.loop_time_ns = t_ns;
  return in;
}

TEST(ExchangeWatchdog, ReadsSkippedDeadlinesFromTheLoopTimeGaps) {
  ExchangeWatchdog w({3, 3, 10}, kT);
  SupervisorCounters c;
  EXPECT_EQ(w.assess(at(0), c), 0U);
  EXPECT_EQ(w.assess(at(1'000'000), c), 0U);
  EXPECT_EQ(w.assess(at(3'000'000), c), 0U);  // 1 skipped
  EXPECT_EQ(c.skipped_deadlines, 1U);
  EXPECT_EQ(w.assess(at(5'000'000), c), 0U);                                  // 2nd in a row
  EXPECT_EQ(w.assess(at(7'000'000), c), faultBit(FaultCode::kCycleTiming));   // 3rd in a row
  EXPECT_EQ(w.assess(at(8'000'000), c), 0U);                                  // on time: cleared
  EXPECT_EQ(w.assess(at(19'000'000), c), faultBit(FaultCode::kCycleTiming));  // 10 skipped at once
  EXPECT_EQ(w.assess(at(19'000'000), c), faultBit(FaultCode::kCycleTiming));  // did not advance
  EXPECT_EQ(c.skipped_deadlines, 1U + 1U + 1U + 10U);
}

}  // namespace
}  // namespace hybridarm::core
