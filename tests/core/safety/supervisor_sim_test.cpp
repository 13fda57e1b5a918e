// Every rule triggered in closed loop with the simulated exoskeleton (device/sim), through the real
// ControlLoop on its simulated clock: the reaction, its timing in cycles, and what the arm does.
// Cycle i of the loop is row i of the log and read i of the plant decorator.
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>

#include "tests/core/safety/sim_rig.h"

namespace hybridarm::core {
namespace {

using testing::CycleRow;
using testing::RigOptions;
using testing::SimRig;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

bool limited(const CycleRow& r, SafetyLimit l) { return (r.limits & limitBit(l)) != 0; }
bool faulted(const CycleRow& r) { return r.state == SupervisorState::kFault; }

void constantTorque(SimRig& rig, double torque_nm) {
  rig.handler.law = [torque_nm](const SensorFrame&, JointCommand& c) {
    c.enable = true;
    c.motor_torque_nm = torque_nm;
  };
}

/// A constant motor torque while bundle b is held at the pressure that balances `load` at the
/// measured angle (bundle a empty).
void balancedConstantTorque(SimRig& rig, const LoadParams& load, double torque_nm) {
  rig.handler.law = [j = rig.joint(), load, torque_nm](const SensorFrame& f, JointCommand& c) {
    c.enable = true;
    c.motor_torque_nm = torque_nm;
    c.bundle_a = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, 0.0};
    c.bundle_b = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0,
                  testing::balancePbKpa(j, load, f.joints[0].q_rad)};
  };
}

double maxOf(const SimRig& rig, std::size_t from, std::size_t to, double (*f)(const CycleRow&)) {
  double m = -1e300;
  for (std::size_t i = from; i < to && i < rig.rows().size(); ++i)
    m = std::max(m, f(rig.rows()[i]));
  return m;
}

TEST(SimSupervisor, AConstantTorqueTowardsTheUpperEndIsHeldByTheVelocityLimitAndTheWall) {
  SimRig rig;
  constantTorque(rig, 0.3);  // 5.3 N m at the joint against 1.4 N m of gravity
  rig.armAndStart();
  rig.run(1500);
  const SafetyLimits& l = rig.limits();
  EXPECT_EQ(rig.find(faulted), rig.rows().size());
  EXPECT_NE(rig.find([](const CycleRow& r) { return limited(r, SafetyLimit::kVelocity); }),
            rig.rows().size());
  EXPECT_NE(rig.find([](const CycleRow& r) { return limited(r, SafetyLimit::kSoftWallUpper); }),
            rig.rows().size());
  // The velocity limit holds the joint near pi rad/s: the filter's lag lets the truth overshoot a
  // little, far below the fault threshold of 1.5 pi.
  const double qd_max =
      maxOf(rig, 0, rig.rows().size(), [](const CycleRow& r) { return r.qd_rad_s; });
  EXPECT_LT(qd_max, 3.4);
  EXPECT_LT(maxOf(rig, 0, rig.rows().size(), [](const CycleRow& r) { return r.qd_estimate_rad_s; }),
            l.velocity.fault_rad_s);
  // The wall stops it 1-3 deg inside the wall zone (equilibrium of the faded command, the
  // spring and gravity), far from the hard limit 8 deg further out.
  const double q_max = maxOf(rig, 0, rig.rows().size(), [](const CycleRow& r) { return r.q_rad; });
  EXPECT_LT(q_max, l.range.soft_max_rad + 3.0 * kDeg);
  const CycleRow& end = rig.rows().back();
  EXPECT_GT(end.q_rad, l.range.soft_max_rad);
  EXPECT_LT(std::abs(end.qd_rad_s), 0.05);
}

TEST(SimSupervisor, AConstantTorqueTowardsTheLowerEndIsHeldTooWithGravityHelpingIt) {
  SimRig rig;
  constantTorque(rig, -0.3);
  rig.armAndStart();
  rig.run(1500);
  const SafetyLimits& l = rig.limits();
  EXPECT_EQ(rig.find(faulted), rig.rows().size());
  const double q_min =
      -maxOf(rig, 0, rig.rows().size(), [](const CycleRow& r) { return -r.q_rad; });
  EXPECT_GT(q_min, l.range.hard_min_rad + 4.0 * kDeg);
  EXPECT_LT(rig.rows().back().q_rad, l.range.soft_min_rad);
}

