#include "ui/session_controller.h"

#include <QLocale>
#include <QMetaObject>

#include <utility>

#include <exception>
#include <filesystem>
#include <string>

#include "core/control/controller_config_json.h"
#include "core/safety/fault_code.h"
#include "core/safety/supervisor_status.h"
#include "core/session/arm_calibration.h"
#include "core/session/device_safety_rules.h"
#include "core/session/session_record.h"
#include "core/store/session_recording.h"
#include "core/store/store_error.h"
#include "ui/facade_adapter.h"
#include "ui/session_database.h"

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

std::string text(std::string_view v) { return std::string(v); }

/// The device's rule changes only the timing watchdogs, so the velocity limit is the same on
/// every device: the profile's, or the session's own.
double sessionVelocityLimit(const core::DeviceProfile& profile,
                            const core::SafetyOverrides& overrides = {}) {
  return core::sessionSafetyLimits(profile, core::DeviceKind::kSimulated, overrides)
      .velocity.limit_rad_s;
}

}  // namespace

QString calibrationText(const core::CalibrationOutcome& o) {
  const core::IdentifiedLoad& r = o.identified;
  const QLocale locale;
  if (!o.calibration_id) {
    return QObject::tr(
               "The arm calibration is refused: %1. Nothing was stored; the patient's "
               "sessions keep their model.")
        .arg(QString::fromStdString(r.refusal));
  }
  return QObject::tr(
             "Arm calibrated: weight moment %1 ± %2 N·m, inertia %3 kg·m², friction "
             "%4 N·m·s/rad and %5 N·m (residual %6 %). Stored as calibration %7: the "
             "patient's sessions use it.")
      .arg(locale.toString(r.gravity_moment_nm.value, 'f', 2),
           locale.toString(r.gravity_moment_nm.ci95, 'f', 2),
           locale.toString(r.inertia_kgm2.value, 'f', 3),
           locale.toString(r.viscous_nms.value, 'f', 3),
           locale.toString(r.coulomb_nm.value, 'f', 3),
           locale.toString(100.0 * r.relative_residual, 'f', 1))
      .arg(*o.calibration_id);
}

QString profileHash(const ProfileChoice& profile) {
  return QString::fromStdString(core::profileSha256(profile.json));
}

core::SessionRequest sessionRequestFor(const SessionSetup& setup,
                                       const core::ControllerConfig& config,
                                       const ProfileChoice& profile, core::SessionStore* store) {
  core::SessionRequest r;
  r.device = setup.device;
  r.profile = profile.profile;
  r.profile_text = profile.json;
  r.profile_source = profile.source.toStdString();
  r.controller = config;
  r.patient = core::simulatedPatientScenario(setup.simulated_patient);
  r.plant_truth = setup.plant_truth;
  r.safety = setup.safety;
  r.clock = core::ClockMode::kRealtime;
  r.drive_at_start = false;
  r.record = {store, setup.patient_id, setup.therapist.trimmed().toStdString()};
  return r;
}

SessionController::SessionController(core::PlantFactory& plants, SessionDatabase& database,
                                     FacadeAdapter& adapter, ProfileChoice profile, QObject* parent)
    : QObject(parent),
      plants_(plants),
      database_(database),
      adapter_(adapter),
      profile_(std::move(profile)),
      joint_(profile_.profile.drivenJoint()),
      velocity_limit_rad_s_(sessionVelocityLimit(profile_.profile)) {
  stop_timeout_.setSingleShot(true);
  stop_timeout_.setInterval(3000);
  connect(&stop_timeout_, &QTimer::timeout, this, &SessionController::finishStop);
  connect(&adapter_, &FacadeAdapter::supervisorStateChanged, this,
          &SessionController::onStateChanged);
  connect(&adapter_, &FacadeAdapter::supervisorEvent, this, &SessionController::onEvent);
  connect(&adapter_, &FacadeAdapter::statusUpdated, this, &SessionController::onStatusTick);
}

SessionController::~SessionController() {
  workers_.waitForDone();
  if (session_) {
    adapter_.attach(nullptr);
    session_->finish(core::EndReason::kStopped);
  }
}

std::int64_t SessionController::sessionId() const noexcept {
  return session_ ? session_->sessionId() : 0;
}

std::optional<QString> SessionController::refuse(const QString& why) {
  Q_EMIT notice(why, true);
  return why;
}

std::optional<QString> SessionController::check(const core::ControllerConfig& config) const {
  // Idle, the same rules the session's handler applies (TherapyHandler::checkConfig).
  auto why = session_ ? session_->facade().checkConfig(config)
                      : core::checkControllerConfig(config, joint_);
  if (!why && !session_) why = core::checkMotionAgainstVelocityLimit(config, velocity_limit_rad_s_);
  if (why) return QString::fromStdString(*why);
  return std::nullopt;
}

