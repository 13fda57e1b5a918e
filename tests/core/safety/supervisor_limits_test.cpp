// The command edits in Running, each with the value computed by hand: motor peak and joint torque
// by power-flow direction (16), thermal foldback, the virtual walls and their ratchet, the
// velocity limit and brake, the hard limit and overspeed faults, the bundles' clamps, the
// wall's pneumatic restriction and the pressure relief.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/safety/synthetic_cycle.h"

namespace hybridarm::core {
namespace {

using testing::motorFrame;
using testing::passiveFrame;
using testing::SyntheticBench;

constexpr double kEta = 0.89;
constexpr double kN = 20.0;

bool has(const SupervisorStatus& s, SafetyLimit l) { return (s.active_limits & limitBit(l)) != 0; }

/// Moves the joint to `q` at 0.5 rad/s, commanding nothing, then holds it still until the
/// velocity estimate has decayed.
void moveTo(SyntheticBench& b, double q) {
  const double dir = q > b.frame.joints[0].q_rad ? 1.0 : -1.0;
  while (dir * (q - b.frame.joints[0].q_rad) > 5e-4) b.moveAt(0.5 * dir, 1);
  b.frame.joints[0].q_rad = q;
  b.run(300);
}

TEST(SupervisorLimits, AtRestTheMotorSaturatesAtTheGearheadLimit) {
  SyntheticBench b;
  b.armAndStart();
  const CommandFrame out = b.step(motorFrame(2.0));
  // At rest the motor drives the load, C = 1/eta: 14 N m at the joint is 14 / (20 0.89) = 0.7865
  // N m at the motor, the same as the gearhead-limited peak 7 / (10 0.89).
  EXPECT_NEAR(out.joints[0].motor_torque_nm, 14.0 / (kN * kEta), 1e-12);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kJointTorque));
  EXPECT_TRUE(b.sawEvent(SupervisorEventKind::kLimitEngaged));
  const CommandFrame neg = b.step(motorFrame(-2.0));
  EXPECT_NEAR(neg.joints[0].motor_torque_nm, -14.0 / (kN * kEta), 1e-12);
  (void)b.step(motorFrame(0.1));
  EXPECT_TRUE(b.sawEvent(SupervisorEventKind::kLimitReleased));
}

TEST(SupervisorLimits, ALowerPeakLimitSaturatesOnItsOwn) {
  SafetyLimits l = defaultSafetyLimits(testing::j2());
  l.torque.motor_peak_nm = 0.6;
  SyntheticBench b(l);
  b.armAndStart();
  const CommandFrame out = b.step(motorFrame(0.7));
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.6);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kMotorPeak));
  EXPECT_FALSE(has(b.status(), SafetyLimit::kJointTorque));
}

TEST(SupervisorLimits, BrakingTheSameMotorTorqueLoadsTheJointMore) {
  SyntheticBench b;
  b.armAndStart();
  b.moveAt(1.0, 200, motorFrame(-0.7));
  const CommandFrame out = b.step(motorFrame(-0.7));
  // Moving +, torque -: the load drives the motor, C = eta, Qe = Qm n / eta. |Qe| <= 14 N m
  // gives |Qm| <= 14 0.89 / 20 = 0.623 N m.
  EXPECT_NEAR(out.joints[0].motor_torque_nm, -14.0 * kEta / kN, 1e-12);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kJointTorque));
}

TEST(SupervisorLimits, ThermalBudgetFoldsBackToNominalAfterThePeakDuration) {
  SyntheticBench b;
  b.armAndStart();
  const double peak = b.supervisor.limits().torque.motor_peak_nm;
  b.run(1990, motorFrame(peak));
  CommandFrame out = b.step(motorFrame(peak));
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, peak);
  EXPECT_NEAR(b.status().thermal_load, 1991.0 / 2000.0, 2e-3);
  b.run(20, motorFrame(peak));
  out = b.step(motorFrame(peak));
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.434);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kMotorThermal));
  // Rest at zero torque until half the budget is gone: B = (0.7865^2 - 0.434^2) 2 s = 0.8605;
  // it drains at 0.434^2 = 0.1884 per second: 0.4303 / 0.1884 = 2.284 s.
  b.run(2250, motorFrame(0.0));
  out = b.step(motorFrame(peak));
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.434);
  b.run(60, motorFrame(0.0));
  out = b.step(motorFrame(peak));
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, peak);
}

