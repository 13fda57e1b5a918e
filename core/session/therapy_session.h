#pragma once
/// The session service: one therapy session from one SessionRequest, the same for the GUI and the
/// CLI. open() checks the request, derives the safety limits (device_safety_rules.h) and the
/// control period (the profile's), opens the plant through the application's PlantFactory, builds
/// the cycle handler (TherapyHandler, or the passive drives) and the loop behind a ControlFacade,
/// opens the record (what was asked, the limits in force, the profile's hash) and starts the event
/// pump, which records the supervisor's events and black boxes on a thread of its own. finish()
/// stops the loop, takes the last events and closes the record; every way a session ends goes
/// through it (the destructor too). The GUI drives it through facade() (realtime clock: the loop's
/// thread); the CLI runs it to its duration with run() (either clock).
/// Units SI; times ns. Thread: one owner thread for open/run/finish and the facade's commands;
/// logEvent(), logParameterChanges(), takeEvents() and the getters from any non-real-time
/// thread. open() throws std::invalid_argument for a request that cannot run (named), and what
/// the factory and the store throw (std::exception with a sentence to act on).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/control/control_facade.h"
#include "core/rt/headless_run.h"
#include "core/rt/passive_handler.h"
#include "core/safety/safety_limits.h"
#include "core/session/device_safety_rules.h"
#include "core/session/event_pump.h"
#include "core/session/plant_factory.h"
#include "core/session/session_request.h"
#include "core/store/recorder.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

class SessionRecording;

/// The cycle handler a session drives `request.controller` with (limits as given, the driven
/// joint at `joint_index` of the plant's frames): what TherapySession builds, for rigs that wire
/// a plant and a loop themselves (the CAN tests and benchmarks). Throws std::invalid_argument.
[[nodiscard]] std::unique_ptr<TherapyHandler> makeTherapyHandler(const SessionRequest& request,
                                                                 const SafetyLimits& limits,
                                                                 std::size_t joint_index);

class TherapySession {
 public:
  [[nodiscard]] static std::unique_ptr<TherapySession> open(SessionRequest request,
                                                            PlantFactory& factory);
  TherapySession(const TherapySession&) = delete;
  TherapySession& operator=(const TherapySession&) = delete;
  /// finish(EndReason::kStopped) unless finished.
  ~TherapySession();

  /// The door to the loop (commands in, telemetry out). Throws std::logic_error for a passive
  /// session, which has no therapy to command.
  [[nodiscard]] ControlFacade& facade();
  [[nodiscard]] bool passive() const noexcept { return therapy_ == nullptr; }
  /// Starts the loop's thread on the request's clock (the GUI). Throws what ControlLoop throws.
  void startLoop();
  /// Runs the whole request.duration_s in the caller's thread (the CLI), `on_sample` seeing every
  /// UI telemetry sample in order; `cancel` ends it early. Then finish(kCompleted) (kStopped when
  /// cancelled). On the simulated clock it keeps pace with the recorder and the event pump.
  HeadlessRunSummary run(const std::function<void(const TelemetrySample&)>& on_sample,
                         const std::atomic<bool>* cancel = nullptr);
  /// Stops the loop, takes the last events and closes the record: `normal` unless the supervisor
  /// ends in its fault state (then kFault). Idempotent; never throws (a failed write is kept in
  /// lastRecordError()).
  void finish(EndReason normal) noexcept;
  [[nodiscard]] bool finished() const noexcept { return finished_; }

  // The record (any non-real-time thread); no effect when not recorded.
  void logEvent(const SessionEvent& event);
  void logParameterChanges(std::span<const ParameterChange> changes);
  /// The supervisor's events, oldest first, once the pump has recorded them (for a UI).
  std::size_t takeEvents(std::span<SupervisorEvent> out);
  [[nodiscard]] SessionEventSummary eventSummary() const { return pump_->summary(); }
  /// The supervisor's state after the loop stopped (finished()); "passive" sessions: kDisabled.
  [[nodiscard]] SupervisorState finalState() const noexcept { return final_state_; }

  [[nodiscard]] const SessionRequest& request() const noexcept { return request_; }
  [[nodiscard]] const JointProfile& joint() const noexcept { return joint_; }
  [[nodiscard]] const SafetyLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] const DeviceSafetyRule& safetyRule() const noexcept { return *rule_; }
  [[nodiscard]] const std::string& profileSha256() const noexcept { return profile_sha256_; }
  [[nodiscard]] const std::string& parametersJson() const noexcept { return parameters_json_; }
  [[nodiscard]] double periodSeconds() const noexcept { return period_s_; }
  [[nodiscard]] std::string plantName() const;
  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept { return joints_; }
  [[nodiscard]] std::size_t drivenJointIndex() const noexcept { return driven_index_; }
  /// 0 when not recorded.
  [[nodiscard]] std::int64_t sessionId() const noexcept { return session_id_; }
  [[nodiscard]] bool recorded() const noexcept { return recording_ != nullptr; }
  [[nodiscard]] std::optional<RecorderStatus> recorderStatus() const;
  [[nodiscard]] std::string lastRecordError() const;
  /// What the plant reported when it closed (after finish()).
  [[nodiscard]] const PlantReport& plantReport() const noexcept { return plant_report_; }

 private:
  TherapySession() = default;
  void build(PlantFactory& factory);
  void beginRecord();
  [[nodiscard]] std::int64_t loopTimeNs() const;

  SessionRequest request_;
  JointProfile joint_;
  SafetyLimits limits_;
  const DeviceSafetyRule* rule_ = nullptr;
  std::string profile_sha256_;
  std::string parameters_json_;
  double period_s_ = 0.0;
  std::vector<std::string> joints_;
  std::size_t driven_index_ = 0;
  // Declared in construction order; destroyed in reverse: the loop stops before its plant goes.
  std::unique_ptr<SessionPlant> plant_;
  std::unique_ptr<PassiveHandler> passive_;
  std::unique_ptr<TherapyHandler> therapy_;
  std::unique_ptr<ControlLoop> passive_loop_;  // a passive session's loop (no facade)
  std::unique_ptr<ControlFacade> facade_;
  std::unique_ptr<SessionRecording> recording_;
  std::unique_ptr<SessionEventPump> pump_;
  std::int64_t session_id_ = 0;
  bool finished_ = false;
  SupervisorState final_state_ = SupervisorState::kDisabled;
  PlantReport plant_report_;
};

}  // namespace hybridarm::core
