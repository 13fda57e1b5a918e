#include <cstdio>
#include <fstream>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/common/profile_option.h"
#include "core/analysis/sweep.h"
#include "core/model/units.h"

namespace hybridarm::app {
namespace {

double toDisplay(core::SweepParam p, double si) {
  return core::sweepParamDisplayUnit(p) == "deg" ? core::radToDeg(si) : si;
}

const char* verdict(bool holds) { return holds ? "holds" : "exceeded"; }

void addSweepOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      QStringLiteral("Varies one parameter of the paper's patient-in-charge (4.1) or "
                     "robot-in-charge (4.2) run and "
                     "reports, per value, peak Qh, Qe and Qm and whether each limit holds.\n"
                     "Parameters: n (gear ratio), pa, pb [kPa], qm, q0 [deg], omega_max [rad/s]."));
  parser.addHelpOption();
  parser.addOption({QStringLiteral("param"),
                    QStringLiteral("Parameter to vary: n, pa, pb, qm, q0, omega_max."),
                    QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("from"), QStringLiteral("First value (deg for angles)."),
                    QStringLiteral("A")});
  parser.addOption(
      {QStringLiteral("to"), QStringLiteral("Last value (deg for angles)."), QStringLiteral("B")});
  parser.addOption({QStringLiteral("steps"), QStringLiteral("Number of values, at least 2."),
                    QStringLiteral("K")});
  parser.addOption({QStringLiteral("mode"),
                    QStringLiteral("patient (4.1, default) or robot (4.2)."),
                    QStringLiteral("MODE"), QStringLiteral("patient")});
  parser.addOption({QStringLiteral("out"), QStringLiteral("Also write the table as CSV."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("profile"),
                    QStringLiteral("Device profile (default: built-in paper-j2)."),
                    QStringLiteral("FILE")});
}

core::SweepRequest sweepRequestFrom(const QCommandLineParser& parser) {
  if (!parser.isSet(QStringLiteral("param"))) throw UsageError("--param NAME is required");
  const QString name = parser.value(QStringLiteral("param"));
  const auto param = core::parseSweepParam(name.toStdString());
  if (!param) {
    throw UsageError("--param: unknown parameter '" + name.toStdString() +
                     "' (known: n, pa, pb, qm, q0, omega_max)");
  }
  const QString mode = parser.value(QStringLiteral("mode"));
  if (mode != QLatin1String("patient") && mode != QLatin1String("robot")) {
    throw UsageError("--mode: '" + mode.toStdString() + "' is not one of patient, robot");
  }
  core::SweepRequest req;
  req.param = *param;
  req.from_si = core::sweepParamToSi(*param, requireNumber(parser, QStringLiteral("from")));
  req.to_si = core::sweepParamToSi(*param, requireNumber(parser, QStringLiteral("to")));
  req.steps = requireInteger(parser, QStringLiteral("steps"));
  req.mode = mode == QLatin1String("robot") ? core::TherapyMode::kRobotInCharge
                                            : core::TherapyMode::kPatientInCharge;
  return req;
}

/// The table on stdout and, when `csv` is open, as CSV.
void printSweep(const core::SweepRequest& req, const std::string& column, const QString& mode,
                const core::DriveTrainParams& dt, const std::vector<core::SweepRow>& rows,
                std::ofstream& csv) {
  std::printf(
      "sweep of %s, %s in charge; limits: motor nominal %.3f N m, gearhead output %.1f N m, "
      "interaction %.1f N m\n",
      column.c_str(), qPrintable(mode), dt.motor_nominal_torque_nm,
      dt.gearhead_max_output_torque_nm, core::kInteractionTargetNm);
  std::printf("%14s %12s %12s %12s %14s  %-9s %-9s %-9s\n", column.c_str(), "peak Qh", "peak Qe",
              "peak Qm", "gearhead out", "motor", "gearhead", "Qh<=1.6");
  if (csv.is_open()) {
    csv << column << ",peak Qh [N m],peak Qe [N m],peak Qm [N m],peak gearhead output [N m],"
        << "motor nominal holds,gearhead holds,interaction holds\n";
    csv.precision(10);
  }
  for (const auto& r : rows) {
    const double v = toDisplay(req.param, r.value_si);
    std::printf("%14.4g %12.4f %12.4f %12.4f %14.4f  %-9s %-9s %-9s\n", v, r.peak_qh_nm,
                r.peak_qe_nm, r.peak_qm_nm, r.peak_gearhead_nm, verdict(r.motor_nominal_holds),
                verdict(r.gearhead_holds), verdict(r.interaction_holds));
    if (csv.is_open()) {
      csv << v << ',' << r.peak_qh_nm << ',' << r.peak_qe_nm << ',' << r.peak_qm_nm << ','
          << r.peak_gearhead_nm << ',' << (r.motor_nominal_holds ? "yes" : "no") << ','
          << (r.gearhead_holds ? "yes" : "no") << ',' << (r.interaction_holds ? "yes" : "no")
          << '\n';
    }
  }
  std::printf(
      "(Qh (14) and Qe (15) are the same expression Qr - Qp: Qh as the patient feels it with "
      "passive "
      "drives, Qe as the electric drive's command when active.)\n");
}

}  // namespace

int runSweepCommand(const QStringList& args) {
  QCommandLineParser parser;
  addSweepOptions(parser);
  if (!parseOrHelp(parser, args)) return kExitOk;
  const core::SweepRequest req = sweepRequestFrom(parser);
  std::ofstream csv;
  if (parser.isSet(QStringLiteral("out"))) {
    const QString path = parser.value(QStringLiteral("out"));
    csv.open(path.toStdString());
    if (!csv) throw UsageError("--out: cannot open '" + path.toStdString() + "' for writing");
  }
  const LoadedProfile loaded = loadProfileOption(parser.value(QStringLiteral("profile")));
  const core::JointProfile& joint = loaded.profile.drivenJoint();
  std::vector<core::SweepRow> rows;
  try {
    rows = core::runSweep(joint, loaded.profile.gravity_m_s2, req);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::string unit(core::sweepParamDisplayUnit(req.param));
  const std::string column =
      parser.value(QStringLiteral("param")).toStdString() + (unit.empty() ? "" : " [" + unit + "]");
  printSweep(req, column, parser.value(QStringLiteral("mode")), joint.params.drive_train, rows,
             csv);
  if (csv.is_open()) {
    csv.close();
    if (!csv) {
      std::fprintf(stderr, "hybridarm-cli sweep: error while writing %s\n",
                   qPrintable(parser.value("out")));
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace hybridarm::app
