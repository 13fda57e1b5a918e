// The state machine: transitions, what each state sends, latching and reset, the e-stop path
// and the safe-state sequence with its timing in cycles (1 kHz).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/safety/synthetic_cycle.h"

namespace hybridarm::core {
namespace {

using testing::motorFrame;
using testing::passiveFrame;
using testing::SyntheticBench;

bool closedValves(const JointCommand& c) {
  return c.bundle_a.mode == BundleCommandMode::kValves && c.bundle_a.inlet_opening == 0.0 &&
         c.bundle_a.exhaust_opening == 0.0 && c.bundle_b.mode == BundleCommandMode::kValves &&
         c.bundle_b.inlet_opening == 0.0 && c.bundle_b.exhaust_opening == 0.0;
}

TEST(SupervisorState, StartsDisabledWithTheDriveOffAndImposesItOnTheController) {
  SyntheticBench b;
  const CommandFrame out = b.step(motorFrame(0.5));
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  EXPECT_FALSE(b.supervisor.controllerMayDrive());
  EXPECT_FALSE(out.joints[0].enable);
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.0);
  EXPECT_TRUE(closedValves(out.joints[0]));
}

TEST(SupervisorState, ArmNeedsSettledSensors) {
  SyntheticBench b;
  b.run(3);
  b.supervisor.request(SupervisorRequest::kArm);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  const SupervisorEvent* e = b.findEvent(SupervisorEventKind::kRequestRejected);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->request, SupervisorRequest::kArm);
  EXPECT_EQ(e->detail, static_cast<std::uint32_t>(RejectReason::kSensorsNotSettled));
  b.run(10);
  b.supervisor.request(SupervisorRequest::kArm);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kReady);
  const SupervisorEvent* s = b.findEvent(SupervisorEventKind::kStateChanged);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->from, SupervisorState::kDisabled);
  EXPECT_EQ(s->to, SupervisorState::kReady);
  EXPECT_EQ(s->request, SupervisorRequest::kArm);
}

TEST(SupervisorState, ReadyHoldsDriveOffValvesClosedThenStartPassesTheCommand) {
  SyntheticBench b;
  b.run(20);
  b.supervisor.request(SupervisorRequest::kArm);
  CommandFrame out = b.step(motorFrame(0.3));
  EXPECT_EQ(b.state(), SupervisorState::kReady);
  EXPECT_FALSE(out.joints[0].enable);
  EXPECT_TRUE(closedValves(out.joints[0]));
  // Ready holds for ever: no venting.
  b.run(5000);
  out = b.step();
  EXPECT_EQ(b.status().phase, SafeStatePhase::kHold);
  EXPECT_TRUE(closedValves(out.joints[0]));
  b.supervisor.request(SupervisorRequest::kStart);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  EXPECT_TRUE(b.supervisor.controllerMayDrive());
  out = b.step(motorFrame(0.3));
  EXPECT_TRUE(out.joints[0].enable);
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.3);
  EXPECT_EQ(b.status().active_limits, 0U);
}

TEST(SupervisorState, StopRampsTheTorqueToZeroThenReady) {
  SyntheticBench b;
  b.armAndStart();
  const double tau = 0.65;
  (void)b.step(motorFrame(tau));
  b.supervisor.request(SupervisorRequest::kStop);
  CommandFrame out = b.step(motorFrame(tau));
  EXPECT_EQ(b.state(), SupervisorState::kStopping);
  EXPECT_FALSE(b.supervisor.controllerMayDrive());
  // Slew = 0.7865 N m / 200 cycles = 3.93e-3 N m per cycle; the first step is already one slew
  // down.
  const double slew = b.supervisor.limits().torque.motor_peak_nm * 1e-3 / 0.2;
  EXPECT_NEAR(out.joints[0].motor_torque_nm, tau - slew, 1e-12);
  int cycles = 1;
  while (b.state() == SupervisorState::kStopping && cycles < 1000) {
    out = b.step(motorFrame(tau));
    ++cycles;
    EXPECT_TRUE(closedValves(out.joints[0]));
  }
  // ceil(0.65 / 3.93e-3) = 166 cycles, the last one disables the drive.
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(tau / slew)));
  EXPECT_EQ(b.state(), SupervisorState::kReady);
  EXPECT_FALSE(out.joints[0].enable);
}

