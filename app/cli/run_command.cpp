#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/common/profile_option.h"
#include "app/session/run_session.h"
#include "core/control/control_figures.h"
#include "core/model/units.h"
#include "core/rt/headless_run.h"
#include "core/rt/passive_handler.h"
#include "core/store/session_recording.h"
#include "core/store/session_store.h"

namespace hybridarm::app {
namespace {

QString modeChoices() { return QStringLiteral("passive, patient, robot, assist"); }

void addRunOptions(QCommandLineParser& p) {
  p.addOption({QStringLiteral("plant"),
               QStringLiteral("Exoskeleton: sim (default), can-emulated (the CANopen path to emulated nodes "
                              "backed by the simulation) or can (the profile's CAN interface)."),
               QStringLiteral("KIND"), QStringLiteral("sim")});
  p.addOption({QStringLiteral("mode"), QStringLiteral("passive (drives off), patient, robot or assist."),
               QStringLiteral("MODE"), QStringLiteral("passive")});
  p.addOption({QStringLiteral("duration"), QStringLiteral("Session length [s] of plant time."), QStringLiteral("S")});
  p.addOption({QStringLiteral("realtime"), QStringLiteral("Run at 1 kHz on the wall clock (default: simulation clock).")});
  p.addOption({QStringLiteral("seed"), QStringLiteral("Seed of the simulated sensor noise."), QStringLiteral("N"),
               QStringLiteral("1")});
  p.addOption({QStringLiteral("profile"), QStringLiteral("Device profile (default: built-in paper-j2)."),
               QStringLiteral("FILE")});
  p.addOption({QStringLiteral("patient"), QStringLiteral("none, passive (relaxed arm) or active (follows the sweep)."),
               QStringLiteral("KIND")});
  p.addOption({QStringLiteral("kd"), QStringLiteral("Stiffness Kd [N m/rad]."), QStringLiteral("V")});
  p.addOption({QStringLiteral("bd"), QStringLiteral("Damping Bd [N m s/rad]."), QStringLiteral("V")});
  p.addOption({QStringLiteral("q0"), QStringLiteral("Centre of the sweep [deg] (235)."), QStringLiteral("DEG")});
  p.addOption({QStringLiteral("qm"), QStringLiteral("Amplitude of the sweep [deg] (55 patient, 40 robot)."),
               QStringLiteral("DEG")});
  p.addOption({QStringLiteral("omega-max"), QStringLiteral("Final frequency of the sweep [rad/s] (6)."),
               QStringLiteral("W")});
  p.addOption({QStringLiteral("pneumatics"),
               QStringLiteral("lowfreq (default), balance (gravity at q0), fixed (--pa/--pb) or off."),
               QStringLiteral("KIND")});
  p.addOption({QStringLiteral("pa"), QStringLiteral("Bundle a pressure with --pneumatics fixed [kPa]."), QStringLiteral("KPA")});
  p.addOption({QStringLiteral("pb"), QStringLiteral("Bundle b pressure with --pneumatics fixed [kPa]."), QStringLiteral("KPA")});
  p.addOption({QStringLiteral("cocontraction"), QStringLiteral("Co-contraction pressure [kPa]."), QStringLiteral("KPA")});
  p.addOption({QStringLiteral("velocity-limit"),
               QStringLiteral("Supervisor's joint-velocity limit [rad/s] (default pi; the paper's sweep needs 6.5)."),
               QStringLiteral("W")});
  p.addOption({QStringLiteral("json"), QStringLiteral("Print the summary as JSON.")});
  p.addOption({QStringLiteral("can-log"),
               QStringLiteral("With a CAN plant: record the bus traffic in this candump log."), QStringLiteral("FILE")});
  p.addOption({QStringLiteral("db"), QStringLiteral("Record the session in this database (created if missing)."),
               QStringLiteral("FILE")});
  p.addOption({QStringLiteral("patient-code"),
               QStringLiteral("Pseudonymous patient code the recorded session belongs to (created if new)."),
               QStringLiteral("CODE"), QStringLiteral("SIM-CLI")});
  p.addOption({QStringLiteral("therapist"), QStringLiteral("Who ran the recorded session."), QStringLiteral("NAME"),
               QStringLiteral("hybridarm-cli")});
}

RunRequest requestFrom(const QCommandLineParser& p) {
  RunRequest r;
  const QString mode = p.value(QStringLiteral("mode"));
  const auto parsed = parseRunMode(mode.toStdString());
  if (!parsed) throw UsageError("--mode: '" + mode.toStdString() + "' is not one of " + modeChoices().toStdString());
  r.mode = *parsed;
  const auto plant = parsePlantKind(p.value(QStringLiteral("plant")).toStdString());
  if (!plant) {
    throw UsageError("--plant: '" + p.value(QStringLiteral("plant")).toStdString() +
                     "' is not available; the choices are: sim, can-emulated, can");
  }
  r.plant = *plant;
  if (p.isSet(QStringLiteral("can-log"))) {
    if (r.plant == PlantKind::kSim) throw UsageError("--can-log needs --plant can-emulated or can");
    r.can_log_path = p.value(QStringLiteral("can-log")).toStdString();
    if (r.can_log_path.empty()) throw UsageError("--can-log needs a file name");
  }
  r.duration_s = requireNumber(p, QStringLiteral("duration"));
  if (!(r.duration_s > 0.0) || r.duration_s > 24.0 * 3600.0) throw UsageError("--duration must lie in (0, 86400] s");
  const QString seed = p.value(QStringLiteral("seed"));
  bool ok = false;
  r.seed = seed.toULongLong(&ok);
  if (!ok) throw UsageError("--seed: '" + seed.toStdString() + "' is not a non-negative integer");
  r.realtime = p.isSet(QStringLiteral("realtime"));
  if (p.isSet(QStringLiteral("patient"))) {
    const auto patient = parsePatientKind(p.value(QStringLiteral("patient")).toStdString());
    if (!patient) throw UsageError("--patient: '" + p.value(QStringLiteral("patient")).toStdString() + "' is not one of none, passive, active");
    r.patient = *patient;
  }
  const auto number = [&](const char* name, std::optional<double>& into, bool degrees) {
    if (p.isSet(QLatin1String(name))) {
      const double v = numberValue(p, QLatin1String(name));
      into = degrees ? core::degToRad(v) : v;
    }
  };
  number("kd", r.stiffness_nm_per_rad, false);
  number("bd", r.damping_nms_per_rad, false);
  number("q0", r.q0_rad, true);
  number("qm", r.qm_rad, true);
  number("omega-max", r.omega_max_rad_s, false);
  number("pa", r.pa_kpa, false);
  number("pb", r.pb_kpa, false);
  number("cocontraction", r.cocontraction_kpa, false);
  number("velocity-limit", r.velocity_limit_rad_s, false);
  if (p.isSet(QStringLiteral("pneumatics"))) {
    const auto kind = parsePneumaticsKind(p.value(QStringLiteral("pneumatics")).toStdString());
    if (!kind) throw UsageError("--pneumatics: '" + p.value(QStringLiteral("pneumatics")).toStdString() + "' is not one of lowfreq, balance, fixed, off");
    r.pneumatics = *kind;
  }
  return r;
}

double deg(double rad) { return core::radToDeg(rad); }

QString jsonText(const QJsonObject& o) { return QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact)); }

