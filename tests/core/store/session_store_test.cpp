#include "core/store/session_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/store/session_review.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "core/version.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

template <typename F>
StoreErrorKind kindOf(F f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.kind();
  }
  return StoreErrorKind::kDatabase;
}

class SessionStoreTest : public ::testing::Test {
 protected:
  TempDir dir_;
  fs::path path_ = dir_.file("sessions.sqlite");
  std::unique_ptr<SessionStore> store_ = SessionStore::open(path_);
};

TEST_F(SessionStoreTest, PatientsAreCreatedFoundAndKeptUnique) {
  PatientInfo p;
  p.code = "P-0042";
  p.name = "Anna Example";
  p.birth_year = 1955;
  p.affected_side = AffectedSide::kRight;
  p.notes = "prefers morning sessions";
  const std::int64_t id = store_->createPatient(p);
  const auto found = store_->findPatient("P-0042");
  ASSERT_TRUE(found);
  EXPECT_EQ(found->id, id);
  EXPECT_EQ(found->info.name, "Anna Example");
  EXPECT_EQ(found->info.birth_year, 1955);
  EXPECT_EQ(found->info.affected_side, AffectedSide::kRight);
  EXPECT_EQ(found->info.notes, "prefers morning sessions");
  EXPECT_FALSE(store_->findPatient("P-0043"));
  EXPECT_EQ(kindOf([&] { store_->createPatient(p); }), StoreErrorKind::kConflict);
  PatientInfo bad;
  bad.code = "";
  EXPECT_EQ(kindOf([&] { store_->createPatient(bad); }), StoreErrorKind::kInvalidArgument);
  bad.code = "P-1";
  bad.birth_year = 1850;
  EXPECT_EQ(kindOf([&] { store_->createPatient(bad); }), StoreErrorKind::kInvalidArgument);
}

TEST_F(SessionStoreTest, TextIsBoundNeverPastedIntoSql) {
  PatientInfo p;
  p.code = "x'); DROP TABLE patient; --";
  p.name = "Robert'); DELETE FROM session; --";
  store_->createPatient(p);
  const auto found = store_->findPatient(p.code);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->info.name, p.name);
  EXPECT_EQ(SessionReview::open(path_)->patients().size(), 1U);
}

TEST_F(SessionStoreTest, ASessionKeepsItsSetupAndVersion) {
  const std::int64_t id = test::beginTestSession(*store_);
  auto review = SessionReview::open(path_);
  const SessionDetails d = review->session(id);
  EXPECT_TRUE(d.summary.isOpen());
  EXPECT_EQ(d.summary.patient_code, "P-0001");
  EXPECT_EQ(d.summary.therapist, "Dr. Example");
  EXPECT_EQ(d.summary.software_version, std::string(kSoftwareVersion));
  EXPECT_EQ(d.summary.mode, "patient_in_charge");
  EXPECT_EQ(d.summary.rate_hz, 1000.0);
  EXPECT_EQ(d.profile_json, R"({"name":"paper-j2"})");
  EXPECT_EQ(d.parameters_json, R"({"controller":{"stiffness_nm_per_rad":2.5}})");
  EXPECT_EQ(d.profile_sha256, std::string(64, 'a'));
  EXPECT_EQ(d.safety_limits_json, R"({"velocity":{"limit_rad_s":3.14}})");
  EXPECT_EQ(d.joint_names, (std::vector<std::string>{"J2"}));
  EXPECT_EQ(review->channels(id).size(), makeSessionChannels(d.joint_names).size());
}

