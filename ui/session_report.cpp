#include "ui/session_report.h"

#include <qcustomplot.h>

#include <QDateTime>
#include <QFileInfo>
#include <QPdfWriter>
#include <QTextDocument>
#include <QTimeZone>

#include "core/store/csv_export.h"
#include "core/store/file_permissions.h"
#include "core/store/session_review.h"
#include "core/store/store_error.h"
#include "ui/plot_style.h"
#include "ui/session_plot.h"

namespace hybridarm::ui {
namespace {

// Drawn at 1.5 times its size: the page shows it 640 px wide, its text near the page's size.
constexpr int kPlotWidthPx = 1200;
constexpr int kPlotHeightPx = 680;
constexpr double kPlotScale = 1.5;

QString text(const std::string& s) { return QString::fromStdString(s).toHtmlEscaped(); }

QString utc(std::int64_t unix_ns) {
  return QDateTime::fromMSecsSinceEpoch(unix_ns / 1'000'000, QTimeZone::utc())
      .toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
}

QString row(const QString& name, const QString& value) {
  return QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(name, value);
}

QString headerTable(const core::SessionReportData& d) {
  const core::SessionSummary& s = d.details.summary;
  QString patient = text(d.patient_code);
  if (!d.patient_name.empty()) patient += QStringLiteral(" (%1)").arg(text(d.patient_name));
  QString html = QStringLiteral("<table cellspacing=\"0\" cellpadding=\"2\">");
  html += row(QObject::tr("Patient"), patient);
  html += row(QObject::tr("Therapist"), text(s.therapist));
  html += row(QObject::tr("Started"), utc(s.started_unix_ns) + QStringLiteral(" UTC"));
  html += row(QObject::tr("Ended"),
              s.ended_unix_ns ? utc(*s.ended_unix_ns) + QStringLiteral(" UTC, ") +
                                    QString::fromUtf8(core::toString(*s.end_reason).data())
                              : QObject::tr("open"));
  html += row(QObject::tr("Device"), text(s.device_kind + " (" + s.device_name + ")"));
  html += row(QObject::tr("Profile"),
              text(s.profile_name) + QStringLiteral(", SHA-256 ") +
                  (d.details.profile_sha256.empty() ? QObject::tr("not recorded")
                                                    : text(d.details.profile_sha256)));
  html += row(QObject::tr("Mode"), text(s.mode));
  html += row(QObject::tr("Control rate"), QStringLiteral("%1 Hz").arg(s.rate_hz));
  html += row(QObject::tr("Software"), QStringLiteral("HybridArm ") + text(s.software_version));
  return html + QStringLiteral("</table>");
}

QString listOf(const std::vector<std::string>& lines) {
  QString html = QStringLiteral("<ul>");
  for (const std::string& l : lines) html += QStringLiteral("<li>%1</li>").arg(text(l));
  return html + QStringLiteral("</ul>");
}

QString settingsAndChanges(const core::SessionReportData& d) {
  QString html = QStringLiteral("<h2>%1</h2>").arg(QObject::tr("Parameters at the start"));
  if (d.settings.empty()) {
    html += QStringLiteral("<p>%1</p>").arg(QObject::tr("none recorded (the passive drives)"));
  } else {
    html += QStringLiteral("<table cellspacing=\"0\" cellpadding=\"1\">");
    for (const auto& [name, value] : d.settings) html += row(text(name), text(value));
    html += QStringLiteral("</table>");
  }
  html += QStringLiteral("<h2>%1 (%2)</h2>")
              .arg(QObject::tr("Parameter changes during the session"))
              .arg(d.changes.size());
  std::vector<std::string> lines;
  for (const core::ParameterChange& c : d.changes) {
    lines.push_back(core::formatSeconds(c.t_ns) + " s  " + c.name + ": " +
                    (c.old_value_json.empty() ? "-" : c.old_value_json) + " -> " +
                    c.new_value_json + "  [" + std::string(core::toString(c.actor)) +
                    (c.actor_name.empty() ? "" : " " + c.actor_name) + "]");
  }
  return html + listOf(lines);
}

QString eventList(const core::SessionReportData& d) {
  std::vector<std::string> lines;
  for (const core::SessionEvent& e : d.events) {
    lines.push_back(core::formatSeconds(e.t_ns) + " s  " + std::string(core::toString(e.kind)) +
                    (e.code ? " #" + std::to_string(*e.code) : "") + " " + e.text + "  [" +
                    std::string(core::toString(e.actor)) +
                    (e.actor_name.empty() ? "" : " " + e.actor_name) + "]");
  }
  return QStringLiteral("<h2>%1 (%2)</h2>").arg(QObject::tr("Events")).arg(d.events.size()) +
         listOf(lines);
}

// The angle and the torques as the review draws them, one pixel column per bucket.
QImage sessionPlotImage(core::SessionReview& review, const core::SessionReportData& d) {
  QCustomPlot plot;
  plot.resize(kPlotWidthPx, kPlotHeightPx);
  plot.setViewport(QRect(0, 0, plot.width(), plot.height()));  // hidden: no resize event
  SessionPlot drawing(plot);
  drawing.setSession(&review, d.details.summary.id);
  QStringList channels;
  if (!d.details.joint_names.empty()) {
    const QString j = QString::fromStdString(d.details.joint_names.front());
    // Qh as the summary figures take it: the simulation's truth where it is valid.
    const bool truth = d.figures.figures.samples > 0 && d.figures.figures.qh_from_truth;
    for (const char* c : {".q", ".target_q", ".Qp", ".Qe", truth ? ".truth.Qh" : ".Qh_estimate"})
      channels << j + QLatin1String(c);
  }
  drawing.build(channels, lightPalette());
  if (!drawing.loadSettled()) throw std::runtime_error(drawing.lastError().toStdString());
  return plot.toPixmap(kPlotWidthPx, kPlotHeightPx, kPlotScale).toImage();
}

}  // namespace

QString sessionReportHtml(const core::SessionReportData& d, double plot_width) {
  QString html = QStringLiteral("<html><body>");
  html += QStringLiteral("<h1>%1</h1>")
              .arg(QObject::tr("HybridArm session %1").arg(d.details.summary.id));
  html += headerTable(d);
  html +=
      QStringLiteral("<h2>%1</h2>")
          .arg(QObject::tr("Summary figures (%1)")
                   .arg(d.figures.joint.empty() ? QObject::tr("no joint") : text(d.figures.joint)));
  html += listOf(d.figure_lines);
  html += QStringLiteral("<p><img src=\"plot://session\" width=\"%1\"></p>")
              .arg(static_cast<int>(plot_width));
  html += settingsAndChanges(d);
  html += eventList(d);
  if (d.pseudonymised) {
    html += QStringLiteral("<p><i>%1</i></p>")
                .arg(QObject::tr("Pseudonymised: no name, no text of the therapists' notes."));
  }
  return html + QStringLiteral("</body></html>");
}

bool writeSessionReportPdf(core::SessionReview& review, const core::SessionReportData& data,
                           const QString& path, QString* error, QString* warning) {
  try {
    const QImage image = sessionPlotImage(review, data);
    const std::string created = core::createPrivateFile(path.toStdString());
    if (warning != nullptr) *warning = QString::fromStdString(created);
    {
      QPdfWriter writer(path);
      writer.setPageSize(QPageSize(QPageSize::A4));
      writer.setPageMargins(QMarginsF(15, 15, 15, 15), QPageLayout::Millimeter);
      writer.setTitle(QObject::tr("HybridArm session %1").arg(data.details.summary.id));
      writer.setCreator(QStringLiteral("HybridArm"));
      QTextDocument doc;
      // Laid out on the page's printable area in points, so that the plot fills the text column
      // exactly (at a guessed width it ran past the right margin, its legends cut off).
      doc.setPageSize(writer.pageLayout().paintRect(QPageLayout::Point).size());
      doc.addResource(QTextDocument::ImageResource, QUrl(QStringLiteral("plot://session")), image);
      doc.setHtml(sessionReportHtml(data, doc.pageSize().width() - 2.0 * doc.documentMargin()));
      doc.print(&writer);
    }
    if (QFileInfo(path).size() == 0) throw std::runtime_error("cannot write " + path.toStdString());
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    return false;
  }
  return true;
}

bool writeSessionReportPdf(core::SessionReview& review, std::int64_t session_id,
                           const core::SessionReportOptions& options, const QString& path,
                           QString* error, QString* warning) {
  core::SessionReportData data;
  try {
    data = core::collectSessionReport(review, session_id, options);
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    return false;
  }
  return writeSessionReportPdf(review, data, path, error, warning);
}

}  // namespace hybridarm::ui
