// The interaction-torque reflex on the simulated exoskeleton (#16, docs/safety.md "The
// interaction-torque reflex"): a patient who moves otherwise than the device is yielded to, a
// spasm within 20 ms, and the patient's torque inside the range stays under 10 N m with the
// profile's default threshold (6 N m), overshoot included. Simulation clock, seed 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/control/control_figures.h"
#include "core/model/units.h"
#include "core/safety/supervisor_status.h"
#include "core/session/therapy_session.h"

namespace hybridarm {
namespace {

using app::PatientKind;
using app::RunMode;
using app::RunRequest;

struct ReflexRun {
  core::ControlFigures figures;
  core::SessionEventSummary events;
  double first_yield_s = -1.0;  ///< plant time of the first cycle the yield acted; -1: none
  double first_over_s = -1.0;   ///< plant time truth |Qh| first exceeded the yield threshold
  /// The largest truth |Qh| in the soft limits, where no virtual wall acts [N m].
  double peak_qh_in_range_nm = 0.0;
  double yield_nm = 0.0;  ///< the session's threshold
  double stop_nm = 0.0;
};

ReflexRun run(const RunRequest& request) {
  const core::DeviceProfile profile = core::defaultProfile();
  app::DevicePlantFactory plants;
  const auto session = core::TherapySession::open(
      app::sessionRequestFor(request, profile, std::string(core::defaultProfileText()), "built-in"),
      plants);
  const auto& range = session->limits().range;
  core::ControlFiguresAccumulator figures(0, range.soft_min_rad, range.soft_max_rad);
  ReflexRun r;
  r.yield_nm = session->limits().interaction.yield_nm;
  r.stop_nm = session->limits().interaction.stop_nm;
  const std::uint32_t yield_bit = core::limitBit(core::SafetyLimit::kInteractionYield);
  (void)session->run([&](const core::TelemetrySample& s) {
    figures.add(s);
    const double t_s = static_cast<double>(s.plant_time_ns) * 1e-9;
    const double qh = s.sensors.truth_valid ? s.sensors.truth[0].interaction_torque_nm : 0.0;
    if (r.first_over_s < 0.0 && std::abs(qh) > r.yield_nm) r.first_over_s = t_s;
    if (r.first_yield_s < 0.0 && (s.outputs.active_limits & yield_bit) != 0) {
      r.first_yield_s = t_s;
    }
  });
  r.figures = figures.figures();
  r.peak_qh_in_range_nm = r.figures.peak_qh_free_nm;
  r.events = session->eventSummary();
  return r;
}

RunRequest sweep(RunMode mode, PatientKind patient, double duration_s = 8.0) {
  RunRequest r;
  r.mode = mode;
  r.patient = patient;
  r.duration_s = duration_s;
  r.velocity_limit_rad_s = 6.5;  // the paper's sweep, as the runs
  return r;
}

void print(const char* what, const ReflexRun& r) {
  std::printf(
      "[figures] %s: peak Qh %.2f N m (in range %.2f N m), yield at %.3f s, faults %llu%s%s\n",
      what, r.figures.peak_qh_nm, r.peak_qh_in_range_nm, r.first_yield_s,
      static_cast<unsigned long long>(r.events.faults), r.events.faults ? ": " : "",
      r.events.first_fault.c_str());
}

// Robot in charge against a patient who performs a motion of their own: 21.4 N m before the
// reflex. The device yields and the patient's torque stays under 10 N m.
TEST(InteractionReflex, RobotInChargeYieldsToAnActivePatient) {
  const ReflexRun r = run(sweep(RunMode::kRobot, PatientKind::kActive));
  print("robot in charge, active patient", r);
  EXPECT_EQ(r.yield_nm, 6.0);  // the profile's default
  EXPECT_GT(r.first_yield_s, 0.0) << "no yield";
  EXPECT_TRUE(r.figures.qh_from_truth);
  EXPECT_LE(r.figures.peak_qh_nm, 10.0);  // 6.20: the whole run stays inside the range
  EXPECT_EQ(r.events.faults, 0u) << r.events.first_fault;
}

// Assist with the default (active) patient: 18.2 N m before the reflex. After the yield the
// device is as transparent as patient in charge; the patient's own sweep then runs into the
// virtual walls, as it does in patient in charge, and those cycles are not the reflex's.
TEST(InteractionReflex, AssistYieldsToAPatientWhoMovesOtherwise) {
  const ReflexRun r = run(sweep(RunMode::kAssist, PatientKind::kActive));
  print("assist, active patient", r);
  EXPECT_GT(r.first_yield_s, 0.0) << "no yield";
  EXPECT_LE(r.peak_qh_in_range_nm, 10.0);  // 6.07
  EXPECT_EQ(r.events.faults, 0u) << r.events.first_fault;
}

// A spasm: a relaxed arm that contracts with 15 N m at 3 s during a robot-in-charge sweep. The
// device yields within 20 ms of the onset; 15 N m is above the stop ceiling (12 N m), so the
// supervisor then stops the device safely.
TEST(InteractionReflex, ASpasmIsYieldedToWithinTwentyMilliseconds) {
  RunRequest request = sweep(RunMode::kRobot, PatientKind::kSpasm);
  request.spasm_start_s = 3.0;
  request.spasm_torque_nm = -15.0;
  const ReflexRun r = run(request);
  print("robot in charge, spasm of -15 N m at 3 s", r);
  ASSERT_GT(r.first_yield_s, 0.0) << "no yield";
  EXPECT_GE(r.first_yield_s, 3.0);          // not before the spasm
  EXPECT_LE(r.first_yield_s - 3.0, 0.020);  // 16 ms from the onset, 7 ms from the crossing
  EXPECT_LE(r.first_yield_s - r.first_over_s, 0.020);
  EXPECT_EQ(r.events.faults, 1u);
  EXPECT_NE(r.events.first_fault.find("interaction_torque"), std::string::npos)
      << r.events.first_fault;
}

// A weaker spasm (-8 N m for 0.2 s) is yielded to within 20 ms of crossing the threshold and,
// when it ends, the device stays yielded and running: no stop, because it neither crossed the
// ceiling nor outlasted persist_s.
TEST(InteractionReflex, AShortSpasmUnderTheCeilingOnlyYields) {
  RunRequest request = sweep(RunMode::kRobot, PatientKind::kSpasm, 5.0);
  request.spasm_start_s = 3.0;
  request.spasm_torque_nm = -8.0;
  request.spasm_duration_s = 0.2;
  const ReflexRun r = run(request);
  print("robot in charge, spasm of -8 N m for 0.2 s", r);
  std::printf("[figures] truth |Qh| above %.1f N m at %.3f s, the yield %.0f ms later\n",
              r.yield_nm, r.first_over_s, (r.first_yield_s - r.first_over_s) * 1e3);
  ASSERT_GE(r.first_over_s, 3.0);
  EXPECT_GE(r.first_yield_s,
            r.first_over_s - 0.002);  // the estimate may lead the truth by its noise
  EXPECT_LE(r.first_yield_s - r.first_over_s, 0.020);
  EXPECT_EQ(r.events.faults, 0u) << r.events.first_fault;
}

// Without a patient who moves otherwise, nothing yields: the relaxed arm in robot in charge and
// patient in charge keep their figures (therapy_acceptance_test holds the figures themselves).
TEST(InteractionReflex, ARelaxedArmIsNeverYieldedTo) {
  const ReflexRun robot = run(sweep(RunMode::kRobot, PatientKind::kRelaxedArm, 7.0));
  print("robot in charge, relaxed arm", robot);
  EXPECT_LT(robot.first_yield_s, 0.0);
  EXPECT_LT(core::radToDeg(robot.figures.rms_tracking_error_rad), 0.05);  // 0.035
  const ReflexRun patient = run(sweep(RunMode::kPatient, PatientKind::kActive, 7.0));
  print("patient in charge, active patient", patient);
  EXPECT_LT(patient.first_yield_s, 0.0);
  EXPECT_LT(patient.peak_qh_in_range_nm, 0.5);  // 0.439
}

// The therapist lowers the threshold for a patient: the yield comes earlier, at the lower torque.
TEST(InteractionReflex, ALowerThresholdPerPatientYieldsEarlier) {
  RunRequest request = sweep(RunMode::kRobot, PatientKind::kSpasm, 4.0);
  request.spasm_start_s = 3.0;
  request.spasm_torque_nm = -15.0;
  const ReflexRun deflt = run(request);
  request.interaction_yield_nm = 3.0;
  const ReflexRun lower = run(request);
  print("spasm, threshold 3 N m", lower);
  EXPECT_EQ(lower.yield_nm, 3.0);
  ASSERT_GT(lower.first_yield_s, 0.0);
  EXPECT_LT(lower.first_yield_s, deflt.first_yield_s);
}

}  // namespace
}  // namespace hybridarm
