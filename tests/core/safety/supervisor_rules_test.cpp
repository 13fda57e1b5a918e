// Every fault rule triggered with synthetic frames: the cycle it latches in, the fault code and
// detail, the reaction, and what must clear before a reset is accepted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/core/safety/synthetic_cycle.h"

namespace hybridarm::core {
namespace {

using testing::motorFrame;
using testing::passiveFrame;
using testing::SyntheticBench;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Running, then `n` cycles until the fault; returns how many cycles it took (0: the first).
template <typename Inject>
int cyclesToFault(SyntheticBench& b, Inject inject, int max_cycles,
                  const CommandFrame& c = motorFrame(0.2)) {
  for (int i = 0; i < max_cycles; ++i) {
    inject(b, i);
    (void)b.step(c);
    if (b.state() == SupervisorState::kFault) return i;
  }
  return -1;
}

void expectReset(SyntheticBench& b, bool accepted) {
  b.supervisor.request(SupervisorRequest::kReset);
  (void)b.step();
  EXPECT_EQ(b.state(), accepted ? SupervisorState::kDisabled : SupervisorState::kFault);
}

TEST(SupervisorRules, NonFiniteAngleFaultsInTheSameCycle) {
  SyntheticBench b;
  b.armAndStart();
  const int k = cyclesToFault(
      b, [](SyntheticBench& s, int) { s.frame.joints[0].q_rad = kNaN; }, 10);
  EXPECT_EQ(k, 0);
  EXPECT_EQ(b.status().fault, FaultCode::kSensorInvalid);
  EXPECT_EQ(b.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kAngle));
  expectReset(b, false);  // still NaN
  b.frame.joints[0].q_rad = 4.1;
  b.run(1);  // close to the last finite angle (mid-range, 4.1015 rad): no jump
  expectReset(b, true);
}

TEST(SupervisorRules, NonFinitePressureOrDriveValueFaults) {
  SyntheticBench b;
  b.armAndStart();
  b.frame.joints[0].pb_kpa = std::numeric_limits<double>::infinity();
  (void)b.step(motorFrame(0.2));
  EXPECT_EQ(b.status().fault, FaultCode::kSensorInvalid);
  EXPECT_EQ(b.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kPressureB));
  SyntheticBench d;
  d.armAndStart();
  d.frame.joints[0].motor_torque_actual_nm = kNaN;
  (void)d.step(motorFrame(0.2));
  EXPECT_EQ(d.status().fault, FaultCode::kSensorInvalid);
  EXPECT_EQ(d.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kDrive));
}

TEST(SupervisorRules, MissingJointFaults) {
  SyntheticBench b;
  b.frame.joint_count = 0;
  (void)b.step();
  EXPECT_EQ(b.status().fault, FaultCode::kSensorInvalid);
  EXPECT_EQ(b.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kJointMissing));
}

TEST(SupervisorRules, OutOfRangeReadingsFault) {
  SyntheticBench b;
  b.run(20);
  // 5 deg beyond the lower end stop is beyond what the mechanics allow. Set it in steps that are
  // not jumps, so that only the range rule can act.
  const double q_min = testing::j2().params.geometry.range_min_rad -
                       b.supervisor.limits().plausibility.angle_margin_rad;
  while (b.frame.joints[0].q_rad > q_min + 0.02) {
    b.frame.joints[0].q_rad -= 0.02;
    (void)b.step();
    ASSERT_NE(b.state(), SupervisorState::kFault) << b.frame.joints[0].q_rad;
  }
  b.frame.joints[0].q_rad = q_min - 1e-6;
  (void)b.step();
  EXPECT_EQ(b.status().fault, FaultCode::kSensorOutOfRange);
  EXPECT_EQ(b.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kAngle));
  SyntheticBench p;
  p.dither = false;
  p.frame.joints[0].pa_kpa = -49.0;
  p.run(5);
  EXPECT_EQ(p.state(), SupervisorState::kDisabled);
  p.frame.joints[0].pa_kpa = -51.0;  // more vacuum than a closed, stretched muscle makes
  (void)p.step();
  EXPECT_EQ(p.status().fault, FaultCode::kSensorOutOfRange);
  EXPECT_EQ(p.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kPressureA));
}

