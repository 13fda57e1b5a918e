// Faults injected in the emulated nodes reach the supervisor through the CAN master and end in the
// safe state within the times of docs/safety.md (#7). Robot in charge, the passive arm of the
// 70 kg person moving on the paper's sweep, the fault injected 2.5 s in (mid-sweep, moving).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/rt/control_loop.h"
#include "core/safety/fault_code.h"
#include "core/session/device_safety_rules.h"
#include "core/session/therapy_session.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace hybridarm {
namespace {

using core::FaultCode;
using core::SupervisorState;
using device::can::Cia402State;
using device::can::EmulatedCanPlant;
using device::can::EmulationFaults;

constexpr std::uint64_t kInjectAt = 2500;  // cycle (ms) of the injection

struct Outcome {
  std::int64_t latched_after = -1;  ///< cycles from the injection to the fault latch
  std::int64_t disabled_after =
      -1;  ///< cycles from the latch to the first command with the drive off
  FaultCode fault = FaultCode::kNone;
  std::uint32_t detail = 0;
  SupervisorState final_state = SupervisorState::kDisabled;
  Cia402State final_drive = Cia402State::kSwitchOnDisabled;
  bool drive_power_off_at_end = false;
  device::can::CanPlantCounters counters;
  std::string fault_text;            ///< CanPlant::faultText() at the end
  std::string text_at_latch;         ///< and in the cycle of the latch
  double q_true_at_latch_rad = 0.0;  ///< the simulation's joint angle when the fault latched
};

class CanFaultRig {
 public:
  /// `still`: the arm held at q0 (a sweep of zero amplitude) instead of the paper's sweep.
  /// `adjust`: changes the session's limits before the handler takes them (to isolate a rule).
  explicit CanFaultRig(bool still = false,
                       const std::function<void(core::SafetyLimits&)>& adjust = {}) {
    app::RunRequest r;
    r.mode = app::RunMode::kRobot;
    r.duration_s = 7.0;
    r.velocity_limit_rad_s = 6.5;
    if (still) r.qm_rad = 0.0;
    // A session's own pieces, wired by hand so that faults can be injected into the nodes.
    const core::SessionRequest sr =
        app::sessionRequestFor(r, profile_, std::string(core::defaultProfileText()), "built-in");
    plant_ = device::can::makeEmulatedCanPlant(profile_, app::makeSimulation(sr));
    limits_ = core::sessionSafetyLimits(profile_, core::DeviceKind::kEmulatedCan, sr.safety);
    if (adjust) adjust(limits_);
    therapy_ = core::makeTherapyHandler(sr, limits_, 0);
    core::ControlLoopOptions o;
    o.rate_hz = 1000.0;
    loop_ = std::make_unique<core::ControlLoop>(*plant_, *therapy_, o);
  }
  ~CanFaultRig() { loop_->stop(); }

  EmulationFaults& faults() { return plant_->nodes().faults(); }
  EmulatedCanPlant& plant() { return *plant_; }
  [[nodiscard]] const core::SafetyLimits& limits() const { return limits_; }
  [[nodiscard]] SupervisorState state() const { return therapy_->supervisor().status().state; }
  [[nodiscard]] const core::SupervisorStatus& status() const {
    return therapy_->supervisor().status();
  }
  /// Runs `cycles` cycles, the telemetry drained.
  void cycles(std::uint64_t cycles) {
    for (std::uint64_t c = 0; c < cycles; ++c) {
      loop_->runCycles(1);
      core::TelemetrySample s;
      while (loop_->telemetry(core::TelemetryChannel::kUi).pop(s)) {
      }
    }
  }
  /// Posts a therapist's command and runs `cycles` more cycles.
  void command(core::TherapyCommand c, std::uint64_t cycles) {
    ASSERT_TRUE(loop_->postCommand(core::therapyCommand(c)));
    loop_->runCycles(cycles);
  }