/// Every setting of the run as the database keeps it: the request as given, resolved defaults
/// included where the request carries them.
std::string parametersJson(const RunRequest& r) {
  QJsonObject o{{"mode", QString::fromStdString(std::string(runModeName(r.mode)))},
                {"duration_s", r.duration_s},
                {"realtime", r.realtime},
                {"seed", static_cast<qint64>(r.seed)}};
  const auto put = [&](const char* name, const std::optional<double>& v) {
    if (v) o.insert(QLatin1String(name), *v);
  };
  put("stiffness_nm_per_rad", r.stiffness_nm_per_rad);
  put("damping_nms_per_rad", r.damping_nms_per_rad);
  put("q0_rad", r.q0_rad);
  put("qm_rad", r.qm_rad);
  put("omega_max_rad_s", r.omega_max_rad_s);
  put("pa_kpa", r.pa_kpa);
  put("pb_kpa", r.pb_kpa);
  put("cocontraction_kpa", r.cocontraction_kpa);
  put("velocity_limit_rad_s", r.velocity_limit_rad_s);
  return jsonText(QJsonObject{{"cli_run", o}}).toStdString();
}

/// The database side of `run --db`: opens (or creates) the store, closes sessions a crash left
/// open, finds or creates the patient.
struct CliRecording {
  std::unique_ptr<core::SessionStore> store;
  std::int64_t patient_id = 0;
  std::vector<std::int64_t> recovered;
  std::unique_ptr<core::SessionRecording> recording;
};