TEST(SupervisorState, StopWinsOverAStartInTheSameCycle) {
  SyntheticBench b;
  b.run(20);
  b.supervisor.request(SupervisorRequest::kArm);
  (void)b.step();
  b.supervisor.request(SupervisorRequest::kStart);
  b.supervisor.request(SupervisorRequest::kStop);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kReady);
  const SupervisorEvent* e = b.findEvent(SupervisorEventKind::kRequestRejected);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->detail, static_cast<std::uint32_t>(RejectReason::kSupersededByStop));
}

TEST(SupervisorState, DisarmHoldsThenVentsSlowly) {
  SyntheticBench b;
  b.run(20);
  b.supervisor.request(SupervisorRequest::kArm);
  (void)b.step();
  b.supervisor.request(SupervisorRequest::kDisarm);
  CommandFrame out = b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  int hold = 1;
  while (b.status().phase == SafeStatePhase::kHold && hold < 10000) {
    EXPECT_TRUE(closedValves(out.joints[0]));
    out = b.step();
    ++hold;
  }
  EXPECT_NEAR(hold, 3001, 1);  // hold_time_s = 3 s
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.exhaust_opening, 0.05);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.exhaust_opening, 0.05);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.inlet_opening, 0.0);
}

TEST(SupervisorState, StartIsRefusedOutsideTheHardLimitsAndWhenMovingFast) {
  SyntheticBench b;
  b.frame.joints[0].q_rad = b.supervisor.limits().range.hard_min_rad - 0.001;
  b.run(20);
  b.supervisor.request(SupervisorRequest::kArm);
  (void)b.step();
  ASSERT_EQ(b.state(), SupervisorState::kReady);  // arming does not need the hard range
  b.supervisor.request(SupervisorRequest::kStart);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kReady);
  const SupervisorEvent* e = b.findEvent(SupervisorEventKind::kRequestRejected);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->detail, static_cast<std::uint32_t>(RejectReason::kOutsideHardLimits));
  // Moving at 4 rad/s (above the 3.14 rad/s limit) in mid-range.
  b.frame.joints[0].q_rad = 4.0;
  b.run(3);  // a 4 - 3.17 rad step is a sensor jump: a fault; reset and try again while moving
  ASSERT_EQ(b.state(), SupervisorState::kFault);
  b.run(5);
  b.supervisor.request(SupervisorRequest::kReset);
  (void)b.step();
  ASSERT_EQ(b.state(), SupervisorState::kDisabled);
  b.moveAt(4.0, 20);
  b.supervisor.request(SupervisorRequest::kArm);
  b.moveAt(4.0, 1);
  ASSERT_EQ(b.state(), SupervisorState::kReady);
  b.supervisor.request(SupervisorRequest::kStart);
  b.moveAt(4.0, 1);
  EXPECT_EQ(b.state(), SupervisorState::kReady);
  e = b.findEvent(SupervisorEventKind::kRequestRejected);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->detail, static_cast<std::uint32_t>(RejectReason::kTooFast));
}

SafetyLimits cutOnEmergencyStop() {
  SafetyLimits l = defaultSafetyLimits(testing::j2());
  l.safe_state.emergency_stop = EmergencyStopReaction::kCutMotor;
  return l;
}

TEST(SupervisorState, EmergencyStopConfiguredToCutDisablesTheDriveInTheSameCycle) {
  SyntheticBench b(cutOnEmergencyStop());
  b.armAndStart();
  CommandFrame out = b.step(motorFrame(0.6));
  ASSERT_TRUE(out.joints[0].enable);
  b.emergency_stop = true;
  out = b.step(motorFrame(0.6));
  // Detection and reaction in the cycle that read the flag: the command leaving this cycle.
  EXPECT_EQ(b.state(), SupervisorState::kFault);
  EXPECT_EQ(b.status().fault, FaultCode::kEmergencyStop);
  EXPECT_FALSE(out.joints[0].enable);
  EXPECT_DOUBLE_EQ(out.joints[0].motor_torque_nm, 0.0);
  EXPECT_TRUE(closedValves(out.joints[0]));
}

