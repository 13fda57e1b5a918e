#include "app/cli/sessions_command.h"

#include <QDateTime>
#include <QFileInfo>
#include <QStandardPaths>
#include <QTimeZone>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "app/cli/cli_support.h"
#include "app/common/profile_option.h"
#include "core/model/units.h"
#include "core/store/csv_export.h"
#include "core/store/file_permissions.h"
#include "core/store/hdf5_export.h"
#include "core/store/session_figures.h"
#include "core/store/session_review.h"

namespace hybridarm::app {
namespace {

constexpr const char* kSessionsUsage =
    "Usage: hybridarm-cli sessions list [--db FILE] [--patient CODE] [--from DATE] [--to DATE]\n"
    "                                   [--mode MODE] [--end-reason REASON] [--open]\n"
    "       hybridarm-cli sessions show ID [--db FILE]\n"
    "       hybridarm-cli sessions export ID --csv FILE [--channels A,B,...] [--events FILE]\n"
    "                                   [--decimate N] [--pseudonymize] [--db FILE]\n"
    "       hybridarm-cli sessions export ID --hdf5 FILE [--channels A,B,...] [--pseudonymize]\n"
    "                                   [--db FILE]\n"
    "       hybridarm-cli sessions progress --patient CODE [--csv FILE] [--db FILE]\n"
    "       hybridarm-cli sessions report ID --pdf FILE [--with-name] [--db FILE]\n"
    "       hybridarm-cli sessions plot ID --channels A,B,... [--from S] [--to S]\n"
    "                                   --out FILE.png|FILE.pdf [--db FILE]\n"
    "Times are UTC. Default database: ";

QCommandLineOption dbOption() { return databaseOption(); }

QString databaseOf(const QCommandLineParser& parser) {
  return parser.isSet(QStringLiteral("db")) ? parser.value(QStringLiteral("db"))
                                            : defaultDatabasePath(false);
}

void warn(const std::string& warning) {
  if (!warning.empty()) std::fprintf(stderr, "hybridarm-cli: %s\n", warning.c_str());
}

std::unique_ptr<core::SessionReview> openReview(const QString& path) {
  if (!QFileInfo::exists(path)) {
    throw core::StoreError(core::StoreErrorKind::kNotFound,
                           "no session database at " + path.toStdString() +
                               " (record a session first, or name the file with --db FILE)");
  }
  auto review = core::SessionReview::open(path.toStdString());
  for (const std::string& w : core::databasePermissionWarnings(path.toStdString())) warn(w);
  return review;
}

std::string utc(std::int64_t unix_ns) {
  return QDateTime::fromMSecsSinceEpoch(unix_ns / 1'000'000, QTimeZone::utc())
      .toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"))
      .toStdString();
}

std::string duration(const core::SessionSummary& s) {
  const auto seconds = std::llround(core::sessionDurationS(s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld", seconds / 3600, seconds / 60 % 60,
                seconds % 60);
  return buf;
}

std::string recording(const core::SessionSummary& s) {
  if (s.isOpen()) return "open";
  return s.recordingComplete() ? "complete" : "incomplete";
}

/// DATE (YYYY-MM-DD) or DATETIME (YYYY-MM-DDTHH:MM:SS), UTC, as ns since 1970. A bare date as
/// --to means the end of that day.
std::int64_t parseInstant(const QString& text, const char* option, bool end_of_day) {
  QDateTime t = QDateTime::fromString(text, Qt::ISODate);
  const bool date_only = text.size() == 10;
  if (!t.isValid())
    throw UsageError(std::string("--") + option + ": '" + text.toStdString() +
                     "' is not YYYY-MM-DD[THH:MM:SS]");
  t.setTimeZone(QTimeZone::utc());
  if (date_only && end_of_day) t = t.addDays(1).addMSecs(-1);
  return t.toMSecsSinceEpoch() * 1'000'000 + (date_only && end_of_day ? 999'999 : 0);
}

int listSessions(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Lists the recorded sessions, oldest first."));
  parser.addHelpOption();
  parser.addOption(dbOption());
  parser.addOption({QStringLiteral("patient"), QStringLiteral("Only this patient's sessions."),
                    QStringLiteral("CODE")});
  parser.addOption({QStringLiteral("from"), QStringLiteral("Started on or after (UTC)."),
                    QStringLiteral("DATE")});
  parser.addOption({QStringLiteral("to"), QStringLiteral("Started on or before (UTC)."),
                    QStringLiteral("DATE")});
  parser.addOption({QStringLiteral("mode"), QStringLiteral("Started in or switched to this mode."),
                    QStringLiteral("MODE")});
  parser.addOption({QStringLiteral("end-reason"),
                    QStringLiteral("completed, stopped, fault or crashed."),
                    QStringLiteral("REASON")});
  parser.addOption(
      {QStringLiteral("open"),
       QStringLiteral("Only sessions not ended (recording now, or not yet recovered).")});
  if (!parseOrHelp(parser, args)) return kExitOk;
  core::SessionFilter filter;
  if (parser.isSet(QStringLiteral("patient")))
    filter.patient_code = parser.value(QStringLiteral("patient")).toStdString();
  if (parser.isSet(QStringLiteral("from")))
    filter.started_from_unix_ns = parseInstant(parser.value(QStringLiteral("from")), "from", false);
  if (parser.isSet(QStringLiteral("to")))
    filter.started_to_unix_ns = parseInstant(parser.value(QStringLiteral("to")), "to", true);
  if (parser.isSet(QStringLiteral("mode")))
    filter.mode = parser.value(QStringLiteral("mode")).toStdString();
  if (parser.isSet(QStringLiteral("end-reason"))) {
    const std::string text = parser.value(QStringLiteral("end-reason")).toStdString();
    filter.end_reason = core::parseEndReason(text);
    if (!filter.end_reason)
      throw UsageError("--end-reason: '" + text +
                       "' is not one of completed, stopped, fault, crashed");
  }
  filter.open_only = parser.isSet(QStringLiteral("open"));

  const auto review = openReview(databaseOf(parser));
  const auto sessions = review->listSessions(filter);
  std::printf("%6s  %-12s  %-19s  %-8s  %-18s  %-9s  %10s  %s\n", "id", "patient", "started (UTC)",
              "duration", "mode", "end", "samples", "recording");
  for (const auto& s : sessions) {
    std::printf("%6lld  %-12s  %-19s  %-8s  %-18s  %-9s  %10lld  %s\n",
                static_cast<long long>(s.id), s.patient_code.c_str(),
                utc(s.started_unix_ns).c_str(), duration(s).c_str(), s.mode.c_str(),
                s.end_reason ? std::string(core::toString(*s.end_reason)).c_str() : "-",
                static_cast<long long>(s.samples_written), recording(s).c_str());
  }
  std::printf("%zu session%s\n", sessions.size(), sessions.size() == 1 ? "" : "s");
  return kExitOk;
}

void printEventsAndChanges(core::SessionReview& review, std::int64_t id) {
  const auto events = review.events(id);
  const auto changes = review.parameterChanges(id);
  std::printf("events (%zu) and parameter changes (%zu)\n", events.size(), changes.size());
  for (const auto& e : events) {
    std::printf("  %14s s  %-14s %s%s  [%s%s%s]\n", core::formatSeconds(e.t_ns).c_str(),
                std::string(core::toString(e.kind)).c_str(),
                e.code ? ("#" + std::to_string(*e.code) + " ").c_str() : "", e.text.c_str(),
                std::string(core::toString(e.actor)).c_str(), e.actor_name.empty() ? "" : " ",
                e.actor_name.c_str());
  }
  for (const auto& c : changes) {
    std::printf("  %14s s  %-14s %s: %s -> %s  [%s%s%s]\n", core::formatSeconds(c.t_ns).c_str(),
                "parameter", c.name.c_str(),
                c.old_value_json.empty() ? "-" : c.old_value_json.c_str(), c.new_value_json.c_str(),
                std::string(core::toString(c.actor)).c_str(), c.actor_name.empty() ? "" : " ",
                c.actor_name.c_str());
  }
}

// The summary figures (core/store/session_figures.h) in the lines `run` prints them
// (summaryFigureLines, which the session report prints too), so that a session reads the same
// from its run, from here, in the review and in its report (#17).
void printFigures(core::SessionReview& review, std::int64_t id) {
  const core::StoredSessionFigures stored = core::computeSessionFigures(review, id);
  std::printf("figures (%s; docs/control.md \"Summary figures\")\n",
              stored.joint.empty() ? "no joint" : stored.joint.c_str());
  for (const std::string& line : core::summaryFigureLines(stored))
    std::printf("  %s\n", line.c_str());
}

int showSession(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Shows one session: its setup, channels, events and parameter changes."));
  parser.addHelpOption();
  parser.addOption(dbOption());
  std::int64_t id = 0;
  if (!parseSessionIdArgument(parser, args, id)) return kExitOk;
  const auto review = openReview(databaseOf(parser));
  const core::SessionDetails d = review->session(id);
  const core::SessionSummary& s = d.summary;
  const auto patient = review->patient(s.patient_id);
  std::printf("session %lld\n", static_cast<long long>(s.id));
  std::printf(
      "  patient      %s%s\n", s.patient_code.c_str(),
      patient && !patient->info.name.empty() ? (" (" + patient->info.name + ")").c_str() : "");
  std::printf("  therapist    %s\n", s.therapist.c_str());
  std::printf("  started      %s UTC\n", utc(s.started_unix_ns).c_str());
  std::printf(
      "  ended        %s\n",
      s.ended_unix_ns
          ? (utc(*s.ended_unix_ns) + " UTC, " + std::string(core::toString(*s.end_reason))).c_str()
          : "- (open)");
  std::printf("  recording    %s, %lld samples written, %lld dropped, %lld lost%s%s\n",
              recording(s).c_str(), static_cast<long long>(s.samples_written),
              static_cast<long long>(s.samples_dropped), static_cast<long long>(s.samples_lost),
              s.incomplete_reason.empty() ? "" : ": ", s.incomplete_reason.c_str());
  std::printf("  device       %s (%s), profile %s, %.0f Hz, mode %s\n", s.device_kind.c_str(),
              s.device_name.c_str(), s.profile_name.c_str(), s.rate_hz, s.mode.c_str());
  std::printf("  software     HybridArm %s\n", s.software_version.c_str());
  std::printf("  profile hash %s\n", d.profile_sha256.empty()
                                         ? "- (recorded before schema 2)"
                                         : ("sha256 " + d.profile_sha256).c_str());
  std::printf("  parameters   %s\n", d.parameters_json.c_str());
  std::printf("  limits       %s\n", d.safety_limits_json.empty() ? "- (recorded before schema 2)"
                                                                  : d.safety_limits_json.c_str());
  const auto channels = review->channels(id);
  std::printf("channels (%zu)\n", channels.size());
  for (const auto& c : channels) {
    std::printf("  %-28s %-8s %s  %s\n", c.name.c_str(), c.unit.c_str(),
                std::string(core::dtypeName(c.type)).c_str(), c.description.c_str());
  }
  printFigures(*review, id);
  printEventsAndChanges(*review, id);
  const auto boxes = review->blackBoxes(id);
  if (!boxes.empty()) std::printf("black boxes: %zu (with the fault events)\n", boxes.size());
  return kExitOk;
}

/// Writes one CSV file through `write`; false (and a message) when the stream failed.
template <typename Write>
bool writeCsvFile(const QString& path, const char* option, Write&& write, std::uint64_t& rows) {
  const std::string file = path.toStdString();
  warn(core::createPrivateFile(file));
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out)
    throw UsageError(std::string("--") + option + ": cannot open '" + file + "' for writing");
  rows = write(out);
  out.close();
  if (!out) {
    std::fprintf(stderr, "hybridarm-cli sessions export: error while writing %s\n", file.c_str());
    return false;
  }
  return true;
}

/// --decimate N: N >= 1, or 0 when not given.
std::size_t decimateOption(const QCommandLineParser& parser) {
  if (!parser.isSet(QStringLiteral("decimate"))) return 0;
  const QString text = parser.value(QStringLiteral("decimate"));
  bool ok = false;
  const qulonglong n = text.toULongLong(&ok);
  if (!ok || n == 0 || n > 100'000'000)
    throw UsageError("--decimate: '" + text.toStdString() + "' is not a bucket count 1..1e8");
  return static_cast<std::size_t>(n);
}

bool exportCsv(core::SessionReview& review, std::int64_t id, const QCommandLineParser& parser,
               const core::CsvExportOptions& options) {
  const QString csv_path = parser.value(QStringLiteral("csv"));
  const std::size_t buckets = decimateOption(parser);
  std::uint64_t rows = 0;
  if (!writeCsvFile(
          csv_path, "csv",
          [&](std::ostream& out) {
            return buckets > 0 ? core::exportDecimatedCsv(review, id, options, buckets, out)
                               : core::exportSamplesCsv(review, id, options, out);
          },
          rows))
    return false;
  std::printf("wrote %llu %s of session %lld to %s\n", static_cast<unsigned long long>(rows),
              buckets > 0 ? "buckets" : "samples", static_cast<long long>(id),
              qPrintable(csv_path));
  if (!parser.isSet(QStringLiteral("events"))) return true;
  const QString events_path = parser.value(QStringLiteral("events"));
  if (!writeCsvFile(
          events_path, "events",
          [&](std::ostream& out) { return core::exportEventsCsv(review, id, options, out); }, rows))
    return false;
  std::printf("wrote %llu events and parameter changes to %s\n",
              static_cast<unsigned long long>(rows), qPrintable(events_path));
  return true;
}

void exportHdf5(core::SessionReview& review, std::int64_t id, const QString& path,
                const core::CsvExportOptions& csv_options) {
  core::Hdf5ExportOptions options;
  options.channels = csv_options.channels;
  options.pseudonymize = csv_options.pseudonymize;
  options.range = csv_options.range;
  const core::Hdf5ExportResult r = core::exportSessionHdf5(review, id, options, path.toStdString());
  warn(r.permission_warning);
  std::printf("wrote %llu samples, %llu events and %llu parameter changes of session %lld to %s\n",
              static_cast<unsigned long long>(r.samples), static_cast<unsigned long long>(r.events),
              static_cast<unsigned long long>(r.parameter_changes), static_cast<long long>(id),
              qPrintable(path));
}

void addExportOptions(QCommandLineParser& parser) {
  parser.addHelpOption();
  parser.addOption(dbOption());
  parser.addOption({QStringLiteral("csv"), QStringLiteral("The samples file to write."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("hdf5"),
                    QStringLiteral("Write the whole session (channels, metadata, events, parameter "
                                   "changes) as HDF5 to FILE."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("channels"),
                    QStringLiteral("Comma-separated channel names (default: all)."),
                    QStringLiteral("A,B,...")});
  parser.addOption({QStringLiteral("events"),
                    QStringLiteral("With --csv: also write events and parameter changes to FILE."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("decimate"),
                    QStringLiteral("With --csv: N equal time buckets over the session, each "
                                   "channel's min and max per bucket (what the review plots)."),
                    QStringLiteral("N")});
  parser.addOption(
      {QStringLiteral("pseudonymize"),
       QStringLiteral("Leave out names (patient, therapist, authors) and free-text notes.")});
}

int exportSession(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Exports a session's samples as CSV or the whole session as HDF5: units with every "
      "channel, SI values written losslessly (angles in rad, pressures in kPa gauge); see "
      "docs/storage.md."));
  addExportOptions(parser);
  std::int64_t id = 0;
  if (!parseSessionIdArgument(parser, args, id)) return kExitOk;
  const bool csv = parser.isSet(QStringLiteral("csv"));
  const bool hdf5 = parser.isSet(QStringLiteral("hdf5"));
  if (!csv && !hdf5) throw UsageError("--csv FILE or --hdf5 FILE is required");
  if (parser.isSet(QStringLiteral("events")) && !csv) throw UsageError("--events needs --csv FILE");
  if (parser.isSet(QStringLiteral("decimate")) && !csv)
    throw UsageError("--decimate needs --csv FILE");
  (void)decimateOption(parser);  // a bad count fails before any file is created
  core::CsvExportOptions options;
  options.pseudonymize = parser.isSet(QStringLiteral("pseudonymize"));
  if (parser.isSet(QStringLiteral("channels"))) {
    for (const QString& name :
         parser.value(QStringLiteral("channels")).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
      options.channels.push_back(name.trimmed().toStdString());
    }
    if (options.channels.empty()) throw UsageError("--channels: no channel named");
  }
  const auto review = openReview(databaseOf(parser));
  (void)review->session(id);  // an unknown session fails before any file is created
  if (csv && !exportCsv(*review, id, parser, options)) return kExitFailure;
  if (hdf5) exportHdf5(*review, id, parser.value(QStringLiteral("hdf5")), options);
  return kExitOk;
}

}  // namespace

QCommandLineOption databaseOption() {
  return {QStringLiteral("db"),
          QStringLiteral("Session database (default: %1).").arg(defaultDatabasePath(false)),
          QStringLiteral("FILE")};
}

std::unique_ptr<core::SessionReview> openDatabaseReview(const QCommandLineParser& parser) {
  return openReview(databaseOf(parser));
}

bool parseSessionIdArgument(QCommandLineParser& parser, const QStringList& args, std::int64_t& id) {
  parser.addPositionalArgument(QStringLiteral("ID"),
                               QStringLiteral("The session's number, as `sessions list` shows."));
  if (!parser.parse(args)) throw UsageError(parser.errorText().toStdString());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(commandHelpText(parser, args)), stdout);
    return false;
  }
  const QStringList positional = parser.positionalArguments();
  if (positional.size() != 1) throw UsageError("expected one session ID, as `sessions list` shows");
  bool ok = false;
  id = positional.front().toLongLong(&ok);
  if (!ok || id <= 0)
    throw UsageError("'" + positional.front().toStdString() + "' is not a session ID");
  return true;
}

QString defaultDatabasePath(bool create_directory) {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation) +
                      QStringLiteral("/HybridArm/hybridarm");
  if (create_directory) core::createPrivateDirectories(dir.toStdString());
  return dir + QStringLiteral("/hybridarm.sqlite");
}

int runSessionsCommand(const QStringList& args) {
  const QString sub = args.size() > 1 ? args.at(1) : QString();
  if (sub.isEmpty() || sub == QLatin1String("-h") || sub == QLatin1String("--help") ||
      sub == QLatin1String("help")) {
    std::fprintf(sub.isEmpty() ? stderr : stdout, "%s%s\n", kSessionsUsage,
                 qPrintable(defaultDatabasePath(false)));
    return sub.isEmpty() ? kExitUsage : kExitOk;
  }
  QStringList rest = args;
  rest.removeAt(1);
  rest[0] = args.at(0) + QLatin1Char(' ') + sub;
  if (sub == QLatin1String("list")) return listSessions(rest);
  if (sub == QLatin1String("show")) return showSession(rest);
  if (sub == QLatin1String("export")) return exportSession(rest);
  if (sub == QLatin1String("progress")) return runProgressCommand(rest);
  if (sub == QLatin1String("report")) return runReportCommand(rest);
  if (sub == QLatin1String("plot")) return runPlotCommand(rest);
  throw UsageError("unknown subcommand '" + sub.toStdString() +
                   "' (list, show, export, progress, report, plot)");
}

}  // namespace hybridarm::app