TEST(SupervisorRules, ImpossibleJumpsFault) {
  SyntheticBench b;
  b.run(20);  // Disabled: a fast arm is no fault there, so only the jump rule can act
  // 50 rad/s x 1 ms = 0.05 rad per frame is the most an angle may change.
  b.frame.joints[0].q_rad += 0.049;
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  b.frame.joints[0].q_rad -= 0.049;
  (void)b.step();
  // A lost frame (sequence + 2) allows twice the change.
  b.frame.sequence += 1;
  b.frame.joints[0].q_rad += 0.09;
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  b.frame.joints[0].q_rad += 0.051;
  (void)b.step();
  EXPECT_EQ(b.status().fault, FaultCode::kSensorJump);
  EXPECT_EQ(b.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kAngle));
  // The jump is a property of one pair of frames: the next consistent frame clears it.
  expectReset(b, true);
  // Pressure: 50 MPa/s x 1 ms = 50 kPa per frame.
  SyntheticBench p;
  p.run(20);
  p.frame.joints[0].pb_kpa += 60.0;
  (void)p.step();
  EXPECT_EQ(p.status().fault, FaultCode::kSensorJump);
  EXPECT_EQ(p.status().fault_detail, static_cast<std::uint32_t>(SensorChannel::kPressureB));
}

TEST(SupervisorRules, FrozenSensorsFaultAfterNCyclesWhileTheMotorIsCommanded) {
  SyntheticBench b;
  b.armAndStart();
  b.dither = false;
  // Identical readings with the motor idle are no evidence: a still arm at steady pressure.
  b.run(500, passiveFrame());
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  // With the motor commanded (>= 0.05 N m): the 100th identical frame latches the fault. The
  // first commanded cycle only sends the torque; the frames after it count.
  const int k = cyclesToFault(
      b, [](SyntheticBench&, int) {}, 500, motorFrame(0.2));
  EXPECT_EQ(k, 100);
  EXPECT_EQ(b.status().fault, FaultCode::kSensorFrozen);
  // Cleared only when a reading changes.
  b.run(50);
  expectReset(b, false);
  b.frame.joints[0].pa_kpa += 0.25;
  b.run(1);
  expectReset(b, true);
}

TEST(SupervisorRules, StaleFramesFaultAfterNSuccessfulReads) {
  SyntheticBench b;
  b.armAndStart();
  b.advance_sequence = false;
  const int k = cyclesToFault(
      b, [](SyntheticBench&, int) {}, 10);
  EXPECT_EQ(k, 2);  // the 3rd read without a new sequence
  EXPECT_EQ(b.status().fault, FaultCode::kSensorStale);
  EXPECT_EQ(b.status().counters.stale_frames, 3U);
  expectReset(b, false);
  b.advance_sequence = true;
  expectReset(b, true);
}

TEST(SupervisorRules, MissedOrLateExchangesInARowTripTheWatchdog) {
  SyntheticBench b;
  b.armAndStart();
  b.advance_sequence = false;  // a missed read keeps the previous frame
  b.read_status = ExchangeStatus::kMissed;
  (void)b.step(motorFrame(0.2));
  b.read_status = ExchangeStatus::kOk;
  b.write_status = ExchangeStatus::kLate;
  (void)b.step(motorFrame(0.2));
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  b.advance_sequence = true;
  b.write_status = ExchangeStatus::kOk;
  b.run(1, motorFrame(0.2));  // a good exchange breaks the run
  for (int i = 0; i < 10; ++i) {
    b.read_status = (i % 2 == 0) ? ExchangeStatus::kMissed : ExchangeStatus::kOk;
    b.advance_sequence = i % 2 != 0;
    (void)b.step(motorFrame(0.2));
  }
  EXPECT_EQ(b.state(), SupervisorState::kRunning);  // alternating never makes 3 in a row
  b.advance_sequence = false;
  b.read_status = ExchangeStatus::kMissed;
  const int k = cyclesToFault(
      b, [](SyntheticBench&, int) {}, 10);
  EXPECT_EQ(k, 2);  // the 3rd in a row
  EXPECT_EQ(b.status().fault, FaultCode::kDeviceWatchdog);
  EXPECT_GE(b.status().counters.missed_exchanges, 8U);
  EXPECT_EQ(b.status().counters.late_exchanges, 1U);
  expectReset(b, false);
  b.read_status = ExchangeStatus::kOk;
  b.advance_sequence = true;
  expectReset(b, true);
}