TEST_F(SessionStoreTest, APatientsLatestArmCalibrationComesBackWithItsSession) {
  const std::int64_t first = test::beginTestSession(*store_, "P-0001");
  const std::int64_t second = test::beginTestSession(*store_, "P-0001");
  const std::int64_t other = test::beginTestSession(*store_, "P-0002");
  const std::int64_t patient = store_->findPatient("P-0001")->id;
  EXPECT_FALSE(store_->latestArmCalibration(patient));
  ArmCalibration c;
  c.patient_id = patient;
  c.session_id = first;
  c.created_unix_ns = 1000;
  c.model = {1.06, 1.82, 0.04, 0.48, 0.54};
  c.result_json = R"({"accepted":true})";
  const std::int64_t older = store_->saveArmCalibration(c);
  c.session_id = second;
  c.created_unix_ns = 2000;
  c.model.inertia_kgm2 = 1.1;
  const std::int64_t newer = store_->saveArmCalibration(c);
  EXPECT_GT(newer, older);
  const auto latest = store_->latestArmCalibration(patient);
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->id, newer);
  EXPECT_EQ(latest->session_id, second);
  EXPECT_EQ(latest->created_unix_ns, 2000);
  EXPECT_EQ(latest->model, c.model);
  EXPECT_EQ(latest->result_json, R"({"accepted":true})");
  EXPECT_FALSE(store_->latestArmCalibration(store_->findPatient("P-0002")->id));

  // Another patient's session, an unknown one, a value out of range, a report that is not JSON.
  c.session_id = other;
  EXPECT_EQ(kindOf([&] { store_->saveArmCalibration(c); }), StoreErrorKind::kInvalidArgument);
  c.session_id = 99;
  EXPECT_EQ(kindOf([&] { store_->saveArmCalibration(c); }), StoreErrorKind::kNotFound);
  c.session_id = second;
  c.model.inertia_kgm2 = 0.0;
  EXPECT_EQ(kindOf([&] { store_->saveArmCalibration(c); }), StoreErrorKind::kInvalidArgument);
  c.model.inertia_kgm2 = 1.1;
  c.model.coulomb_friction_nm = std::nan("");
  EXPECT_EQ(kindOf([&] { store_->saveArmCalibration(c); }), StoreErrorKind::kInvalidArgument);
  c.model.coulomb_friction_nm = 0.5;
  c.result_json = "{";
  EXPECT_EQ(kindOf([&] { store_->saveArmCalibration(c); }), StoreErrorKind::kInvalidArgument);
  EXPECT_EQ(store_->latestArmCalibration(patient)->id, newer);
}

TEST_F(SessionStoreTest, BeginSessionRefusesWhatItCannotStore) {
  const auto patient = store_->createPatient({"P-1", "", std::nullopt, AffectedSide::kUnknown, ""});
  auto info = test::sessionInfoFor(patient);
  info.patient_id = patient + 100;
  EXPECT_EQ(kindOf([&] { store_->beginSession(info); }), StoreErrorKind::kNotFound);
  info = test::sessionInfoFor(patient);
  info.profile_json = "{not json";
  EXPECT_EQ(kindOf([&] { store_->beginSession(info); }), StoreErrorKind::kInvalidArgument);
  info = test::sessionInfoFor(patient);
  info.therapist.clear();
  EXPECT_EQ(kindOf([&] { store_->beginSession(info); }), StoreErrorKind::kInvalidArgument);
  info = test::sessionInfoFor(patient, {"J1", "J2", "J3", "J4", "J5"});
  EXPECT_EQ(kindOf([&] { store_->beginSession(info); }), StoreErrorKind::kInvalidArgument);
  // #15: the limits must be JSON, the profile's hash 64 lower-case hex digits.
  info = test::sessionInfoFor(patient);
  info.safety_limits_json = "{limits";
  EXPECT_EQ(kindOf([&] { store_->beginSession(info); }), StoreErrorKind::kInvalidArgument);
  for (const std::string& bad :
       {std::string(63, 'a'), std::string(64, 'A'), std::string(64, 'g')}) {
    info = test::sessionInfoFor(patient);
    info.profile_sha256 = bad;
    EXPECT_EQ(kindOf([&] { store_->beginSession(info); }), StoreErrorKind::kInvalidArgument) << bad;
  }
  EXPECT_TRUE(SessionReview::open(path_)->listSessions().empty());
}