TEST(SupervisorLimits, TheLowerWallPushesBackAndFadesOutwardTorque) {
  SyntheticBench b;
  b.armAndStart();
  const RangeLimits& r = b.supervisor.limits().range;
  moveTo(b, r.soft_min_rad - 0.05);
  CommandFrame out = b.step(motorFrame(0.0));
  // 0.05 rad is inside the 4 deg onset: 152.68 N m/rad x 0.05^2 / (2 x 0.06981) = 2.734 N m at
  // the joint; at rest C = 1/eta: 2.734 / 17.8.
  const double push = wallSpringTorque(r, 0.05) / (kN * kEta);
  EXPECT_NEAR(out.joints[0].motor_torque_nm, push, 1e-6);
  EXPECT_NEAR(push, 0.1536, 1e-4);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kSoftWallLower));
  // Outward -0.4 N m is scaled by 1 - 0.05 / (9 deg = 0.1571 rad) = 0.682.
  out = b.step(motorFrame(-0.4));
  const double depth = 0.05 / (r.soft_min_rad - r.hard_min_rad);
  EXPECT_NEAR(out.joints[0].motor_torque_nm, -0.4 * (1.0 - depth) + push, 1e-6);
  // Inward torque passes unscaled.
  out = b.step(motorFrame(0.3));
  EXPECT_NEAR(out.joints[0].motor_torque_nm, 0.3 + push, 1e-6);
}

TEST(SupervisorLimits, TheUpperWallIsTheMirrorImage) {
  SyntheticBench b;
  b.armAndStart();
  const RangeLimits& r = b.supervisor.limits().range;
  moveTo(b, r.soft_max_rad + 0.05);
  const CommandFrame out = b.step(motorFrame(0.0));
  EXPECT_NEAR(out.joints[0].motor_torque_nm, -wallSpringTorque(r, 0.05) / (kN * kEta), 1e-6);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kSoftWallUpper));
}

TEST(SupervisorLimits, AJointThatStartsInsideAWallIsNotPushedOutButHeld) {
  SyntheticBench b;
  const RangeLimits& r = b.supervisor.limits().range;
  b.frame.joints[0].q_rad = r.soft_min_rad - 0.1;
  b.armAndStart();
  ASSERT_EQ(b.state(), SupervisorState::kRunning);
  CommandFrame out = b.step(motorFrame(0.0));
  EXPECT_NEAR(out.joints[0].motor_torque_nm, 0.0, 1e-12);  // no jolt at start
  moveTo(b, r.soft_min_rad - 0.12);  // 0.02 rad further out: the spring acts from the start angle
  out = b.step(motorFrame(0.0));
  // Its onset starts there too: 152.68 x 0.02^2 / (2 x 0.06981) = 0.4374 N m, / 17.8.
  const double push = wallSpringTorque(r, 0.02) / (kN * kEta);
  EXPECT_NEAR(out.joints[0].motor_torque_nm, push, 1e-6);
  EXPECT_NEAR(push, 0.02457, 1e-5);
  moveTo(b, r.soft_min_rad - 0.03);  // the wall ratchets behind the joint as it leaves
  moveTo(b, r.soft_min_rad - 0.05);
  out = b.step(motorFrame(0.0));
  EXPECT_NEAR(out.joints[0].motor_torque_nm, push, 1e-6);
}

TEST(SupervisorLimits, BeyondAHardLimitWhileRunningFaults) {
  SyntheticBench b;
  b.armAndStart();
  const RangeLimits& r = b.supervisor.limits().range;
  moveTo(b, r.hard_min_rad + 0.002);
  ASSERT_EQ(b.state(), SupervisorState::kRunning);
  b.run(5, motorFrame(0.0));  // the wall pushes: that is the torque the ramp starts from
  b.frame.joints[0].q_rad = r.hard_min_rad - 0.001;
  const CommandFrame out = b.step(motorFrame(0.0));
  EXPECT_EQ(b.status().fault, FaultCode::kJointHardLimit);
  // The ramp starts from the wall's last push, which points back into the range.
  EXPECT_TRUE(out.joints[0].enable);
  EXPECT_GT(out.joints[0].motor_torque_nm, 0.0);
  // Reset is allowed with the arm there (Disabled is safe); start is not.
  b.supervisor.request(SupervisorRequest::kReset);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
}

TEST(SupervisorLimits, AboveTheVelocityLimitTorqueAlongTheMotionIsCutAndABrakeAdded) {
  SyntheticBench b;
  b.armAndStart();
  b.moveAt(3.5, 100, motorFrame(0.3));
  b.frame.joints[0].q_rad += 3.5e-3;
  CommandFrame out = b.step(motorFrame(0.3));
  // Brake 14 / (0.5 pi) x (3.5 - pi) = 3.193 N m at the joint against the motion; the load drives
  // the motor, C = eta: 3.193 x 0.89 / 20 = 0.1421 N m.
  const VelocityLimits& v = b.supervisor.limits().velocity;
  const double brake = v.brake_damping_nms_per_rad * (3.5 - v.limit_rad_s) * kEta / kN;
  EXPECT_NEAR(out.joints[0].motor_torque_nm, -brake, 1e-6);
  EXPECT_NEAR(brake, 0.1421, 1e-4);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kVelocity));
  b.frame.joints[0].q_rad += 3.5e-3;
  out = b.step(motorFrame(-0.3));  // torque against the motion is kept, the brake added
  EXPECT_NEAR(out.joints[0].motor_torque_nm, -0.3 - brake, 1e-6);
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
}