TEST(SupervisorRules, LinkFaultLatchesAtOnce) {
  SyntheticBench b;
  b.armAndStart();
  b.write_status = ExchangeStatus::kFault;
  (void)b.step(motorFrame(0.2));
  EXPECT_EQ(b.status().fault, FaultCode::kDeviceLink);
}

TEST(SupervisorRules, OverrunsInARowOrOneLongGapFault) {
  SyntheticBench b;
  b.armAndStart();
  b.skip_next = 1;
  (void)b.step(motorFrame(0.2));
  b.skip_next = 2;
  (void)b.step(motorFrame(0.2));
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  b.run(1, motorFrame(0.2));  // on time: the run restarts
  for (int i = 0; i < 2; ++i) {
    b.skip_next = 1;
    (void)b.step(motorFrame(0.2));
  }
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  b.skip_next = 1;
  (void)b.step(motorFrame(0.2));  // 3rd in a row
  EXPECT_EQ(b.status().fault, FaultCode::kCycleTiming);
  EXPECT_EQ(b.status().counters.skipped_deadlines, 1U + 2U + 3U);
  expectReset(b, true);  // the reset cycle is on time
  SyntheticBench g;
  g.armAndStart();
  g.skip_next = 10;
  (void)g.step(motorFrame(0.2));
  EXPECT_EQ(g.status().fault, FaultCode::kCycleTiming);
}

TEST(SupervisorRules, DriveFaultLatchesWithItsErrorCode) {
  SyntheticBench b;
  b.armAndStart();
  b.frame.joints[0].drive_state = DriveState::kFault;
  b.frame.joints[0].drive_error_code = 0x2310;  // CiA 402: continuous over-current
  const CommandFrame out = b.step(motorFrame(0.4));
  EXPECT_EQ(b.status().fault, FaultCode::kDriveFault);
  EXPECT_EQ(b.status().fault_detail, 0x2310U);
  EXPECT_FALSE(out.joints[0].enable);  // cut at once, no ramp
  expectReset(b, false);
  b.frame.joints[0].drive_state = DriveState::kDisabled;
  expectReset(b, true);
}

TEST(SupervisorRules, ADriveThatDoesNotFollowIsCutAfterNCycles) {
  SyntheticBench b;
  b.armAndStart();
  const double peak = b.supervisor.limits().torque.motor_peak_nm;
  b.frame.joints[0].drive_state = DriveState::kEnabled;
  b.frame.joints[0].motor_torque_actual_nm = 1.05 * peak;  // within the 10 % margin
  b.run(50, motorFrame(0.2));
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  b.frame.joints[0].motor_torque_actual_nm = 1.15 * peak;
  const int k = cyclesToFault(
      b, [](SyntheticBench&, int) {}, 50);
  EXPECT_EQ(k, 9);  // the 10th cycle in a row
  EXPECT_EQ(b.status().fault, FaultCode::kDriveNotFollowing);
  // Enabled although the supervisor disabled it.
  SyntheticBench e;
  e.run(20);
  e.frame.joints[0].drive_state = DriveState::kEnabled;
  const int j = cyclesToFault(
      e, [](SyntheticBench&, int) {}, 50, passiveFrame());
  EXPECT_EQ(j, 9);
  EXPECT_EQ(e.status().fault, FaultCode::kDriveNotFollowing);
}

TEST(SupervisorRules, OverPressureAboveTheMarginFaults) {
  SyntheticBench b;
  b.dither = false;
  b.run(20);
  // Raise pa in plausible steps to 655 kPa: relief acts above 600, no fault up to 660.
  while (b.frame.joints[0].pa_kpa < 640.0) {
    b.frame.joints[0].pa_kpa += 40.0;
    (void)b.step();
  }
  b.frame.joints[0].pa_kpa = 655.0;
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
  EXPECT_NE(b.status().active_limits & limitBit(SafetyLimit::kPressureReliefA), 0U);
  b.frame.joints[0].pa_kpa = 661.0;
  const CommandFrame out = b.step();
  EXPECT_EQ(b.status().fault, FaultCode::kOverPressure);
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.exhaust_opening,
                   1.0);  // relief goes on in the safe state
  EXPECT_DOUBLE_EQ(out.joints[0].bundle_a.inlet_opening, 0.0);
  expectReset(b, false);
  b.frame.joints[0].pa_kpa = 630.0;
  expectReset(b, true);  // back under the fault threshold; relief continues until < 580
  EXPECT_NE(b.status().active_limits & limitBit(SafetyLimit::kPressureReliefA), 0U);
}

