#include "app/cli/run_support.h"

#include <cstdio>
#include <string>

#include "app/cli/cli_support.h"
#include "core/store/file_permissions.h"

namespace hybridarm::app {

// Ctrl-C and SIGTERM (a shutdown) end the run as Stop does (#16).
std::atomic<bool> g_stop_signal{false};
std::atomic<int> g_signal_number{0};

namespace {
extern "C" void onStopSignal(int signal_number) {
  g_signal_number.store(signal_number);
  g_stop_signal.store(true);
}
}  // namespace

StopSignals::StopSignals() {
  struct sigaction a {};
  a.sa_handler = onStopSignal;
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, &old_int_);
  sigaction(SIGTERM, &a, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

void addOption(QCommandLineParser& p, const char* name, const char* help, const char* value,
               const char* fallback) {
  QCommandLineOption o(QString::fromLatin1(name), QString::fromUtf8(help));
  if (value != nullptr) o.setValueName(QString::fromLatin1(value));
  if (fallback != nullptr) o.setDefaultValue(QString::fromLatin1(fallback));
  p.addOption(o);
}

void addPlantTruthOptions(QCommandLineParser& p) {
  addOption(p, "arm-mass-kg",
            "Simulation: the patient's arm weighs this [kg] (default: the profile's arm, its "
            "exoskeleton_with_arm load less the exoskeleton). The controller keeps the profile's.",
            "KG");
  addOption(p, "arm-com-m", "Simulation: the arm's centre of mass this far from the axis [m].",
            "M");
  addOption(p, "arm-inertia",
            "Simulation: the arm's inertia about the axis [kg m^2] (default: "
            "the profile's arm's, scaled as m l^2).",
            "KGM2");
  addOption(p, "friction-scale",
            "Simulation: the joint's Coulomb and viscous friction (11) times this.", "F");
  addOption(p, "coulomb-friction", "Simulation: the joint's Coulomb friction Tc [N m].", "NM");
  addOption(p, "viscous-friction", "Simulation: the joint's viscous friction N [N m s/rad].",
            "NMS");
}

void readPlantTruth(const QCommandLineParser& p, core::PlantTruth& t) {
  const auto number = [&](const char* name, std::optional<double>& into) {
    if (p.isSet(QLatin1String(name))) into = numberValue(p, QLatin1String(name));
  };
  number("arm-mass-kg", t.arm_mass_kg);
  number("arm-com-m", t.arm_com_m);
  number("arm-inertia", t.arm_inertia_kgm2);
  number("friction-scale", t.friction_scale);
  number("coulomb-friction", t.coulomb_friction_nm);
  number("viscous-friction", t.viscous_friction_nms);
}

CliRecording openRecording(const QString& db, const QString& patient_code) {
  if (patient_code.trimmed().isEmpty()) throw UsageError("--patient-code must not be empty");
  CliRecording r;
  r.store = core::SessionStore::open(db.toStdString());
  for (const std::string& w : core::databasePermissionWarnings(db.toStdString()))
    std::fprintf(stderr, "hybridarm-cli: %s\n", w.c_str());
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

void readDeviceOptions(const QCommandLineParser& p, RunRequest& r) {
  const std::string plant = p.value(QStringLiteral("plant")).toStdString();
  const auto kind = core::parseDeviceKind(plant);
  if (!kind) throw UsageError("--plant: '" + plant + "' is not one of sim, can-emulated, can");
  r.plant = *kind;
  r.realtime = p.isSet(QStringLiteral("realtime"));
  const QString seed = p.value(QStringLiteral("seed"));
  bool ok = false;
  r.seed = seed.toULongLong(&ok);
  if (!ok) throw UsageError("--seed: '" + seed.toStdString() + "' is not a non-negative integer");
  if (p.isSet(QStringLiteral("velocity-limit")))
    r.velocity_limit_rad_s = numberValue(p, QStringLiteral("velocity-limit"));
  if (p.isSet(QStringLiteral("interaction-limit")))
    r.interaction_yield_nm = numberValue(p, QStringLiteral("interaction-limit"));
  readPlantTruth(p, r.plant_truth);
  if (r.plant_truth.any() && r.plant == PlantKind::kCan) {
    throw UsageError(
        "--arm-mass-kg, --arm-com-m, --arm-inertia and the friction options set the "
        "simulated plant's truth: the real exoskeleton (--plant can) has the "
        "patient's own");
  }
}

}  // namespace hybridarm::app