std::optional<QString> SessionController::setProfile(ProfileChoice profile) {
  if (session_) return refuse(tr("The device profile cannot change during a session."));
  if (profile.profile.joints.empty()) return refuse(tr("The device profile has no joints."));
  double velocity_limit_rad_s = 0.0;
  try {
    velocity_limit_rad_s = sessionVelocityLimit(profile.profile);
  } catch (const std::exception& e) {
    return refuse(tr("The device profile's safety limits are not valid: %1")
                      .arg(QString::fromStdString(e.what())));
  }
  profile_ = std::move(profile);
  joint_ = profile_.profile.drivenJoint();
  velocity_limit_rad_s_ = velocity_limit_rad_s;
  overrides_ = {};  // the limits were the old profile's to bound
  Q_EMIT profileChanged(joint_);
  return std::nullopt;
}

std::optional<QString> SessionController::setSessionLimits(const core::SafetyOverrides& overrides) {
  if (session_) return refuse(tr("The safety limits cannot change during a session."));
  try {
    velocity_limit_rad_s_ = sessionVelocityLimit(profile_.profile, overrides);
  } catch (const std::invalid_argument& e) {
    return refuse(tr("These limits cannot be used: %1.").arg(QString::fromStdString(e.what())));
  }
  overrides_ = overrides;
  return std::nullopt;
}

std::optional<QString> SessionController::refuseStart(const SessionSetup& setup) {
  if (session_) return refuse(tr("A session is already running. Stop it before starting another."));
  if (fitting_) {
    return refuse(
        tr("The arm calibration is still being fitted. Start when its result is shown, "
           "so that the session uses it."));
  }
  if (!database_.available()) {
    return refuse(tr("Sessions cannot be recorded, so none can start: %1").arg(database_.error()));
  }
  if (setup.patient_id <= 0) return refuse(tr("Choose or create a patient before starting."));
  if (setup.therapist.trimmed().isEmpty())
    return refuse(tr("Enter the therapist's name before starting."));
  return std::nullopt;
}

std::optional<QString> SessionController::start(const SessionSetup& requested_setup,
                                                const core::ControllerConfig& requested) {
  SessionSetup setup = requested_setup;
  setup.safety = overrides_;  // the limits are the session's, set before it starts
  if (auto why = refuseStart(setup)) return why;
  core::ControllerConfig config = requested;
  config.use_arm_load = core::carriesArmWeight(setup.simulated_patient);
  if (auto why = check(config)) return refuse(tr("These settings cannot be used: %1.").arg(*why));
  return openSession(setup, sessionRequestFor(setup, config, profile_, database_.store()));
}

std::optional<QString> SessionController::startCalibration(const SessionSetup& requested_setup,
                                                           const core::CalibrationRange& range) {
  SessionSetup setup = requested_setup;
  setup.safety = overrides_;
  setup.simulated_patient = core::SimulatedPatientKind::kRelaxedArm;
  if (auto why = refuseStart(setup)) return why;
  core::SessionRequest request;
  try {
    request = core::calibrationSessionRequest(
        sessionRequestFor(setup, applied_, profile_, database_.store()), range);
  } catch (const std::invalid_argument& e) {
    return refuse(tr("The calibration cannot run: %1").arg(QString::fromStdString(e.what())));
  }
  // Started by the controller as every GUI session is; the loop ends itself after the motion.
  request.drive_at_start = false;
  if (auto why = openSession(setup, std::move(request))) return why;
  calibrating_ = true;
  Q_EMIT notice(tr("Calibrating the arm of patient %1: the device moves the relaxed arm, then "
                   "weighs it.")
                    .arg(setup.patient_code),
                false);
  return std::nullopt;
}

std::optional<QString> SessionController::openSession(const SessionSetup& setup,
                                                      core::SessionRequest request) {
  const core::ControllerConfig config = *request.controller;
  try {
    session_ = core::TherapySession::open(std::move(request), plants_);
  } catch (const core::StoreError& e) {
    return refuse(
        tr("The session could not be recorded: %1").arg(QString::fromStdString(e.what())));
  } catch (const std::exception& e) {
    return refuse(
        tr("The exoskeleton could not be opened: %1").arg(QString::fromStdString(e.what())));
  }
  adapter_.attach(session_.get());
  try {
    session_->startLoop();
  } catch (const std::exception& e) {
    adapter_.attach(nullptr);
    session_->finish(core::EndReason::kStopped);
    session_.reset();
    return refuse(tr("The control loop could not start: %1").arg(QString::fromStdString(e.what())));
  }
  setup_ = setup;
  arm_load_ = config.use_arm_load;
  applied_ = config;
  faulted_ = false;
  fault_ = core::FaultCode::kNone;
  stopping_ = false;
  calibrating_ = false;
  want_drive_ = session_->facade().startTherapy();
  note(tr("Session started"), core::Actor::kTherapist);
  setPhase(SessionPhase::kStarting);
  database_.notifyChanged();
  Q_EMIT configApplied(applied_);
  Q_EMIT sessionStarted(session_->sessionId());
  Q_EMIT notice(tr("Session started for patient %1.").arg(setup.patient_code), false);
  return std::nullopt;
}

