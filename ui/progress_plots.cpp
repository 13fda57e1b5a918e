#include "ui/progress_plots.h"

#include <qcustomplot.h>

#include <QDateTime>
#include <QTimeZone>

#include <cmath>

#include "core/model/units.h"
#include "core/store/session_review.h"
#include "ui/plot_style.h"

namespace hybridarm::ui {

const std::vector<OverlayChannel>& overlayChannels() {
  static const std::vector<OverlayChannel> channels{
      {"q", QT_TRANSLATE_NOOP("ProgressPanel", "Angle q [deg]")},
      {"Qh_estimate", QT_TRANSLATE_NOOP("ProgressPanel", "Interaction torque Qh, estimated [N·m]")},
      {"Qp", QT_TRANSLATE_NOOP("ProgressPanel", "Pneumatic torque Qp [N·m]")},
      {"Qe", QT_TRANSLATE_NOOP("ProgressPanel", "Electric torque Qe [N·m]")},
  };
  return channels;
}

void drawTrend(QCustomPlot& plot, const std::vector<core::ProgressRow>& rows,
               core::ProgressColumn column) {
  plot.clearPlottables();
  auto* graph = plot.addGraph();
  graph->setPen(QPen(traceColour(0, plot.palette()), 2.0));
  graph->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 7.0));
  auto ticker = QSharedPointer<QCPAxisTickerText>::create();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double x = static_cast<double>(i + 1);
    const double v = core::progressValue(rows[i], column);
    if (std::isfinite(v)) graph->addData(x, v);
    const QString date =
        QDateTime::fromMSecsSinceEpoch(rows[i].started_unix_ns / 1'000'000, QTimeZone::utc())
            .toString(QStringLiteral("MM-dd"));
    ticker->addTick(x, QStringLiteral("#%1\n%2").arg(rows[i].session_id).arg(date));
  }
  plot.xAxis->setTicker(ticker);
  plot.xAxis->setLabel(QObject::tr("session (oldest first; date UTC)"));
  plot.yAxis->setLabel(QString::fromUtf8(core::progressColumnName(column).data()));
  plot.xAxis->setRange(0.5, static_cast<double>(std::max<std::size_t>(rows.size(), 1)) + 0.5);
  bool found = false;
  const QCPRange values = graph->data()->valueRange(found);
  if (found) {
    const double pad = std::max(1e-6, 0.1 * values.size());
    plot.yAxis->setRange(values.lower - pad, values.upper + pad);
  }
  stylePlot(plot, plot.palette());
  plot.replot();
}

namespace {

void addSession(QCustomPlot& plot, core::SessionReview& review, std::int64_t id,
                const std::string& name, int colour) {
  const auto span = review.sampleSpan(id);
  if (!span) return;
  const std::vector<std::string> names{name};
  const core::BucketGrid grid =
      core::BucketGrid::spanning(span->from_ns, span->to_ns, kOverlayBuckets);
  const core::DecimatedSeries s = review.loadDecimated(id, names, grid).front();
  const double factor = s.channel.unit == "rad" ? core::radToDeg(1.0) : 1.0;
  auto* graph = plot.addGraph();
  graph->setProperty("session", QVariant::fromValue<qint64>(id));
  graph->setName(QObject::tr("session %1").arg(id));
  graph->setPen(QPen(traceColour(colour, plot.palette()), 1.5));
  for (std::size_t b = 0; b < s.count.size(); ++b) {
    if (s.count[b] == 0 || std::isnan(s.min[b])) continue;
    const double t_s = (static_cast<double>(grid.from_ns - span->from_ns) +
                        (static_cast<double>(b) + 0.5) * grid.bucket_ns) *
                       1e-9;  // the bucket's centre
    graph->addData(t_s, s.min[b] * factor);
    if (s.max[b] != s.min[b]) graph->addData(t_s, s.max[b] * factor);
  }
}

}  // namespace

void drawOverlay(QCustomPlot& plot, core::SessionReview& review, std::int64_t a, std::int64_t b,
                 const std::string& channel) {
  plot.clearPlottables();
  int colour = 0;
  for (const std::int64_t id : {a, b}) {
    if (id <= 0) continue;
    const auto joints = review.session(id).joint_names;
    if (!joints.empty()) addSession(plot, review, id, joints.front() + "." + channel, colour);
    ++colour;
  }
  plot.xAxis->setLabel(QObject::tr("time within the session [s]"));
  plot.legend->setVisible(plot.graphCount() > 0);
  plot.rescaleAxes();
  stylePlot(plot, plot.palette());
  plot.replot();
}

}  // namespace hybridarm::ui