CliRecording openRecording(const QString& db, const QString& patient_code) {
  if (patient_code.trimmed().isEmpty()) throw UsageError("--patient-code must not be empty");
  CliRecording r;
  r.store = core::SessionStore::open(db.toStdString());
  r.recovered = r.store->recoverCrashedSessions();
  const std::string code = patient_code.trimmed().toStdString();
  if (const auto existing = r.store->findPatient(code)) {
    r.patient_id = existing->id;
  } else {
    core::PatientInfo info;
    info.code = code;
    r.patient_id = r.store->createPatient(info);
  }
  return r;
}

}  // namespace

int runRunCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Runs a session on the simulated exoskeleton (or through the emulated CAN bus, or on the real one) and "
      "prints its figures: cycles, latency (with "
      "--realtime), peak and RMS interaction torque Qh, tracking error, peak motor torque, the pneumatic "
      "share, the supervisor's faults."));
  parser.addHelpOption();
  addRunOptions(parser);
  if (!parseOrHelp(parser, args)) return kExitOk;
  const RunRequest request = requestFrom(parser);
  const LoadedProfile loaded = loadProfileOption(parser.value(QStringLiteral("profile")));

  RunSession session = [&] {
    try {
      return makeRunSession(loaded.profile, request);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }();
  std::optional<CliRecording> db;
  if (parser.isSet(QStringLiteral("db"))) {
    db = openRecording(parser.value(QStringLiteral("db")), parser.value(QStringLiteral("patient-code")));
  }
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(session.loopPlant().periodSeconds() * 1e9));

  // Qh in the free range (between the soft limits) measures the exoskeleton's impedance alone;
  // beyond them the patient also feels the virtual walls and the end stops, by design.
  const core::RangeLimits& free_range = session.limits.range;
  core::ControlFiguresAccumulator figures(0, kDrivenStateCode, free_range.soft_min_rad, free_range.soft_max_rad);
  core::HeadlessRunOptions options;
  options.duration_s = request.duration_s;
  options.realtime = request.realtime;
  options.loop.rate_hz = 1.0 / session.loopPlant().periodSeconds();
  SessionEvents events;
  std::function<void(const core::SupervisorEvent&)> record_event;
  if (db) {
    options.wait_for_recorder = true;
    options.before_start = [&](core::ControlLoop& loop) {
      core::SessionInfo info;
      info.patient_id = db->patient_id;
      info.therapist = parser.value(QStringLiteral("therapist")).toStdString();
      info.started_unix_ns = core::unixNowNs();
      info.device_kind = std::string(plantKindName(request.plant));
      info.device_name = std::string(session.loopPlant().name());
      info.profile_name = loaded.profile.name;
      info.profile_json = loaded.json;
      info.parameters_json = parametersJson(request);
      info.mode = std::string(runModeName(request.mode));
      info.rate_hz = 1.0 / session.loopPlant().periodSeconds();
      info.joint_names = {session.joint.params.name};
      db->recording = core::SessionRecording::begin(*db->store, info,
                                                    loop.telemetry(core::TelemetryChannel::kRecorder));
      if (!request.can_log_path.empty()) {
        // The capture lives next to the session: the session says where.
        core::SessionEvent note;
        note.kind = core::EventKind::kNote;
        note.actor = core::Actor::kSystem;
        note.text = "raw CAN traffic (candump log): " +
                    std::filesystem::absolute(request.can_log_path).string();
        db->recording->logEvent(note);
      }
    };
    record_event = [&](const core::SupervisorEvent& e) {
      db->recording->supervisorEvent(e, static_cast<std::int64_t>(e.cycle) * period_ns);
    };
  }
  const auto poll = [&] {
    drainEvents(session, events, record_event);
    if (db && db->recording && session.therapy) db->recording->pollBlackBox(session.therapy->blackBox());
  };
  options.on_sample = [&](const core::TelemetrySample& s) {
    figures.add(s);
    if ((s.cycle & 255U) == 0) poll();
  };
  if (db) {
    // The recorder reads the loop's ring, which ends with the loop: finish while it exists.
    options.after_stop = [&](core::ControlLoop&) {
      poll();
      if (!db->recording) return;
      const auto reason = events.faults > 0 ? core::EndReason::kFault : core::EndReason::kCompleted;
      db->recording->finish(reason, core::unixNowNs(), session.therapy ? &session.therapy->blackBox() : nullptr);
    };
  }
  const core::HeadlessRunSummary summary = core::runHeadless(session.loopPlant(), session.handler(), options);
  poll();
  if (session.can_log) {
    session.can_log->stop();
    if (!session.can_log->writeError().empty()) {
      std::fprintf(stderr, "hybridarm-cli run: the CAN log could not be written: %s\n",
                   session.can_log->writeError().c_str());
    }
  }
  const core::ControlFigures f = figures.figures();

  const auto& lat = summary.loop.wake_latency;
  if (parser.isSet(QStringLiteral("json"))) {
    QJsonObject o{{"mode", QString::fromStdString(std::string(runModeName(request.mode)))},
                  {"plant", QString::fromStdString(std::string(session.loopPlant().name()))},
                  {"cycles", static_cast<qint64>(summary.loop.cycles)},
                  {"plant_time_s", summary.loop_time_s},
                  {"realtime", request.realtime},
                  {"latency_p50_us", static_cast<double>(lat.p50_ns) * 1e-3},
                  {"latency_p99_us", static_cast<double>(lat.p99_ns) * 1e-3},
                  {"latency_max_us", static_cast<double>(lat.max_ns) * 1e-3},
                  {"overruns", static_cast<qint64>(summary.loop.overruns)},
                  {"peak_qh_nm", f.peak_qh_nm},
                  {"rms_qh_nm", f.rms_qh_nm},
                  {"free_range_min_deg", deg(free_range.soft_min_rad)},
                  {"free_range_max_deg", deg(free_range.soft_max_rad)},
                  {"free_range_samples", static_cast<qint64>(f.free_samples)},
                  {"peak_qh_free_nm", f.peak_qh_free_nm},
                  {"rms_qh_free_nm", f.rms_qh_free_nm},
                  {"rms_tracking_error_deg", deg(f.rms_tracking_error_rad)},
                  {"peak_tracking_error_deg", deg(f.peak_tracking_error_rad)},
                  {"peak_motor_torque_nm", f.peak_motor_torque_nm},
                  {"rms_qp_nm", f.rms_qp_nm},
                  {"rms_qe_nm", f.rms_qe_nm},
                  {"pneumatic_share", f.pneumatic_share},
                  {"q_min_deg", deg(f.q_min_rad)},
                  {"q_max_deg", deg(f.q_max_rad)},
                  {"faults", static_cast<qint64>(events.faults)},
                  {"final_state", QString::fromStdString(events.final_state)}};
    if (db && db->recording) {
      const core::RecorderStatus rs = db->recording->recorderStatus();
      o.insert(QStringLiteral("recorded_session_id"), static_cast<qint64>(db->recording->sessionId()));
      o.insert(QStringLiteral("samples_written"), static_cast<qint64>(rs.samples_written));
      o.insert(QStringLiteral("samples_dropped"), static_cast<qint64>(rs.samples_dropped));
      o.insert(QStringLiteral("recording_incomplete"), rs.incomplete);
      if (!db->recording->lastError().empty())
        o.insert(QStringLiteral("recording_error"), QString::fromStdString(db->recording->lastError()));
    }
    std::fputs(QJsonDocument(o).toJson(QJsonDocument::Indented).constData(), stdout);
    return kExitOk;
  }
  std::printf("session: mode %s on %s, %s clock, %.3f s of plant time, %llu cycles\n",
              std::string(runModeName(request.mode)).c_str(), std::string(session.loopPlant().name()).c_str(),
              request.realtime ? "wall" : "simulation",
              summary.loop_time_s, static_cast<unsigned long long>(summary.loop.cycles));
  if (request.realtime) {
    std::printf("loop: wake-up latency p50 %.1f us, p99 %.1f us, max %.1f us; overruns %llu; real-time priority %s; memory %s\n",
                static_cast<double>(lat.p50_ns) * 1e-3, static_cast<double>(lat.p99_ns) * 1e-3, static_cast<double>(lat.max_ns) * 1e-3,
                static_cast<unsigned long long>(summary.loop.overruns),
                summary.loop.rt_priority_granted ? "granted" : "refused (normal priority)",
                summary.loop.memory_locked ? "locked" : "not locked");
  }
  std::printf("range reached: %.2f .. %.2f deg\n", deg(f.q_min_rad), deg(f.q_max_rad));
  std::printf("interaction torque Qh%s: peak %.3f N m, RMS %.3f N m\n", f.qh_from_truth ? " (simulated)" : " (estimated)",
              f.peak_qh_nm, f.rms_qh_nm);
  if (f.free_samples > 0) {
    std::printf("  inside the soft limits (%.1f .. %.1f deg, %llu samples, no wall acting): peak %.3f N m, RMS %.3f N m\n",
                deg(free_range.soft_min_rad), deg(free_range.soft_max_rad),
                static_cast<unsigned long long>(f.free_samples), f.peak_qh_free_nm, f.rms_qh_free_nm);
  }
  if (f.driven_samples > 0) {
    std::printf("tracking error: RMS %.3f deg, peak %.3f deg\n", deg(f.rms_tracking_error_rad),
                deg(f.peak_tracking_error_rad));
    std::printf("joint torque RMS: pneumatic Qp %.3f N m, electric Qe %.3f N m; pneumatic share %.1f %%\n", f.rms_qp_nm,
                f.rms_qe_nm, 100.0 * f.pneumatic_share);
  }
  std::printf("motor torque Qm: peak %.4f N m, RMS %.4f N m (nominal %.3f, limit %.3f N m)\n", f.peak_motor_torque_nm,
              f.rms_motor_torque_nm, session.joint.params.drive_train.motor_nominal_torque_nm, session.motor_limit_nm);
  std::printf("supervisor: final state %s, faults %llu%s%s\n", events.final_state.c_str(),
              static_cast<unsigned long long>(events.faults), events.first_fault.empty() ? "" : ", first: ",
              events.first_fault.c_str());
  if (db && db->recording) {
    for (const std::int64_t id : db->recovered) {
      std::printf("database: session %lld had been left open by a crash; closed as crashed\n",
                  static_cast<long long>(id));
    }
    const core::RecorderStatus rs = db->recording->recorderStatus();
    std::printf("recorded: session %lld in %s, %llu samples written, %llu dropped%s%s\n",
                static_cast<long long>(db->recording->sessionId()), qPrintable(parser.value(QStringLiteral("db"))),
                static_cast<unsigned long long>(rs.samples_written), static_cast<unsigned long long>(rs.samples_dropped),
                rs.incomplete ? "; INCOMPLETE: " : "", rs.incomplete ? rs.incomplete_reason.c_str() : "");
    if (!db->recording->lastError().empty()) {
      std::printf("recording error: %s\n", db->recording->lastError().c_str());
    }
  }
  if (session.can_log) {
    std::printf("CAN log: %llu frames written to %s, %llu dropped\n",
                static_cast<unsigned long long>(session.can_log->written()), request.can_log_path.c_str(),
                static_cast<unsigned long long>(session.can_log->dropped()));
  }
  if (summary.loop.telemetry_dropped[0] > 0) {
    std::printf("warning: %llu telemetry samples were dropped; the figures above miss them\n",
                static_cast<unsigned long long>(summary.loop.telemetry_dropped[0]));
  }
  return kExitOk;
}

}  // namespace hybridarm::app