TEST(SupervisorLimits, OverspeedFaultsWhenTheEstimateCrossesTheThreshold) {
  SyntheticBench b;
  b.armAndStart();
  int k = 0;
  while (b.state() == SupervisorState::kRunning && k < 100) {
    b.moveAt(5.0, 1, motorFrame(0.0));
    ++k;
  }
  // From rest to 5 rad/s the estimate is 5 (1 - a^n), a = exp(-2 pi 50 Hz 1 ms); it passes
  // 1.5 pi = 4.712 rad/s at n = 10 (4.784; n = 9 gives 4.704).
  EXPECT_EQ(k, 10);
  EXPECT_EQ(b.status().fault, FaultCode::kJointOverspeed);
}

TEST(SupervisorLimits, BundleCommandsAreClamped) {
  SyntheticBench b;
  b.armAndStart();
  CommandFrame c = passiveFrame();
  c.joints[0].bundle_a = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, -10.0};
  c.joints[0].bundle_b = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, 700.0};
  CommandFrame out = b.step(c);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.pressure_setpoint_kpa, 0.0);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.pressure_setpoint_kpa,
                   580.0);  // 600 - the 20 kPa hysteresis
  EXPECT_TRUE(has(b.status(), SafetyLimit::kPressureSetpoint));
  c.joints[0].bundle_a = {BundleCommandMode::kValves, 1.5, -0.2, 0.0};
  c.joints[0].bundle_b = {BundleCommandMode::kValves, 0.3, 0.0, 0.0};
  out = b.step(c);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.inlet_opening, 1.0);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.exhaust_opening, 0.0);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.inlet_opening, 0.3);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kValveOpening));
}

TEST(SupervisorLimits, InAWallZoneTheOutwardBundleIsNotInflated) {
  SyntheticBench b;
  b.armAndStart();
  moveTo(b, b.supervisor.limits().range.soft_min_rad - 0.02);
  CommandFrame c = passiveFrame();
  c.joints[0].bundle_a = {BundleCommandMode::kValves, 0.5, 0.0, 0.0};  // a pulls towards q_min
  c.joints[0].bundle_b = {BundleCommandMode::kValves, 0.5, 0.0, 0.0};
  CommandFrame out = b.step(c);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.inlet_opening, 0.0);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.inlet_opening, 0.5);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kWallPneumatic));
  c.joints[0].bundle_a = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, 300.0};
  out = b.step(c);
  // Capped at the measured pressure (50 kPa, dithered by 0.25).
  EXPECT_NEAR(out.joints[0].bundle_a.pressure_setpoint_kpa, 50.0, 0.3);
}

TEST(SupervisorLimits, PressureAboveTheMaximumIsRelievedWithHysteresis) {
  SyntheticBench b;
  b.dither = false;
  b.armAndStart();
  CommandFrame c = passiveFrame();
  c.joints[0].bundle_b = {BundleCommandMode::kValves, 1.0, 0.0, 0.0};
  for (double p = 200.0; p <= 600.0; p += 40.0) {
    b.frame.joints[0].pb_kpa = p;
    (void)b.step(c);
  }
  b.frame.joints[0].pb_kpa = 605.0;
  CommandFrame out = b.step(c);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.inlet_opening, 0.0);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.exhaust_opening, 1.0);
  EXPECT_TRUE(has(b.status(), SafetyLimit::kPressureReliefB));
  b.frame.joints[0].pb_kpa = 585.0;  // above 600 - 20: still relieving
  out = b.step(c);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.exhaust_opening, 1.0);
  b.frame.joints[0].pb_kpa = 579.0;
  out = b.step(c);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.inlet_opening, 1.0);
  EXPECT_FALSE(has(b.status(), SafetyLimit::kPressureReliefB));
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
}

TEST(SupervisorLimits, ADisabledDriveStaysDisabled) {
  SyntheticBench b;
  b.armAndStart();
  moveTo(b, b.supervisor.limits().range.soft_min_rad - 0.05);
  CommandFrame c = motorFrame(0.5);
  c.joints[0].enable = false;
  const CommandFrame out = b.step(c);
  EXPECT_FALSE(out.joints[0].enable);
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.0);
}

}  // namespace
}  // namespace hybridarm::core