TEST(SupervisorRules, InvalidControllerCommandFaultsAndIsNotSent) {
  SyntheticBench b;
  b.armAndStart();
  (void)b.step(motorFrame(0.3));
  CommandFrame bad = motorFrame(std::nan(""));
  CommandFrame out = b.step(bad);
  EXPECT_EQ(b.status().fault, FaultCode::kControllerOutput);
  EXPECT_TRUE(std::isfinite(out.joints[0].motor_torque_nm));
  EXPECT_LT(out.joints[0].motor_torque_nm, 0.3);  // ramping from the last good command
  expectReset(b, true);  // the controller is passive now: its command is well formed again
  SyntheticBench m;
  m.armAndStart();
  CommandFrame mode = motorFrame(0.1);
  mode.joints[0].bundle_a.mode = static_cast<BundleCommandMode>(7);
  (void)m.step(mode);
  EXPECT_EQ(m.status().fault, FaultCode::kControllerOutput);
  // Outside Running the controller's command is replaced anyway, and not judged.
  SyntheticBench d;
  d.run(5, bad);
  EXPECT_EQ(d.state(), SupervisorState::kDisabled);
}

TEST(SupervisorRules, TheFirstOfSimultaneousConditionsIsLatchedAndAllAreKept) {
  SyntheticBench b;
  b.armAndStart();
  b.emergency_stop = true;
  b.frame.joints[0].pa_kpa = kNaN;
  (void)b.step();
  EXPECT_EQ(b.status().fault, FaultCode::kEmergencyStop);
  EXPECT_NE(b.status().fault_conditions & faultBit(FaultCode::kSensorInvalid), 0U);
  const SupervisorEvent* e = b.findEvent(SupervisorEventKind::kFaultLatched);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->fault, FaultCode::kEmergencyStop);
  EXPECT_EQ(e->limits, b.status().fault_conditions);
}

}  // namespace
}  // namespace hybridarm::core