  /// Runs to the injection, injects, runs `after` cycles more, one cycle at a time.
  Outcome run(const std::function<void(CanFaultRig&)>& inject, std::uint64_t after = 3000) {
    Outcome o;
    const auto& sup = therapy_->supervisor();
    std::int64_t latched_cycle = -1;
    for (std::uint64_t c = 0; c < kInjectAt + after; ++c) {
      if (c == kInjectAt) {
        EXPECT_EQ(sup.status().state, SupervisorState::kRunning) << "not driving at the injection";
        inject(*this);
      }
      loop_->runCycles(1);
      core::TelemetrySample s;
      while (loop_->telemetry(core::TelemetryChannel::kUi).pop(s)) {
        if (latched_cycle >= 0 && o.disabled_after < 0 && !s.command.joints[0].enable) {
          o.disabled_after = static_cast<std::int64_t>(s.cycle) - latched_cycle;
        }
      }
      const auto& st = sup.status();
      if (latched_cycle < 0 && st.state == SupervisorState::kFault) {
        latched_cycle = static_cast<std::int64_t>(c);
        o.latched_after = static_cast<std::int64_t>(c) - static_cast<std::int64_t>(kInjectAt);
        o.fault = st.fault;
        o.detail = st.fault_detail;
        o.text_at_latch = plant_->master().faultText();
        o.q_true_at_latch_rad = s.sensors.truth[0].q_rad;
        if (!s.command.joints[0].enable) o.disabled_after = 0;
      }
      if (latched_cycle < 0 && c < kInjectAt) {
        EXPECT_NE(st.state, SupervisorState::kFault)
            << "fault before the injection: " << core::technicalName(st.fault);
      }
    }
    o.final_state = sup.status().state;
    o.final_drive = plant_->nodes().driveState();
    o.drive_power_off_at_end = o.final_drive != Cia402State::kOperationEnabled;
    o.counters = plant_->master().counters();
    o.fault_text = plant_->master().faultText();
    std::printf(
        "[fault] %s after %lld cycles, drive off %lld cycles after the latch, drive %s; %s\n",
        std::string(core::technicalName(o.fault)).c_str(), static_cast<long long>(o.latched_after),
        static_cast<long long>(o.disabled_after),
        std::string(device::can::cia402StateName(o.final_drive)).c_str(), o.fault_text.c_str());
    return o;
  }

 private:
  core::DeviceProfile profile_ = core::defaultProfile();
  core::SafetyLimits limits_;
  std::unique_ptr<EmulatedCanPlant> plant_;
  std::unique_ptr<core::TherapyHandler> therapy_;
  std::unique_ptr<core::ControlLoop> loop_;
};

// docs/safety.md "Safe state": drive disabled at most 2.2 s after the fault (brake 2.0 s + ramp 0.2
// s).
constexpr std::int64_t kSafeStateCycles = 2200;

void expectSafeState(const Outcome& o) {
  EXPECT_EQ(o.final_state, SupervisorState::kFault);
  ASSERT_GE(o.disabled_after, 0) << "the drive was never commanded off";
  EXPECT_LE(o.disabled_after, kSafeStateCycles);
  EXPECT_TRUE(o.drive_power_off_at_end);
}

TEST(CanFaults, ADriveFaultCutsTheMotorAtOnceWithItsErrorCode) {
  CanFaultRig rig;
  const Outcome o =
      rig.run([](CanFaultRig& r) { r.faults().drive_fault_code = 0x2310; });  // overcurrent
  // The drive trips during the SYNC of cycle k; its statusword and EMCY arrive in the read of k
  // + 1.
  EXPECT_EQ(o.fault, FaultCode::kDriveFault);
  EXPECT_EQ(o.detail, 0x2310u);
  EXPECT_LE(o.latched_after, 1);
  EXPECT_EQ(o.disabled_after, 0);  // rule 2: motor cut in the cycle that sees it
  EXPECT_NE(o.text_at_latch.find("drive EMCY 0x2310: overcurrent"), std::string::npos)
      << o.text_at_latch;
  // With the drive commanded off the master resets the drive's fault (the supervisor keeps its
  // latched fault): the drive sends the error-reset EMCY and is back in ready to switch on.
  EXPECT_EQ(o.fault_text, "");
  EXPECT_EQ(o.final_drive, Cia402State::kReadyToSwitchOn);
  expectSafeState(o);
}

TEST(CanFaults, AnEmcyFromThePneumaticNodeIsALinkFault) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().pneumatic_emcy_code = 0x5000; });
  EXPECT_EQ(o.fault, FaultCode::kDeviceLink);  // rule 4: latched at once, brake/ramp
  EXPECT_LE(o.latched_after, 1);
  EXPECT_NE(o.fault_text.find("pneumatic node EMCY 0x5000: device hardware error"),
            std::string::npos)
      << o.fault_text;
  expectSafeState(o);
}

