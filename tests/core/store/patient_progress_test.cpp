// #17: a patient's progress, one row per session. Hand-made samples check each figure's
// arithmetic; two sessions run on the simulation clock by the session service check that a row
// is the session's summary figures and its recorded settings.
#include <gtest/gtest.h>

#include <cmath>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/profile/device_profile.h"
#include "core/rt/supervisor_codes.h"
#include "core/session/therapy_session.h"
#include "core/store/patient_progress.h"
#include "core/store/recorder.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

constexpr auto kParameters =
    R"({"controller":{"controller.stiffness_nm_per_rad":30.0,"controller.damping_nms_per_rad":2.0,)"
    R"("controller.resist.viscous_nms_per_rad":0.5,"controller.resist.constant_nm":0.0}})";

// 500 samples 1 ms apart, q rising 1 mrad a cycle, Qh (the estimate) 1 N m, Qp 2 N m, Qe 1 N m,
// driven from sample `driven_from` on.
void recordRamp(SessionStore& store, std::int64_t id, std::uint64_t driven_from) {
  SpscRing<TelemetrySample> ring(1024);
  Recorder recorder(store, id, ring);
  recorder.start();
  for (std::uint64_t i = 0; i < 500; ++i) {
    TelemetrySample s{};
    s.cycle = i;
    s.loop_time_ns = static_cast<std::int64_t>(i) * 1'000'000;
    s.sensors.joints[0].q_rad = 0.001 * static_cast<double>(i);
    s.outputs.joints[0].qh_estimate_nm = 1.0;
    s.outputs.joints[0].qp_nm = 2.0;
    s.outputs.joints[0].qe_nm = 1.0;
    s.command.joints[0].enable = i >= driven_from;
    s.outputs.supervisor_state = SupervisorState::kRunning;
    ring.push(s);
  }
  recorder.stop();
}

class PatientProgressTest : public ::testing::Test {
 protected:
  test::TempDir dir_;
  std::filesystem::path db_ = dir_.file("progress.sqlite");
};

