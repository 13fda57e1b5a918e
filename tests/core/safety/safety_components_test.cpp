// The supervisor's parts on their own: the velocity estimate, the I^2 t budget, the safe-state
// sequence, and the watchdog's reading of the deadlines.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/safety/exchange_watchdog.h"
#include "core/safety/interaction_monitor.h"
#include "core/safety/joint_velocity_estimator.h"
#include "core/safety/motor_thermal_budget.h"
#include "core/safety/safe_state_sequencer.h"
#include "core/safety/sensor_monitor.h"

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

// 3 in a row, 10 skipped at once; at most 20 in any 1 s window.
WatchdogLimits watchdogLimits() {
  WatchdogLimits l;
  l.max_bad_exchanges = 3;
  l.max_overrun_cycles = 3;
  l.max_skipped_deadlines = 10;
  l.window_s = 1.0;
  l.max_bad_in_window = 20;
  l.max_overruns_in_window = 20;
  return l;
}

CycleInput at(std::int64_t t_ns) {
  CycleInput in;
  in.loop_time_ns = t_ns;
  return in;
}

TEST(ExchangeWatchdog, ReadsSkippedDeadlinesFromTheLoopTimeGaps) {
  ExchangeWatchdog w(watchdogLimits(), kT);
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

// A miss every other cycle never makes a run of two, but the sliding window counts it: the 21st
// miss within one second is a watchdog fault, and not one cycle earlier (#16).
TEST(ExchangeWatchdog, AMissEveryOtherCycleFillsTheWindow) {
  ExchangeWatchdog w(watchdogLimits(), kT);
  SupervisorCounters c;
  int misses = 0;
  for (int k = 0; k < 1000; ++k) {
    CycleInput in = at(std::int64_t{k} * 1'000'000);
    in.read_status = (k % 2 == 1) ? ExchangeStatus::kMissed : ExchangeStatus::kOk;
    if (in.read_status == ExchangeStatus::kMissed) ++misses;
    const std::uint32_t f = w.assess(in, c);
    ASSERT_EQ(f != 0, misses > 20) << "cycle " << k << ", " << misses << " misses";
    if (f != 0) {
      EXPECT_EQ(f, faultBit(FaultCode::kDeviceWatchdog));
      break;
    }
  }
  EXPECT_EQ(misses, 21);
}

// Overruns one cycle apart the same way, and the window forgets: 20 misses per second, spread
// evenly, run for ten seconds without a fault.
TEST(ExchangeWatchdog, TheWindowSlidesAndForgetsOldOverruns) {
  ExchangeWatchdog w(watchdogLimits(), kT);
  SupervisorCounters c;
  std::int64_t t = 0;
  for (int k = 0; k < 10'000; ++k) {
    t += (k % 50 == 49) ? 2'000'000 : 1'000'000;  // one skipped deadline every 50 cycles
    CycleInput in = at(t);
    in.read_status = (k % 50 == 25) ? ExchangeStatus::kLate : ExchangeStatus::kOk;
    ASSERT_EQ(w.assess(in, c), 0U) << "cycle " << k;
  }
  EXPECT_EQ(c.late_exchanges, 200U);
  EXPECT_EQ(c.skipped_deadlines, 200U);
}

// The interaction monitor (#16): 6 N m yield, 12 N m stop, 0.5 s persistence, 40 Hz filter.
InteractionLimits interactionLimits() { return {6.0, 12.0, 0.5, 40.0}; }

InteractionSample tracked(double qh_nm, double push_nm = 0.0) {
  return {qh_nm, push_nm, true, true, false};
}

// Cycles until the first yield, or -1.
int cyclesToYield(InteractionMonitor& m, const InteractionSample& s, int max_cycles) {
  for (int i = 0; i < max_cycles; ++i) {
    if (m.assess(s, true).yield_now) return i;
  }
  return -1;
}

// #16, rule 20: what counts as a demand for a change of a bundle's pressure (600 kPa rated).
TEST(SensorMonitor, APressureChangeIsDemandedByOpenValvesOrAFarSetPoint) {
  const auto valves = [](double inlet, double exhaust) {
    return BundleCommand{BundleCommandMode::kValves, inlet, exhaust, 0.0};
  };
  const auto setpoint = [](double kpa) {
    return BundleCommand{BundleCommandMode::kPressureSetpoint, 0.0, 0.0, kpa};
  };
  EXPECT_FALSE(demandsPressureChange(valves(0.0, 0.0), 200.0, 600.0));  // held: closed valves
  EXPECT_TRUE(demandsPressureChange(valves(0.2, 0.0), 200.0, 600.0));
  EXPECT_FALSE(demandsPressureChange(valves(0.19, 0.0), 200.0, 600.0));
  EXPECT_FALSE(demandsPressureChange(valves(0.5, 0.4), 200.0, 600.0));  // net 0.1
  EXPECT_FALSE(demandsPressureChange(valves(1.0, 0.0), 575.0, 600.0));  // full: at the supply
  EXPECT_TRUE(demandsPressureChange(valves(0.0, 0.3), 200.0, 600.0));
  EXPECT_FALSE(demandsPressureChange(valves(0.0, 1.0), 25.0, 600.0));  // vented: empty
  EXPECT_TRUE(demandsPressureChange(setpoint(230.0), 200.0, 600.0));
  EXPECT_TRUE(demandsPressureChange(setpoint(170.0), 200.0, 600.0));
  EXPECT_FALSE(demandsPressureChange(setpoint(229.0), 200.0, 600.0));
}

TEST(InteractionMonitor, YieldsOnTheFilteredEstimateOrOnThePush) {
  InteractionMonitor m(interactionLimits(), kT);
  EXPECT_EQ(cyclesToYield(m, tracked(5.9), 2000), -1);  // below: never
  const int k = cyclesToYield(m, tracked(9.0), 100);
  // From 5.9 to 9 N m the filter (tau 4 ms) passes 6 N m within 1 ms; from rest a step of 9 N m
  // takes ln(9/3) tau = 4.4 ms.
  EXPECT_GE(k, 0);
  EXPECT_LE(k, 1);
  EXPECT_TRUE(m.yielding());
  InteractionMonitor fresh(interactionLimits(), kT);
  const int from_rest = cyclesToYield(fresh, tracked(9.0), 100);
  EXPECT_GE(from_rest, 3);
  EXPECT_LE(from_rest, 5);
  InteractionMonitor push(interactionLimits(), kT);
  EXPECT_EQ(cyclesToYield(push, tracked(0.0, 6.5), 10), 0);  // the push is not filtered
}

TEST(InteractionMonitor, JudgesOnlyWhileTrackingAndOutsideTheWalls) {
  InteractionMonitor m(interactionLimits(), kT);
  for (int i = 0; i < 500; ++i) {
    EXPECT_FALSE(m.assess({20.0, 20.0, false, true, false}, true).stop);  // patient in charge
  }
  EXPECT_FALSE(m.yielding());
  for (int i = 0; i < 500; ++i) {
    const InteractionAssessment a = m.assess({20.0, 20.0, true, true, true}, true);  // a wall acts
    EXPECT_FALSE(a.stop || a.yield_now);
  }
  EXPECT_TRUE(m.assess(tracked(20.0), true).stop);  // the filter ran: 20 N m, above the ceiling
}

TEST(InteractionMonitor, StopsWhenTheTorqueOutlastsThePersistenceAfterTheYield) {
  InteractionMonitor m(interactionLimits(), kT);
  ASSERT_GE(cyclesToYield(m, tracked(8.0), 100), 0);
  int stop_at = -1;
  for (int i = 0; i < 1000 && stop_at < 0; ++i) {
    if (m.assess({8.0, 0.0, false, true, false}, true).stop) stop_at = i;
  }
  EXPECT_EQ(stop_at, 500);  // persist_s at 1 kHz, counted after the yield
  // Below the threshold again in between: the count restarts.
  InteractionMonitor n(interactionLimits(), kT);
  ASSERT_GE(cyclesToYield(n, tracked(8.0), 100), 0);
  for (int i = 0; i < 400; ++i) EXPECT_FALSE(n.assess(tracked(8.0), true).stop);
  for (int i = 0; i < 100; ++i) (void)n.assess(tracked(0.0), true);
  for (int i = 0; i < 400; ++i) EXPECT_FALSE(n.assess(tracked(8.0), true).stop);
}

TEST(InteractionMonitor, HoldsAfterAnInvalidSampleAndForgetsWhenNotRunning) {
  InteractionMonitor m(interactionLimits(), kT);
  (void)m.assess({0.0, 0.0, true, false, false}, true);  // a missed frame
  for (unsigned i = 0; i < InteractionMonitor::kSettleCycles; ++i) {
    const InteractionAssessment a = m.assess(tracked(80.0, 80.0), true);  // the observer's spike
    EXPECT_FALSE(a.stop || a.yield_now) << i;
    EXPECT_EQ(a.filtered_nm, 0.0);
  }
  EXPECT_TRUE(m.assess(tracked(80.0, 80.0), true).yield_now);  // then judged again
  (void)m.assess(tracked(0.0), false);                         // the supervisor left Running
  EXPECT_FALSE(m.yielding());
  m.release();
  EXPECT_FALSE(m.yielding());
}

}  // namespace
}  // namespace hybridarm::core