TEST(CanFaults, AnEmcyFromTheDriveWithoutAFaultStateStillCountsAsADriveFault) {
  CanFaultRig rig;
  const Outcome o =
      rig.run([](CanFaultRig& r) { r.faults().drive_emcy_code = 0x4210; });  // overtemperature
  EXPECT_EQ(o.fault, FaultCode::kDriveFault);
  EXPECT_EQ(o.detail, 0x4210u);
  EXPECT_LE(o.latched_after, 1);
  expectSafeState(o);
}

TEST(CanFaults, BusOffIsALinkFaultAndTheDrivesOwnWatchdogCutsTheMotor) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) {
    r.faults().bus_off = true;
    r.faults().bus_down = true;  // and from then on nothing reaches the nodes
  });
  EXPECT_EQ(o.fault, FaultCode::kDeviceLink);
  EXPECT_LE(o.latched_after, 1);
  EXPECT_NE(o.fault_text.find("bus-off"), std::string::npos) << o.fault_text;
  // No command reaches the drive any more: its RPDO1 deadline (5 ms, 0x1400:05) trips it: 0x8250.
  EXPECT_EQ(o.final_drive, Cia402State::kFault);
  EXPECT_EQ(o.final_state, SupervisorState::kFault);
}

// #16: the e-stop contact wired to the pneumatic node (0x2100:04, its TPDO2) is pressed mid-sweep:
// sampled at the SYNC of cycle k, read at the start of k + 1, it faults there; the therapist's
// reset is refused while it stays pressed and accepted once it is released.
TEST(CanFaults, TheNodesEmergencyStopContactFaultsWithinOneCycleAndBlocksTheReset) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().estop_contact = true; }, 2500);
  EXPECT_EQ(o.fault, FaultCode::kEmergencyStop) << core::technicalName(o.fault);
  ASSERT_GE(o.latched_after, 0);
  EXPECT_LE(o.latched_after, 1);
  rig.command(core::TherapyCommand::kReset, 50);
  EXPECT_EQ(rig.state(), SupervisorState::kFault) << "reset accepted with the contact pressed";
  rig.faults().estop_contact = false;
  rig.cycles(2);  // the release is sampled at the next SYNC and read a cycle later
  rig.command(core::TherapyCommand::kReset, 50);
  EXPECT_NE(rig.state(), SupervisorState::kFault)
      << "reset refused after the release, conditions 0x" << std::hex
      << rig.status().fault_conditions;
}

// #16 section 2: the master falls silent mid-sweep (a crash: nothing more reaches the nodes). The
// drive's RPDO1 deadline (5 ms) cuts its motor, the pneumatic node's (3 ms) closes every valve:
// both within 10 ms of the last frame they received. The air trapped in the muscles then holds
// the arm, which moves no more than the bound of docs/can-protocol.md, until the hold time (2 s)
// ends and the exhausts vent slowly. Silenced at 72.6 deg/s, the arm swings on the trapped air
// (bundle a near 21 kPa is a soft spring): 0.67 deg in the first 10 ms, 25.8 deg at most (about
// 0.5 s in), then it oscillates about the held position; bound 30 deg (measured 2026-12-23).
constexpr double kSilencedMasterArmBoundRad = 30.0 * 3.14159265358979 / 180.0;

