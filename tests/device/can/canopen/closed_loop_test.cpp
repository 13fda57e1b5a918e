// The same closed-loop sessions as tests/integration/therapy_acceptance_test.cpp (#4), once on
// `--plant sim` and once on the emulated CAN path (#7): controller -> CANopen frames over a
// socketpair -> emulated drive and pneumatic node -> simulated physics -> frames back. The figures
// must agree within the tolerances below; what differs is the PDO quantisation:
//   target torque 0x6071 and torque actual 0x6077 in thousandths of 0.434 N m (0.43 mN m),
//   valve openings 1e-4, pressures 0.05 kPa (the simulated sensor's 0.25 kPa steps pass exactly),
//   joint angle 2^17 counts per turn (the simulated encoder's resolution: passes exactly),
//   motor velocity 0.001 rpm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/control/control_figures.h"
#include "core/model/units.h"
#include "core/rt/headless_run.h"
#include "core/session/device_safety_rules.h"
#include "core/session/event_pump.h"
#include "core/session/therapy_session.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace hybridarm {
namespace {

using app::RunMode;
using app::RunRequest;

struct Result {
  core::ControlFigures figures;
  core::SessionEventSummary events;
  std::uint64_t not_ok = 0;
};

// The session's own pieces (its simulation, limits, handler and event pump), wired here by hand
// so that the CAN master's counters can be read.
Result run(const RunRequest& request, bool over_can) {
  const core::DeviceProfile profile = core::defaultProfile();
  const core::SessionRequest sr =
      app::sessionRequestFor(request, profile, std::string(core::defaultProfileText()), "built-in");
  std::unique_ptr<core::Plant> plant;
  device::can::EmulatedCanPlant* can_plant = nullptr;
  if (over_can) {
    auto p = device::can::makeEmulatedCanPlant(profile, app::makeSimulation(sr));
    can_plant = p.get();
    plant = std::move(p);
  } else {
    plant = app::makeSimulation(sr);
  }
  // Both devices get the same limits: the comparison is about the bus, not the rule.
  const core::SafetyLimits limits =
      core::sessionSafetyLimits(profile, core::DeviceKind::kSimulated, sr.safety);
  const auto handler = core::makeTherapyHandler(sr, limits, 0);
  core::SessionEventPump pump(&handler->events(), &handler->blackBox(), nullptr,
                              profile.control_period_s);
  core::ControlFiguresAccumulator acc(0, limits.range.soft_min_rad, limits.range.soft_max_rad);
  Result r;
  core::HeadlessRunOptions options;
  options.duration_s = request.duration_s;
  options.loop.rate_hz = 1.0 / plant->periodSeconds();
  options.between_chunks = [&] { pump.flush(); };
  options.on_sample = [&](const core::TelemetrySample& s) {
    acc.add(s);
    if (s.read_status != core::ExchangeStatus::kOk || s.write_status != core::ExchangeStatus::kOk)
      ++r.not_ok;
  };
  const auto summary = core::runHeadless(*plant, *handler, options);
  pump.flush();
  r.events = pump.summary();
  EXPECT_EQ(summary.loop.telemetry_dropped[0], 0u);
  if (can_plant != nullptr) {
    const auto c = can_plant->master().counters();
    EXPECT_EQ(c.reads_missed + c.reads_late + c.reads_fault, 0u);
    EXPECT_EQ(c.malformed_frames + c.unexpected_frames, 0u);
    EXPECT_GE(c.syncs, 7000u);
  }
  r.figures = acc.figures();
  return r;
}

RunRequest paperSweep(RunMode mode) {
  RunRequest r;
  r.mode = mode;
  r.duration_s = 7.0;
  r.velocity_limit_rad_s = 6.5;  // as in the acceptance test: the paper's sweep reaches 5.76 rad/s
  return r;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-9); }

TEST(CanClosedLoop, PatientInChargeGivesTheSimulationsFigures) {
  const Result sim = run(paperSweep(RunMode::kPatient), false);
  const Result can = run(paperSweep(RunMode::kPatient), true);
  const auto& a = sim.figures;
  const auto& b = can.figures;
  std::printf(
      "[figures] patient in charge: sim peak Qh free %.4f N m, RMS %.4f; can-emulated peak %.4f, "
      "RMS %.4f; "
      "peak Qm sim %.4f, can %.4f N m\n",
      a.peak_qh_free_nm, a.rms_qh_free_nm, b.peak_qh_free_nm, b.rms_qh_free_nm,
      a.peak_motor_torque_nm, b.peak_motor_torque_nm);
  EXPECT_EQ(can.not_ok, 0u);
  EXPECT_EQ(can.events.faults, 0u) << can.events.first_fault;
  EXPECT_TRUE(b.qh_from_truth);
  // Tolerance: 5 % on RMS figures, 10 % on peaks (a peak is one sample: a 0.43 mN m torque step
  // moves it more than it moves an RMS over 7000 samples).
  EXPECT_LT(rel(b.rms_qh_free_nm, a.rms_qh_free_nm), 0.05);
  EXPECT_LT(rel(b.peak_qh_free_nm, a.peak_qh_free_nm), 0.10);
  EXPECT_LT(rel(b.peak_motor_torque_nm, a.peak_motor_torque_nm), 0.05);
  // And over CAN, too, the patient covers the whole motion of the acceptance run.
  EXPECT_GT(core::radToDeg(b.q_max_rad - b.q_min_rad), 100.0);
}

TEST(CanClosedLoop, RobotInChargeTracksAsInTheSimulation) {
  const Result sim = run(paperSweep(RunMode::kRobot), false);
  const Result can = run(paperSweep(RunMode::kRobot), true);
  const auto& a = sim.figures;
  const auto& b = can.figures;
  std::printf(
      "[figures] robot in charge: sim RMS error %.4f deg, peak %.4f deg, peak Qm %.4f N m, share "
      "%.1f %%; "
      "can-emulated RMS %.4f deg, peak %.4f deg, peak Qm %.4f N m, share %.1f %%\n",
      core::radToDeg(a.rms_tracking_error_rad), core::radToDeg(a.peak_tracking_error_rad),
      a.peak_motor_torque_nm, 100 * a.pneumatic_share, core::radToDeg(b.rms_tracking_error_rad),
      core::radToDeg(b.peak_tracking_error_rad), b.peak_motor_torque_nm, 100 * b.pneumatic_share);
  EXPECT_EQ(can.not_ok, 0u);
  EXPECT_EQ(can.events.faults, 0u) << can.events.first_fault;
  EXPECT_EQ(b.following_samples, a.following_samples);
  // Tolerance: 0.05 deg absolute on the tracking errors (the #4 targets are 1 deg RMS, 3 deg peak),
  // 5 % on peak Qm and 2 percentage points on the pneumatic share.
  EXPECT_NEAR(core::radToDeg(b.rms_tracking_error_rad), core::radToDeg(a.rms_tracking_error_rad),
              0.05);
  EXPECT_NEAR(core::radToDeg(b.peak_tracking_error_rad), core::radToDeg(a.peak_tracking_error_rad),
              0.05);
  EXPECT_LT(rel(b.peak_motor_torque_nm, a.peak_motor_torque_nm), 0.05);
  EXPECT_NEAR(b.pneumatic_share, a.pneumatic_share, 0.02);
  EXPECT_LE(core::radToDeg(b.rms_tracking_error_rad), 1.0);
  EXPECT_LE(core::radToDeg(b.peak_tracking_error_rad), 3.0);
}

}  // namespace
}  // namespace hybridarm
