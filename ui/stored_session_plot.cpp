#include "ui/stored_session_plot.h"

#include <qcustomplot.h>

#include <string>

#include "core/store/file_permissions.h"
#include "core/store/session_review.h"
#include "core/store/store_error.h"
#include "ui/plot_style.h"
#include "ui/session_plot.h"

namespace hybridarm::ui {
namespace {

std::string seconds(double s) { return QString::number(s, 'f', 3).toStdString(); }

void checkRange(const SessionPlot& drawing, const SessionPlotRequest& r) {
  const double from = r.from_s.value_or(drawing.spanFromS());
  const double to = r.to_s.value_or(drawing.spanToS());
  if (!(from < to) || from > drawing.spanToS() || to < drawing.spanFromS()) {
    throw core::StoreError(core::StoreErrorKind::kInvalidArgument,
                           "the range " + seconds(from) + " .. " + seconds(to) +
                               " s does not overlap session " + std::to_string(r.session_id) +
                               "'s samples, " + seconds(drawing.spanFromS()) + " .. " +
                               seconds(drawing.spanToS()) + " s");
  }
}

}  // namespace

core::BucketGrid drawStoredSession(QCustomPlot& plot, core::SessionReview& review,
                                   const SessionPlotRequest& request) {
  SessionPlot drawing(plot);
  drawing.setSession(&review, request.session_id);
  if (!review.sampleSpan(request.session_id)) {
    throw core::StoreError(core::StoreErrorKind::kNotFound,
                           "session " + std::to_string(request.session_id) + " has no samples");
  }
  if (const QStringList missing = drawing.missingChannels(request.channels); !missing.isEmpty()) {
    throw core::StoreError(core::StoreErrorKind::kNotFound,
                           "session " + std::to_string(request.session_id) + " has no channel '" +
                               missing.front().toStdString() + "' (`sessions show " +
                               std::to_string(request.session_id) + "` lists them)");
  }
  checkRange(drawing, request);
  plot.resize(request.width_px, request.height_px);
  plot.setViewport(QRect(0, 0, plot.width(), plot.height()));  // hidden: no resize event
  drawing.build(request.channels, lightPalette());
  drawing.timeRect()
      ->axis(QCPAxis::atBottom)
      ->setRange(request.from_s.value_or(drawing.spanFromS()),
                 request.to_s.value_or(drawing.spanToS()));
  if (!drawing.loadSettled()) throw std::runtime_error(drawing.lastError().toStdString());
  return drawing.loadedGrid();
}

bool writePlotFile(QCustomPlot& plot, const QString& path, QString* error) {
  const bool pdf = path.endsWith(QLatin1String(".pdf"), Qt::CaseInsensitive);
  const bool png = path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive);
  if (!pdf && !png) {
    if (error != nullptr) *error = QObject::tr("'%1' is neither .png nor .pdf").arg(path);
    return false;
  }
  try {
    (void)core::createPrivateFile(path.toStdString());
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    return false;
  }
  const bool ok = pdf ? plot.savePdf(path, plot.width(), plot.height())
                      : plot.savePng(path, plot.width(), plot.height(), 1.0);
  if (!ok && error != nullptr) *error = QObject::tr("cannot write %1").arg(path);
  return ok;
}

}  // namespace hybridarm::ui