TEST_F(SessionStoreTest, EventsAndParameterChangesComeBackInTimeOrderWithTheirAuthors) {
  const std::int64_t id = test::beginTestSession(*store_);
  // Logged out of time order on purpose; the two at t = 2 s keep the order they were logged in.
  store_->logEvent(id, {0, 3'000'000'000, EventKind::kEmergencyStop, std::nullopt, "e-stop button",
                        Actor::kTherapist, "Dr. Example"});
  store_->logEvent(id, {0, 1'000'000'000, EventKind::kModeSwitch, std::nullopt, "robot_in_charge",
                        Actor::kTherapist, "Dr. Example"});
  store_->logEvent(id, {0, 2'000'000'000, EventKind::kLimitHit, 7, "motor nominal torque",
                        Actor::kSupervisor, ""});
  store_->logEvent(id, {0, 2'000'000'000, EventKind::kNote, std::nullopt, "patient reports fatigue",
                        Actor::kTherapist, "Dr. Example"});
  store_->logParameterChange(id, {0, 2'500'000'000, "controller.stiffness_nm_per_rad", "2.5", "3.0",
                                  Actor::kTherapist, "Dr. Example"});
  store_->logParameterChange(
      id, {0, 500'000'000, "supervisor.max_qh_nm", "", "1.6", Actor::kSystem, ""});
  auto review = SessionReview::open(path_);
  const auto events = review->events(id);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].kind, EventKind::kModeSwitch);
  EXPECT_EQ(events[1].kind, EventKind::kLimitHit);
  EXPECT_EQ(events[1].code, 7);
  EXPECT_EQ(events[1].actor, Actor::kSupervisor);
  EXPECT_EQ(events[2].kind, EventKind::kNote);
  EXPECT_EQ(events[2].actor_name, "Dr. Example");
  EXPECT_EQ(events[3].kind, EventKind::kEmergencyStop);
  const auto changes = review->parameterChanges(id);
  ASSERT_EQ(changes.size(), 2U);
  EXPECT_EQ(changes[0].name, "supervisor.max_qh_nm");
  EXPECT_EQ(changes[0].old_value_json, "");
  EXPECT_EQ(changes[1].old_value_json, "2.5");
  EXPECT_EQ(changes[1].new_value_json, "3.0");
  const auto middle = review->events(id, {1'500'000'000, 2'000'000'000});
  ASSERT_EQ(middle.size(), 2U);
  EXPECT_EQ(review->parameterChanges(id, {0, 1'000'000'000}).size(), 1U);
  EXPECT_EQ(kindOf([&] {
              store_->logParameterChange(id, {0, 0, "x", "", "not json", Actor::kSystem, ""});
            }),
            StoreErrorKind::kInvalidArgument);
  EXPECT_EQ(kindOf([&] { store_->logEvent(id + 1, {}); }), StoreErrorKind::kNotFound);
}

TEST_F(SessionStoreTest, AFaultKeepsItsBlackBoxBitExact) {
  const std::int64_t id = test::beginTestSession(*store_);
  std::mt19937_64 rng(9);
  std::vector<TelemetrySample> box;
  for (int i = 0; i < 2000; ++i) box.push_back(testing::randomSample(rng, 1));  // 2 s at 1 kHz
  const std::int64_t event = store_->logFault(
      id,
      {0, 42'000'000'000, EventKind::kFault, 0x2310, "drive overcurrent", Actor::kSupervisor, ""},
      box);
  auto review = SessionReview::open(path_);
  const auto boxes = review->blackBoxes(id);
  ASSERT_EQ(boxes.size(), 1U);
  EXPECT_EQ(boxes[0].event_id, event);
  ASSERT_EQ(boxes[0].samples.size(), box.size());
  for (std::size_t i = 0; i < box.size(); ++i)
    ASSERT_EQ(test::sampleDifference(boxes[0].samples[i], box[i]), "") << i;
  const auto events = review->events(id);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].code, 0x2310);
  EXPECT_EQ(events[0].text, "drive overcurrent");
  EXPECT_EQ(
      kindOf([&] {
        store_->logFault(id, {0, 0, EventKind::kNote, std::nullopt, "", Actor::kSystem, ""}, box);
      }),
      StoreErrorKind::kInvalidArgument);
}

TEST_F(SessionStoreTest, EndingASession) {
  const std::int64_t id = test::beginTestSession(*store_);
  EXPECT_EQ(kindOf([&] { store_->endSession(id, EndReason::kCrashed, 1); }),
            StoreErrorKind::kInvalidArgument);
  store_->endSession(id, EndReason::kStopped, 1'797'000'600'000'000'000);
  EXPECT_EQ(kindOf([&] { store_->endSession(id, EndReason::kCompleted, 2); }),
            StoreErrorKind::kConflict);
  EXPECT_EQ(kindOf([&] { store_->endSession(id + 7, EndReason::kCompleted, 2); }),
            StoreErrorKind::kNotFound);
  const auto s = SessionReview::open(path_)->session(id).summary;
  EXPECT_EQ(s.end_reason, EndReason::kStopped);
  EXPECT_EQ(s.ended_unix_ns, 1'797'000'600'000'000'000);
  EXPECT_TRUE(s.recordingComplete());
  store_->markIncomplete(id, "the plant reported missed exchanges");
  store_->markIncomplete(id, "a second reason is not kept");
  EXPECT_EQ(SessionReview::open(path_)->session(id).summary.incomplete_reason,
            "the plant reported missed exchanges");
}

TEST_F(SessionStoreTest, RecoveryClosesWhatACrashLeftOpenAndKeepsItsSamples) {
  const std::int64_t crashed = test::beginTestSession(*store_);
  const std::int64_t ended = test::beginTestSession(*store_);
  store_->endSession(ended, EndReason::kCompleted, 5);
  testing::SyntheticTelemetry synth;
  SpscRing<TelemetrySample> ring(4096);
  {
    Recorder recorder(*store_, crashed, ring);
    recorder.start();
    for (std::uint64_t i = 0; i < 3000; ++i) ring.push(synth.sample(i));
    recorder.stop();
  }
  // A crash: the store goes away without endSession().
  store_.reset();
  store_ = SessionStore::open(path_);
  EXPECT_EQ(store_->recoverCrashedSessions(), (std::vector<std::int64_t>{crashed}));
  EXPECT_TRUE(store_->recoverCrashedSessions().empty());
  auto review = SessionReview::open(path_);
  const auto s = review->session(crashed).summary;
  EXPECT_EQ(s.end_reason, EndReason::kCrashed);
  EXPECT_FALSE(s.recordingComplete());
  EXPECT_NE(s.incomplete_reason.find("crash"), std::string::npos);
  EXPECT_EQ(s.samples_written, 3000);
  EXPECT_EQ(s.ended_unix_ns, s.started_unix_ns + 2'999'000'000);  // start + last loop_time
  EXPECT_EQ(review->loadSamples(crashed).size(), 3000U);
  EXPECT_EQ(review->session(ended).summary.end_reason, EndReason::kCompleted);
}

TEST_F(SessionStoreTest, RecoveryAndEndLeaveASessionBeingRecordedAlone) {
  const std::int64_t id = test::beginTestSession(*store_);
  SpscRing<TelemetrySample> ring(1024);
  Recorder recorder(*store_, id, ring);
  recorder.start();
  EXPECT_TRUE(store_->recoverCrashedSessions().empty());
  EXPECT_EQ(kindOf([&] { store_->endSession(id, EndReason::kCompleted, 1); }),
            StoreErrorKind::kConflict);
  Recorder second(*store_, id, ring);
  EXPECT_EQ(kindOf([&] { second.start(); }), StoreErrorKind::kConflict);
  recorder.stop();
  store_->endSession(id, EndReason::kCompleted, 1);
  Recorder late(*store_, id, ring);
  EXPECT_EQ(kindOf([&] { late.start(); }), StoreErrorKind::kConflict);
}

}  // namespace
}  // namespace hybridarm::core
