// The session service (#15): what TherapySession takes from the profile and the device's rule,
// what its record says, and that every way a session ends closes the record. On the simulated
// exoskeleton, on the simulation clock unless a test needs the loop's own thread.
#include "core/session/therapy_session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/safety/safety_limits_json.h"
#include "core/session/device_safety_rules.h"
#include "core/session/session_record.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm {
namespace {

using core::DeviceKind;
using core::SessionRequest;
using core::TherapySession;

/// A robot-in-charge session on the simulation clock, recorded in `store` when given.
SessionRequest robotRequest(core::SessionStore* store = nullptr, std::int64_t patient = 0) {
  app::RunRequest r;
  r.mode = app::RunMode::kRobot;
  r.duration_s = 0.5;
  r.qm_rad = core::degToRad(10.0);  // 10 deg x 6 rad/s stays below the default pi rad/s
  SessionRequest s = app::sessionRequestFor(r, core::defaultProfile(),
                                            std::string(core::defaultProfileText()), "built-in");
  s.record = {store, patient, "Dr. Test"};
  return s;
}

/// Hands out the simulation for any device kind, at a period of its choosing: lets the service's
/// own checks be seen for the real device's kind, which this machine cannot open.
class SimulationAsAnyDevice final : public core::PlantFactory {
 public:
  explicit SimulationAsAnyDevice(double period_s = 0.0) : period_s_(period_s) {}
  std::unique_ptr<core::SessionPlant> open(const SessionRequest& request) override {
    ++opened;
    SessionRequest sim = request;
    if (period_s_ > 0.0) sim.profile.control_period_s = period_s_;
    sim.device = DeviceKind::kSimulated;
    keep_.push_back(std::make_unique<SessionRequest>(sim));
    return app::DevicePlantFactory().open(*keep_.back());
  }
  int opened = 0;