TEST(SimSupervisor, APatientWhoThrowsTheArmTripsOverspeedWithinSixCycles) {
  SimRig rig;
  rig.plant.setHuman(0, {device::HumanMode::kActivePatient});  // up to 30 N m
  device::TargetMotion t;
  t.hold_angle_rad = 235.0 * kDeg;
  rig.plant.setTarget(0, t);
  constantTorque(rig, 0.0);
  rig.armAndStart();
  rig.run(50);
  t.hold_angle_rad = 170.0 * kDeg;
  rig.plant.setTarget(0, t);
  rig.run(600);
  const double threshold = rig.limits().velocity.fault_rad_s;
  const std::size_t crossed =
      rig.find([threshold](const CycleRow& r) { return std::abs(r.qd_rad_s) > threshold; });
  const std::size_t fault = rig.find(faulted);
  ASSERT_LT(fault, rig.rows().size());
  EXPECT_EQ(rig.rows()[fault].fault, FaultCode::kJointOverspeed);
  // The filtered difference lags the truth by about its time constant, 3.2 ms.
  EXPECT_GE(fault, crossed);
  EXPECT_LE(fault - crossed, 6U);
  // The reaction brakes against the motion (q falling: positive torque) in the fault's cycle.
  EXPECT_GT(rig.rows()[fault].torque_nm, 0.0);
  EXPECT_EQ(rig.rows()[fault].phase, SafeStatePhase::kBrake);
  // The patient wins against the brake and the arm reaches the end stop; once still the drive is
  // disabled, within the brake and ramp times.
  const std::size_t off = rig.find([](const CycleRow& r) { return !r.enable; }, fault);
  ASSERT_LT(off, rig.rows().size());
  EXPECT_LE(off - fault, 2200U);
  RecordProperty("overspeed_detect_cycles", std::to_string(fault - crossed));
  RecordProperty("overspeed_drive_off_cycles", std::to_string(off - fault));
}

TEST(SimSupervisor, APatientPushingThroughTheWallTripsTheHardLimit) {
  SimRig rig;
  device::HumanParams h;
  h.mode = device::HumanMode::kActivePatient;
  h.stiffness_nm_per_rad = 100.0;  // slow and strong: 20 N m against the wall's 14
  h.damping_nms_per_rad = 100.0;
  h.max_torque_nm = 20.0;
  rig.plant.setHuman(0, h);
  device::TargetMotion t;
  t.hold_angle_rad = 235.0 * kDeg;
  rig.plant.setTarget(0, t);
  constantTorque(rig, 0.0);
  rig.armAndStart();
  t.hold_angle_rad = 170.0 * kDeg;
  rig.plant.setTarget(0, t);
  rig.runUntil(faulted, 8000);
  const SafetyLimits& l = rig.limits();
  const std::size_t fault = rig.find(faulted);
  ASSERT_LT(fault, rig.rows().size());
  EXPECT_EQ(rig.rows()[fault].fault, FaultCode::kJointHardLimit);
  // Detected in the first cycle whose measured angle is beyond the limit (encoder LSB 4.8e-5 rad).
  EXPECT_LT(rig.rows()[fault].q_rad, l.range.hard_min_rad + 1e-4);
  EXPECT_GT(rig.rows()[fault - 1].q_rad, l.range.hard_min_rad - 1e-3);
  const std::size_t wall =
      rig.find([](const CycleRow& r) { return limited(r, SafetyLimit::kSoftWallLower); });
  EXPECT_LT(wall, fault);
  RecordProperty("hard_limit_fault_cycle", std::to_string(fault));
  // It was slow: no overspeed on the way.
  EXPECT_LT(maxOf(rig, 0, fault, [](const CycleRow& r) { return std::abs(r.qd_rad_s); }),
            l.velocity.limit_rad_s);
}

