// `hybridarm-cli sessions progress --patient CODE [--csv FILE]` (#17): a patient's sessions, one
// row each (core/store/patient_progress.h), as a table on stdout and optionally as CSV.
#include <QDateTime>
#include <QTimeZone>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "app/cli/cli_support.h"
#include "app/cli/sessions_command.h"
#include "app/common/profile_option.h"
#include "core/model/units.h"
#include "core/store/file_permissions.h"
#include "core/store/patient_progress.h"
#include "core/store/session_review.h"
#include "core/store/store_error.h"

namespace hybridarm::app {
namespace {

std::string utcMinute(std::int64_t unix_ns) {
  return QDateTime::fromMSecsSinceEpoch(unix_ns / 1'000'000, QTimeZone::utc())
      .toString(QStringLiteral("yyyy-MM-dd HH:mm"))
      .toStdString();
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string optionalFixed(const std::optional<double>& v, int decimals) {
  return v ? fixed(*v, decimals) : std::string("-");
}

/// A setting as the table shows it: its value at the start, "start>end" when it was changed.
std::string setting(const std::optional<double>& start, const std::optional<double>& end,
                    int decimals) {
  if (start == end) return optionalFixed(start, decimals);
  return optionalFixed(start, decimals) + ">" + optionalFixed(end, decimals);
}

void printTable(const std::string& code, const std::vector<core::ProgressRow>& rows) {
  std::printf("patient %s: %zu session%s (docs/control.md \"Summary figures\")\n", code.c_str(),
              rows.size(), rows.size() == 1 ? "" : "s");
  std::printf("%6s  %-16s  %-17s  %9s  %8s  %9s  %9s  %7s  %9s  %7s  %8s  %6s  %7s\n", "id",
              "started (UTC)", "mode", "duration", "ROM", "peak |Qh|", "RMS Qh", "device", "Kd",
              "Bd", "resist", "faults", "e-stops");
  std::printf("%6s  %-16s  %-17s  %9s  %8s  %9s  %9s  %7s  %9s  %7s  %8s  %6s  %7s\n", "", "", "",
              "[s]", "[deg]", "[N m]", "[N m]", "work %", "[N m/rad]", "[N m s]", "[N m s]", "",
              "");
  for (const core::ProgressRow& r : rows) {
    const core::SummaryFigures& f = r.figures.figures;
    std::printf(
        "%6lld  %-16s  %-17s  %9s  %8s  %9s  %9s  %7s  %9s  %7s  %8s  %6d  %7d\n",
        static_cast<long long>(r.session_id), utcMinute(r.started_unix_ns).c_str(), r.mode.c_str(),
        fixed(r.figures.duration_s, 1).c_str(),
        fixed(core::progressValue(r, core::ProgressColumn::kRangeOfMotion), 2).c_str(),
        fixed(f.peak_qh_nm, 3).c_str(), fixed(f.rms_qh_nm, 3).c_str(),
        fixed(100.0 * f.device_work_share, 1).c_str(),
        setting(r.settings_at_start.stiffness_nm_per_rad, r.settings_at_end.stiffness_nm_per_rad, 1)
            .c_str(),
        setting(r.settings_at_start.damping_nms_per_rad, r.settings_at_end.damping_nms_per_rad, 1)
            .c_str(),
        setting(r.settings_at_start.resist_viscous_nms_per_rad,
                r.settings_at_end.resist_viscous_nms_per_rad, 2)
            .c_str(),
        r.figures.faults, r.figures.emergency_stops);
  }
}

constexpr const char* kCsvHeader =
    "session,started (UTC),mode,end,duration [s],q min [deg],q max [deg],range of motion [deg],"
    "peak |Qh| [N m],RMS Qh [N m],Qh source,device work share [%],device work [J],patient work "
    "[J],Kd [N m/rad],Bd [N m s/rad],resist viscous [N m s/rad],resist constant [N m],Kd at end "
    "[N m/rad],Bd at end [N m s/rad],resist viscous at end [N m s/rad],resist constant at end [N "
    "m],setting changes,faults,e-stops\n";

std::string csvValue(const std::optional<double>& v) { return v ? fixed(*v, 6) : std::string(); }

void writeCsvRow(std::ostream& out, const core::ProgressRow& r) {
  const core::SummaryFigures& f = r.figures.figures;
  const bool any = f.samples > 0;
  const auto deg = [&](double rad) { return any ? fixed(core::radToDeg(rad), 6) : std::string(); };
  out << r.session_id << ',' << utcMinute(r.started_unix_ns) << ',' << r.mode << ','
      << (r.end_reason ? core::toString(*r.end_reason) : std::string_view("open")) << ','
      << fixed(r.figures.duration_s, 3) << ',' << deg(f.q_min_rad) << ',' << deg(f.q_max_rad) << ','
      << deg(r.rangeOfMotionRad()) << ',' << fixed(f.peak_qh_nm, 6) << ',' << fixed(f.rms_qh_nm, 6)
      << ',' << (f.qh_from_truth ? "simulated" : "estimated") << ','
      << fixed(100.0 * f.device_work_share, 4) << ',' << fixed(f.device_work_j, 6) << ','
      << fixed(f.patient_work_j, 6);
  for (const core::AssistanceSettings* s : {&r.settings_at_start, &r.settings_at_end}) {
    out << ',' << csvValue(s->stiffness_nm_per_rad) << ',' << csvValue(s->damping_nms_per_rad)
        << ',' << csvValue(s->resist_viscous_nms_per_rad) << ',' << csvValue(s->resist_constant_nm);
  }
  out << ',' << r.setting_changes << ',' << r.figures.faults << ',' << r.figures.emergency_stops
      << '\n';
}

void writeCsv(const QString& path, const std::vector<core::ProgressRow>& rows) {
  const std::string file = path.toStdString();
  const std::string warning = core::createPrivateFile(file);
  if (!warning.empty()) std::fprintf(stderr, "hybridarm-cli: %s\n", warning.c_str());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw UsageError("--csv: cannot open '" + file + "' for writing");
  out << kCsvHeader;
  for (const core::ProgressRow& r : rows) writeCsvRow(out, r);
  out.close();
  if (!out) throw std::runtime_error("error while writing " + file);
  std::printf("wrote %zu sessions to %s\n", rows.size(), file.c_str());
}

}  // namespace

int runProgressCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "A patient's progress: one row per session, oldest first, with its duration, range of "
      "motion, interaction torque Qh, the device's share of the work, the assistance settings "
      "and the faults (docs/control.md \"Summary figures\"). Times are UTC."));
  parser.addHelpOption();
  parser.addOption(databaseOption());
  parser.addOption(
      {QStringLiteral("patient"), QStringLiteral("The patient's code."), QStringLiteral("CODE")});
  parser.addOption({QStringLiteral("csv"), QStringLiteral("Also write the rows as CSV to FILE."),
                    QStringLiteral("FILE")});
  if (!parseOrHelp(parser, args)) return kExitOk;
  const std::string code = parser.value(QStringLiteral("patient")).trimmed().toStdString();
  if (!parser.isSet(QStringLiteral("patient")) || code.empty())
    throw UsageError("--patient CODE is required (the patient's code, as `sessions list` shows)");
  if (parser.isSet(QStringLiteral("csv")) && parser.value(QStringLiteral("csv")).isEmpty())
    throw UsageError("--csv: no file named");
  const auto review = openDatabaseReview(parser);
  std::vector<core::ProgressRow> rows;
  try {
    rows = core::patientProgress(*review, code);
  } catch (const core::StoreError& e) {
    if (e.kind() != core::StoreErrorKind::kNotFound) throw;
    throw core::StoreError(e.kind(), std::string(e.what()) +
                                         " in the database (`sessions list` "
                                         "shows the patients' sessions)");
  }
  printTable(code, rows);
  if (parser.isSet(QStringLiteral("csv"))) writeCsv(parser.value(QStringLiteral("csv")), rows);
  return kExitOk;
}

}  // namespace hybridarm::app
