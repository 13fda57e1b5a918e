#include "core/session/therapy_session.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/control/controller_config_json.h"
#include "core/safety/safety_limits_json.h"
#include "core/session/arm_calibration.h"
#include "core/session/session_record.h"
#include "core/store/session_recording.h"

namespace hybridarm::core {
namespace {

/// A motion the robot drives must stay below the supervisor's velocity limit: refused, not
/// silently limited.
void checkTrajectoryAgainstLimits(const ControllerConfig& c, const SafetyLimits& limits) {
  if (auto why = checkMotionAgainstVelocityLimit(c, limits.velocity.limit_rad_s))
    throw std::invalid_argument(*why);
}

std::string formatMs(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g ms", seconds * 1e3);
  return buf;
}

ControlLoopOptions loopOptions(const SessionRequest& r, double period_s) {
  ControlLoopOptions o;
  o.rate_hz = 1.0 / period_s;
  o.clock = r.clock;
  if (r.duration_s > 0.0) {
    o.max_cycles = static_cast<std::uint64_t>(std::llround(r.duration_s * o.rate_hz));
  }
  return o;
}

}  // namespace

std::unique_ptr<TherapyHandler> makeTherapyHandler(const SessionRequest& request,
                                                   const SafetyLimits& limits,
                                                   std::size_t joint_index) {
  if (!request.controller) throw std::invalid_argument("a passive session has no therapy handler");
  TherapyHandlerOptions options;
  options.joint_index = joint_index;
  options.start_on_session_start = request.drive_at_start;
  // The controller models the patient's arm by their calibration, if the session has one; the
  // plant (factory.open) keeps the profile and its own truth.
  const DeviceProfile profile =
      request.arm_calibration ? calibratedProfile(request.profile, request.arm_calibration->model)
                              : request.profile;
  return std::make_unique<TherapyHandler>(profile, *request.controller, limits,
                                          profile.control_period_s, options);
}

std::unique_ptr<TherapySession> TherapySession::open(SessionRequest request,
                                                     PlantFactory& factory) {
  if (!std::isfinite(request.duration_s) || request.duration_s < 0.0 ||
      request.duration_s > 24.0 * 3600.0) {
    throw std::invalid_argument("the session's duration must lie in [0, 86400] s");
  }
  if (request.device == DeviceKind::kCan && request.clock != ClockMode::kRealtime) {
    // On the simulation clock the loop would run as fast as it can against a real bus and a real
    // arm: the exoskeleton's time is the wall clock's.
    throw std::invalid_argument(
        "the real exoskeleton runs on the wall clock only (hybridarm-cli: add --realtime)");
  }
  if (request.device == DeviceKind::kCan && request.plant_truth.any()) {
    throw std::invalid_argument(
        "the real exoskeleton's arm and friction are the patient's and the joint's own: the "
        "simulated plant's truth (--arm-mass-kg, --friction-scale, ...) is for simulated devices");
  }
  if (!request.arm_calibration && request.use_patient_calibration && request.record.store)
    request.arm_calibration = request.record.store->latestArmCalibration(request.record.patient_id);
  std::unique_ptr<TherapySession> s(new TherapySession());
  s->request_ = std::move(request);
  const SessionRequest& r = s->request_;
  s->joint_ = r.profile.drivenJoint();
  s->period_s_ = r.profile.control_period_s;
  // The request is checked before any plant is made: a bad one never starts a bus.
  if (r.controller) {
    if (auto why = checkControllerConfig(*r.controller, s->joint_))
      throw std::invalid_argument(*why);
  }
  s->limits_ = sessionSafetyLimits(r.profile, r.device, r.safety);
  // The operator lease guards a screen that froze while a patient's arm moves in real time; on
  // the simulation clock the loop's time runs as fast as the machine allows and is nobody's: the
  // lease is off, and the record says so (operator_lease_s 0).
  if (r.clock == ClockMode::kSimulated) s->limits_.watchdog.operator_lease_s = 0.0;
  if (r.controller) checkTrajectoryAgainstLimits(*r.controller, s->limits_);
  s->rule_ = &safetyRuleFor(r.device);
  s->profile_sha256_ = core::profileSha256(r.profile_text);
  s->build(factory);
  s->beginRecord();
  s->pump_->start();
  return s;
}

void TherapySession::build(PlantFactory& factory) {
  plant_ = factory.open(request_);
  Plant& plant = plant_->plant();
  if (std::abs(plant.periodSeconds() - period_s_) > 1e-12) {
    throw std::invalid_argument("the device " + std::string(plant.name()) + " runs at " +
                                formatMs(plant.periodSeconds()) +
                                ", the profile's control period is " + formatMs(period_s_));
  }
  joints_ = plant_->jointNames();
  driven_index_ = plant_->drivenJointIndex();
  const ControlLoopOptions options = loopOptions(request_, period_s_);
  if (!request_.controller) {
    passive_ = std::make_unique<PassiveHandler>();
    passive_loop_ = std::make_unique<ControlLoop>(plant, *passive_, options);
  } else {
    therapy_ = makeTherapyHandler(request_, limits_, driven_index_);
    facade_ = std::make_unique<ControlFacade>(plant, *therapy_, options);
  }
  parameters_json_ = sessionParametersJson(request_, *plant_, *rule_, profile_sha256_).dump();
}

void TherapySession::beginRecord() {
  SessionRecording* recording = nullptr;
  if (request_.record.store != nullptr) {
    const SessionInfo info = sessionInfoFor(request_, *plant_, *this);
    SpscRing<TelemetrySample>& ring =
        facade_ ? facade_->recorderRing() : passive_loop_->telemetry(TelemetryChannel::kRecorder);
    recording_ = SessionRecording::begin(*request_.record.store, info, ring);
    session_id_ = recording_->sessionId();
    recording = recording_.get();
    for (const std::string& text : plant_->startNotes()) {
      SessionEvent note;
      note.kind = EventKind::kNote;
      note.actor = Actor::kSystem;
      note.text = text;
      recording_->logEvent(note);
    }
  }
  pump_ = std::make_unique<SessionEventPump>(therapy_ ? &therapy_->events() : nullptr,
                                             therapy_ ? &therapy_->blackBox() : nullptr, recording,
                                             period_s_);
}

TherapySession::~TherapySession() { finish(EndReason::kStopped); }

ControlFacade& TherapySession::facade() {
  if (!facade_) throw std::logic_error("a passive session has no therapy to command");
  return *facade_;
}

void TherapySession::startLoop() {
  if (facade_) {
    facade_->startLoop();
  } else if (!passive_loop_->running()) {
    passive_loop_->start();
  }
}

HeadlessRunSummary TherapySession::run(const std::function<void(const TelemetrySample&)>& on_sample,
                                       const std::atomic<bool>* cancel) {
  HeadlessRunHooks hooks;
  hooks.cancel = cancel;
  hooks.on_sample = on_sample;
  hooks.wait_for_recorder = recording_ != nullptr;
  hooks.between_chunks = [this] { pump_->flush(); };
  const HeadlessRunSummary summary =
      facade_ ? facade_->runHeadless(hooks) : runLoopHeadless(*passive_loop_, hooks);
  finish(summary.cancelled ? EndReason::kStopped : EndReason::kCompleted);
  return summary;
}

void TherapySession::finish(EndReason normal) noexcept {
  if (finished_) return;
  finished_ = true;
  // Also for a session whose open() failed half-way: each part only if it was made.
  if (facade_) facade_->stopLoop();
  if (passive_loop_) passive_loop_->stop();
  if (pump_) pump_->stop();
  // The loop's thread has been joined: the supervisor is read on the thread that owns it now.
  final_state_ = therapy_ ? therapy_->supervisor().state() : SupervisorState::kDisabled;
  try {
    if (plant_) plant_report_ = plant_->close();
  } catch (const std::exception& e) {
    plant_report_.errors.emplace_back(e.what());
  }
  if (!recording_) return;
  try {
    for (const std::string& line : plant_report_.errors) {
      SessionEvent note;
      note.t_ns = loopTimeNs();
      note.kind = EventKind::kNote;
      note.actor = Actor::kSystem;
      note.text = line;
      recording_->logEvent(note);
    }
  } catch (...) {
    // Out of memory for a note: the record still closes below.
  }
  const EndReason reason = final_state_ == SupervisorState::kFault ? EndReason::kFault : normal;
  recording_->finish(reason, unixNowNs(), therapy_ ? &therapy_->blackBox() : nullptr);
}

void TherapySession::logEvent(const SessionEvent& event) {
  if (recording_) recording_->logEvent(event);
}

void TherapySession::logParameterChanges(std::span<const ParameterChange> changes) {
  if (recording_) recording_->logParameterChanges(changes);
}

std::size_t TherapySession::takeEvents(std::span<SupervisorEvent> out) { return pump_->take(out); }

std::int64_t TherapySession::loopTimeNs() const {
  const std::uint64_t cycles = facade_         ? facade_->status().loop.cycles
                               : passive_loop_ ? passive_loop_->cycles()
                                               : 0;
  return static_cast<std::int64_t>(std::llround(static_cast<double>(cycles) * period_s_ * 1e9));
}

std::string TherapySession::plantName() const { return std::string(plant_->plant().name()); }

std::optional<RecorderStatus> TherapySession::recorderStatus() const {
  if (!recording_) return std::nullopt;
  return recording_->recorderStatus();
}

std::string TherapySession::lastRecordError() const {
  return recording_ ? recording_->lastError() : std::string();
}

}  // namespace hybridarm::core
