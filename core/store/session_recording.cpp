#include "core/store/session_recording.h"

#include <chrono>

#include "core/safety/fault_code.h"

namespace hybridarm::core {
namespace {

std::string_view requestWords(SupervisorRequest request) noexcept {
  switch (request) {
    case SupervisorRequest::kArm:
      return "The device could not get ready";
    case SupervisorRequest::kDisarm:
      return "The device could not be switched off";
    case SupervisorRequest::kStart:
      return "The motion could not start";
    case SupervisorRequest::kStop:
      return "Stop did not apply";
    case SupervisorRequest::kReset:
      return "The fault could not be reset";
    case SupervisorRequest::kNone:
      break;
  }
  return "A request was refused";
}

// A refusal as a clinician reads it: what did not happen and why, in their words (#17).
std::string refusalText(const SupervisorEvent& ev) {
  std::string why;
  switch (static_cast<RejectReason>(ev.detail)) {
    case RejectReason::kWrongState:
      why = "the device was " + std::string(stateName(ev.from));
      break;
    case RejectReason::kConditionActive:
      why = ev.fault == FaultCode::kNone ? std::string("a safety condition holds")
                                         : std::string(clinicianMessage(ev.fault));
      break;
    case RejectReason::kSensorsNotSettled:
      why = "the sensors had not yet given steady, plausible readings";
      break;
    case RejectReason::kOutsideHardLimits:
      why = "the arm is beyond its hard limits";
      break;
    case RejectReason::kTooFast:
      why = "the arm was moving faster than the velocity limit";
      break;
    case RejectReason::kSupersededByStop:
      why = "stop was pressed at the same moment";
      break;
    case RejectReason::kNone:
      return std::string(requestWords(ev.request));
  }
  return std::string(requestWords(ev.request)) + ": " + why;
}

// A change of the supervisor's state as a clinician reads it (#17).
std::string stateChangeText(SupervisorState from, SupervisorState to) {
  switch (to) {
    case SupervisorState::kReady:
      return from == SupervisorState::kStopping ? "The device stopped and is ready again"
                                                : "The device is ready (armed)";
    case SupervisorState::kRunning:
      return "The device started driving the motion (running)";
    case SupervisorState::kStopping:
      return "The device is stopping: the motor ramps down";
    case SupervisorState::kFault:
      return "The device went to its safe state after a fault";
    case SupervisorState::kDisabled:
      return from == SupervisorState::kFault ? "The fault was reset; the device is off"
                                             : "The device was switched off";
  }
  return "The device changed from " + std::string(stateName(from)) + " to " +
         std::string(stateName(to));
}

}  // namespace

std::vector<SessionEvent> sessionEventsFor(const SupervisorEvent& ev, std::int64_t t_ns) {
  std::vector<SessionEvent> out;
  SessionEvent e;
  e.t_ns = t_ns;
  e.actor = Actor::kSupervisor;
  switch (ev.kind) {
    case SupervisorEventKind::kFaultLatched:
      e.kind = EventKind::kFault;
      e.code = static_cast<std::int64_t>(ev.fault);
      e.text =
          std::string(technicalName(ev.fault)) + ": " + std::string(clinicianMessage(ev.fault));
      out.push_back(e);
      break;
    case SupervisorEventKind::kLimitEngaged:
      for (std::size_t bit = 0; bit < kSafetyLimitCount; ++bit) {
        if ((ev.limits & (1U << bit)) == 0) continue;
        e.kind = EventKind::kLimitHit;
        e.code = static_cast<std::int64_t>(bit);
        e.text = std::string(limitName(static_cast<SafetyLimit>(bit)));
        out.push_back(e);
      }
      break;
    case SupervisorEventKind::kStateChanged:
      e.kind = EventKind::kNote;
      e.text = stateChangeText(ev.from, ev.to);
      out.push_back(e);
      break;
    case SupervisorEventKind::kRequestRejected:
      e.kind = EventKind::kNote;
      e.text = refusalText(ev);
      out.push_back(e);
      break;
    default:
      break;
  }
  return out;
}

void SessionRecording::supervisorEvent(const SupervisorEvent& event, std::int64_t t_ns) {
  for (const SessionEvent& e : sessionEventsFor(event, t_ns)) {
    if (e.kind == EventKind::kFault) {
      faultLatched(e);
    } else {
      logEvent(e);
    }
  }
}

std::int64_t unixNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::unique_ptr<SessionRecording> SessionRecording::begin(SessionStore& store,
                                                          const SessionInfo& info,
                                                          SpscRing<TelemetrySample>& ring) {
  const std::int64_t id = store.beginSession(info);
  std::unique_ptr<SessionRecording> r(new SessionRecording(store, id, ring));
  try {
    r->recorder_->start();
  } catch (...) {
    r->finished_ = true;
    store.endSession(id, EndReason::kStopped, unixNowNs());
    throw;
  }
  return r;
}

SessionRecording::SessionRecording(SessionStore& store, std::int64_t session_id,
                                   SpscRing<TelemetrySample>& ring)
    : store_(store),
      session_id_(session_id),
      recorder_(std::make_unique<Recorder>(store, session_id, ring)) {}

SessionRecording::~SessionRecording() {
  if (!finished_) finish(EndReason::kStopped, unixNowNs(), nullptr);
}

std::string SessionRecording::lastError() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

std::uint64_t SessionRecording::writeFailures() const {
  std::lock_guard lock(mutex_);
  return failures_;
}

void SessionRecording::failedLocked(const std::exception& e) {
  ++failures_;
  last_error_ = e.what();
}

void SessionRecording::logEvent(const SessionEvent& event) {
  std::lock_guard lock(mutex_);
  logEventLocked(event);
}

void SessionRecording::logEventLocked(const SessionEvent& event) {
  try {
    store_.logEvent(session_id_, event);
  } catch (const std::exception& e) {
    failedLocked(e);
  }
}

void SessionRecording::logParameterChanges(std::span<const ParameterChange> changes) {
  std::lock_guard lock(mutex_);
  for (const ParameterChange& p : changes) {
    try {
      store_.logParameterChange(session_id_, p);
    } catch (const std::exception& e) {
      failedLocked(e);
    }
  }
}

void SessionRecording::faultLatched(const SessionEvent& event) {
  std::lock_guard lock(mutex_);
  // A second fault before the first box froze is logged at once: the box belongs to the first.
  if (pending_fault_) {
    logEventLocked(event);
    return;
  }
  pending_fault_ = event;
}

void SessionRecording::logPendingFaultLocked(const std::vector<TelemetrySample>& samples) {
  if (!pending_fault_) return;
  try {
    store_.logFault(session_id_, *pending_fault_, samples);
  } catch (const std::exception& e) {
    failedLocked(e);
  }
  pending_fault_.reset();
}

void SessionRecording::pollBlackBox(BlackBox& box) {
  std::lock_guard lock(mutex_);
  pollBlackBoxLocked(box);
}

void SessionRecording::pollBlackBoxLocked(BlackBox& box) {
  if (!pending_fault_ || !box.frozen()) return;
  std::vector<TelemetrySample> samples;
  if (box.copyOut(box_copy_)) {
    samples.reserve(box_copy_.size());
    for (const auto& r : box_copy_) samples.push_back(r.telemetry);
  }
  box.release();
  logPendingFaultLocked(samples);
}

void SessionRecording::finish(EndReason reason, std::int64_t ended_unix_ns, BlackBox* box) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  recorder_->stop();
  if (box != nullptr) pollBlackBoxLocked(*box);
  logPendingFaultLocked({});
  try {
    store_.endSession(session_id_, reason, ended_unix_ns);
  } catch (const std::exception& e) {
    failedLocked(e);
  }
}

}  // namespace hybridarm::core