/// Moves the arm up slowly at a near-constant motor torque, then corrupts the plant from `cycle`.
SimRig& slowRise(SimRig& rig) {
  constantTorque(rig, 0.1);  // 1.78 N m at the joint against 1.36 N m of gravity
  rig.armAndStart();
  return rig;
}

TEST(SimSupervisor, ANaNAngleFaultsInItsCycleAndTheBrakeUsesTheDrivesVelocity) {
  SimRig rig;
  slowRise(rig);
  rig.faulty.nan_from = 400;
  rig.run(2600);
  const std::size_t fault = rig.find(faulted);
  ASSERT_EQ(fault, 400U);
  EXPECT_EQ(rig.rows()[fault].fault, FaultCode::kSensorInvalid);
  EXPECT_EQ(rig.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kAngle));
  // Moving up (q' > 0): the brake pushes down, on the drive's velocity (the angle is NaN).
  ASSERT_GT(rig.rows()[fault].qd_rad_s, 0.2);
  EXPECT_LT(rig.rows()[fault].torque_nm, 0.0);
  const std::size_t off = rig.find([](const CycleRow& r) { return !r.enable; }, fault);
  EXPECT_LE(off - fault, 2200U);
  RecordProperty("nan_drive_off_cycles", std::to_string(off - fault));
}

TEST(SimSupervisor, AFrozenFrameFaultsOnTheHundredthIdenticalFrame) {
  SimRig rig;
  slowRise(rig);
  rig.faulty.freeze_from = 300;
  rig.run(500);
  // Frames 300, 301, ... repeat frame 299: the 100th identical one is frame 399.
  EXPECT_EQ(rig.find(faulted), 399U);
  EXPECT_EQ(rig.status().fault, FaultCode::kSensorFrozen);
}

// One position sensor is not trusted alone (#16): the joint encoder freezes while the arm rises
// towards the upper end; the drive's motor position keeps counting, and the cross-check faults
// when they disagree by 2 deg for 5 frames, long before the arm reaches the hard limit. The
// frozen-frame rule would not: the pressures still change.
TEST(SimSupervisor, AFrozenAngleAloneFaultsOnTheMotorPositionBeforeTheHardLimit) {
  SimRig rig;
  constantTorque(rig, 0.3);  // 5.3 N m at the joint: the arm accelerates upwards
  rig.armAndStart();
  rig.faulty.angle_freeze_from = 200;
  rig.run(3000);
  const std::size_t fault = rig.find(faulted);
  ASSERT_LT(fault, rig.rows().size());
  EXPECT_EQ(rig.rows()[fault].fault, FaultCode::kPositionDisagreement);
  const double frozen_q = rig.rows()[199].q_rad;
  const double moved_deg = (rig.rows()[fault].q_rad - frozen_q) / kDeg;
  std::printf(
      "[figures] frozen angle: fault %zu cycles after the freeze, the arm %.2f deg on, %.1f deg "
      "before the hard limit\n",
      fault - 199, moved_deg, (rig.limits().range.hard_max_rad - rig.rows()[fault].q_rad) / kDeg);
  EXPECT_GT(moved_deg, 2.0);  // the 2 deg limit
  EXPECT_LT(moved_deg, 3.5);  // plus at most 5 frames of motion (2.91 measured)
  EXPECT_LT(rig.rows()[fault].q_rad, rig.limits().range.hard_max_rad);
  // Nothing moves the arm after the stop beyond the hard limit either.
  EXPECT_LT(maxOf(rig, fault, rig.rows().size(), [](const CycleRow& r) { return r.q_rad; }),
            rig.limits().range.hard_max_rad);
}

