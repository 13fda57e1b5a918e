#include <gtest/gtest.h>

#include "core/store/session_recording.h"

namespace hybridarm::core {
namespace {

TEST(SessionEvents, AFaultIsOneEventWithItsCodeAndTheClinicianSentence) {
  SupervisorEvent ev;
  ev.kind = SupervisorEventKind::kFaultLatched;
  ev.fault = FaultCode::kEmergencyStop;
  const auto out = sessionEventsFor(ev, 1'500'000);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].kind, EventKind::kFault);
  EXPECT_EQ(out[0].code, static_cast<std::int64_t>(FaultCode::kEmergencyStop));
  EXPECT_EQ(out[0].t_ns, 1'500'000);
  EXPECT_EQ(out[0].actor, Actor::kSupervisor);
  EXPECT_NE(out[0].text.find(std::string(clinicianMessage(FaultCode::kEmergencyStop))),
            std::string::npos);
}

TEST(SessionEvents, EachEngagedLimitIsItsOwnEvent) {
  SupervisorEvent ev;
  ev.kind = SupervisorEventKind::kLimitEngaged;
  ev.limits = limitBit(SafetyLimit::kVelocity) | limitBit(SafetyLimit::kMotorPeak);
  const auto out = sessionEventsFor(ev, 0);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].kind, EventKind::kLimitHit);
  EXPECT_EQ(out[0].text, std::string(limitName(SafetyLimit::kVelocity)));
  EXPECT_EQ(out[1].text, std::string(limitName(SafetyLimit::kMotorPeak)));
}

TEST(SessionEvents, PhaseChangesAreNotRecordedAndStateChangesAreNotes) {
  SupervisorEvent ev;
  ev.kind = SupervisorEventKind::kPhaseChanged;
  EXPECT_TRUE(sessionEventsFor(ev, 0).empty());
  ev.kind = SupervisorEventKind::kStateChanged;
  ev.from = SupervisorState::kReady;
  ev.to = SupervisorState::kRunning;
  const auto out = sessionEventsFor(ev, 0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].kind, EventKind::kNote);
  EXPECT_EQ(out[0].text, "The device started driving the motion (running)");  // #17: plain words
}

// #17: a refusal says what did not happen and why, in a clinician's words.
TEST(SessionEvents, ARefusalSaysWhatDidNotHappenAndWhyInPlainWords) {
  SupervisorEvent ev;
  ev.kind = SupervisorEventKind::kRequestRejected;
  ev.request = SupervisorRequest::kArm;
  ev.detail = static_cast<std::uint32_t>(RejectReason::kSensorsNotSettled);
  auto out = sessionEventsFor(ev, 1'000'000);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].kind, EventKind::kNote);
  EXPECT_EQ(out[0].text,
            "The device could not get ready: the sensors had not yet given steady, plausible "
            "readings");
  ev.request = SupervisorRequest::kStart;
  ev.detail = static_cast<std::uint32_t>(RejectReason::kConditionActive);
  ev.fault = FaultCode::kEmergencyStop;
  out = sessionEventsFor(ev, 0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].text, "The motion could not start: " +
                             std::string(clinicianMessage(FaultCode::kEmergencyStop)));
}

// #17: a session's duration is its own time, cycles over the rate, whatever the wall clock did:
// 7000 written + 4 dropped + 1 lost at 1 kHz = 7005 cycles = 7.005 s, although it ended 0.2 s of
// wall time after it started (the simulation clock).
TEST(SessionDuration, IsTheSessionsCyclesTimesItsPeriodNotTheWallClock) {
  SessionSummary s;
  s.started_unix_ns = 1'000'000'000;
  s.ended_unix_ns = 1'200'000'000;
  s.rate_hz = 1000.0;
  s.samples_written = 7000;
  s.samples_dropped = 4;
  s.samples_lost = 1;
  EXPECT_DOUBLE_EQ(sessionDurationS(s), 7.005);
  s.rate_hz = 250.0;
  EXPECT_DOUBLE_EQ(sessionDurationS(s), 28.02);
  s.rate_hz = 0.0;  // a record without its rate says nothing rather than a wrong figure
  EXPECT_EQ(sessionDurationS(s), 0.0);
}

}  // namespace
}  // namespace hybridarm::core
