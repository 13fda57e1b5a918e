// The control facade over a loop thread on the simulated exoskeleton: commands in, telemetry and
// status out, the e-stop from another thread, reset.
#include "core/control/control_facade.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/session/therapy_session.h"

namespace hybridarm {
namespace {

using namespace std::chrono_literals;

class ControlFacadeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    app::RunRequest r;
    r.mode = app::RunMode::kRobot;
    r.velocity_limit_rad_s = 6.5;      // the robot's sweep peaks at 40 deg * 6 rad/s = 4.2 rad/s
    r.start_on_session_start = false;  // startTherapy() starts it
    core::SessionRequest request =
        app::sessionRequestFor(r, profile_, std::string(core::defaultProfileText()), "built-in");
    // The loop runs on its own thread, but on the simulation clock: this test is about the
    // facade's commands, telemetry and status, and must not depend on the VM's wake-up latency
    // (under ASan on a loaded machine the wall-clock loop overruns and the supervisor, rightly,
    // faults on cycle timing). Until stopped: no duration.
    request.clock = core::ClockMode::kSimulated;
    request.duration_s = 0.0;
    session_ = core::TherapySession::open(std::move(request), plants_);
    facade_ = &session_->facade();
  }
  void TearDown() override {
    if (session_) session_->finish(core::EndReason::kStopped);
  }

  /// Drains telemetry until `done` holds or the deadline passes; true if it held.
  template <typename Pred>
  bool drainUntil(Pred done, std::chrono::milliseconds deadline = 5000ms) {
    const auto end = std::chrono::steady_clock::now() + deadline;
    std::vector<core::TelemetrySample> buffer(256);
    while (std::chrono::steady_clock::now() < end) {
      const std::size_t n = facade_->drainTelemetry(buffer);
      for (std::size_t i = 0; i < n; ++i) samples_ += 1;
      if (done(facade_->status())) return true;
      std::this_thread::sleep_for(5ms);  // polling interval of the consumer, not an assertion
    }
    return false;
  }

  core::DeviceProfile profile_ = core::defaultProfile();
  app::DevicePlantFactory plants_;
  std::unique_ptr<core::TherapySession> session_;
  core::ControlFacade* facade_ = nullptr;
  std::uint64_t samples_ = 0;
};

TEST_F(ControlFacadeTest, StartRunEmergencyStopResetStop) {
  facade_->startLoop();
  ASSERT_TRUE(drainUntil([](const core::FacadeStatus& s) { return s.have_sample; }));
  EXPECT_EQ(facade_->status().supervisor_state, core::SupervisorState::kDisabled);
  ASSERT_TRUE(facade_->startTherapy());
  ASSERT_TRUE(drainUntil([](const core::FacadeStatus& s) {
    return s.supervisor_state == core::SupervisorState::kRunning;
  }));

  // The e-stop from another thread, as a key handler or a watchdog thread would set it.
  std::thread([this] { facade_->emergencyStop(); }).join();
  ASSERT_TRUE(drainUntil([](const core::FacadeStatus& s) {
    return s.supervisor_state == core::SupervisorState::kFault;
  }));
  EXPECT_EQ(facade_->status().fault, core::FaultCode::kEmergencyStop);
  EXPECT_TRUE(facade_->status().emergency_stop_latched);

  ASSERT_TRUE(facade_->resetFault());
  ASSERT_TRUE(drainUntil([](const core::FacadeStatus& s) {
    return s.supervisor_state != core::SupervisorState::kFault;
  }));
  EXPECT_FALSE(facade_->status().emergency_stop_latched);
  EXPECT_GT(samples_, 0u);
  // The session's event pump has taken the supervisor's events from the loop on its own thread.
  bool fault_seen = false;
  std::vector<core::SupervisorEvent> events(64);
  const auto end = std::chrono::steady_clock::now() + 5000ms;
  while (!fault_seen && std::chrono::steady_clock::now() < end) {
    const std::size_t n = session_->takeEvents(events);
    for (std::size_t i = 0; i < n; ++i)
      fault_seen |= events[i].kind == core::SupervisorEventKind::kFaultLatched;
    if (!fault_seen) std::this_thread::sleep_for(5ms);  // polling interval, not an assertion
  }
  EXPECT_TRUE(fault_seen);
  EXPECT_EQ(session_->eventSummary().faults, 1u);
}

TEST_F(ControlFacadeTest, RefusesAnInvalidConfigurationWithTheReason) {
  core::ControllerConfig c = facade_->lastAppliedConfig();
  c.stiffness_nm_per_rad = 900.0;
  const auto why = facade_->applyConfig(c);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("stiffness Kd = 900"), std::string::npos) << *why;
  EXPECT_NE(facade_->lastAppliedConfig().stiffness_nm_per_rad, 900.0);
}

// #16: a motion faster than the session's velocity limit is refused when it is applied during the
// session too, with the reason, not only when the session opens: 40 deg at 10 rad/s peaks at
// 0.698 * 10 = 6.98 rad/s against the limit of 6.5; at 9 rad/s (6.28 rad/s) it is taken.
TEST_F(ControlFacadeTest, RefusesAMotionFasterThanTheVelocityLimitDuringTheSession) {
  core::ControllerConfig c = facade_->lastAppliedConfig();
  ASSERT_EQ(c.mode, core::ControlMode::kRobotInCharge);
  c.trajectory.kind = core::TrajectoryKind::kHarmonic;
  c.trajectory.qm_rad = core::degToRad(40.0);
  c.trajectory.omega_start_rad_s = 10.0;
  const auto why = facade_->applyConfig(c);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("exceeds the supervisor's joint-velocity limit 6.5"), std::string::npos)
      << *why;
  c.trajectory.omega_start_rad_s = 9.0;
  const auto taken = facade_->applyConfig(c);
  EXPECT_FALSE(taken.has_value()) << taken.value_or("");
}

TEST_F(ControlFacadeTest, ParameterChangeWhileRunningIsTaken) {
  facade_->startLoop();
  ASSERT_TRUE(facade_->startTherapy());
  ASSERT_TRUE(drainUntil([](const core::FacadeStatus& s) {
    return s.supervisor_state == core::SupervisorState::kRunning;
  }));
  core::ControllerConfig c = facade_->lastAppliedConfig();
  c.stiffness_nm_per_rad = 150.0;
  EXPECT_FALSE(facade_->applyConfig(c).has_value());
  EXPECT_DOUBLE_EQ(facade_->lastAppliedConfig().stiffness_nm_per_rad, 150.0);
  ASSERT_TRUE(facade_->stopTherapy());
  ASSERT_TRUE(drainUntil([](const core::FacadeStatus& s) {
    return s.supervisor_state == core::SupervisorState::kReady;
  }));
}

}  // namespace
}  // namespace hybridarm