TEST(SupervisorState, EmergencyStopBrakesAMovingJointThenRampsAndLatches) {
  SyntheticBench b;
  b.armAndStart();
  b.frame.joints[0].motor_velocity_rad_s = 20.0 * 2.0;  // the drive sees the joint at 2 rad/s
  CommandFrame out = b.step(motorFrame(0.6));
  ASSERT_TRUE(out.joints[0].enable);
  b.emergency_stop = true;
  out = b.step(motorFrame(0.6));
  EXPECT_EQ(b.state(), SupervisorState::kFault);
  EXPECT_EQ(b.status().fault, FaultCode::kEmergencyStop);
  EXPECT_EQ(b.status().phase, SafeStatePhase::kBrake);
  EXPECT_TRUE(closedValves(out.joints[0]));
  // The damper at 2 rad/s: -14 x 2 = -28 N m, saturated at the joint limit -14 N m; the load
  // drives the motor (C = eta): -14 x 0.89 / 20 = -0.623 N m, in the cycle that read the flag.
  EXPECT_NEAR(out.joints[0].motor_torque_nm, -14.0 * 0.89 / 20.0, 1e-9);
  EXPECT_TRUE(b.sawEvent(SupervisorEventKind::kFaultLatched));
  EXPECT_EQ(b.status().counters.faults, 1U);
  // The joint comes to rest: the ramp takes the brake's torque to zero, then the drive is off.
  b.frame.joints[0].motor_velocity_rad_s = 0.0;
  int cycles = 0;
  while (out.joints[0].enable && cycles < 1000) {
    out = b.step(motorFrame(0.6));
    ++cycles;
  }
  EXPECT_LE(cycles, 200);  // ramp_time_s from the peak
  // Latched: releasing the flag is not enough.
  b.emergency_stop = false;
  b.run(100, motorFrame(0.6));
  EXPECT_EQ(b.state(), SupervisorState::kFault);
  EXPECT_EQ(b.status().fault, FaultCode::kEmergencyStop);
}

TEST(SupervisorState, EmergencyStopAtRestRampsTheLastTorqueWithinTheRampTime) {
  SyntheticBench b;
  b.armAndStart();
  (void)b.step(motorFrame(0.6));
  b.emergency_stop = true;
  CommandFrame out = b.step(motorFrame(0.6));
  const double slew = b.supervisor.limits().torque.motor_peak_nm * 1e-3 / 0.2;
  EXPECT_NEAR(out.joints[0].motor_torque_nm, 0.6 - slew, 1e-12);  // still: no brake, no jolt
  int cycles = 1;
  while (out.joints[0].enable && cycles < 1000) {
    out = b.step();
    ++cycles;
  }
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(0.6 / slew)));  // 153 cycles
}

TEST(SupervisorState, ResetOnlyAfterTheEmergencyStopIsReleased) {
  SyntheticBench b;
  b.armAndStart();
  b.emergency_stop = true;
  (void)b.step();
  b.supervisor.request(SupervisorRequest::kReset);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kFault);
  const SupervisorEvent* e = b.findEvent(SupervisorEventKind::kRequestRejected);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->fault, FaultCode::kEmergencyStop);
  EXPECT_EQ(e->detail, static_cast<std::uint32_t>(RejectReason::kConditionActive));
  b.emergency_stop = false;
  b.supervisor.request(SupervisorRequest::kReset);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  EXPECT_EQ(b.status().fault, FaultCode::kNone);
  // Reset leads to Disabled, never straight back to driving.
  EXPECT_FALSE(b.supervisor.controllerMayDrive());
}

TEST(SupervisorState, EmergencyStopInAnyStateLatchesAFault) {
  for (int which = 0; which < 3; ++which) {
    SyntheticBench b;
    b.run(20);
    if (which >= 1) {
      b.supervisor.request(SupervisorRequest::kArm);
      (void)b.step();
    }
    double before_nm = 0.0;
    if (which == 2) {
      b.supervisor.request(SupervisorRequest::kStart);
      (void)b.step(motorFrame(0.5));
      b.supervisor.request(SupervisorRequest::kStop);
      before_nm = b.step(motorFrame(0.5)).joints[0].motor_torque_nm;
      ASSERT_EQ(b.state(), SupervisorState::kStopping);
    }
    b.emergency_stop = true;
    const CommandFrame out = b.step(motorFrame(0.5));
    EXPECT_EQ(b.state(), SupervisorState::kFault) << which;
    EXPECT_EQ(out.joints[0].enable, which == 2) << which;  // a stop's ramp goes on
    EXPECT_LT(out.joints[0].motor_torque_nm, before_nm + 1e-12) << which;
  }
}