// Frozen per channel (#16): only bundle b's pressure sensor stops mid-session while both bundles'
// set-points keep moving (150 +/- 80 kPa at 0.5 Hz, alike, so that their torques nearly cancel)
// and the motor holds the arm in the free range: bundle a and the angle still change, so the
// whole-frame rule cannot see it. The fault comes once 100 frames of the frozen run demanded a
// change (|set-point - reading| >= 30 kPa): at most 100 frames plus the time the sine stays within
// 30 kPa of the frozen value, a third of its period near a peak (667 ms), so under 800 cycles.
TEST(SimSupervisor, AFrozenPressureBAloneFaultsWhileItsSetPointMoves) {
  SimRig rig;
  rig.handler.law = [](const SensorFrame& f, JointCommand& c) {
    const double t_s = static_cast<double>(f.sequence) * 1e-3;
    const JointSensors& s = f.joints[0];
    const double p_kpa = 150.0 + 80.0 * std::sin(2.0 * 3.14159265358979323846 * 0.5 * t_s);
    c.enable = true;
    c.motor_torque_nm = -1.0 * (s.q_rad - 235.0 * kDeg) - 0.002 * s.motor_velocity_rad_s;
    c.bundle_a = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, p_kpa};
    c.bundle_b = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, p_kpa};
  };
  rig.armAndStart();
  rig.run(1500);
  ASSERT_EQ(rig.find(faulted), rig.rows().size()) << "a fault before the freeze";
  const std::size_t freeze = rig.rows().size();
  rig.faulty.pb_freeze_from = static_cast<std::int64_t>(freeze);
  rig.run(2000);
  const std::size_t fault = rig.find(faulted);
  ASSERT_LT(fault, rig.rows().size());
  EXPECT_EQ(rig.rows()[fault].fault, FaultCode::kSensorFrozen);
  EXPECT_EQ(rig.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kPressureB));
  EXPECT_GE(fault - freeze, 100U);  // N frames of demand at least
  EXPECT_LT(fault - freeze, 800U);
  std::printf("[figures] frozen pressure b: fault %zu cycles after the freeze\n", fault - freeze);
  RecordProperty("frozen_pb_fault_cycles", std::to_string(fault - freeze));
}

// The hardware contact (#16): reported in the frame, it faults in the same cycle as the flag does,
// and a reset waits until it is released.
TEST(SimSupervisor, TheDevicesEmergencyStopContactFaultsInItsCycle) {
  SimRig rig;
  slowRise(rig);
  rig.run(100);
  rig.faulty.contact_from = static_cast<std::int64_t>(rig.rows().size());
  const std::size_t pressed = rig.rows().size();
  rig.run(2500);
  const std::size_t fault = rig.find(faulted);
  ASSERT_LT(fault, rig.rows().size());
  EXPECT_EQ(fault, pressed);
  EXPECT_EQ(rig.rows()[fault].fault, FaultCode::kEmergencyStop);
  rig.request(SupervisorRequest::kReset);
  rig.run(1);
  EXPECT_EQ(rig.status().state, SupervisorState::kFault);  // still pressed
  rig.faulty.contact_from = -1;
  rig.run(1);
  rig.request(SupervisorRequest::kReset);
  rig.run(1);
  EXPECT_EQ(rig.status().state, SupervisorState::kDisabled);
}

TEST(SimSupervisor, MissedReadsTripTheWatchdogOnTheThirdAndTheTorqueRampsOut) {
  SimRig rig;
  slowRise(rig);
  rig.faulty.missed_from = 300;
  rig.run(700);
  const std::size_t fault = rig.find(faulted);
  EXPECT_EQ(fault, 302U);
  EXPECT_EQ(rig.status().fault, FaultCode::kDeviceWatchdog);
  // No fresh velocity to brake on: the last torque (0.1 N m) ramps out at 3.9e-3 N m per cycle.
  const double slew =
      rig.limits().torque.motor_peak_nm * 1e-3 / rig.limits().safe_state.ramp_time_s;
  EXPECT_EQ(rig.rows()[fault].phase, SafeStatePhase::kRamp);
  EXPECT_NEAR(rig.rows()[fault].torque_nm, 0.1 - slew, 1e-9);
  const std::size_t off = rig.find([](const CycleRow& r) { return !r.enable; }, fault);
  EXPECT_EQ(off - fault, static_cast<std::size_t>(std::ceil(0.1 / slew)) - 1);
}

