// Faults injected in the emulated nodes reach the supervisor through the CAN master and end in the
// safe state within the times of docs/safety.md (#7). Robot in charge, the passive arm of the
// 70 kg person moving on the paper's sweep, the fault injected 2.5 s in (mid-sweep, moving).
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/session/device_safety_rules.h"
#include "core/session/therapy_session.h"
#include "core/rt/control_loop.h"
#include "core/safety/fault_code.h"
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
  std::string fault_text;     ///< CanPlant::faultText() at the end
  std::string text_at_latch;  ///< and in the cycle of the latch
};

class CanFaultRig {
 public:
  /// `still`: the arm held at q0 (a sweep of zero amplitude) instead of the paper's sweep.
  explicit CanFaultRig(bool still = false) {
    app::RunRequest r;
    r.mode = app::RunMode::kRobot;
    r.duration_s = 7.0;
    r.velocity_limit_rad_s = 6.5;
    if (still) r.qm_rad = 0.0;
    // A session's own pieces, wired by hand so that faults can be injected into the nodes.
    const core::SessionRequest sr = app::sessionRequestFor(
        r, profile_, std::string(core::defaultProfileText()), "built-in");
    plant_ = device::can::makeEmulatedCanPlant(profile_, app::makeSimulation(sr));
    therapy_ = core::makeTherapyHandler(
        sr, core::sessionSafetyLimits(profile_, core::DeviceKind::kEmulatedCan, sr.safety),
        0);
    core::ControlLoopOptions o;
    o.rate_hz = 1000.0;
    loop_ = std::make_unique<core::ControlLoop>(*plant_, *therapy_, o);
  }
  ~CanFaultRig() { loop_->stop(); }

  EmulationFaults& faults() { return plant_->nodes().faults(); }
  EmulatedCanPlant& plant() { return *plant_; }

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
  EXPECT_EQ(o.counters.late_tpdos, 3u);  // drive TPDO1, TPDO2, pneumatic TPDO1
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