TEST(SupervisorState, FaultRampsFromTheLastTorqueHoldsThenVents) {
  SyntheticBench b;
  b.armAndStart();
  const double tau = -0.5;
  (void)b.step(motorFrame(tau));
  b.read_status = ExchangeStatus::kFault;  // a ramp-class fault
  CommandFrame out = b.step(motorFrame(0.7));
  b.read_status = ExchangeStatus::kOk;
  EXPECT_EQ(b.status().fault, FaultCode::kDeviceLink);
  const double slew = b.supervisor.limits().torque.motor_peak_nm * 1e-3 / 0.2;
  EXPECT_TRUE(out.joints[0].enable);
  EXPECT_NEAR(out.joints[0].motor_torque_nm, tau + slew,
              1e-12);  // from the last sent, not the new 0.7
  int ramp = 1;
  while (out.joints[0].enable && ramp < 1000) {
    out = b.step(motorFrame(0.7));
    ++ramp;
    EXPECT_TRUE(closedValves(out.joints[0]));
  }
  EXPECT_EQ(ramp, static_cast<int>(std::ceil(0.5 / slew)));  // 128 cycles, < 200 (ramp_time_s)
  int hold = 0;
  while (b.status().phase == SafeStatePhase::kHold && hold < 10000) {
    out = b.step();
    ++hold;
  }
  EXPECT_NEAR(hold, 3000, 1);
  EXPECT_EQ(b.status().phase, SafeStatePhase::kVent);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_b.exhaust_opening, 0.05);
  EXPECT_EQ(b.state(), SupervisorState::kFault);
}

TEST(SupervisorState, EmergencyStopConfiguredToCutCutsAFaultRamp) {
  SyntheticBench b(cutOnEmergencyStop());
  b.armAndStart();
  (void)b.step(motorFrame(0.7));
  b.read_status = ExchangeStatus::kFault;
  CommandFrame out = b.step();
  b.read_status = ExchangeStatus::kOk;
  ASSERT_TRUE(out.joints[0].enable);
  out = b.step();
  ASSERT_TRUE(out.joints[0].enable);
  b.emergency_stop = true;
  out = b.step();
  EXPECT_FALSE(out.joints[0].enable);
  EXPECT_EQ(b.status().fault, FaultCode::kDeviceLink);  // the first fault stays the latched one
}

TEST(SupervisorState, EventsAreNumberedAndCounted) {
  SyntheticBench b;
  b.run(20);
  const std::uint64_t before = b.status().event_count;
  b.supervisor.request(SupervisorRequest::kArm);
  (void)b.step();
  ASSERT_EQ(b.status().events_this_cycle, 1U);
  EXPECT_EQ(b.status().events[0].sequence, before + 1);
  EXPECT_EQ(b.status().events[0].cycle, b.cycle() - 1);
  (void)b.step();
  EXPECT_EQ(b.status().events_this_cycle, 0U);
  EXPECT_EQ(b.status().event_count, before + 1);
}

TEST(SupervisorState, JointsItDoesNotSuperviseAreWithheld) {
  SyntheticBench b;
  b.armAndStart();
  CommandFrame c = motorFrame(0.2);
  c.joint_count = 2;
  c.joints[1].enable = true;
  c.joints[1].motor_torque_nm = 0.5;
  c.joints[1].bundle_b.inlet_opening = 1.0;
  const CommandFrame out = b.step(c);
  EXPECT_FALSE(out.joints[1].enable);
  EXPECT_DOUBLE_EQ(out.joints[1].bundle_b.inlet_opening, 0.0);
  EXPECT_TRUE(out.joints[0].enable);
  EXPECT_NE(b.status().active_limits & limitBit(SafetyLimit::kUnsupervisedJoint), 0U);
}

}  // namespace
}  // namespace hybridarm::core
