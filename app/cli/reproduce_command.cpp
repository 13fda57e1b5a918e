#include <QDir>
#include <QFileInfo>
#include <cstdio>
#include <fstream>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/common/profile_option.h"
#include "core/analysis/reproduction.h"
#include "ui/figure_plot.h"

#include <nlohmann/json.hpp>

namespace hybridarm::app {
namespace {

QString describeClaim(const core::Claim& c) {
  return QStringLiteral("%1 %2%3").arg(
      QString::fromStdString(c.figure), QString::fromStdString(c.statement),
      c.alternative ? QStringLiteral(" [alternative]") : QString());
}

void printTable(const core::Reproduction& rep) {
  std::printf("%-8s %-8s %12s %12s  %s\n", "figure", "series", "min [N m]", "max [N m]", "label");
  for (const auto& f : rep.figures) {
    for (const auto& s : f.series) {
      const auto [lo, hi] = core::seriesRange(s);
      std::printf("%-8s %-8s %12.4f %12.4f  %s\n", f.id.c_str(), s.symbol.c_str(), lo, hi,
                  s.label.c_str());
    }
  }
  std::printf("\n%-66s %-7s %10s %10s  %s\n", "claim", "series", "limit", "peak", "verdict");
  for (const auto& c : rep.claims) {
    std::printf("%-66s %-7s %10.4f %10.4f  %s\n", qPrintable(describeClaim(c)), c.series.c_str(),
                c.limit, c.computed_peak, c.holds() ? "holds" : "does not hold");
  }
  std::printf("\n");
  for (const auto& n : rep.notes) std::printf("note: %s\n", n.c_str());
}

nlohmann::json toJson(const core::Reproduction& rep, const QDir& out) {
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : rep.figures) {
    nlohmann::json series = nlohmann::json::array();
    for (const auto& s : f.series) {
      const auto [lo, hi] = core::seriesRange(s);
      series.push_back({{"symbol", s.symbol},
                        {"unit", s.unit},
                        {"label", s.label},
                        {"alternative", s.alternative},
                        {"min", lo},
                        {"max", hi}});
    }
    const QString id = QString::fromStdString(f.id);
    figures.push_back({{"id", f.id},
                       {"title", f.title},
                       {"samples", f.t_s.size()},
                       {"csv", out.filePath(id + ".csv").toStdString()},
                       {"png", out.filePath(id + ".png").toStdString()},
                       {"series", series}});
  }
  nlohmann::json claims = nlohmann::json::array();
  for (const auto& c : rep.claims) {
    claims.push_back({{"figure", c.figure},
                      {"statement", c.statement},
                      {"series", c.series},
                      {"alternative", c.alternative},
                      {"limit", c.limit},
                      {"computed_peak", c.computed_peak},
                      {"unit", c.unit},
                      {"holds", c.holds()}});
  }
  return {{"figures", figures}, {"claims", claims}, {"notes", rep.notes}};
}

QDir writableOutputDirectory(const QString& out_path);
bool writeFigures(const core::Reproduction& rep, const QDir& out);

}  // namespace

int runReproduceCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Reproduces the paper's section 4: writes figN.csv and figN.png for Figures 5a, 5b, 6, 7, 8, "
      "9, "
      "10a, 10b and prints each series' range and the check of the paper's claims."));
  parser.addHelpOption();
  parser.addOption({QStringLiteral("out"),
                    QStringLiteral("Directory for the CSV and PNG files (created)."),
                    QStringLiteral("DIR")});
  parser.addOption(
      {QStringLiteral("json"), QStringLiteral("Print the summary as JSON instead of a table.")});
  parser.addOption({QStringLiteral("profile"),
                    QStringLiteral("Device profile (default: built-in paper-j2)."),
                    QStringLiteral("FILE")});
  if (!parseOrHelp(parser, args)) return kExitOk;
  if (!parser.isSet(QStringLiteral("out"))) throw UsageError("--out DIR is required");
  const QDir out = writableOutputDirectory(parser.value(QStringLiteral("out")));
  const LoadedProfile loaded = loadProfileOption(parser.value(QStringLiteral("profile")));
  // The paper simulates its J2: the profile's driven joint.
  const core::Reproduction rep =
      core::reproducePaper(loaded.profile.drivenJoint(), loaded.profile.gravity_m_s2);
  if (!writeFigures(rep, out)) return kExitFailure;
  if (parser.isSet(QStringLiteral("json"))) {
    std::printf("%s\n", toJson(rep, out).dump(4).c_str());
  } else {
    printTable(rep);
    std::printf("wrote %zu CSV and %zu PNG files to %s\n", rep.figures.size(), rep.figures.size(),
                qPrintable(out.absolutePath()));
  }
  return kExitOk;
}

namespace {

QDir writableOutputDirectory(const QString& out_path) {
  const QFileInfo out_info(out_path);
  if (out_info.exists() && !out_info.isDir()) {
    throw UsageError("--out: '" + out_path.toStdString() + "' exists and is not a directory");
  }
  if (!QDir().mkpath(out_path)) {
    throw UsageError("--out: cannot create the directory '" + out_path.toStdString() + "'");
  }
  const QDir out(out_path);
  const QString probe = out.filePath(QStringLiteral(".hybridarm-write-test"));
  {
    QFile f(probe);
    if (!f.open(QIODevice::WriteOnly)) {
      throw UsageError("--out: the directory '" + out_path.toStdString() + "' is not writable");
    }
  }
  QFile::remove(probe);
  return out;
}

/// figN.csv and figN.png for every figure; false (the reason on stderr) when one cannot be written.
bool writeFigures(const core::Reproduction& rep, const QDir& out) {
  for (const auto& f : rep.figures) {
    const QString id = QString::fromStdString(f.id);
    const QString csv_path = out.filePath(id + ".csv");
    std::ofstream csv(csv_path.toStdString());
    core::writeFigureCsv(f, csv);
    csv.close();
    if (!csv) {
      std::fprintf(stderr, "hybridarm-cli reproduce: cannot write %s\n", qPrintable(csv_path));
      return false;
    }
    QString error;
    if (!ui::renderFigurePng(f, out.filePath(id + ".png"), ui::kFigureWidthPx, ui::kFigureHeightPx,
                             &error)) {
      std::fprintf(stderr, "hybridarm-cli reproduce: %s\n", qPrintable(error));
      return false;
    }
  }
  return true;
}

}  // namespace

}  // namespace hybridarm::app