TEST(CanFaults, ASilencedMasterLeavesBothNodesInTheirSafeStateAndTheArmHeld) {
  CanFaultRig rig;
  rig.cycles(kInjectAt);
  ASSERT_EQ(rig.state(), SupervisorState::kRunning);
  auto& nodes = rig.plant().nodes();
  const double q0 = nodes.lastFrame().truth[0].q_rad;
  const double qd0 = nodes.lastFrame().truth[0].qd_rad_s;
  rig.faults().bus_down = true;
  double moved_rad = 0.0;
  const std::uint64_t before_vent = 1990;  // cycles: the deadline and the hold, less a margin
  for (std::uint64_t c = 0; c < before_vent; ++c) {
    rig.cycles(1);
    const double q = nodes.lastFrame().truth[0].q_rad;
    moved_rad = std::max(moved_rad, std::abs(q - q0));
    ASSERT_GT(q, rig.limits().range.hard_min_rad) << c << " ms after the silence";
    ASSERT_LT(q, rig.limits().range.hard_max_rad) << c << " ms after the silence";
    if (c == 9 || c == 49 || c == 99 || c == 199 || c == 499 || c == 999 || c == 1989)
      std::printf(
          "[silenced master] %llu ms: q - q0 = %.3f deg, max %.3f deg, pa %.1f pb %.1f kPa\n",
          static_cast<unsigned long long>(c + 1),
          (nodes.lastFrame().truth[0].q_rad - q0) * 180 / 3.14159265358979,
          moved_rad * 180 / 3.14159265358979, nodes.lastFrame().truth[0].pa_kpa,
          nodes.lastFrame().truth[0].pb_kpa);
  }
  device::can::DeadlineEvents e = nodes.deadlineEvents();
  ASSERT_GT(e.drive_fault_ns, 0) << "the drive's deadline never tripped";
  ASSERT_GT(e.valves_closed_ns, 0) << "the pneumatic node's deadline never tripped";
  const double drive_ms = static_cast<double>(e.drive_fault_ns - e.drive_last_rpdo_ns) * 1e-6;
  const double valves_ms =
      static_cast<double>(e.valves_closed_ns - e.pneumatic_last_rpdo_ns) * 1e-6;
  std::printf(
      "[silenced master] at %.1f deg/s: drive off %.1f ms, valves closed %.1f ms after the "
      "last frame; the arm moved %.3f deg in %.2f s; %llu plant steps without SYNC\n",
      qd0 * 180 / 3.14159265358979, drive_ms, valves_ms, moved_rad * 180 / 3.14159265358979,
      static_cast<double>(before_vent) * 1e-3,
      static_cast<unsigned long long>(nodes.stepsWithoutSync()));
  EXPECT_GT(std::abs(qd0), 0.1) << "not mid-sweep";
  EXPECT_LE(drive_ms, 10.0);
  EXPECT_LE(valves_ms, 10.0);
  EXPECT_EQ(nodes.driveState(), Cia402State::kFault);
  EXPECT_EQ(nodes.pneumaticWatchdog(), device::can::PneumaticWatchdog::kHolding);
  EXPECT_EQ(e.vent_ns, 0) << "vented before the hold time";
  EXPECT_GE(nodes.stepsWithoutSync(), before_vent - 5);  // the arm went on moving without SYNC
  EXPECT_LE(moved_rad, kSilencedMasterArmBoundRad);
  // The hold time over, the exhausts open at 2 %: the pressures fall.
  const double pa_at_vent = nodes.lastFrame().truth[0].pa_kpa;
  rig.cycles(500);
  EXPECT_EQ(nodes.pneumaticWatchdog(), device::can::PneumaticWatchdog::kVenting);
  e = nodes.deadlineEvents();
  EXPECT_NEAR(static_cast<double>(e.vent_ns - e.valves_closed_ns) * 1e-6, 2000.0, 1.0);
  EXPECT_LT(nodes.lastFrame().truth[0].pa_kpa, pa_at_vent - 1.0);
}