TEST_F(PatientProgressTest, OneRowPerSessionOfThePatientWithItsFiguresAndSettings) {
  {
    auto store = SessionStore::open(db_);
    PatientInfo p;
    p.code = "P-0042";
    const std::int64_t patient = store->createPatient(p);
    SessionInfo info = test::sessionInfoFor(patient);
    info.parameters_json = kParameters;
    const std::int64_t first = store->beginSession(info);
    recordRamp(*store, first, 0);
    store->logParameterChange(first, {0, 100'000'000, "controller.stiffness_nm_per_rad", "30.0",
                                      "45.0", Actor::kTherapist, "Dr. Example"});
    store->logParameterChange(
        first, {0, 200'000'000, "controller.gain", "1", "2", Actor::kTherapist, "Dr. Example"});
    store->logEvent(first, {0, 300'000'000, EventKind::kEmergencyStop, std::nullopt, "pressed",
                            Actor::kTherapist, ""});
    store->endSession(first, EndReason::kStopped, info.started_unix_ns + 1'000'000'000);
    info.started_unix_ns += 86'400'000'000'000;  // the next day
    info.mode = "robot_in_charge";
    const std::int64_t second = store->beginSession(info);
    recordRamp(*store, second, 250);
    store->endSession(second, EndReason::kCompleted, info.started_unix_ns + 1'000'000'000);
    (void)test::beginTestSession(*store, "P-0099");  // another patient's
  }
  auto review = SessionReview::open(db_);
  const std::vector<ProgressRow> rows = patientProgress(*review, "P-0042");
  ASSERT_EQ(rows.size(), 2U);
  const ProgressRow& a = rows[0];
  const ProgressRow& b = rows[1];
  EXPECT_LT(a.started_unix_ns, b.started_unix_ns);
  EXPECT_EQ(a.mode, "patient_in_charge");
  EXPECT_EQ(b.mode, "robot_in_charge");
  EXPECT_EQ(a.end_reason, EndReason::kStopped);
  EXPECT_DOUBLE_EQ(a.figures.duration_s, 0.5);  // 500 cycles at 1 kHz
  EXPECT_NEAR(a.rangeOfMotionRad(), 0.499, 1e-12);
  EXPECT_NEAR(progressValue(a, ProgressColumn::kRangeOfMotion), 0.499 * 180.0 / M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(a.figures.figures.peak_qh_nm, 1.0);
  // Every step of 1 mrad: the device's work |(2 + 1) x 0.001| = 3 mJ, the patient's 1 mJ;
  // share 3 / (3 + 1) = 75 % over the 499 steps. Driven from sample 250 on: 250 steps of the
  // device (samples 250..499, each with the step from the sample before) against 499 of the
  // patient: 3 x 250 / (3 x 250 + 499) = 750 / 1249.
  EXPECT_NEAR(a.figures.figures.device_work_share, 0.75, 1e-12);
  EXPECT_NEAR(a.figures.figures.device_work_j, 3.0 * 0.499, 1e-12);
  EXPECT_NEAR(b.figures.figures.device_work_share, 750.0 / 1249.0, 1e-12);
  EXPECT_NEAR(progressValue(a, ProgressColumn::kDeviceWorkShare), 75.0, 1e-9);
  EXPECT_EQ(a.settings_at_start.stiffness_nm_per_rad, 30.0);
  EXPECT_EQ(a.settings_at_start.damping_nms_per_rad, 2.0);
  EXPECT_EQ(a.settings_at_start.resist_viscous_nms_per_rad, 0.5);
  EXPECT_EQ(a.settings_at_start.resist_constant_nm, 0.0);
  EXPECT_EQ(a.settings_at_end.stiffness_nm_per_rad, 45.0);
  EXPECT_EQ(a.setting_changes, 1);  // controller.gain is no assistance setting
  EXPECT_EQ(b.settings_at_end, b.settings_at_start);
  EXPECT_EQ(a.figures.emergency_stops, 1);
  EXPECT_EQ(progressValue(a, ProgressColumn::kEmergencyStops), 1.0);
  EXPECT_EQ(b.figures.faults, 0);
}

TEST_F(PatientProgressTest, AnUnknownPatientIsRefusedByCodeAndOneWithoutSessionsHasNoRows) {
  {
    auto store = SessionStore::open(db_);
    PatientInfo p;
    p.code = "P-NEW";
    (void)store->createPatient(p);
  }
  auto review = SessionReview::open(db_);
  EXPECT_TRUE(patientProgress(*review, "P-NEW").empty());
  try {
    (void)patientProgress(*review, "P-NOPE");
    FAIL() << "an unknown patient gave rows";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("'P-NOPE'"), std::string::npos) << e.what();
  }
}

// Two sessions of one patient on the simulation clock, as `hybridarm-cli run --db` records them:
// the paper's sweep with the robot in charge of a relaxed arm, then the active patient in charge.
std::int64_t recordRun(SessionStore& store, std::int64_t patient, app::RunMode mode,
                       double stiffness) {
  app::RunRequest run;
  run.mode = mode;
  run.duration_s = 3.0;
  run.sweep_duration_s = 1.0;
  run.velocity_limit_rad_s = 6.5;
  run.stiffness_nm_per_rad = stiffness;
  SessionRequest request = app::sessionRequestFor(
      run, defaultProfile(), std::string(defaultProfileText()), "built-in paper-j2");
  request.record = {&store, patient, "Dr. Progress"};
  app::DevicePlantFactory factory;
  auto session = TherapySession::open(std::move(request), factory);
  (void)session->run([](const TelemetrySample&) {});
  return session->sessionId();
}

TEST_F(PatientProgressTest, SessionsOnTheSimulationClockGiveTheirSummaryFiguresAndSettings) {
  std::int64_t robot = 0;
  std::int64_t patient = 0;
  {
    auto store = SessionStore::open(db_);
    PatientInfo p;
    p.code = "P-SIM";
    const std::int64_t id = store->createPatient(p);
    robot = recordRun(*store, id, app::RunMode::kRobot, 250.0);
    patient = recordRun(*store, id, app::RunMode::kPatient, 2.0);
  }
  auto review = SessionReview::open(db_);
  const std::vector<ProgressRow> rows = patientProgress(*review, "P-SIM");
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].session_id, robot);
  EXPECT_EQ(rows[1].session_id, patient);
  EXPECT_EQ(rows[0].mode, "robot_in_charge");
  EXPECT_EQ(rows[1].mode, "patient_in_charge");
  for (const ProgressRow& row : rows) {
    const StoredSessionFigures f = computeSessionFigures(*review, row.session_id);
    EXPECT_EQ(row.figures.duration_s, f.duration_s);
    EXPECT_GE(row.figures.duration_s, 3.0);
    EXPECT_EQ(row.figures.figures.q_min_rad, f.figures.q_min_rad);
    EXPECT_EQ(row.figures.figures.q_max_rad, f.figures.q_max_rad);
    EXPECT_EQ(row.figures.figures.peak_qh_nm, f.figures.peak_qh_nm);
    EXPECT_EQ(row.figures.figures.rms_qh_nm, f.figures.rms_qh_nm);
    EXPECT_EQ(row.figures.figures.device_work_share, f.figures.device_work_share);
    EXPECT_GT(row.rangeOfMotionRad(), 0.1) << "the sweep moved the joint";
  }
  EXPECT_EQ(rows[0].settings_at_start.stiffness_nm_per_rad, 250.0);
  EXPECT_EQ(rows[1].settings_at_start.stiffness_nm_per_rad, 2.0);
  EXPECT_TRUE(rows[0].settings_at_start.damping_nms_per_rad.has_value());
  // The robot moves a relaxed arm: most of the work is the device's; an active patient in charge
  // moves the joint with the device only yielding, so the device's share falls.
  EXPECT_GT(rows[0].figures.figures.device_work_share, 0.5);
  EXPECT_LT(rows[1].figures.figures.device_work_share, rows[0].figures.figures.device_work_share);
}

}  // namespace
}  // namespace hybridarm::core
