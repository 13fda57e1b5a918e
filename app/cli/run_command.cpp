// hybridarm-cli run: the CLI's adapter over the session service (core/session): the command line
// becomes a RunRequest, then a core::SessionRequest, and the same TherapySession the GUI runs
// runs it to its duration; the figures come from its telemetry.
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/run_support.h"
#include "app/common/profile_option.h"
#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/analysis/summary_figures.h"
#include "core/control/control_figures.h"
#include "core/model/units.h"
#include "core/session/arm_calibration.h"
#include "core/session/therapy_session.h"
#include "core/store/file_permissions.h"
#include "core/store/session_store.h"

namespace hybridarm::app {
namespace {

/// The plant, the session's length and the simulated patient and arm.
void addPlantOptions(QCommandLineParser& p) {
  addOption(
      p, "plant",
      "Exoskeleton: sim (default), can-emulated (the CANopen path to emulated nodes backed by "
      "the simulation) or can (the profile's CAN interface).",
      "KIND", "sim");
  addOption(p, "mode", "passive (drives off), patient, robot or assist.", "MODE", "passive");
  addOption(p, "duration", "Session length [s] of plant time.", "S");
  addOption(p, "realtime", "Run at 1 kHz on the wall clock (default: simulation clock).");
  addOption(p, "seed", "Seed of the simulated sensor noise.", "N", "1");
  addOption(p, "profile", "Device profile (default: built-in paper-j2).", "FILE");
  addOption(p, "patient",
            "The simulated patient (docs/simulation.md): none, relaxed (a relaxed arm; also "
            "'passive'), active (the paper's: performs the sweep on their own), cooperative (goes "
            "with the session's motion), resisting (holds the start), spasm (a relaxed arm that "
            "contracts at --spasm-at).",
            "KIND");
  addOption(p, "patient-lag", "Cooperative patient: how late they go with the device [s] (0.15).",
            "S");
  addOption(p, "patient-weakness", "The patient's weakness, 0 (full strength) .. 1 (none).", "F");
  addOption(p, "spasm-at", "A spasm at this plant time [s] (spasm: 3).", "S");
  addOption(p, "spasm-torque", "The spasm's torque [N m], its sign the direction (spasm: -15).",
            "NM");
  addOption(p, "spasm-duration", "The spasm's duration [s] (spasm: 1).", "S");
  addPlantTruthOptions(p);
}

/// Kd, Bd, the support, the sweep, the pneumatics, the limits and the friction observer.
void addControllerOptions(QCommandLineParser& p) {
  addOption(p, "kd", "Stiffness Kd [N m/rad].", "V");
  addOption(p, "bd", "Damping Bd [N m s/rad].", "V");
  addOption(p, "arm-support",
            "Arm-weight support [%]: the share of the arm's weight the device carries in patient "
            "in charge and assist (the patient's calibration, if any; default 0).",
            "PCT");
  addOption(p, "q0", "Centre of the sweep [deg] (235).", "DEG");
  addOption(p, "qm", "Amplitude of the sweep [deg] (55 patient, 40 robot).", "DEG");
  addOption(p, "omega-max", "Final frequency of the sweep [rad/s] (6).", "W");
  addOption(p, "pneumatics",
            "lowfreq (default), balance (gravity at q0), fixed (--pa/--pb) or off.", "KIND");
  addOption(p, "pa", "Bundle a pressure with --pneumatics fixed [kPa].", "KPA");
  addOption(p, "pb", "Bundle b pressure with --pneumatics fixed [kPa].", "KPA");
  addOption(p, "cocontraction", "Co-contraction pressure [kPa].", "KPA");
  addOption(p, "velocity-limit",
            "Supervisor's joint-velocity limit [rad/s] (default pi; the paper's sweep needs 6.5).",
            "W");
  addOption(p, "interaction-limit",
            "The interaction reflex's yield threshold for this patient [N m] (default: the "
            "profile's, 6; it may be lowered, never raised).",
            "NM");
  addOption(p, "friction-observer",
            "on or off (default): where the patient leads, the model's velocity comes from the "
            "motor's encoder through the gear and the Coulomb friction's sign is smoothed over "
            "a narrower band (docs/control.md, \"The friction observer\").",
            "ON|OFF");
}

void addRunOptions(QCommandLineParser& p) {
  addPlantOptions(p);
  addControllerOptions(p);
  addOption(p, "json", "Print the summary as JSON.");
  addOption(p, "can-log", "With a CAN plant: record the bus traffic in this candump log.", "FILE");
  addOption(p, "db", "Record the session in this database (created if missing).", "FILE");
  addOption(p, "patient-code",
            "Pseudonymous patient code the recorded session belongs to (created if new).", "CODE",
            "SIM-CLI");
  addOption(p, "therapist", "Who ran the recorded session.", "NAME", "hybridarm-cli");
  addOption(p, "without-calibration",
            "The controller models the arm by the profile even for a patient with an arm "
            "calibration (hybridarm-cli calibrate); by default it uses their latest.");
}

template <typename E>
E choice(const QCommandLineParser& p, const char* name, std::optional<E> (*parse)(std::string_view),
         const char* choices) {
  const std::string text = p.value(QString::fromLatin1(name)).toStdString();
  const auto parsed = parse(text);
  if (!parsed)
    throw UsageError(std::string("--") + name + ": '" + text + "' is not one of " + choices);
  return *parsed;
}

void readNumbers(const QCommandLineParser& p, RunRequest& r) {
  const auto number = [&](const char* name, std::optional<double>& into, bool degrees) {
    if (!p.isSet(QLatin1String(name))) return;
    const double v = numberValue(p, QLatin1String(name));
    into = degrees ? core::degToRad(v) : v;
  };
  number("kd", r.stiffness_nm_per_rad, false);
  number("bd", r.damping_nms_per_rad, false);
  number("arm-support", r.arm_support, false);
  if (r.arm_support) *r.arm_support /= 100.0;  // percent on the command line
  number("q0", r.q0_rad, true);
  number("qm", r.qm_rad, true);
  number("omega-max", r.omega_max_rad_s, false);
  number("pa", r.pa_kpa, false);
  number("pb", r.pb_kpa, false);
  number("cocontraction", r.cocontraction_kpa, false);
  number("patient-lag", r.patient_lag_s, false);
  number("patient-weakness", r.patient_weakness, false);
  number("spasm-at", r.spasm_start_s, false);
  number("spasm-torque", r.spasm_torque_nm, false);
  number("spasm-duration", r.spasm_duration_s, false);
}

RunRequest requestFrom(const QCommandLineParser& p) {
  RunRequest r;
  r.mode = choice<RunMode>(p, "mode", parseRunMode, "passive, patient, robot, assist");
  readDeviceOptions(p, r);
  if (p.isSet(QStringLiteral("can-log"))) {
    if (r.plant == PlantKind::kSimulated)
      throw UsageError("--can-log needs --plant can-emulated or can");
    r.can_log_path = p.value(QStringLiteral("can-log")).toStdString();
    if (r.can_log_path.empty()) throw UsageError("--can-log needs a file name");
  }
  r.duration_s = requireNumber(p, QStringLiteral("duration"));
  if (!(r.duration_s > 0.0) || r.duration_s > 24.0 * 3600.0)
    throw UsageError("--duration must lie in (0, 86400] s");
  r.use_patient_calibration = !p.isSet(QStringLiteral("without-calibration"));
  if (p.isSet(QStringLiteral("patient"))) {
    r.patient =
        choice<PatientKind>(p, "patient", parsePatientKind,
                            "none, relaxed (passive), active, cooperative, resisting, spasm");
  }
  if (p.isSet(QStringLiteral("pneumatics"))) {
    r.pneumatics = choice<PneumaticsKind>(p, "pneumatics", parsePneumaticsKind,
                                          "lowfreq, balance, fixed, off");
  }
  if (p.isSet(QStringLiteral("friction-observer"))) {
    const QString v = p.value(QStringLiteral("friction-observer"));
    if (v != QLatin1String("on") && v != QLatin1String("off"))
      throw UsageError("--friction-observer: '" + v.toStdString() + "' is not on or off");
    r.observe_friction = v == QLatin1String("on");
  }
  readNumbers(p, r);
  return r;
}

double deg(double rad) { return core::radToDeg(rad); }

std::string finalStateName(const core::TherapySession& session) {
  if (session.passive()) return "passive";
  return std::string(core::stateName(session.finalState()));
}

/// Everything the run prints, in one place for the text and the JSON summary.
struct RunOutcome {
  const RunRequest& request;
  const core::TherapySession& session;
  const core::HeadlessRunSummary& summary;
  const core::ControlFigures& figures;
  const core::SummaryFigures& summary_figures;  ///< of the same samples: the shared wording
  const CliRecording* db;
  QString db_path;
};

nlohmann::json outcomeJson(const RunOutcome& o) {
  const auto& lat = o.summary.loop.wake_latency;
  const auto& f = o.figures;
  const auto& range = o.session.limits().range;
  const core::SessionEventSummary events = o.session.eventSummary();
  nlohmann::json j{
      {"mode", runModeName(o.request.mode)},
      {"plant", o.session.plantName()},
      {"cycles", o.summary.loop.cycles},
      {"plant_time_s", o.summary.loop_time_s},
      {"realtime", o.request.realtime},
      {"latency_p50_us", static_cast<double>(lat.p50_ns) * 1e-3},
      {"latency_p99_us", static_cast<double>(lat.p99_ns) * 1e-3},
      {"latency_max_us", static_cast<double>(lat.max_ns) * 1e-3},
      {"overruns", o.summary.loop.overruns},
      {"peak_qh_nm", f.peak_qh_nm},
      {"rms_qh_nm", f.rms_qh_nm},
      {"free_range_min_deg", deg(range.soft_min_rad)},
      {"free_range_max_deg", deg(range.soft_max_rad)},
      {"free_range_samples", f.free_samples},
      {"peak_qh_free_nm", f.peak_qh_free_nm},
      {"rms_qh_free_nm", f.rms_qh_free_nm},
      {"rms_tracking_error_deg", deg(f.rms_tracking_error_rad)},
      {"peak_tracking_error_deg", deg(f.peak_tracking_error_rad)},
      {"peak_motor_torque_nm", f.peak_motor_torque_nm},
      {"rms_motor_torque_nm", f.rms_motor_torque_nm},
      {"rms_qp_nm", f.rms_qp_nm},
      {"rms_qe_nm", f.rms_qe_nm},
      {"pneumatic_share", f.pneumatic_share},
      {"device_work_share", o.summary_figures.device_work_share},
      {"device_work_j", o.summary_figures.device_work_j},
      {"patient_work_j", o.summary_figures.patient_work_j},
      {"q_min_deg", deg(f.q_min_rad)},
      {"q_max_deg", deg(f.q_max_rad)},
      {"arm_calibration", core::armCalibrationJson(o.session.request().arm_calibration)},
      {"friction_observer", o.request.observe_friction.value_or(false)},
      {"faults", events.faults},
      {"final_state", finalStateName(o.session)},
      {"safety_rule", o.session.safetyRule().name},
      {"profile_sha256", o.session.profileSha256()}};
  if (const auto rs = o.session.recorderStatus()) {
    j["recorded_session_id"] = o.session.sessionId();
    j["samples_written"] = rs->samples_written;
    j["samples_dropped"] = rs->samples_dropped;
    j["recording_incomplete"] = rs->incomplete;
    if (const std::string e = o.session.lastRecordError(); !e.empty()) j["recording_error"] = e;
  }
  return j;
}

void printLoopAndRange(const RunOutcome& o) {
  const auto& s = o.summary;
  std::printf("session: mode %s on %s, %s clock, %.3f s of plant time, %llu cycles\n",
              std::string(runModeName(o.request.mode)).c_str(), o.session.plantName().c_str(),
              o.request.realtime ? "wall" : "simulation", s.loop_time_s,
              static_cast<unsigned long long>(s.loop.cycles));
  if (o.request.realtime) {
    const auto& lat = s.loop.wake_latency;
    std::printf(
        "loop: wake-up latency p50 %.1f us, p99 %.1f us, max %.1f us; overruns %llu; real-time "
        "priority %s; memory %s\n",
        static_cast<double>(lat.p50_ns) * 1e-3, static_cast<double>(lat.p99_ns) * 1e-3,
        static_cast<double>(lat.max_ns) * 1e-3, static_cast<unsigned long long>(s.loop.overruns),
        s.loop.rt_priority_granted ? "granted" : "refused (normal priority)",
        s.loop.memory_locked ? "locked" : "not locked");
  }
  std::printf("%s\n", core::summaryFigureText(o.summary_figures).range.c_str());
  if (const auto& c = o.session.request().arm_calibration) {
    std::printf("arm model: the patient's calibration %lld (from session %lld)\n",
                static_cast<long long>(c->id), static_cast<long long>(c->session_id));
  } else {
    std::printf("arm model: the profile's\n");
  }
  if (o.request.observe_friction.value_or(false))
    std::printf("friction observer: on (the velocity from the motor's encoder)\n");
}

void printTorques(const RunOutcome& o) {
  // The summary figures in the words `sessions show` prints them with; beside them the live run's
  // own: Qh in the free range, the tracking error and the motor's ratings.
  const auto& f = o.figures;
  const auto& range = o.session.limits().range;
  const core::SummaryFigureText text = core::summaryFigureText(o.summary_figures);
  std::printf("%s\n", text.interaction.c_str());
  if (f.free_samples > 0) {
    std::printf(
        "  inside the soft limits (%.1f .. %.1f deg, %llu samples, no wall acting): peak %.3f N m, "
        "RMS %.3f N m\n",
        deg(range.soft_min_rad), deg(range.soft_max_rad),
        static_cast<unsigned long long>(f.free_samples), f.peak_qh_free_nm, f.rms_qh_free_nm);
  }
  if (f.driven_samples > 0) {
    std::printf("tracking error: RMS %.3f deg, peak %.3f deg\n", deg(f.rms_tracking_error_rad),
                deg(f.peak_tracking_error_rad));
  }
  if (!text.joint_torque.empty()) std::printf("%s\n", text.joint_torque.c_str());
  std::printf("%s\n", text.work_share.c_str());
  const auto& dt = o.session.joint().params.drive_train;
  std::printf("%s (nominal %.3f, limit %.3f N m)\n", text.motor_torque.c_str(),
              dt.motor_nominal_torque_nm, o.session.limits().torque.motor_peak_nm);
}

void printRecordAndLogs(const RunOutcome& o) {
  const core::SessionEventSummary events = o.session.eventSummary();
  std::printf("supervisor: final state %s, faults %llu%s%s\n", finalStateName(o.session).c_str(),
              static_cast<unsigned long long>(events.faults),
              events.first_fault.empty() ? "" : ", first: ", events.first_fault.c_str());
  if (const auto rs = o.session.recorderStatus()) {
    for (const std::int64_t id : o.db->recovered) {
      std::printf("database: session %lld had been left open by a crash; closed as crashed\n",
                  static_cast<long long>(id));
    }
    std::printf("recorded: session %lld in %s, %llu samples written, %llu dropped%s%s\n",
                static_cast<long long>(o.session.sessionId()), qPrintable(o.db_path),
                static_cast<unsigned long long>(rs->samples_written),
                static_cast<unsigned long long>(rs->samples_dropped),
                rs->incomplete ? "; INCOMPLETE: " : "",
                rs->incomplete ? rs->incomplete_reason.c_str() : "");
    if (const std::string e = o.session.lastRecordError(); !e.empty()) {
      std::printf("recording error: %s\n", e.c_str());
    }
  }
  for (const std::string& line : o.session.plantReport().lines) std::printf("%s\n", line.c_str());
  if (o.summary.loop.telemetry_dropped[0] > 0) {
    std::printf("warning: %llu telemetry samples were dropped; the figures above miss them\n",
                static_cast<unsigned long long>(o.summary.loop.telemetry_dropped[0]));
  }
}

std::unique_ptr<core::TherapySession> openSession(const QCommandLineParser& parser,
                                                  const RunRequest& request,
                                                  std::optional<CliRecording>& db,
                                                  DevicePlantFactory& factory) {
  const LoadedProfile loaded = loadProfileOption(parser.value(QStringLiteral("profile")));
  core::SessionRequest session =
      sessionRequestFor(request, loaded.profile, loaded.json, loaded.source.toStdString());
  if (parser.isSet(QStringLiteral("db"))) {
    db = openRecording(parser.value(QStringLiteral("db")),
                       parser.value(QStringLiteral("patient-code")));
    session.record = {db->store.get(), db->patient_id,
                      parser.value(QStringLiteral("therapist")).toStdString()};
  }
  try {
    return core::TherapySession::open(std::move(session), factory);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

int runRunCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Runs a session on the simulated exoskeleton (or through the emulated CAN bus, or on the "
      "real one) and prints its figures: cycles, latency (with --realtime), peak and RMS "
      "interaction torque Qh, tracking error, peak motor torque, the pneumatic share, the "
      "device's share of the work, the supervisor's faults."));
  parser.addHelpOption();
  addRunOptions(parser);
  if (!parseOrHelp(parser, args)) return kExitOk;
  const RunRequest request = requestFrom(parser);
  DevicePlantFactory factory;
  std::optional<CliRecording> db;
  const auto session = openSession(parser, request, db, factory);

  // Qh in the free range (between the soft limits) measures the exoskeleton's impedance alone;
  // beyond them the patient also feels the virtual walls and the end stops, by design.
  const core::RangeLimits& free_range = session->limits().range;
  core::ControlFiguresAccumulator figures(session->drivenJointIndex(), free_range.soft_min_rad,
                                          free_range.soft_max_rad);
  core::HeadlessRunSummary summary;
  {
    const StopSignals stop_signals;
    summary = session->run([&](const core::TelemetrySample& s) { figures.add(s); }, &g_stop_signal);
  }
  if (summary.cancelled) {
    std::fprintf(
        stderr,
        "hybridarm-cli run: stopped by %s: the device was brought to rest and the record closed\n",
        g_signal_number.load() == SIGTERM ? "SIGTERM" : "SIGINT");
  }
  for (const std::string& e : session->plantReport().errors) {
    std::fprintf(stderr, "hybridarm-cli run: %s\n", e.c_str());
  }
  const core::ControlFigures f = figures.figures();
  const core::SummaryFigures summary_figures = figures.summaryFigures();
  const RunOutcome outcome{request,
                           *session,
                           summary,
                           f,
                           summary_figures,
                           db ? &*db : nullptr,
                           parser.value(QStringLiteral("db"))};
  if (parser.isSet(QStringLiteral("json"))) {
    std::printf("%s\n", outcomeJson(outcome).dump(4).c_str());
    return kExitOk;
  }
  printLoopAndRange(outcome);
  printTorques(outcome);
  printRecordAndLogs(outcome);
  return kExitOk;
}

}  // namespace hybridarm::app
