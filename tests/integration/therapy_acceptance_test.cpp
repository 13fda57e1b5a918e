// Acceptance of the hybrid controller in simulation (#4): figures with numbers, on the
// simulation clock, with the session wiring `hybridarm-cli run` uses.
#include <gtest/gtest.h>

#include <cstdio>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/control/control_figures.h"
#include "core/model/units.h"
#include "core/session/therapy_session.h"

namespace hybridarm {
namespace {

using app::RunMode;
using app::RunRequest;

struct RunResult {
  core::ControlFigures figures;  ///< the whole run
  /// The paper's sweep, plant time t = 1..6 s (RunRequest::sweep_start_s, sweep_duration_s): the
  /// simulated patient's motion, without the second before it and the fade-out after it.
  core::ControlFigures sweep;
  core::SessionEventSummary events;
};

RunResult runSession(const RunRequest& request) {
  const core::DeviceProfile profile = core::defaultProfile();
  app::DevicePlantFactory plants;
  const auto session = core::TherapySession::open(
      app::sessionRequestFor(request, profile, std::string(core::defaultProfileText()), "built-in"),
      plants);
  // Inside the supervisor's soft limits neither a virtual wall nor an end stop acts.
  const auto& range = session->limits().range;
  core::ControlFiguresAccumulator whole(0, range.soft_min_rad, range.soft_max_rad);
  core::ControlFiguresAccumulator sweep(0, range.soft_min_rad, range.soft_max_rad);
  const double sweep_from_s = request.sweep_start_s;
  const double sweep_to_s = request.sweep_start_s + request.sweep_duration_s;
  RunResult result;
  const auto summary = session->run([&](const core::TelemetrySample& s) {
    whole.add(s);
    const double t_s = static_cast<double>(s.plant_time_ns) * 1e-9;
    if (t_s >= sweep_from_s && t_s < sweep_to_s) sweep.add(s);
  });
  EXPECT_EQ(summary.loop.telemetry_dropped[0], 0u);
  result.figures = whole.figures();
  result.sweep = sweep.figures();
  result.events = session->eventSummary();
  return result;
}

RunRequest paperSweep(RunMode mode) {
  RunRequest r;
  r.mode = mode;
  // The patient's sweep: 1 s before it, the 5 s sweep, its 1 s fade-out. The controller's own
  // reference (robot, assist) starts at 0.06 s and has come to rest at 6.06 s.
  r.duration_s = 7.0;
  // The paper's sweep reaches qm * 6 rad/s = 5.76 rad/s (qm = 55 deg), above the supervisor's
  // default 180 deg/s: the session raises the limit explicitly, as a therapist would have to.
  r.velocity_limit_rad_s = 6.5;
  return r;
}

// Target of #4: peak reduced at least 5x. Counted over the paper's sweep, t = 1..6 s, inside the
// soft limits. Measured 2026-12-15 (docs/control.md), estimator at 100 Hz, seed 1: passive peak
// 2.543 N m, RMS 1.553 N m; hybrid peak 0.439 N m (5.79x), RMS 0.056 N m (27.6x); seeds 2-5:
// 5.86-6.17x. The 55 deg sweep spans J2's whole range, so the patient meets the virtual walls at
// both ends; the largest free-range torques are the few cycles after each wall exit. With the
// former linear wall (stiff from the soft limit) the arm left it slower than the patient meant and
// the peak was 0.782 N m (3.25x); the wall's soft onset lets it leave in step (docs/safety.md).
// The whole run adds the fade-out after the sweep, a further second at 6 rad/s through both walls.
TEST(PatientInCharge, HybridControlCutsTheInteractionTorque) {
  // An active patient performs the paper's sweep (q0 = 235 deg, qm = 55 deg, omega 1 -> 6 rad/s).
  // Passive drives: the patient overcomes the exoskeleton's impedance, eq (14). Hybrid: Q = Qr.
  const RunResult passive = runSession(paperSweep(RunMode::kPassive));
  const RunResult hybrid = runSession(paperSweep(RunMode::kPatient));
  const auto& p = passive.sweep;
  const auto& h = hybrid.sweep;
  std::printf(
      "[figures] patient in charge, the sweep t = 1..6 s, free range: passive peak Qh %.3f N m, "
      "RMS %.3f "
      "N m; hybrid peak %.3f N m, RMS %.3f N m; peak ratio %.2f, RMS ratio %.1f; whole run, free "
      "range: "
      "hybrid peak %.3f N m; whole run incl. walls/end stops: passive peak %.3f, hybrid peak %.3f "
      "N m; "
      "hybrid peak Qm %.3f N m\n",
      p.peak_qh_free_nm, p.rms_qh_free_nm, h.peak_qh_free_nm, h.rms_qh_free_nm,
      p.peak_qh_free_nm / h.peak_qh_free_nm, p.rms_qh_free_nm / h.rms_qh_free_nm,
      hybrid.figures.peak_qh_free_nm, passive.figures.peak_qh_nm, hybrid.figures.peak_qh_nm,
      hybrid.figures.peak_motor_torque_nm);
  EXPECT_TRUE(p.qh_from_truth);
  EXPECT_GT(core::radToDeg(h.q_max_rad - h.q_min_rad), 100.0);         // the whole motion
  EXPECT_GE(p.peak_qh_free_nm / h.peak_qh_free_nm, 5.0);               // 5.79
  EXPECT_GE(p.rms_qh_free_nm / h.rms_qh_free_nm, 20.0);                // 27.6
  EXPECT_LT(hybrid.figures.peak_qh_free_nm, p.peak_qh_free_nm / 5.0);  // the fade-out too: 0.439
  EXPECT_EQ(hybrid.events.faults, 0u) << hybrid.events.first_fault;
}

// The same sweep with an amplitude of 44 deg, which stays 1 deg clear of both soft limits
// (190 and 280 deg): no wall acts, and the figure is the controller's transparency alone, beside
// the paper's 55 deg run above (which the target is about). Measured 2026-12-24 (the C2 fade-in),
// the whole run: passive peak 2.222 N m, RMS 1.204 N m; hybrid peak 0.239 N m (9.3x), RMS
// 0.034 N m (35x).
TEST(PatientInCharge, InsideTheSoftLimitsTheHybridControlCutsThePeakMoreThanFiveTimes) {
  RunRequest request = paperSweep(RunMode::kPassive);
  request.qm_rad = core::degToRad(44.0);
  const RunResult passive = runSession(request);
  request.mode = RunMode::kPatient;
  const RunResult hybrid = runSession(request);
  const auto& p = passive.figures;
  const auto& h = hybrid.figures;
  std::printf(
      "[figures] patient in charge, sweep qm = 44 deg (no wall reached), whole run: passive peak "
      "Qh "
      "%.3f N m, RMS %.3f N m; hybrid peak %.3f N m, RMS %.3f N m; peak ratio %.1f, RMS ratio "
      "%.1f\n",
      p.peak_qh_free_nm, p.rms_qh_free_nm, h.peak_qh_free_nm, h.rms_qh_free_nm,
      p.peak_qh_free_nm / h.peak_qh_free_nm, p.rms_qh_free_nm / h.rms_qh_free_nm);
  // Every sample was in the free range: no wall or end stop took part.
  EXPECT_EQ(h.free_samples, h.samples);
  EXPECT_EQ(p.free_samples, p.samples);
  EXPECT_GT(core::radToDeg(h.q_max_rad - h.q_min_rad), 87.0);  // the whole sweep
  EXPECT_GE(p.peak_qh_free_nm / h.peak_qh_free_nm, 5.0);       // 9.3
  EXPECT_GE(p.rms_qh_free_nm / h.rms_qh_free_nm, 25.0);        // 35
  EXPECT_EQ(hybrid.events.faults, 0u) << hybrid.events.first_fault;
}

TEST(RobotInCharge, TracksThePaperSweepWithinOneDegreeRms) {
  // The passive arm of the 70 kg person, qm = 40 deg, omega up to 6 rad/s.
  const RunResult hybrid = runSession(paperSweep(RunMode::kRobot));
  RunRequest no_air = paperSweep(RunMode::kRobot);
  no_air.pneumatics = app::PneumaticsKind::kOff;
  const RunResult electric = runSession(no_air);
  const auto& f = hybrid.figures;
  std::printf(
      "[figures] robot in charge: RMS error %.3f deg, peak %.3f deg; peak Qm %.3f N m, RMS Qm %.3f "
      "N m; "
      "RMS Qp %.3f N m, RMS Qe %.3f N m, pneumatic share %.1f %%; without pneumatics: peak Qm %.3f "
      "N m, "
      "RMS error %.3f deg, faults %llu\n",
      core::radToDeg(f.rms_tracking_error_rad), core::radToDeg(f.peak_tracking_error_rad),
      f.peak_motor_torque_nm, f.rms_motor_torque_nm, f.rms_qp_nm, f.rms_qe_nm,
      100.0 * f.pneumatic_share, electric.figures.peak_motor_torque_nm,
      core::radToDeg(electric.figures.rms_tracking_error_rad),
      static_cast<unsigned long long>(electric.events.faults));
  EXPECT_GT(f.following_samples,
            5700u);  // the 5 s sweep and its 1 s fade-out, less the 0.2 s enable ramp
  EXPECT_LE(core::radToDeg(f.rms_tracking_error_rad), 1.0);
  EXPECT_LE(core::radToDeg(f.peak_tracking_error_rad), 3.0);
  EXPECT_LE(f.peak_motor_torque_nm, 0.7866);  // min(drive peak, gearhead limit)
  // 0.589: the motor does not saturate. (It did, at 0.787, when the sweep stopped dead from
  // 0.9 rad/s at its end; the fade-out brings the arm to rest at q0 instead.)
  EXPECT_LT(f.peak_motor_torque_nm, 0.70);
  EXPECT_LE(f.rms_motor_torque_nm, 0.434);  // the continuous limit
  EXPECT_GT(f.pneumatic_share, 0.3);
  EXPECT_EQ(hybrid.events.faults, 0u) << hybrid.events.first_fault;
}

TEST(AssistResist, TheAssistSpringCarriesAnArmThatDoesNotMove) {
  // Nobody moves the arm: the assist spring (Kd 30 N m/rad) with the feed-forward pulls it along
  // the target motion (qm = 40 deg, inside the soft limits, slowed to omega <= 2 rad/s); a spring
  // lags, so the error is bounded, not small. (The paper's 55 deg would drive the arm into the
  // upper wall at 280 deg, where it bounces: the interaction reflex rightly yields there, #16.)
  RunRequest assist = paperSweep(RunMode::kAssist);
  assist.patient = app::PatientKind::kNobody;
  assist.qm_rad = core::degToRad(40.0);
  assist.stiffness_nm_per_rad = 30.0;
  assist.omega_max_rad_s = 2.0;
  const RunResult r = runSession(assist);
  std::printf(
      "[figures] assist without a patient: RMS error %.2f deg, peak %.2f deg, range %.1f..%.1f "
      "deg\n",
      core::radToDeg(r.figures.rms_tracking_error_rad),
      core::radToDeg(r.figures.peak_tracking_error_rad), core::radToDeg(r.figures.q_min_rad),
      core::radToDeg(r.figures.q_max_rad));
  EXPECT_LT(core::radToDeg(r.figures.rms_tracking_error_rad), 10.0);
  EXPECT_GT(core::radToDeg(r.figures.q_max_rad - r.figures.q_min_rad), 60.0);
  EXPECT_EQ(r.events.faults, 0u) << r.events.first_fault;
}

}  // namespace
}  // namespace hybridarm
