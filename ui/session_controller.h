#pragma once
/// The therapy session's controller (no widgets), the GUI's adapter over the session service
/// (core/session/therapy_session.h, the same the CLI runs): Start turns the therapist's set-up and
/// the panels' settings into a core::SessionRequest (sessionRequestFor() below), opens the session
/// (device, limits, record) and starts its loop; Stop ramps the motor down and finishes the
/// session. Settings are checked, applied bumplessly and recorded with who changed them; the
/// service records the supervisor's events on its own thread; a fault is announced in plain
/// language and cleared by an explicit reset. The views call it and listen to its signals; every
/// refusal comes back as a sentence and as notice().
/// Thread: GUI thread; emergencyStop() is one atomic store (FacadeAdapter::emergencyStop()).

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <QTimer>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/control/controller_config.h"
#include "core/profile/device_profile.h"
#include "core/safety/supervisor_status.h"
#include "core/session/arm_calibration.h"
#include "core/session/plant_factory.h"
#include "core/session/therapy_session.h"
#include "core/store/recorder.h"

namespace hybridarm::ui {

class FacadeAdapter;
class SessionDatabase;

/// Where the session stands, as the therapist sees it.
enum class SessionPhase : std::uint8_t {
  kIdle,      ///< no session: the settings wait for Start
  kStarting,  ///< the loop runs, the supervisor arms and starts
  kRunning,   ///< the controller drives the joint
  kPaused,    ///< in session, not driving (after a reset): Resume or Stop
  kYielded,   ///< the interaction reflex gave way to the patient (#16): Resume or Stop
  kFault,     ///< the supervisor's safe state: read the message, then Reset
  kStopping,  ///< the motor ramps down; the session then ends
};

/// The device profile in use and where it came from.
struct ProfileChoice {
  core::DeviceProfile profile;
  QString source;           ///< a path, or "built-in paper-j2"
  std::string json = "{}";  ///< the profile's text, kept with each session
};

/// The SHA-256 of the profile's text, in hex: the hash each session's record keeps
/// (core::profileSha256()), so that what the window shows can be compared with a record.
[[nodiscard]] QString profileHash(const ProfileChoice& profile);

/// Who and what a session is for.
struct SessionSetup {
  std::int64_t patient_id = 0;
  QString patient_code;
  QString therapist;
  core::SimulatedPatientKind simulated_patient = core::SimulatedPatientKind::kCooperative;
  core::DeviceKind device = core::DeviceKind::kSimulated;
  core::PlantTruth plant_truth{};  ///< the simulated arm and friction (#20); simulated devices
  core::SafetyOverrides safety{};  ///< the session's own limits (#16); SessionController's
};

/// The GUI's session as the service takes it: the device, the profile as loaded, the panels'
/// settings, on the realtime clock, started by the Start button, recorded in `store` for the
/// patient and therapist. The simulated patient is the named scenario the therapist chose
/// (core::simulatedPatientScenario()).
[[nodiscard]] core::SessionRequest sessionRequestFor(const SessionSetup& setup,
                                                     const core::ControllerConfig& config,
                                                     const ProfileChoice& profile,
                                                     core::SessionStore* store);

/// A calibration's outcome in the therapist's words: the figures and that they are stored, or
/// the refusal.
[[nodiscard]] QString calibrationText(const core::CalibrationOutcome& outcome);

/// What the status bar shows.
struct SessionStatus {
  SessionPhase phase = SessionPhase::kIdle;
  QString device;  ///< "sim", "can0", "" when no link is open
  core::FacadeStatus facade;
  double rate_hz = 0.0;
  std::optional<core::RecorderStatus> recorder;  ///< while recording
  QString database;                              ///< path, or why it is unavailable
  bool database_ok = false;
  QString record_error;  ///< the last failed write, "" when none
};

class SessionController : public QObject {
  Q_OBJECT

 public:
  SessionController(core::PlantFactory& plants, SessionDatabase& database, FacadeAdapter& adapter,
                    ProfileChoice profile, QObject* parent = nullptr);
  ~SessionController() override;

  /// Opens a session; the reason when it cannot start (also sent as notice()).
  std::optional<QString> start(const SessionSetup& setup, const core::ControllerConfig& config);
  /// Calibrates the setup's patient's arm (#20, core/session/arm_calibration.h): a session of its
  /// own, recorded, the guarded motion over `range` with a relaxed arm; when its loop ends after
  /// the motion the load is identified from the record and, if the fit is good, stored for the
  /// patient (calibrationFinished). Stop ends it early and stores nothing.
  std::optional<QString> startCalibration(const SessionSetup& setup,
                                          const core::CalibrationRange& range);
  [[nodiscard]] bool calibrating() const noexcept { return calibrating_; }
  /// A calibration's motion has ended and its fit is not yet stored (about a second): no session
  /// starts meanwhile, or it would run on the patient's previous arm model.
  [[nodiscard]] bool fittingCalibration() const noexcept { return fitting_; }
  /// Drives again after a reset, in the same session.
  std::optional<QString> resume();
  /// Ends the session: motor torque ramps to zero first (at most stop_timeout_ms), then the loop
  /// stops and the record closes. Asynchronous: phaseChanged(kIdle) follows.
  void stop();
  /// Checks and applies settings (bumpless while running, recorded); idle: kept for Start.
  std::optional<QString> apply(const core::ControllerConfig& config);
  /// Acknowledges a fault (releases a latched e-stop); accepted once its cause has cleared.
  void resetFault();
  /// The e-stop: the loop's stop flag first, the record after.
  void emergencyStop() noexcept;
  /// Why the settings could not be applied, or nullopt.
  [[nodiscard]] std::optional<QString> check(const core::ControllerConfig& config) const;
  /// Idle only: the reason otherwise.
  std::optional<QString> setProfile(ProfileChoice profile);