std::optional<QString> SessionController::resume() {
  if (!session_) return refuse(tr("No session is open: press Start."));
  if (phase_ == SessionPhase::kFault) return refuse(tr("Reset the fault before resuming."));
  if (phase_ != SessionPhase::kPaused && phase_ != SessionPhase::kYielded) {
    return refuse(tr("The therapy is already running."));
  }
  if (!session_->facade().startTherapy()) return refuse(tr("The control loop is busy; try again."));
  want_drive_ = true;
  if (phase_ == SessionPhase::kYielded) {
    // Still Running: the phase returns to Running when the telemetry shows the yield ended.
    note(tr("Therapy resumed after the device gave way to the patient"), core::Actor::kTherapist);
    return std::nullopt;
  }
  note(tr("Therapy resumed"), core::Actor::kTherapist);
  setPhase(SessionPhase::kStarting);
  return std::nullopt;
}

void SessionController::stop() {
  if (!session_ || stopping_) return;
  stopping_ = true;
  want_drive_ = false;
  note(tr("Session stopped"), core::Actor::kTherapist);
  const auto state = adapter_.supervisorState();
  if (state == core::SupervisorState::kRunning || state == core::SupervisorState::kStopping) {
    session_->facade().stopTherapy();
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

void SessionController::finishStop() { endSession(core::EndReason::kStopped); }

void SessionController::endSession(core::EndReason reason) {
  if (!session_) return;
  stop_timeout_.stop();
  const bool calibration = std::exchange(calibrating_, false);
  fitting_ = calibration;  // from here until its result is told: no start on the old arm model
  const char* incomplete =
      faulted_ ? "the supervisor stopped the calibration motion (see the session's events)"
      : reason == core::EndReason::kCompleted
          ? ""
          : "the calibration was stopped before its motion ended";
  // The service stops the loop, records the last events and closes the record; the adapter then
  // takes what the loop and the pump left for the views.
  session_->finish(reason);
  adapter_.drainNow();
  adapter_.attach(nullptr);
  const std::int64_t id = session_->sessionId();
  const QString error = QString::fromStdString(session_->lastRecordError());
  session_.reset();
  stopping_ = false;
  setPhase(SessionPhase::kIdle);
  database_.notifyChanged();
  Q_EMIT sessionEnded(id);
  if (!error.isEmpty())
    Q_EMIT notice(tr("Part of the session could not be recorded: %1").arg(error), true);
  Q_EMIT notice(tr("Session ended and saved."), false);
  Q_EMIT statusChanged(status());
  if (calibration) finishCalibration(id, incomplete);
}

void SessionController::finishCalibration(std::int64_t session_id, const char* incomplete) {
  const std::filesystem::path path = database_.path();
  const std::int64_t patient_id = setup_.patient_id;
  const std::string reason = incomplete;
  workers_.start([this, path, session_id, patient_id, reason] {
    try {
      core::CalibrationOutcome outcome = core::fitArmCalibration(path, session_id, reason);
      QMetaObject::invokeMethod(
          this,
          [this, patient_id, o = std::move(outcome)]() mutable {
            storeCalibration(patient_id, std::move(o));
          },
          Qt::QueuedConnection);
    } catch (const std::exception& e) {
      const QString text =
          tr("The calibration could not be identified: %1").arg(QString::fromStdString(e.what()));
      QMetaObject::invokeMethod(
          this, [this, text] { tellCalibration(text, false); }, Qt::QueuedConnection);
    }
  });
}

void SessionController::storeCalibration(std::int64_t patient_id,
                                         core::CalibrationOutcome outcome) {
  try {
    core::storeArmCalibration(*database_.store(), patient_id, outcome);
  } catch (const std::exception& e) {
    tellCalibration(tr("The calibration's result could not be stored: %1")
                        .arg(QString::fromStdString(e.what())),
                    false);
    return;
  }
  database_.notifyChanged();
  tellCalibration(calibrationText(outcome), outcome.calibration_id.has_value());
}

void SessionController::tellCalibration(const QString& text, bool stored) {
  fitting_ = false;
  Q_EMIT notice(text, !stored);
  Q_EMIT calibrationFinished(text, stored);
}

std::optional<QString> SessionController::apply(const core::ControllerConfig& requested) {
  core::ControllerConfig config = requested;
  if (session_) config.use_arm_load = arm_load_;
  if (auto why = check(config)) return refuse(tr("These settings cannot be used: %1.").arg(*why));
  if (!session_) {
    applied_ = config;
    Q_EMIT configApplied(applied_);
    return std::nullopt;
  }
  if (auto why = session_->facade().applyConfig(config))
    return refuse(QString::fromStdString(*why));
  const std::size_t changes = core::diffConfigs(applied_, config).size();
  logSettingsChange(config);
  applied_ = config;
  Q_EMIT configApplied(applied_);
  Q_EMIT notice(tr("Settings applied (%n change(s)).", nullptr, static_cast<int>(changes)), false);
  return std::nullopt;
}

void SessionController::logSettingsChange(const core::ControllerConfig& config) {
  const std::int64_t t = adapter_.lastLoopTimeNs();
  std::vector<core::ParameterChange> logged;
  for (const core::ConfigChange& c : core::diffConfigs(applied_, config)) {
    core::ParameterChange p;
    p.t_ns = t;
    p.name = c.name;
    p.old_value_json = c.old_json;
    p.new_value_json = c.new_json;
    p.actor = core::Actor::kTherapist;
    p.actor_name = setup_.therapist.toStdString();
    logged.push_back(std::move(p));
  }
  session_->logParameterChanges(logged);
  if (config.mode != applied_.mode) {
    core::SessionEvent e;
    e.t_ns = t;
    e.kind = core::EventKind::kModeSwitch;
    e.text = text(core::modeRecordName(config.mode));
    e.actor = core::Actor::kTherapist;
    e.actor_name = setup_.therapist.toStdString();
    session_->logEvent(e);
  }
}

void SessionController::resetFault() {
  if (!session_) return;
  session_->facade().resetFault();
  note(tr("Fault reset requested"), core::Actor::kTherapist);
}

void SessionController::emergencyStop() noexcept {
  adapter_.emergencyStop();  // first: nothing below may delay it
  if (!session_) {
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
    session_->logEvent(e);
  } catch (...) {
    // The stop flag is set; a record that fails to allocate must not turn into a crash here.
  }
}

void SessionController::note(const QString& text, core::Actor actor) {
  if (!session_) return;
  core::SessionEvent e;
  e.t_ns = adapter_.lastLoopTimeNs();
  e.kind = core::EventKind::kNote;
  e.text = text.toStdString();
  e.actor = actor;
  if (actor == core::Actor::kTherapist) e.actor_name = setup_.therapist.toStdString();
  session_->logEvent(e);
}

void SessionController::onEvent(const core::SupervisorEvent& ev) {
  // The service has recorded the event already; the controller only tells the therapist.
  if (!session_) return;
  if (ev.kind != core::SupervisorEventKind::kRequestRejected) return;
  const QString why = rejectionText(ev);
  if (!why.isEmpty() && ev.request == core::SupervisorRequest::kStart) Q_EMIT notice(why, true);
  if (ev.request == core::SupervisorRequest::kReset) {
    Q_EMIT notice(tr("The fault cannot be reset yet: its cause is still present."), true);
  }
}

void SessionController::onStateChanged(core::SupervisorState state, core::FaultCode fault) {
  if (!session_) return;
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
  // The calibration's loop ends itself after its motion: the session is complete.
  if (session_ && calibrating_ && !stopping_ && !session_->facade().loopRunning())
    endSession(core::EndReason::kCompleted);
  watchYield();
  Q_EMIT statusChanged(status());
}

void SessionController::watchYield() {
  const core::FacadeStatus& f = adapter_.lastStatus();
  const bool yielded =
      f.have_sample && f.supervisor_state == core::SupervisorState::kRunning &&
      (f.active_limits & core::limitBit(core::SafetyLimit::kInteractionYield)) != 0;
  if (yielded && (phase_ == SessionPhase::kRunning || phase_ == SessionPhase::kStarting)) {
    setPhase(SessionPhase::kYielded);
    Q_EMIT notice(tr("The patient pushed against the exoskeleton, so it stopped pushing and now "
                     "follows the arm. Check the patient, then press Resume or Stop."),
                  true);
  } else if (!yielded && phase_ == SessionPhase::kYielded &&
             f.supervisor_state == core::SupervisorState::kRunning) {
    setPhase(SessionPhase::kRunning);  // the resume took effect
  }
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
  if (session_) {
    s.device = QString::fromStdString(session_->plantName());
    s.facade = adapter_.lastStatus();
    s.rate_hz = adapter_.controlRateHz();
    s.recorder = session_->recorderStatus();
    s.record_error = QString::fromStdString(session_->lastRecordError());
  }
  return s;
}

}  // namespace hybridarm::ui