TEST(SimSupervisor, ReliefHoldsAMuscleBelowItsMaximumOnAnOverPressuredSupply) {
  RigOptions o;
  o.sim.pneumatics.gas.supply_pressure_kpa = 800.0;  // a regulator set too high
  SimRig rig(o);
  rig.plant.setJointLocked(0, true);
  rig.handler.law = [](const SensorFrame&, JointCommand& c) { c.bundle_b.inlet_opening = 1.0; };
  rig.armAndStart();
  rig.run(3000);
  EXPECT_EQ(rig.find(faulted), rig.rows().size());
  EXPECT_NE(rig.find([](const CycleRow& r) { return limited(r, SafetyLimit::kPressureReliefB); }),
            rig.rows().size());
  const double pb_max =
      maxOf(rig, 0, rig.rows().size(), [](const CycleRow& r) { return r.pb_kpa; });
  // Noise (0.3 kPa) and one cycle of filling (< 3 kPa) above the 600 kPa threshold.
  EXPECT_LT(pb_max, 605.0);
  EXPECT_GT(pb_max, 600.0);
}

/// The fastest motion the supervisor allows (the velocity limit) with the patient's arm in the
/// exoskeleton, balanced by bundle b, and an e-stop at 245 deg. Returns the e-stop's cycle.
std::size_t emergencyStopAtTheFastestMotion(SimRig& rig) {
  rig.plant.setHuman(0, {device::HumanMode::kPassiveArm});
  balancedConstantTorque(rig, rig.joint().loads.exoskeleton_with_arm, 0.6);
  rig.armAndStart();
  rig.runUntil([](const CycleRow& r) { return r.q_rad > 245.0 * kDeg; }, 3000);
  rig.emergencyStop();
  rig.run(1);
  return rig.rows().size() - 1;
}

RigOptions armAt200() {
  RigOptions o;
  o.load = device::LoadChoice::kExoskeletonWithArm;
  o.q0_deg = 200.0;
  const JointProfile j = defaultProfile().joints.at(0);
  o.pb0_kpa = testing::balancePbKpa(j, j.loads.exoskeleton_with_arm, 200.0 * kDeg);
  return o;
}

struct Excursion {
  double up_rad = 0.0;
  double down_rad = 0.0;
};

Excursion excursionAfter(const SimRig& rig, std::size_t from, std::size_t cycles) {
  Excursion e;
  const double q0 = rig.rows()[from].q_rad;
  for (std::size_t i = from; i < from + cycles && i < rig.rows().size(); ++i) {
    e.up_rad = std::max(e.up_rad, rig.rows()[i].q_rad - q0);
    e.down_rad = std::max(e.down_rad, q0 - rig.rows()[i].q_rad);
  }
  return e;
}

TEST(SimSupervisor, AfterAnEmergencyStopAtTheFastestMotionTheArmStaysWithinTheBound) {
  SimRig rig(armAt200());
  const std::size_t stop = emergencyStopAtTheFastestMotion(rig);
  const CycleRow& at = rig.rows()[stop];
  ASSERT_GT(at.qd_rad_s, 3.0);  // at the velocity limit
  EXPECT_EQ(at.state, SupervisorState::kFault);
  EXPECT_EQ(at.fault, FaultCode::kEmergencyStop);
  EXPECT_EQ(at.phase, SafeStatePhase::kBrake);
  // In the cycle that read the flag: full braking (joint limit, load driving the motor) and both
  // bundles closed on their air.
  EXPECT_NEAR(at.torque_nm, -14.0 * 0.89 / 20.0, 1e-9);
  EXPECT_EQ(at.bundle_a.mode, BundleCommandMode::kValves);
  EXPECT_EQ(at.bundle_b.inlet_opening + at.bundle_b.exhaust_opening, 0.0);
  rig.run(6000);
  // docs/safety.md, "The e-stop": from 245 deg at pi rad/s the brake stops the arm within 11 deg,
  // and it creeps, damped, onto the balance its held air gives it (234 deg) before the drive is
  // disabled; it never swings.
  const Excursion e = excursionAfter(rig, stop, 5000);
  EXPECT_LT(e.up_rad, 12.0 * kDeg);
  EXPECT_LT(e.down_rad, 13.0 * kDeg);
  const std::size_t off = rig.find([](const CycleRow& r) { return !r.enable; }, stop);
  EXPECT_LE(off - stop, 2200U);  // brake_time_s + ramp_time_s
  RecordProperty("estop_drive_off_cycles", std::to_string(off - stop));
  RecordProperty("estop_brake_up_deg", std::to_string(e.up_rad / kDeg));
  RecordProperty("estop_brake_down_deg", std::to_string(e.down_rad / kDeg));
}