namespace hybridarm::core {
namespace {

using testing::motorFrame;
using testing::SyntheticBench;

CommandFrame valveFrame(double inlet_b, double exhaust_a = 0.0) {
  CommandFrame f = motorFrame(0.1);
  f.joints[0].bundle_b.inlet_opening = inlet_b;
  f.joints[0].bundle_a.exhaust_opening = exhaust_a;
  return f;
}

TEST(SupervisorRules, ValvesThatKeepWorkingWhileTheJointIsStillFault) {
  // Rule 16: 1 % inlet opening all the time (10 ms of full opening per second; the limit is 3 ms)
  // on a still joint: judged after 3 s of stillness, then three windows of 1 s above the limit.
  SyntheticBench b;
  b.armAndStart();
  int cycles = -1;
  for (int i = 0; i < 8000 && cycles < 0; ++i) {
    (void)b.step(valveFrame(0.01));
    if (b.state() == SupervisorState::kFault) cycles = i;
  }
  ASSERT_GE(cycles, 0) << "no fault";
  EXPECT_EQ(b.status().fault, FaultCode::kPneumaticHold);
  EXPECT_EQ(b.status().fault_detail, 2U) << "bundle b";
  EXPECT_GE(cycles, 5900);
  EXPECT_LE(cycles, 6100);  // docs/safety.md: 3 s of stillness + 3 windows
  // Not a blocking condition: the controller is passive after the reset.
  b.supervisor.request(SupervisorRequest::kReset);
  (void)b.step();
  EXPECT_EQ(b.state(), SupervisorState::kDisabled);
}

TEST(SupervisorRules, ValveWorkWhileMovingOrInShortBurstsIsNoFault) {
  // Moving: the volumes change and the loop works; rule 16 does not judge.
  SyntheticBench moving;
  moving.armAndStart();
  for (int i = 0; i < 8000; ++i) {
    moving.frame.joints[0].q_rad += 0.1 * 1e-3 * ((i / 500) % 2 == 0 ? 1.0 : -1.0);  // 0.1 rad/s
    (void)moving.step(valveFrame(0.2, 0.2));
  }
  EXPECT_EQ(moving.state(), SupervisorState::kRunning) << technicalName(moving.status().fault);
  // Still, but set-point changes: 0.3 s of a fully open inlet every 3 s, quiet in between; one
  // that straddles two windows makes two windows in a row, never three.
  SyntheticBench still;
  still.armAndStart();
  for (int i = 0; i < 15000; ++i) (void)still.step(valveFrame(i % 3000 < 300 ? 1.0 : 0.0));
  EXPECT_EQ(still.state(), SupervisorState::kRunning) << technicalName(still.status().fault);
  for (int i = 0; i < 15000; ++i) {
    (void)still.step(valveFrame((i + 850) % 3000 < 300 ? 1.0 : 0.0));  // straddling
  }
  EXPECT_EQ(still.state(), SupervisorState::kRunning) << technicalName(still.status().fault);
  // Below the limit all the time: 2 ms of opening per second.
  SyntheticBench quiet;
  quiet.armAndStart();
  for (int i = 0; i < 8000; ++i) (void)quiet.step(valveFrame(0.002));
  EXPECT_EQ(quiet.state(), SupervisorState::kRunning) << technicalName(quiet.status().fault);
}

TEST(SupervisorRules, PneumaticHoldLimitsAreValidated) {
  SafetyLimits l = defaultSafetyLimits(testing::j2());
  l.pneumatic_hold.max_valve_activity_s = 0.0;
  try {
    validate(l);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pneumatic_hold.max_valve_activity_s"), std::string::npos)
        << e.what();
  }
  l = defaultSafetyLimits(testing::j2());
  l.pneumatic_hold.windows = 0;
  EXPECT_THROW(validate(l), std::invalid_argument);
  l = defaultSafetyLimits(testing::j2());
  l.pneumatic_hold.settle_s = -1.0;
  EXPECT_THROW(validate(l), std::invalid_argument);
}

// The operator's screen stopped taking telemetry while the device drove (#16): the handler tells
// the supervisor, which latches kOperatorLease in that cycle; a reset waits for the lease.
TEST(SupervisorRules, AnExpiredOperatorLeaseFaultsWhileDriving) {
  SyntheticBench b;
  b.armAndStart();
  b.run(5, motorFrame(0.2));
  ASSERT_EQ(b.state(), SupervisorState::kRunning);
  b.supervisor.setOperatorLeaseExpired(true);
  (void)b.step(motorFrame(0.2));
  EXPECT_EQ(b.state(), SupervisorState::kFault);
  EXPECT_EQ(b.status().fault, FaultCode::kOperatorLease);
  b.run(300);  // the safe stop ends; the operator who presses Reset is back, so it is accepted
  b.supervisor.setOperatorLeaseExpired(false);
  b.run(1);
  expectReset(b, true);
}

// The reflex (#16): a controller's estimate above the yield threshold while tracking yields, at
// once and without a fault; above the stop ceiling it faults with kInteractionTorque.
TEST(SupervisorRules, TheInteractionReflexYieldsThenStops) {
  SyntheticBench b;
  b.armAndStart();
  const std::uint32_t yield_bit = limitBit(SafetyLimit::kInteractionYield);
  for (int i = 0; i < 100; ++i) {  // the 40 Hz filter settles on 7 N m
    b.supervisor.observeInteraction(7.0, 0.0, true);
    (void)b.step(motorFrame(0.2));
    if (b.supervisor.yielding()) break;
  }
  EXPECT_TRUE(b.supervisor.yielding());
  EXPECT_NE(b.status().active_limits & yield_bit, 0U);
  EXPECT_EQ(b.state(), SupervisorState::kRunning);
  // Not tracking and below the threshold: nothing more happens; a resume (kStart) ends the yield.
  for (int i = 0; i < 100; ++i) {
    b.supervisor.observeInteraction(0.0, 0.0, false);
    (void)b.step(motorFrame(0.2));
  }
  b.supervisor.request(SupervisorRequest::kStart);
  b.supervisor.observeInteraction(0.0, 0.0, true);
  (void)b.step(motorFrame(0.2));
  EXPECT_FALSE(b.supervisor.yielding());
  int k = -1;
  for (int i = 0; i < 200 && k < 0; ++i) {
    b.supervisor.observeInteraction(30.0, 0.0, true);
    (void)b.step(motorFrame(0.2));
    if (b.state() == SupervisorState::kFault) k = i;
  }
  EXPECT_GE(k, 0);
  EXPECT_LE(k, 4);  // the filter crosses 12 N m of 30 in 3 cycles
  EXPECT_EQ(b.status().fault, FaultCode::kInteractionTorque);
}

}  // namespace
}  // namespace hybridarm::core
