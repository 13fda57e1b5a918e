// hybridarm-cli calibrate: the guarded calibration of a patient's arm (#20, docs/control.md
// "Calibrating the arm"). The device moves the relaxed arm robot in charge through the range the
// clinician sets, under the supervisor and its interaction reflex; the recorded motion is
// identified by least squares; an accepted fit is stored for the patient, and the controller of
// their later sessions models the arm by it. A refused fit stores nothing and says why.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>
#include <string>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/run_support.h"
#include "app/cli/sessions_command.h"
#include "app/common/profile_option.h"
#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/session/arm_calibration.h"
#include "core/session/therapy_session.h"

namespace hybridarm::app {
namespace {

void addCalibrateOptions(QCommandLineParser& p) {
  addOption(p, "patient-code", "The patient whose arm is calibrated (created if new).", "CODE");
  addOption(p, "db", "Session database (created if missing).", "FILE");
  addOption(p, "range",
            "The range the device moves the arm through [deg], within the joint's free range "
            "(default 210..260).",
            "DEG..DEG");
  addOption(p, "plant", "Exoskeleton: sim (default), can-emulated or can.", "KIND", "sim");
  addOption(p, "realtime",
            "Run at 1 kHz on the wall clock (default: simulation clock; can: always).");
  addOption(p, "seed", "Seed of the simulated sensor noise.", "N", "1");
  addOption(p, "profile", "Device profile (default: built-in paper-j2).", "FILE");
  addOption(
      p, "velocity-limit",
      "Supervisor's joint-velocity limit [rad/s] (default pi); the motion peaks at 80 % of it.",
      "W");
  addOption(p, "interaction-limit",
            "The interaction reflex's yield threshold [N m] (default: the profile's).", "NM");
  addOption(p, "therapist", "Who ran the calibration.", "NAME", "hybridarm-cli");
  addOption(p, "json", "Print the result as JSON.");
  addPlantTruthOptions(p);
}

/// "210..260" in degrees.
core::CalibrationRange parseRange(const QString& text) {
  const QStringList parts = text.split(QStringLiteral(".."));
  bool ok_low = false;
  bool ok_high = false;
  const double low = parts.size() == 2 ? parts[0].trimmed().toDouble(&ok_low) : 0.0;
  const double high = parts.size() == 2 ? parts[1].trimmed().toDouble(&ok_high) : 0.0;
  if (!ok_low || !ok_high) {
    throw UsageError("--range: '" + text.toStdString() +
                     "' is not two angles in degrees, lower..upper, e.g. 210..260");
  }
  return {core::degToRad(low), core::degToRad(high)};
}

RunRequest runRequestFrom(const QCommandLineParser& p) {
  RunRequest r;
  r.mode = RunMode::kRobot;
  r.patient = PatientKind::kRelaxedArm;
  readDeviceOptions(p, r);
  r.realtime = r.realtime || r.plant == PlantKind::kCan;  // the real device runs on the wall clock
  return r;
}

/// The calibration's session (core::calibrationSessionRequest) on the command line's device,
/// profile and simulated arm, recorded for the patient.
core::SessionRequest calibrationSession(const QCommandLineParser& p, const CliRecording& db) {
  const RunRequest run = runRequestFrom(p);
  const LoadedProfile loaded = loadProfileOption(p.value(QStringLiteral("profile")));
  core::SessionRequest base =
      sessionRequestFor(run, loaded.profile, loaded.json, loaded.source.toStdString());
  base.record = {db.store.get(), db.patient_id, p.value(QStringLiteral("therapist")).toStdString()};
  const core::CalibrationRange range = p.isSet(QStringLiteral("range"))
                                           ? parseRange(p.value(QStringLiteral("range")))
                                           : core::defaultCalibrationRange();
  try {
    return core::calibrationSessionRequest(std::move(base), range);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

/// Runs the motion, then identifies the load from its record and stores an accepted result.
core::CalibrationOutcome calibrate(const QCommandLineParser& p, CliRecording& db) {
  DevicePlantFactory factory;
  std::unique_ptr<core::TherapySession> session;
  try {
    session = core::TherapySession::open(calibrationSession(p, db), factory);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  core::HeadlessRunSummary summary;
  {
    const StopSignals stop_signals;
    summary = session->run(nullptr, &g_stop_signal);
  }
  const std::int64_t id = session->sessionId();
  const bool faulted = session->finalState() == core::SupervisorState::kFault;
  session.reset();  // the record is closed
  const char* incomplete =
      summary.cancelled ? "the calibration was stopped before its motion ended"
      : faulted         ? "the supervisor stopped the calibration motion (see the session's events)"
                        : "";
  return core::finishArmCalibration(*db.store, db.patient_id, id, incomplete);
}

}  // namespace

int runCalibrateCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Calibrates a patient's arm (docs/control.md \"Calibrating the arm\"): the device moves the "
      "relaxed arm robot in charge through --range, guarded by the supervisor; the arm's weight, "
      "its inertia and the joint's friction are identified from the recorded motion and, when "
      "the fit is good, stored for the patient. Their later sessions' controller uses it."));
  parser.addHelpOption();
  addCalibrateOptions(parser);
  if (!parseOrHelp(parser, args)) return kExitOk;
  const QString code = parser.value(QStringLiteral("patient-code"));
  if (code.trimmed().isEmpty()) throw UsageError("--patient-code is required: whose arm it is");
  const QString db_path = parser.isSet(QStringLiteral("db")) ? parser.value(QStringLiteral("db"))
                                                             : defaultDatabasePath(true);
  CliRecording db = openRecording(db_path, code);
  const core::CalibrationOutcome r = calibrate(parser, db);
  if (parser.isSet(QStringLiteral("json"))) {
    const nlohmann::json out = {
        {"session_id", r.session_id},
        {"calibration_id", r.calibration_id ? nlohmann::json(*r.calibration_id) : nullptr},
        {"identification", r.report}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("calibration motion recorded: session %lld in %s\n",
                static_cast<long long>(r.session_id), qPrintable(db_path));
    printIdentifiedLoad(r.identified, r.joint, r.gravity_m_s2);
    if (r.calibration_id) {
      std::printf("stored as calibration %lld of patient %s: their sessions' controller uses it\n",
                  static_cast<long long>(*r.calibration_id), qPrintable(code.trimmed()));
    } else {
      std::printf("nothing stored: the patient's controller keeps its model\n");
    }
  }
  return r.calibration_id ? kExitOk : kExitFailure;
}

}  // namespace hybridarm::app