// #16: the pneumatic node's joint encoder freezes mid-sweep, at full speed towards the upper
// limit, while the drive's 0x6064 goes on; the cross-check through the gear ratio faults while the
// arm is still well inside its hard limits. In a full session the interaction-torque stop latches
// first (the angle's sudden stop reads as a huge deceleration, 1 cycle, as the first test below
// shows); with that reflex out of the way the cross-check alone must catch it.
TEST(CanFaults, AFrozenJointAngleIsCaughtByTheInteractionStopFirst) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().freeze_joint_angle = true; }, 500);
  EXPECT_EQ(o.fault, FaultCode::kInteractionTorque) << core::technicalName(o.fault);
  EXPECT_LE(o.latched_after, 1);
}

TEST(CanFaults, AFrozenJointAngleIsCaughtByTheDrivesMotorPosition) {
  CanFaultRig rig(false, [](core::SafetyLimits& l) {
    // The interaction-torque reflex as far out as validation allows: the cross-check alone.
    l.interaction.yield_nm = l.torque.joint_torque_nm;
    l.interaction.stop_nm = 1e9;
    l.interaction.persist_s = 1e3;
  });
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().freeze_joint_angle = true; }, 2500);
  const double deg = 180 / 3.14159265358979;
  std::printf("[frozen angle] latched after %lld ms at q = %.2f deg (hard limits %.1f..%.1f deg)\n",
              static_cast<long long>(o.latched_after), o.q_true_at_latch_rad * deg,
              rig.limits().range.hard_min_rad * deg, rig.limits().range.hard_max_rad * deg);
  EXPECT_EQ(o.fault, FaultCode::kPositionDisagreement) << core::technicalName(o.fault);
  ASSERT_GE(o.latched_after, 0);
  EXPECT_LE(o.latched_after, 100);
  EXPECT_GT(o.q_true_at_latch_rad, rig.limits().range.hard_min_rad);
  EXPECT_LT(o.q_true_at_latch_rad, rig.limits().range.hard_max_rad);
  expectSafeState(o);
}

TEST(CanFaults, ASilentDriveTripsTheWatchdogOnTheThirdMissedExchange) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().drive_silent = true; });
  // Its TPDOs stop at once: rule 5 on the 3rd missed read, long before the 50 ms heartbeat timeout.
  EXPECT_EQ(o.fault, FaultCode::kDeviceWatchdog);
  EXPECT_GE(o.latched_after, 2);
  EXPECT_LE(o.latched_after, 4);
  // Later the heartbeat consumer sees it too.
  EXPECT_NE(o.fault_text.find("drive (node 1) silent: heartbeat lost"), std::string::npos)
      << o.fault_text;
  expectSafeState(o);  // the drive still listens: it follows brake, ramp and disable
}

TEST(CanFaults, ASilentPneumaticNodeTripsTheWatchdog) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().pneumatic_silent = true; });
  EXPECT_EQ(o.fault, FaultCode::kDeviceWatchdog);
  EXPECT_LE(o.latched_after, 4);
  EXPECT_NE(o.fault_text.find("pneumatic node (node 2) silent: heartbeat lost"), std::string::npos)
      << o.fault_text;
  expectSafeState(o);
}

TEST(CanFaults, LateFramesInARowTripTheWatchdog) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().late_syncs = 10; });
  EXPECT_EQ(o.fault, FaultCode::kDeviceWatchdog);
  EXPECT_LE(o.latched_after, 4);
  EXPECT_GE(o.counters.reads_late, 3u);
  expectSafeState(o);
}