TEST(SimSupervisor, AnEmergencyStopThatCutsTheMotorLetsTheArmSwingFarther) {
  // The alternative the e-stop does not use by default (docs/safety.md "The e-stop").
  SafetyLimits cut = defaultSafetyLimits(defaultProfile().joints.at(0));
  cut.safe_state.emergency_stop = EmergencyStopReaction::kCutMotor;
  SimRig rig(armAt200(), &cut);
  const std::size_t stop = emergencyStopAtTheFastestMotion(rig);
  EXPECT_FALSE(rig.rows()[stop].enable);
  rig.run(6000);
  const Excursion e = excursionAfter(rig, stop, 5000);
  EXPECT_GT(e.up_rad, 25.0 * kDeg);  // about 32 deg up, then swings of +-30 deg on the air spring
  RecordProperty("estop_cut_up_deg", std::to_string(e.up_rad / kDeg));
  RecordProperty("estop_cut_down_deg", std::to_string(e.down_rad / kDeg));
}

TEST(SimSupervisor, AfterTheHoldTimeTheBundlesVentAndTheArmSettlesSlowly) {
  SimRig rig(armAt200());
  const std::size_t stop = emergencyStopAtTheFastestMotion(rig);
  rig.run(20000);
  const std::size_t off = rig.find([](const CycleRow& r) { return !r.enable; }, stop);
  const std::size_t vent =
      rig.find([](const CycleRow& r) { return r.phase == SafeStatePhase::kVent; }, stop);
  ASSERT_LT(vent, rig.rows().size());
  EXPECT_NEAR(static_cast<double>(vent - off), 3000.0, 2.0);  // hold_time_s
  for (std::size_t i = stop; i < vent; ++i) {
    ASSERT_EQ(rig.rows()[i].bundle_b.exhaust_opening, 0.0) << i;
  }
  EXPECT_DOUBLE_EQ(rig.rows()[vent].bundle_b.exhaust_opening, 0.05);
  // Venting through 5 % of the exhaust the arm goes down slowly, and ends at rest low in its range.
  const double qd_max =
      maxOf(rig, vent, rig.rows().size(), [](const CycleRow& r) { return std::abs(r.qd_rad_s); });
  EXPECT_LT(qd_max, 0.5);
  RecordProperty("vent_max_speed_rad_s", std::to_string(qd_max));
  EXPECT_LT(rig.rows().back().q_rad, rig.rows()[vent].q_rad - 20.0 * kDeg);
}

TEST(SimSupervisor, AStopRequestBrakesTheArmThenReadyHoldsIt) {
  SimRig rig;
  constantTorque(rig, 0.3);
  rig.armAndStart();
  rig.run(150);  // moving up at the velocity limit
  ASSERT_GT(rig.rows().back().qd_rad_s, 2.5);
  rig.request(SupervisorRequest::kStop);
  rig.runUntil([](const CycleRow& r) { return r.state == SupervisorState::kReady; }, 3000);
  const std::size_t stop =
      rig.find([](const CycleRow& r) { return r.state == SupervisorState::kStopping; });
  const std::size_t ready =
      rig.find([](const CycleRow& r) { return r.state == SupervisorState::kReady; }, stop);
  ASSERT_LT(ready, rig.rows().size());
  EXPECT_EQ(rig.rows()[stop].phase, SafeStatePhase::kBrake);
  EXPECT_LT(rig.rows()[stop].torque_nm, 0.0);
  EXPECT_LE(ready - stop, 2200U);
  RecordProperty("stop_to_ready_cycles", std::to_string(ready - stop));
  EXPECT_FALSE(rig.handler.supervisor.controllerMayDrive());
  EXPECT_EQ(rig.find(faulted), rig.rows().size());
}