  [[nodiscard]] SessionPhase phase() const noexcept { return phase_; }
  [[nodiscard]] bool sessionOpen() const noexcept { return session_ != nullptr; }
  [[nodiscard]] std::int64_t sessionId() const noexcept;
  [[nodiscard]] const core::ControllerConfig& appliedConfig() const noexcept { return applied_; }
  [[nodiscard]] const ProfileChoice& profile() const noexcept { return profile_; }
  /// The joint-velocity limit the supervisor of the next session enforces [rad/s]: the
  /// profile's default, or the therapist's lower one (setSessionLimits()).
  [[nodiscard]] double velocityLimitRadS() const noexcept { return velocity_limit_rad_s_; }
  /// The next session's own limits (#16): a lower velocity limit and interaction threshold for
  /// this patient. Refused, with the reason, during a session or beyond the profile's ceilings
  /// (core::sessionSafetyLimits). A new profile clears them.
  std::optional<QString> setSessionLimits(const core::SafetyOverrides& overrides);
  [[nodiscard]] const core::SafetyOverrides& sessionLimits() const noexcept { return overrides_; }
  [[nodiscard]] const core::JointProfile& joint() const noexcept { return joint_; }
  [[nodiscard]] core::FaultCode fault() const noexcept { return fault_; }
  [[nodiscard]] SessionStatus status() const;
  void setStopTimeoutMs(int ms) { stop_timeout_.setInterval(ms); }

 signals:
  void phaseChanged(hybridarm::ui::SessionPhase phase);
  /// A fault latched: the plain-language message and what to do.
  void faultShown(hybridarm::core::FaultCode fault, const QString& message);
  void faultCleared();
  /// A sentence for the therapist; `error` for refusals and failures.
  void notice(const QString& text, bool error);
  void configApplied(const hybridarm::core::ControllerConfig& config);
  void profileChanged(const hybridarm::core::JointProfile& joint);
  void sessionStarted(std::int64_t session_id);
  void sessionEnded(std::int64_t session_id);
  /// A calibration's result in the therapist's words; `stored`: the patient's sessions use it.
  void calibrationFinished(const QString& text, bool stored);
  void statusChanged(const hybridarm::ui::SessionStatus& status);

 private:
  std::optional<QString> refuse(const QString& why);
  void onStateChanged(core::SupervisorState state, core::FaultCode fault);
  void onEvent(const core::SupervisorEvent& event);
  void onStatusTick();
  /// The interaction reflex's yield, read from the telemetry's limit bits: Yielded and back.
  void watchYield();
  void scheduleFinish();
  void finishStop();
  void endSession(core::EndReason reason);
  /// `incomplete`: why the motion did not run to its end, "" when it did. The record is read and
  /// fitted on a worker (its own connection, as the review's); the result is stored and told on
  /// the GUI thread.
  void finishCalibration(std::int64_t session_id, const char* incomplete);
  void storeCalibration(std::int64_t patient_id, core::CalibrationOutcome outcome);
  /// Tells the calibration's outcome in the therapist's words (`stored`: the patient's sessions
  /// use it; else `text` says why not); the fit is over, so a session may start again.
  void tellCalibration(const QString& text, bool stored);
  std::optional<QString> refuseStart(const SessionSetup& setup);
  std::optional<QString> openSession(const SessionSetup& setup, core::SessionRequest request);
  void setPhase(SessionPhase phase);
  void note(const QString& text, core::Actor actor);
  void logSettingsChange(const core::ControllerConfig& config);

  core::PlantFactory& plants_;
  SessionDatabase& database_;
  FacadeAdapter& adapter_;
  ProfileChoice profile_;
  core::JointProfile joint_;
  double velocity_limit_rad_s_ = 0.0;
  core::SafetyOverrides overrides_;
  core::ControllerConfig applied_;
  std::unique_ptr<core::TherapySession> session_;
  SessionSetup setup_;
  bool arm_load_ = false;
  bool want_drive_ = false;
  bool stopping_ = false;
  bool faulted_ = false;      // the session saw a fault that was not reset
  bool calibrating_ = false;  // the session is an arm calibration (startCalibration)
  bool fitting_ = false;  // its motion has ended and its fit is not yet told (fittingCalibration)
  core::FaultCode fault_ = core::FaultCode::kNone;
  SessionPhase phase_ = SessionPhase::kIdle;
  QTimer stop_timeout_;
  QThreadPool workers_;  // last: waited for before the members it reports to go away
};

}  // namespace hybridarm::ui
