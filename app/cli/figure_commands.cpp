// `hybridarm-cli sessions report ID --pdf FILE [--with-name]` and `sessions plot ID --channels
// A,B [--from S --to S] --out FILE.png|.pdf` (#17): a stored session drawn with the review's own
// code (ui/session_plot.h, ui/session_report.h in hybridarm_figures). Both run on the offscreen
// platform (main.cpp makes their QApplication).
#include <qcustomplot.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "app/cli/cli_support.h"
#include "app/cli/sessions_command.h"
#include "app/common/profile_option.h"
#include "core/store/session_review.h"
#include "ui/session_report.h"
#include "ui/stored_session_plot.h"

namespace hybridarm::app {
namespace {

std::optional<double> seconds(const QCommandLineParser& parser, const QString& name) {
  if (!parser.isSet(name)) return std::nullopt;
  const double v = numberValue(parser, name);
  if (!std::isfinite(v) || v < 0.0)
    throw UsageError("--" + name.toStdString() + ": '" + parser.value(name).toStdString() +
                     "' is not a time of the session in s (0 or more)");
  return v;
}

QStringList channelList(const QCommandLineParser& parser) {
  if (!parser.isSet(QStringLiteral("channels")))
    throw UsageError("--channels A,B,... is required (`sessions show ID` lists them)");
  QStringList names;
  for (const QString& n :
       parser.value(QStringLiteral("channels")).split(QLatin1Char(','), Qt::SkipEmptyParts))
    names << n.trimmed();
  if (names.isEmpty()) throw UsageError("--channels: no channel named");
  return names;
}

void checkOutput(const QString& path, const char* option, const QStringList& suffixes) {
  if (path.isEmpty()) throw UsageError(std::string("--") + option + " FILE is required");
  for (const QString& s : suffixes) {
    if (path.endsWith(s, Qt::CaseInsensitive)) return;
  }
  throw UsageError(std::string("--") + option + ": '" + path.toStdString() + "' must end in " +
                   suffixes.join(QStringLiteral(" or ")).toStdString());
}

}  // namespace

int runPlotCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Draws channels of a stored session as the review tab does (one stacked plot per unit, "
      "angles in degrees, events marked, each pixel column the min and max of its samples) into "
      "a PNG or PDF."));
  parser.addHelpOption();
  parser.addOption(databaseOption());
  parser.addOption({QStringLiteral("channels"), QStringLiteral("Comma-separated channel names."),
                    QStringLiteral("A,B,...")});
  parser.addOption(
      {QStringLiteral("from"), QStringLiteral("From this session time [s]."), QStringLiteral("S")});
  parser.addOption(
      {QStringLiteral("to"), QStringLiteral("To this session time [s]."), QStringLiteral("S")});
  parser.addOption(
      {QStringLiteral("out"), QStringLiteral("FILE.png or FILE.pdf."), QStringLiteral("FILE")});
  std::int64_t id = 0;
  if (!parseSessionIdArgument(parser, args, id)) return kExitOk;
  ui::SessionPlotRequest request;
  request.session_id = id;
  request.channels = channelList(parser);
  request.from_s = seconds(parser, QStringLiteral("from"));
  request.to_s = seconds(parser, QStringLiteral("to"));
  if (request.from_s && request.to_s && !(*request.from_s < *request.to_s))
    throw UsageError("--from must be before --to");
  const QString out = parser.value(QStringLiteral("out"));
  checkOutput(out, "out", {QStringLiteral(".png"), QStringLiteral(".pdf")});
  const auto review = openDatabaseReview(parser);
  QCustomPlot plot;
  const core::BucketGrid grid = ui::drawStoredSession(plot, *review, request);
  QString error;
  if (!ui::writePlotFile(plot, out, &error)) throw std::runtime_error(error.toStdString());
  std::printf("wrote %s: session %lld, %s, %d x %d px, %zu pixel columns of %.3f ms each\n",
              qPrintable(out), static_cast<long long>(id),
              qPrintable(request.channels.join(QLatin1Char(','))), plot.width(), plot.height(),
              grid.count, grid.bucket_ns * 1e-6);
  return kExitOk;
}

int runReportCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Writes a session's report for the patient file as PDF: the patient's code (the name "
      "only with --with-name), therapist, times, device, profile and its SHA-256, mode, the "
      "parameters and their changes, the summary figures as `sessions show` prints them, the "
      "angle and the torques, and the events."));
  parser.addHelpOption();
  parser.addOption(databaseOption());
  parser.addOption(
      {QStringLiteral("pdf"), QStringLiteral("The PDF file to write."), QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("with-name"),
                    QStringLiteral("Print the patient's name too (where one is recorded); "
                                   "without it the report is pseudonymised.")});
  std::int64_t id = 0;
  if (!parseSessionIdArgument(parser, args, id)) return kExitOk;
  const QString pdf = parser.value(QStringLiteral("pdf"));
  checkOutput(pdf, "pdf", {QStringLiteral(".pdf")});
  const auto review = openDatabaseReview(parser);
  (void)review->session(id);  // an unknown session fails before any file is created
  core::SessionReportOptions options;
  options.with_name = parser.isSet(QStringLiteral("with-name"));
  QString error;
  QString warning;
  if (!ui::writeSessionReportPdf(*review, id, options, pdf, &error, &warning))
    throw std::runtime_error(error.toStdString());
  if (!warning.isEmpty()) std::fprintf(stderr, "hybridarm-cli: %s\n", qPrintable(warning));
  std::printf("wrote the report of session %lld to %s%s\n", static_cast<long long>(id),
              qPrintable(pdf), options.with_name ? "" : " (pseudonymised)");
  return kExitOk;
}

}  // namespace hybridarm::app