/// The deepest penetration past the soft limit when a constant motor torque drives the joint at
/// the velocity limit into the wall at one end, with `limits`; and whether anything faulted.
struct WallStop {
  double depth_rad = 0.0;
  double hold_depth_rad = 0.0;  ///< where it rests at the end
  bool faulted = false;
};

WallStop stopInTheWall(const SafetyLimits& limits, bool with_arm, double motor_torque_nm) {
  RigOptions o;
  const JointProfile j = defaultProfile().joints.at(0);
  const LoadParams load = with_arm ? j.loads.exoskeleton_with_arm : j.loads.exoskeleton;
  o.load = with_arm ? device::LoadChoice::kExoskeletonWithArm : device::LoadChoice::kExoskeleton;
  o.pb0_kpa = testing::balancePbKpa(j, load, o.q0_deg * kDeg);
  SimRig rig(o, &limits);
  balancedConstantTorque(rig, load, motor_torque_nm);
  rig.armAndStart();
  rig.run(3000);
  const RangeLimits& r = limits.range;
  WallStop w;
  for (const CycleRow& row : rig.rows()) {
    const double depth =
        motor_torque_nm > 0 ? row.q_rad - r.soft_max_rad : r.soft_min_rad - row.q_rad;
    w.depth_rad = std::max(w.depth_rad, depth);
    w.faulted = w.faulted || faulted(row);
  }
  const double q_end = rig.rows().back().q_rad;
  w.hold_depth_rad = motor_torque_nm > 0 ? q_end - r.soft_max_rad : r.soft_min_rad - q_end;
  return w;
}

// docs/safety.md, "Limits": the wall's soft onset against the linear wall it replaced (the same
// energy up to the hard limit). A constant motor torque drives the joint at the velocity limit into
// either end, the bare exoskeleton and with the patient's arm (bundle b balancing it). Measured:
// bare, +-0.3 / +-0.6 N m: soft onset 3.19 / 2.57 / 4.22 / 3.72 deg deep, linear 2.46 / 1.76 /
// 3.98 / 3.30 deg (the onset is weaker up to 4.8 deg: a moderate push rests up to 0.81 deg
// deeper); with the arm the damper stops it at the lower end, to the same depth within 0.01 deg
// (-0.3: 5.98, -0.6: 7.93 deg), and at the upper end the heavy arm reaches the hard limit with
// either wall, where the hard-limit fault acts.
TEST(SimSupervisor, TheSoftOnsetWallStopsWhatTheLinearWallStoppedAtMostADegreeDeeper) {
  const SafetyLimits soft = defaultSafetyLimits(defaultProfile().joints.at(0));
  SafetyLimits linear = soft;
  linear.range.wall_onset_rad = 0.0;
  linear.range.wall_stiffness_nm_per_rad = 14.0 / (9.0 * kDeg);
  for (const bool arm : {false, true}) {
    for (const double tau : {0.3, -0.3, 0.6, -0.6}) {
      const WallStop a = stopInTheWall(soft, arm, tau);
      const WallStop b = stopInTheWall(linear, arm, tau);
      SCOPED_TRACE(::testing::Message()
                   << "arm " << arm << ", motor torque " << tau << " N m: soft onset "
                   << a.depth_rad / kDeg << " deg, linear " << b.depth_rad / kDeg << " deg");
      EXPECT_EQ(a.faulted, b.faulted);
      EXPECT_LT(a.depth_rad, b.depth_rad + 1.0 * kDeg);
      if (!a.faulted) {
        EXPECT_LT(a.depth_rad, 9.0 * kDeg);  // stopped before the hard limit
        EXPECT_GT(a.hold_depth_rad, 0.0);    // and held in the wall
      }
      if (arm) {
        EXPECT_NEAR(a.depth_rad, b.depth_rad, 0.05 * kDeg);  // the damper did it
      }
    }
  }
  // Without the arm nothing reaches the hard limit; with it, the upper end does for both walls.
  EXPECT_FALSE(stopInTheWall(soft, false, 0.6).faulted);
  EXPECT_TRUE(stopInTheWall(soft, true, 0.6).faulted);
}

}  // namespace
}  // namespace hybridarm::core