TEST(CanFaults, OneLateAnswerIsToleratedAndCounted) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().late_syncs = 1; }, 200);
  EXPECT_EQ(o.fault, FaultCode::kNone);
  EXPECT_EQ(o.final_state, SupervisorState::kRunning);
  // The read after the held SYNC misses; the held answer arrives before the next SYNC and is
  // counted late; the read after that has fresh data again, so it is kOk, not kLate.
  EXPECT_EQ(o.counters.reads_missed, 1u);
  EXPECT_EQ(o.counters.reads_late, 0u);
  EXPECT_EQ(o.counters.late_tpdos, 4u);  // drive TPDO1, TPDO2, pneumatic TPDO1, TPDO2
}

TEST(CanFaults, MalformedPdosAreMissedExchangesAndTripTheWatchdog) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().malformed_syncs = 20; });
  EXPECT_EQ(o.fault, FaultCode::kDeviceWatchdog);
  EXPECT_LE(o.latched_after, 4);
  EXPECT_GE(o.counters.malformed_frames, 3u);
  expectSafeState(o);
}

TEST(CanFaults, UnexpectedFramesAreCountedAndIgnored) {
  CanFaultRig rig;
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().unexpected_syncs = 500; }, 1000);
  EXPECT_EQ(o.fault, FaultCode::kNone);
  EXPECT_EQ(o.final_state, SupervisorState::kRunning);
  EXPECT_EQ(o.counters.unexpected_frames, 1500u);  // three per SYNC: unknown ID, remote, extended
  EXPECT_EQ(o.counters.reads_missed + o.counters.reads_late + o.counters.reads_fault, 0u);
}

// Rule 16 (docs/safety.md): physical faults behind the node, which it cannot see, while the arm is
// held still (since the start: the 3 s of settling are over when the fault comes at 2.5 s + the
// window it falls in): the pressure loop keeps working the valves. Detected within 3 windows of
// 1 s after the loop has taken the fault on, then the safe state as for every fault.
constexpr std::int64_t kPneumaticHoldCycles = 4000;

TEST(CanPneumaticFaults, WithoutAFaultAHeldArmRunsOn) {
  CanFaultRig rig(true);
  const Outcome o = rig.run([](CanFaultRig&) {}, 6000);
  EXPECT_EQ(o.fault, FaultCode::kNone) << core::technicalName(o.fault);
  EXPECT_EQ(o.final_state, SupervisorState::kRunning);
}

/// Rule 16's verdict on a fault in bundle b while the arm is held: found in time, safe state.
void expectBundleBDoesNotHold(const Outcome& o) {
  EXPECT_EQ(o.fault, FaultCode::kPneumaticHold) << core::technicalName(o.fault);
  EXPECT_EQ(o.detail, 2U) << "bundle b";
  EXPECT_LE(o.latched_after, kPneumaticHoldCycles);
  expectSafeState(o);
}

/// Valve `valve` (2 inlet b, 3 exhaust b) stuck 20 % open while the arm is held.
Outcome runWithAStuckValve(int valve) {
  CanFaultRig rig(true);
  return rig.run(
      [valve](CanFaultRig& r) {
        r.faults().stuck_valve = valve;
        r.faults().stuck_opening = 2000;
      },
      7000);
}

TEST(CanPneumaticFaults, ALeakIsFoundWhileTheArmIsHeld) {
  CanFaultRig rig(true);
  const Outcome o = rig.run([](CanFaultRig& r) { r.faults().leak_b = 100; }, 7000);  // 1 %
  EXPECT_GE(o.latched_after, 2000);  // the window the leak began in, and two more
  expectBundleBDoesNotHold(o);
}

TEST(CanPneumaticFaults, AStuckInletIsFoundWhileTheArmIsHeld) {
  expectBundleBDoesNotHold(runWithAStuckValve(2));
}

TEST(CanPneumaticFaults, AStuckExhaustIsFoundWhileTheArmIsHeld) {
  expectBundleBDoesNotHold(runWithAStuckValve(3));
}

}  // namespace
}  // namespace hybridarm
