#include "ui/session_controller.h"

#include <QJsonDocument>
#include <QJsonObject>

#include <exception>

#include "core/safety/fault_code.h"
#include "ui/config_json.h"
#include "ui/facade_adapter.h"
#include "ui/session_database.h"
#include "core/store/session_recording.h"

namespace hybridarm::ui {
namespace {

QString rejectionText(const core::SupervisorEvent& e) {
  switch (static_cast<core::RejectReason>(e.detail)) {
    case core::RejectReason::kSensorsNotSettled:
      return SessionController::tr(
          "The exoskeleton is waiting for steady sensor readings before it starts.");
    case core::RejectReason::kOutsideHardLimits:
      return SessionController::tr(
          "The joint is outside its safe range: move the arm back into the range, then start.");
    case core::RejectReason::kTooFast:
      return SessionController::tr(
          "The joint is moving too fast to start: let the arm come to rest.");
    case core::RejectReason::kConditionActive:
      return SessionController::tr("A fault condition is still present: %1")
          .arg(QString::fromUtf8(core::clinicianMessage(e.fault).data()));
    default:
      return {};
  }
}

const core::JointProfile& supervisedJoint(const core::DeviceProfile& p) {
  const core::JointProfile* j = p.findJoint("J2");
  return j != nullptr ? *j : p.joints.front();
}

}  // namespace

SessionController::SessionController(DeviceConnector& connector, SessionDatabase& database,
                                     FacadeAdapter& adapter, ProfileChoice profile, QObject* parent)
    : QObject(parent),
      connector_(connector),
      database_(database),
      adapter_(adapter),
      profile_(std::move(profile)),
      joint_(supervisedJoint(profile_.profile)) {
  stop_timeout_.setSingleShot(true);
  stop_timeout_.setInterval(3000);
  connect(&stop_timeout_, &QTimer::timeout, this, &SessionController::finishStop);
  connect(&adapter_, &FacadeAdapter::supervisorStateChanged, this,
          &SessionController::onStateChanged);
  connect(&adapter_, &FacadeAdapter::supervisorEvent, this, &SessionController::onEvent);
  connect(&adapter_, &FacadeAdapter::statusUpdated, this, &SessionController::onStatusTick);
}

SessionController::~SessionController() {
  if (link_) {
    link_->facade().stopLoop();
    adapter_.attach(nullptr);
    if (recording_)
      recording_->finish(core::EndReason::kStopped, core::unixNowNs(), &link_->facade().blackBox());
  }
}

std::int64_t SessionController::sessionId() const noexcept {
  return recording_ ? recording_->sessionId() : 0;
}

std::optional<QString> SessionController::refuse(const QString& why) {
  Q_EMIT notice(why, true);
  return why;
}

std::optional<QString> SessionController::check(const core::ControllerConfig& config) const {
  const auto why =
      link_ ? link_->facade().checkConfig(config) : core::checkControllerConfig(config, joint_);
  if (why) return QString::fromStdString(*why);
  return std::nullopt;
}

std::optional<QString> SessionController::setProfile(ProfileChoice profile) {
  if (link_) return refuse(tr("The device profile cannot change during a session."));
  if (profile.profile.joints.empty()) return refuse(tr("The device profile has no joints."));
  profile_ = std::move(profile);
  joint_ = supervisedJoint(profile_.profile);
  Q_EMIT profileChanged(joint_);
  return std::nullopt;
}

std::optional<QString> SessionController::start(const SessionSetup& setup,
                                                const core::ControllerConfig& requested) {
  if (link_) return refuse(tr("A session is already running. Stop it before starting another."));
  if (!database_.available()) {
    return refuse(tr("Sessions cannot be recorded, so none can start: %1").arg(database_.error()));
  }
  if (setup.patient_id <= 0) return refuse(tr("Choose or create a patient before starting."));
  if (setup.therapist.trimmed().isEmpty())
    return refuse(tr("Enter the therapist's name before starting."));
  core::ControllerConfig config = requested;
  config.use_arm_load = setup.simulated_patient == SimulatedPatient::kRelaxedArm;
  if (auto why = check(config)) return refuse(tr("These settings cannot be used: %1.").arg(*why));

  std::unique_ptr<DeviceLink> link;
  try {
    link = connector_.connect(profile_.profile, {setup.device, config, setup.simulated_patient, 1});
  } catch (const std::exception& e) {
    return refuse(
        tr("The exoskeleton could not be opened: %1").arg(QString::fromStdString(e.what())));
  }
  core::ControlFacade& facade = link->facade();
  core::SessionInfo info;
  info.patient_id = setup.patient_id;
  info.therapist = setup.therapist.trimmed().toStdString();
  info.started_unix_ns = core::unixNowNs();
  info.device_kind = link->kind();
  info.device_name = link->name();
  info.profile_name = profile_.profile.name;
  info.profile_json = profile_.json;
  info.parameters_json =
      "{\"controller\":" + configJson(config) + ",\"device\":" + link->parametersJson() + "}";
  info.mode = modeRecordName(config.mode);
  info.rate_hz = 1.0 / facade.periodSeconds();
  info.joint_names = link->jointNames();
  try {
    recording_ = core::SessionRecording::begin(*database_.store(), info, facade.recorderRing());
  } catch (const std::exception& e) {
    return refuse(
        tr("The session could not be recorded: %1").arg(QString::fromStdString(e.what())));
  }
  link_ = std::move(link);
  adapter_.attach(&facade);
  try {
    facade.startLoop();
  } catch (const std::exception& e) {
    adapter_.attach(nullptr);
    recording_->finish(core::EndReason::kStopped, core::unixNowNs(), nullptr);
    recording_.reset();
    link_.reset();
    return refuse(tr("The control loop could not start: %1").arg(QString::fromStdString(e.what())));
  }
  setup_ = setup;
  arm_load_ = config.use_arm_load;
  applied_ = config;
  faulted_ = false;
  fault_ = core::FaultCode::kNone;
  stopping_ = false;
  want_drive_ = facade.startTherapy();
  note(tr("Session started"), core::Actor::kTherapist);
  setPhase(SessionPhase::kStarting);
  database_.notifyChanged();
  Q_EMIT configApplied(applied_);
  Q_EMIT sessionStarted(recording_->sessionId());
  Q_EMIT notice(tr("Session started for patient %1.").arg(setup.patient_code), false);
  return std::nullopt;
}

std::optional<QString> SessionController::resume() {
  if (!link_) return refuse(tr("No session is open: press Start."));
  if (phase_ == SessionPhase::kFault) return refuse(tr("Reset the fault before resuming."));
  if (phase_ != SessionPhase::kPaused) return refuse(tr("The therapy is already running."));
  if (!link_->facade().startTherapy()) return refuse(tr("The control loop is busy; try again."));
  want_drive_ = true;
  note(tr("Therapy resumed"), core::Actor::kTherapist);
  setPhase(SessionPhase::kStarting);
  return std::nullopt;
}

void SessionController::stop() {
  if (!link_ || stopping_) return;
  stopping_ = true;
  want_drive_ = false;
  note(tr("Session stopped"), core::Actor::kTherapist);
  const auto state = adapter_.supervisorState();
  if (state == core::SupervisorState::kRunning || state == core::SupervisorState::kStopping) {
    link_->facade().stopTherapy();
    setPhase(SessionPhase::kStopping);
    stop_timeout_.start();
    return;
  }
  finishStop();
}

void SessionController::scheduleFinish() {
  // Called from inside the adapter's drain: the link must outlive that call, so finish later.
  QMetaObject::invokeMethod(this, &SessionController::finishStop, Qt::QueuedConnection);
}

void SessionController::finishStop() {
  if (!link_) return;
  stop_timeout_.stop();
  core::ControlFacade& facade = link_->facade();
  facade.stopLoop();
  adapter_.drainNow();
  adapter_.attach(nullptr);
  const std::int64_t id = recording_->sessionId();
  const auto reason = faulted_ ? core::EndReason::kFault : core::EndReason::kStopped;
  recording_->finish(reason, core::unixNowNs(), &facade.blackBox());
  const QString error = QString::fromStdString(recording_->lastError());
  recording_.reset();
  link_.reset();
  stopping_ = false;
  setPhase(SessionPhase::kIdle);
  database_.notifyChanged();
  Q_EMIT sessionEnded(id);
  if (!error.isEmpty())
    Q_EMIT notice(tr("Part of the session could not be recorded: %1").arg(error), true);
  Q_EMIT notice(tr("Session ended and saved."), false);
  Q_EMIT statusChanged(status());
}

std::optional<QString> SessionController::apply(const core::ControllerConfig& requested) {
  core::ControllerConfig config = requested;
  if (link_) config.use_arm_load = arm_load_;
  if (auto why = check(config)) return refuse(tr("These settings cannot be used: %1.").arg(*why));
  if (!link_) {
    applied_ = config;
    Q_EMIT configApplied(applied_);
    return std::nullopt;
  }
  if (auto why = link_->facade().applyConfig(config)) return refuse(QString::fromStdString(*why));
  const auto changes = diffConfigs(applied_, config);
  const std::int64_t t = adapter_.lastLoopTimeNs();
  std::vector<core::ParameterChange> logged;
  logged.reserve(changes.size());
  for (const ConfigChange& c : changes) {
    core::ParameterChange p;
    p.t_ns = t;
    p.name = c.name;
    p.old_value_json = c.old_json;
    p.new_value_json = c.new_json;
    p.actor = core::Actor::kTherapist;
    p.actor_name = setup_.therapist.toStdString();
    logged.push_back(std::move(p));
  }
  recording_->logParameterChanges(logged);
  if (config.mode != applied_.mode) {
    core::SessionEvent e;
    e.t_ns = t;
    e.kind = core::EventKind::kModeSwitch;
    e.text = modeRecordName(config.mode);
    e.actor = core::Actor::kTherapist;
    e.actor_name = setup_.therapist.toStdString();
    recording_->logEvent(e);
  }
  applied_ = config;
  Q_EMIT configApplied(applied_);
  Q_EMIT notice(tr("Settings applied (%n change(s)).", nullptr, static_cast<int>(changes.size())),
                false);
  return std::nullopt;
}

void SessionController::resetFault() {
  if (!link_) return;
  link_->facade().resetFault();
  note(tr("Fault reset requested"), core::Actor::kTherapist);
}

void SessionController::emergencyStop() noexcept {
  adapter_.emergencyStop();  // first: nothing below may delay it
  if (!recording_) {
    Q_EMIT notice(tr("No session is running: nothing is driven, so there is nothing to stop."),
                  false);
    return;
  }
  try {
    core::SessionEvent e;
    e.t_ns = adapter_.lastLoopTimeNs();
    e.kind = core::EventKind::kEmergencyStop;
    e.text = "emergency stop pressed";
    e.actor = core::Actor::kTherapist;
    e.actor_name = setup_.therapist.toStdString();
    recording_->logEvent(e);
  } catch (...) {
    // The stop flag is set; a record that fails to allocate must not turn into a crash here.
  }
}

void SessionController::note(const QString& text, core::Actor actor) {
  if (!recording_) return;
  core::SessionEvent e;
  e.t_ns = adapter_.lastLoopTimeNs();
  e.kind = core::EventKind::kNote;
  e.text = text.toStdString();
  e.actor = actor;
  if (actor == core::Actor::kTherapist) e.actor_name = setup_.therapist.toStdString();
  recording_->logEvent(e);
}

std::int64_t SessionController::eventTimeNs(std::uint64_t cycle) const {
  if (!link_) return adapter_.lastLoopTimeNs();
  return static_cast<std::int64_t>(static_cast<double>(cycle) * link_->facade().periodSeconds() *
                                   1e9);
}

void SessionController::onEvent(const core::SupervisorEvent& ev) {
  if (!recording_) return;
  recording_->supervisorEvent(ev, eventTimeNs(ev.cycle));
  if (ev.kind != core::SupervisorEventKind::kRequestRejected) return;
  const QString why = rejectionText(ev);
  if (!why.isEmpty() && ev.request == core::SupervisorRequest::kStart) Q_EMIT notice(why, true);
  if (ev.request == core::SupervisorRequest::kReset) {
    Q_EMIT notice(tr("The fault cannot be reset yet: its cause is still present."), true);
  }
}

void SessionController::onStateChanged(core::SupervisorState state, core::FaultCode fault) {
  if (!link_) return;
  if (state == core::SupervisorState::kFault) {
    const bool fresh = phase_ != SessionPhase::kFault || fault != fault_;
    fault_ = fault;
    faulted_ = true;
    want_drive_ = false;
    if (stopping_) {
      scheduleFinish();
      return;
    }
    setPhase(SessionPhase::kFault);
    if (fresh) Q_EMIT faultShown(fault, QString::fromUtf8(core::clinicianMessage(fault).data()));
    return;
  }
  if (phase_ == SessionPhase::kFault) {
    fault_ = core::FaultCode::kNone;
    faulted_ = false;
    Q_EMIT faultCleared();
    Q_EMIT notice(
        tr("The fault has been reset. Press Resume to continue, or Stop to end the session."),
        false);
  }
  if (stopping_) {
    if (state != core::SupervisorState::kRunning && state != core::SupervisorState::kStopping)
      scheduleFinish();
    return;
  }
  switch (state) {
    case core::SupervisorState::kRunning:
      setPhase(SessionPhase::kRunning);
      break;
    case core::SupervisorState::kStopping:
      setPhase(SessionPhase::kStopping);
      break;
    default:
      setPhase(want_drive_ ? SessionPhase::kStarting : SessionPhase::kPaused);
      break;
  }
}

void SessionController::onStatusTick() {
  if (link_ && recording_) recording_->pollBlackBox(link_->facade().blackBox());
  Q_EMIT statusChanged(status());
}

void SessionController::setPhase(SessionPhase phase) {
  if (phase == phase_) return;
  phase_ = phase;
  Q_EMIT phaseChanged(phase);
  Q_EMIT statusChanged(status());
}

SessionStatus SessionController::status() const {
  SessionStatus s;
  s.phase = phase_;
  s.database_ok = database_.available();
  s.database = database_.available() ? database_.displayPath() : database_.error();
  if (link_) {
    s.device = QString::fromStdString(link_->name());
    s.facade = adapter_.lastStatus();
    s.rate_hz = adapter_.controlRateHz();
  }
  if (recording_) {
    s.recorder = recording_->recorderStatus();
    s.record_error = QString::fromStdString(recording_->lastError());
  }
  return s;
}

}  // namespace hybridarm::ui