 private:
  double period_s_;
  std::vector<std::unique_ptr<SessionRequest>> keep_;
};

class FailingFactory final : public core::PlantFactory {
 public:
  std::unique_ptr<core::SessionPlant> open(const SessionRequest&) override {
    throw std::runtime_error("the interface can0 cannot be opened: no such device");
  }
};

struct Recorded {
  test::TempDir dir;
  std::unique_ptr<core::SessionStore> store;
  std::int64_t patient = 0;
  Recorded() : store(core::SessionStore::open(dir.file("s.sqlite"))) {
    core::PatientInfo p;
    p.code = "P-1";
    patient = store->createPatient(p);
  }
  [[nodiscard]] std::unique_ptr<core::SessionReview> review() const {
    return core::SessionReview::open(dir.file("s.sqlite"));
  }
};

TEST(SessionLimits, TheRealDeviceGetsExactlyTheProfilesDefaults) {
  const core::DeviceProfile profile = core::defaultProfile();
  const core::JointProfile& joint = profile.drivenJoint();
  EXPECT_EQ(core::safetyLimitsJsonText(core::sessionSafetyLimits(profile, DeviceKind::kCan, {})),
            core::safetyLimitsJsonText(core::defaultSafetyLimits(joint, profile.safety)));
  EXPECT_EQ(core::safetyRuleFor(DeviceKind::kCan).name, "device-defaults");
}

// The simulated joint cannot be hurt by a late cycle: both simulated devices, GUI or CLI, widen
// the cycle-timing watchdog by the same named rule, and nothing else.
TEST(SessionLimits, TheSimulatedDevicesWidenOnlyTheCycleTimingWatchdog) {
  const core::DeviceProfile profile = core::defaultProfile();
  const core::JointProfile& joint = profile.drivenJoint();
  for (const DeviceKind kind : {DeviceKind::kSimulated, DeviceKind::kEmulatedCan}) {
    core::SafetyLimits l = core::sessionSafetyLimits(profile, kind, {});
    EXPECT_EQ(core::safetyRuleFor(kind).name, "simulated-joint-timing");
    EXPECT_EQ(l.watchdog.max_overrun_cycles, 25U);
    EXPECT_EQ(l.watchdog.max_skipped_deadlines, 250U);
    EXPECT_EQ(l.watchdog.max_overruns_in_window, 250U);
    const core::SafetyLimits d = core::defaultSafetyLimits(joint, profile.safety);
    EXPECT_EQ(l.watchdog.max_bad_exchanges, d.watchdog.max_bad_exchanges);
    EXPECT_EQ(l.watchdog.max_bad_in_window, d.watchdog.max_bad_in_window);
    l.watchdog = d.watchdog;
    EXPECT_EQ(core::safetyLimitsJsonText(l), core::safetyLimitsJsonText(d));
  }
}

TEST(SessionLimits, AVelocityOverrideMovesTheFaultAndTheBrakeWithIt) {
  const core::DeviceProfile profile = core::defaultProfile();
  core::SafetyOverrides o;
  o.velocity_limit_rad_s = 6.5;
  const core::SafetyLimits l = core::sessionSafetyLimits(profile, DeviceKind::kCan, o);
  EXPECT_EQ(l.velocity.limit_rad_s, 6.5);
  EXPECT_EQ(l.velocity.fault_rad_s, 9.75);
  // The brake reaches the joint torque limit at the fault threshold: 14 N m / 3.25 rad/s.
  EXPECT_NEAR(l.velocity.brake_damping_nms_per_rad, l.torque.joint_torque_nm / 3.25, 1e-12);
  o.velocity_limit_rad_s = -1.0;
  EXPECT_THROW((void)core::sessionSafetyLimits(profile, DeviceKind::kCan, o),
               std::invalid_argument);
}

// The profile's safety section is the ceiling a session may not raise: 401 deg/s is refused by
// name, as is a patient's interaction threshold above the profile's.
TEST(SessionLimits, AnOverrideAboveTheProfilesCeilingIsRefusedByName) {
  const core::DeviceProfile profile = core::defaultProfile();
  core::SafetyOverrides o;
  o.velocity_limit_rad_s = 401.0 * std::numbers::pi / 180.0;
  try {
    (void)core::sessionSafetyLimits(profile, DeviceKind::kSimulated, o);
    ADD_FAILURE() << "401 deg/s was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("velocity_limit_max_deg_s"));
    EXPECT_THAT(e.what(), testing::HasSubstr("400.0 deg/s"));
  }
  o.velocity_limit_rad_s.reset();
  o.interaction_yield_nm = 3.5;
  EXPECT_EQ(core::sessionSafetyLimits(profile, DeviceKind::kSimulated, o).interaction.yield_nm,
            3.5);
  o.interaction_yield_nm = 6.5;
  try {
    (void)core::sessionSafetyLimits(profile, DeviceKind::kSimulated, o);
    ADD_FAILURE() << "6.5 N m was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("interaction_yield_nm"));
  }
}

// #16: Kd, Bd and the trajectory's frequency are bounded by the profile's ratings, not by the
// code's constants: a profile rated for 300 N m/rad refuses Kd 400 by name, for the GUI (which
// asks checkControllerConfig) and the CLI (TherapySession::open) alike; the ratings themselves are
// bounded.
TEST(SessionLimits, TheControllersSettingsAreBoundedByTheProfilesRatings) {
  nlohmann::json text = nlohmann::json::parse(core::defaultProfileText());
  text["safety"]["stiffness_max_nm_per_rad"] = 300.0;
  text["safety"]["damping_max_nms_per_rad"] = 20.0;
  text["safety"]["frequency_max_rad_s"] = 4.0;
  const core::DeviceProfile rated = core::parseProfile(text.dump(), "rated.json");
  const core::JointProfile& joint = rated.drivenJoint();
  EXPECT_EQ(joint.ratings.stiffness_max_nm_per_rad, 300.0);
  core::ControllerConfig c;
  c.mode = core::ControlMode::kRobotInCharge;
  c.trajectory.kind = core::TrajectoryKind::kHarmonic;
  c.trajectory.q0_rad = 4.1;
  c.trajectory.qm_rad = 0.2;
  c.trajectory.omega_start_rad_s = 3.0;
  c.stiffness_nm_per_rad = 300.0;
  c.damping_nms_per_rad = 20.0;
  EXPECT_EQ(core::checkControllerConfig(c, joint), std::nullopt);
  c.stiffness_nm_per_rad = 400.0;
  EXPECT_THAT(core::checkControllerConfig(c, joint).value_or(""),
              testing::HasSubstr("stiffness Kd"));
  EXPECT_EQ(core::checkControllerConfig(c, core::defaultProfile().drivenJoint()), std::nullopt)
      << "the built-in profile keeps its 500 N m/rad";
  c.stiffness_nm_per_rad = 300.0;
  c.damping_nms_per_rad = 25.0;
  EXPECT_THAT(core::checkControllerConfig(c, joint).value_or(""), testing::HasSubstr("damping Bd"));
  c.damping_nms_per_rad = 20.0;
  c.trajectory.omega_start_rad_s = 5.0;
  EXPECT_THAT(core::checkControllerConfig(c, joint).value_or(""), testing::HasSubstr("frequency"));
  EXPECT_EQ(core::maxStiffness(core::ControlMode::kPatientInCharge, joint.ratings),
            core::kPatientInChargeMaxStiffness);
  text["safety"]["stiffness_max_nm_per_rad"] = 5000.0;
  try {
    (void)core::parseProfile(text.dump(), "rated.json");
    ADD_FAILURE() << "a rating of 5000 N m/rad was accepted";
  } catch (const core::ProfileError& e) {
    EXPECT_EQ(e.field(), "safety.stiffness_max_nm_per_rad");
  }
}

TEST(SessionRecord, TheLimitsRoundTripThroughTheirJson) {
  const core::DeviceProfile profile = core::defaultProfile();
  core::SafetyLimits l = core::defaultSafetyLimits(profile.drivenJoint());
  l.range.wall_onset_rad = 0.0625;
  l.watchdog.max_overrun_cycles = 7;
  l.safe_state.emergency_stop = core::EmergencyStopReaction::kCutMotor;
  const std::string text = core::safetyLimitsJsonText(l);
  EXPECT_EQ(core::safetyLimitsJsonText(core::safetyLimitsFromJson(text)), text);
  EXPECT_NE(text.find(R"("emergency_stop":"cut_motor")"), std::string::npos) << text;
  EXPECT_THROW((void)core::safetyLimitsFromJson(R"({"range":{}})"), std::invalid_argument);
}

// A known digest: SHA-256("abc") (FIPS 180-2, appendix B.1).
TEST(SessionRecord, TheProfileHashIsSha256OfItsText) {
  EXPECT_EQ(core::profileSha256("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

// The control period is the profile's, for every device: the factory is given the profile, and
// the session refuses a plant that runs at another period instead of stretching its time.
TEST(SessionService, AllDevicesRunAtTheProfilesPeriodAndAnotherPeriodIsRefused) {
  SessionRequest r = robotRequest();
  r.profile.control_period_s = 2e-3;
  SimulationAsAnyDevice plants;
  const auto s = TherapySession::open(r, plants);
  EXPECT_EQ(s->periodSeconds(), 2e-3);
  const auto summary = s->run({});
  // 0.5 s at 500 Hz, then the stop that ends every session (#16), within its wind-down.
  EXPECT_GE(summary.loop.cycles, 250U);
  EXPECT_LT(summary.loop.cycles, 250U + 1500U);
  EXPECT_NEAR(summary.loop_time_s, static_cast<double>(summary.loop.cycles) * 2e-3, 1e-12);

  r.device = DeviceKind::kCan;
  r.clock = core::ClockMode::kRealtime;  // the real device's clock; the session never runs
  SimulationAsAnyDevice wrong(1e-3);
  try {
    (void)TherapySession::open(r, wrong);
    ADD_FAILURE() << "a plant at 1 ms was accepted for a profile of 2 ms";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 ms"), std::string::npos) << e.what();
  }
}

TEST(SessionService, ABadRequestIsRefusedBeforeAnyPlantIsOpened) {
  SimulationAsAnyDevice plants;
  SessionRequest fast = robotRequest();
  fast.controller->trajectory.qm_rad = core::degToRad(40.0);  // 40 deg x 6 rad/s = 4.2 rad/s
  try {
    (void)TherapySession::open(fast, plants);
    ADD_FAILURE() << "a sweep above the velocity limit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the supervisor's joint-velocity limit"),
              std::string::npos)
        << e.what();
  }
  SessionRequest stiff = robotRequest();
  stiff.controller->stiffness_nm_per_rad = 900.0;
  EXPECT_THROW((void)TherapySession::open(stiff, plants), std::invalid_argument);
  EXPECT_EQ(plants.opened, 0);
}

// A simulated clock runs the loop as fast as it can: never against the real bus and arm.
TEST(SessionService, TheRealDeviceIsRefusedOnTheSimulationClock) {
  SimulationAsAnyDevice plants;
  SessionRequest r = robotRequest();
  r.device = DeviceKind::kCan;
  r.clock = core::ClockMode::kSimulated;
  try {
    (void)TherapySession::open(r, plants);
    ADD_FAILURE() << "the real device was opened on the simulation clock";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wall clock only"), std::string::npos) << e.what();
  }
  EXPECT_EQ(plants.opened, 0);
}

TEST(SessionService, ADeviceThatCannotOpenLeavesNoSessionInTheRecord) {
  Recorded db;
  FailingFactory plants;
  EXPECT_THROW((void)TherapySession::open(robotRequest(db.store.get(), db.patient), plants),
               std::runtime_error);
  EXPECT_TRUE(db.review()->listSessions().empty());
}

TEST(SessionService, TheRecordSaysWhatRanWithWhichLimitsAndProfile) {
  Recorded db;
  app::DevicePlantFactory plants;
  const auto s = TherapySession::open(robotRequest(db.store.get(), db.patient), plants);
  const auto run = s->run({});
  const auto review = db.review();
  const core::SessionDetails d = review->session(s->sessionId());
  EXPECT_EQ(d.summary.end_reason, core::EndReason::kCompleted);
  EXPECT_EQ(d.summary.mode, "robot_in_charge");
  EXPECT_GE(d.summary.samples_written, 500);  // the duration, then the stop
  EXPECT_EQ(d.summary.samples_written, static_cast<std::int64_t>(run.loop.cycles));
  EXPECT_EQ(d.profile_sha256, core::profileSha256(core::defaultProfileText()));
  EXPECT_EQ(d.safety_limits_json, core::safetyLimitsJsonText(s->limits()));
  const nlohmann::json p = nlohmann::json::parse(d.parameters_json);
  EXPECT_EQ(p["safety"]["rule"], "simulated-joint-timing");
  EXPECT_EQ(p["run"]["clock"], "simulated");
  EXPECT_EQ(p["controller"]["controller.stiffness_nm_per_rad"], 300.0);
  EXPECT_EQ(p["device"]["simulated_patient"]["kind"], "relaxed_arm");
  EXPECT_EQ(d.joint_names, std::vector<std::string>{"J2"});
}

// #17: every session's record began with "supervisor refused arm" at 1 ms: the handler asked to
// arm before the sensors had given the plausible frames in a row the supervisor needs. It now
// waits for them: a fresh session arms and starts at its first try, and no refusal is recorded.
TEST(SessionService, AFreshSessionArmsWithoutARefusal) {
  Recorded db;
  app::DevicePlantFactory plants;
  const auto s = TherapySession::open(robotRequest(db.store.get(), db.patient), plants);
  (void)s->run({});
  const auto events = db.review()->events(s->sessionId());
  std::vector<std::string> notes;
  for (const core::SessionEvent& e : events) notes.push_back(e.text);
  EXPECT_THAT(notes, ::testing::Not(::testing::Contains(::testing::HasSubstr("refused"))));
  EXPECT_THAT(notes, ::testing::Not(::testing::Contains(::testing::HasSubstr("could not"))));
  EXPECT_THAT(notes, ::testing::Contains(::testing::HasSubstr("running")))
      << "the session drove: its start is recorded";
}

// #15: JSON is built by a library, not by concatenation: a quote or a backslash in the profile's
// strings and in its file's name is recorded and reads back as it was.
TEST(SessionService, QuotesAndBackslashesInTheProfileRecordAndReadBack) {
  Recorded db;
  std::string text(core::defaultProfileText());
  const std::string odd = R"(can"0\1)";
  nlohmann::json profile = nlohmann::json::parse(text);
  profile["can"]["interface"] = odd;
  profile["name"] = R"(paper "j2" \ odd)";
  text = profile.dump(2);
  const std::string source = (db.dir.path() / R"(a "quoted" \ profile.json)").string();
  std::ofstream(source) << text;
  SessionRequest r = robotRequest(db.store.get(), db.patient);
  r.profile = core::loadProfileFile(source);
  r.profile_text = text;
  r.profile_source = source;
  app::DevicePlantFactory plants;
  const auto s = TherapySession::open(r, plants);
  s->run({});
  const core::SessionDetails d = db.review()->session(s->sessionId());
  EXPECT_EQ(d.summary.profile_name, R"(paper "j2" \ odd)");
  EXPECT_EQ(nlohmann::json::parse(d.profile_json)["can"]["interface"], odd);
  const nlohmann::json p = nlohmann::json::parse(d.parameters_json);
  EXPECT_EQ(p["profile"]["source"], source);
  EXPECT_EQ(p["profile"]["name"], R"(paper "j2" \ odd)");
  EXPECT_EQ(d.profile_sha256, core::profileSha256(text));
}

TEST(SessionService, DestroyingAnOpenSessionClosesItsRecordAsStopped) {
  Recorded db;
  std::int64_t id = 0;
  {
    SimulationAsAnyDevice plants;
    SessionRequest r = robotRequest(db.store.get(), db.patient);
    r.duration_s = 0.0;
    r.clock = core::ClockMode::kSimulated;
    const auto s = TherapySession::open(r, plants);
    id = s->sessionId();
    s->startLoop();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (s->facade().status().loop.cycles < 1000 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // polling, not an assertion
    }
  }
  const auto summary = db.review()->session(id).summary;
  EXPECT_EQ(summary.end_reason, core::EndReason::kStopped);
  EXPECT_GE(summary.samples_written, 1000);
}

// The e-stop latches a fault: the session ends as a fault, and its black box is in the record,
// written by the event pump while the loop ran on.
TEST(SessionService, AFaultEndsTheSessionAsAFaultWithItsBlackBox) {
  Recorded db;
  app::DevicePlantFactory plants;
  SessionRequest r = robotRequest(db.store.get(), db.patient);
  r.duration_s = 2.0;
  const auto s = TherapySession::open(r, plants);
  s->run([&](const core::TelemetrySample& sample) {
    if (sample.cycle == 500) s->facade().emergencyStop();
  });
  EXPECT_EQ(s->finalState(), core::SupervisorState::kFault);
  EXPECT_EQ(s->eventSummary().faults, 1U);
  EXPECT_EQ(s->eventSummary().first_fault.rfind("emergency_stop", 0), 0U);
  const auto review = db.review();
  EXPECT_EQ(review->session(s->sessionId()).summary.end_reason, core::EndReason::kFault);
  const auto boxes = review->blackBoxes(s->sessionId());
  ASSERT_EQ(boxes.size(), 1U);
  EXPECT_GT(boxes.front().samples.size(), 500U);
}

TEST(SessionService, APassiveSessionRunsTheDrivesOffAndHasNoFacade) {
  app::RunRequest r;
  r.mode = app::RunMode::kPassive;
  r.duration_s = 0.2;
  app::DevicePlantFactory plants;
  const auto s =
      TherapySession::open(app::sessionRequestFor(r, core::defaultProfile(),
                                                  std::string(core::defaultProfileText()), ""),
                           plants);
  EXPECT_TRUE(s->passive());
  EXPECT_THROW((void)s->facade(), std::logic_error);
  std::uint64_t enabled = 0;
  const auto summary = s->run([&](const core::TelemetrySample& sample) {
    enabled += sample.command.joints[0].enable ? 1 : 0;
  });
  EXPECT_EQ(summary.loop.cycles, 200U);
  EXPECT_EQ(enabled, 0U);
}

}  // namespace
// Every orderly end ramps (#16): a session that ends while the robot moves the arm is stopped by
// the supervisor (brake, ramp, hold) before the loop ends, so the last frame the device gets has
// the drive disabled and every valve closed, and the arm is at rest.
TEST(SessionService, TheEndOfADurationStopsTheDeviceAndLeavesTheSafeFrame) {
  SessionRequest r = robotRequest();
  r.duration_s = 2.5;  // mid-sweep: the arm moves at the end
  app::DevicePlantFactory plants;
  const auto s = TherapySession::open(r, plants);
  core::TelemetrySample last{};
  double speed_at_duration = 0.0;
  const auto summary = s->run([&](const core::TelemetrySample& t) {
    if (t.cycle == 2499) speed_at_duration = std::abs(t.sensors.truth[0].qd_rad_s);
    last = t;
  });
  std::printf("[figures] the stop after the duration: %llu cycles, from %.2f rad/s to %.3f rad/s\n",
              static_cast<unsigned long long>(summary.loop.cycles - 2500), speed_at_duration,
              std::abs(last.sensors.truth[0].qd_rad_s));
  EXPECT_GT(speed_at_duration, 0.1);
  EXPECT_GT(summary.loop.cycles, 2500U);
  EXPECT_LE(summary.loop.cycles, 2500U + 3000U);
  EXPECT_EQ(s->finalState(), core::SupervisorState::kReady);
  EXPECT_FALSE(last.command.joints[0].enable);
  EXPECT_EQ(last.command.joints[0].motor_torque_nm, 0.0);
  for (const core::BundleCommand* b :
       {&last.command.joints[0].bundle_a, &last.command.joints[0].bundle_b}) {
    EXPECT_EQ(b->inlet_opening, 0.0);
    EXPECT_EQ(b->exhaust_opening, 0.0);
  }
  EXPECT_LT(std::abs(last.sensors.truth[0].qd_rad_s), 0.06);  // the brake's "stopped"
}

}  // namespace hybridarm
