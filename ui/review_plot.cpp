#include "ui/review_plot.h"

#include <qcustomplot.h>

#include <QHBoxLayout>
#include <QLineEdit>
#include <QListWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <map>

#include "core/model/units.h"
#include "core/safety/fault_code.h"
#include "core/store/session_review.h"
#include "ui/plot_style.h"
#include "ui/session_list_model.h"

namespace hybridarm::ui {
namespace {

constexpr int kMaxMarkers = 300;

struct DisplayUnit {
  QString unit;
  double factor;
};

DisplayUnit displayUnit(const std::string& unit) {
  if (unit == "rad") return {QStringLiteral("deg"), core::radToDeg(1.0)};
  if (unit == "rad/s") return {QStringLiteral("deg/s"), core::radToDeg(1.0)};
  if (unit == "rad/s^2") return {QStringLiteral("deg/s²"), core::radToDeg(1.0)};
  if (unit == "N m") return {QStringLiteral("N·m"), 1.0};
  return {QString::fromStdString(unit), 1.0};
}

QString axisLabel(const QString& unit) {
  if (unit == QStringLiteral("deg")) return ReviewPlot::tr("Angle [deg]");
  if (unit == QStringLiteral("N·m")) return ReviewPlot::tr("Torque [N·m]");
  if (unit == QStringLiteral("kPa")) return ReviewPlot::tr("Pressure [kPa]");
  if (unit == QStringLiteral("deg/s")) return ReviewPlot::tr("Velocity [deg/s]");
  if (unit == QStringLiteral("-")) return ReviewPlot::tr("Code / count [-]");
  return QStringLiteral("[%1]").arg(unit);
}

QString shortSetting(const std::string& name) {
  const QString n = QString::fromStdString(name).section(QLatin1Char('.'), 1);
  if (n == QLatin1String("stiffness_nm_per_rad")) return QStringLiteral("Kd");
  if (n == QLatin1String("damping_nms_per_rad")) return QStringLiteral("Bd");
  return n.section(QLatin1Char('.'), -1);
}

}  // namespace

ReviewPlot::ReviewPlot(QWidget* parent)
    : QWidget(parent),
      plot_(new QCustomPlot(this)),
      channel_list_(new QListWidget(this)),
      channel_filter_(new QLineEdit(this)) {
  plot_->setMinimumSize(480, 360);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->setNotAntialiasedElements(QCP::aePlottables);
  channel_filter_->setPlaceholderText(tr("Filter channels"));
  channel_filter_->setClearButtonEnabled(true);
  channel_list_->setToolTip(
      tr("Tick the channels to plot; channels of the same unit share a plot"));
  auto* side = new QVBoxLayout;
  side->addWidget(channel_filter_);
  side->addWidget(channel_list_, 1);
  auto* side_widget = new QWidget(this);
  side_widget->setLayout(side);
  side_widget->setMaximumWidth(230);
  side->setContentsMargins(0, 0, 0, 0);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(side_widget);
  layout->addWidget(plot_, 1);
  reload_timer_.setSingleShot(true);
  reload_timer_.setInterval(60);
  connect(&reload_timer_, &QTimer::timeout, this, &ReviewPlot::reload);
  connect(channel_filter_, &QLineEdit::textChanged, this, [this](const QString& text) {
    for (int i = 0; i < channel_list_->count(); ++i) {
      QListWidgetItem* item = channel_list_->item(i);
      item->setHidden(!text.isEmpty() && !item->text().contains(text, Qt::CaseInsensitive));
    }
  });
  connect(channel_list_, &QListWidget::itemChanged, this, [this] {
    QStringList names;
    for (int i = 0; i < channel_list_->count(); ++i) {
      if (channel_list_->item(i)->checkState() == Qt::Checked)
        names << channel_list_->item(i)->data(Qt::UserRole).toString();
    }
    if (names == selected_) return;
    selected_ = names;
    rebuild();
  });
  rebuild();
}

void ReviewPlot::setSession(core::SessionReview* review, std::int64_t id) {
  review_ = review;
  session_id_ = id;
  channels_.clear();
  events_.clear();
  changes_.clear();
  error_.clear();
  span_from_s_ = 0.0;
  span_to_s_ = 1.0;
  origin_ns_ = 0;
  if (review_ != nullptr && id > 0) {
    try {
      channels_ = review_->channels(id);
      events_ = review_->events(id);
      changes_ = review_->parameterChanges(id);
      if (const auto span = review_->sampleSpan(id)) {
        origin_ns_ = span->from_ns;
        span_to_s_ = std::max(1e-3, static_cast<double>(span->to_ns - span->from_ns) * 1e-9);
      }
    } catch (const std::exception& e) {
      error_ = QString::fromStdString(e.what());
    }
  }
  fillChannelList();
  rebuild();
}

void ReviewPlot::fillChannelList() {
  const QSignalBlocker block(channel_list_);
  channel_list_->clear();
  // The joints' channels first (what a researcher plots), the loop's housekeeping after them.
  std::vector<const core::SessionChannel*> ordered;
  for (const auto& c : channels_) {
    if (c.name.find('.') != std::string::npos) ordered.push_back(&c);
  }
  for (const auto& c : channels_) {
    if (c.name.find('.') == std::string::npos) ordered.push_back(&c);
  }
  for (const core::SessionChannel* cp : ordered) {
    const core::SessionChannel& c = *cp;
    const QString name = QString::fromStdString(c.name);
    if (name == QLatin1String("loop_time")) continue;
    auto* item =
        new QListWidgetItem(tr("%1 [%2]").arg(name, displayUnit(c.unit).unit), channel_list_);
    item->setData(Qt::UserRole, name);
    item->setToolTip(QString::fromStdString(c.description));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(selected_.contains(name) ? Qt::Checked : Qt::Unchecked);
  }
}

void ReviewPlot::setSelectedChannels(const QStringList& names) {
  selected_ = names;
  fillChannelList();
  rebuild();
}

QStringList ReviewPlot::selectedChannels() const { return selected_; }

void ReviewPlot::rebuild() {
  plot_->clearItems();
  plot_->clearPlottables();
  plot_->plotLayout()->clear();
  markers_ = 0;
  std::map<QString, std::vector<const core::SessionChannel*>> by_unit;
  std::vector<QString> order;
  for (const QString& name : selected_) {
    const auto it = std::find_if(channels_.begin(), channels_.end(),
                                 [&](const auto& c) { return c.name == name.toStdString(); });
    if (it == channels_.end()) continue;
    const QString unit = displayUnit(it->unit).unit;
    if (by_unit.find(unit) == by_unit.end()) order.push_back(unit);
    by_unit[unit].push_back(&*it);
  }
  if (order.empty()) {
    auto* rect = new QCPAxisRect(plot_);
    plot_->plotLayout()->addElement(0, 0, rect);
    rect->axis(QCPAxis::atBottom)->setLabel(tr("Time [s]"));
    stylePlot(*plot_, palette());
    plot_->replot();
    return;
  }
  auto* margins = new QCPMarginGroup(plot_);
  std::vector<QCPAxisRect*> rects;
  plot_->plotLayout()->setColumnSpacing(0);
  int colour = 0;
  for (std::size_t r = 0; r < order.size(); ++r) {
    auto* rect = new QCPAxisRect(plot_);
    plot_->plotLayout()->addElement(static_cast<int>(r), 0, rect);
    rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    rect->setRangeDrag(Qt::Horizontal);
    rect->setRangeZoom(Qt::Horizontal);
    rect->axis(QCPAxis::atLeft)->setLabel(axisLabel(order[r]));
    const bool last = r + 1 == order.size();
    rect->axis(QCPAxis::atBottom)->setTickLabels(last);
    if (last) rect->axis(QCPAxis::atBottom)->setLabel(tr("Session time [s]"));
    // The legend beside its plot, not over it: the markers' labels run along the plot's top.
    auto* side = new QCPLayoutGrid;
    plot_->plotLayout()->addElement(static_cast<int>(r), 1, side);
    auto* legend = new QCPLegend;
    side->addElement(0, 0, legend);
    side->addElement(1, 0, new QCPLayoutElement(plot_));  // takes the rest of the height
    side->setRowStretchFactor(0, 0.001);
    side->setMargins(QMargins(8, 12, 0, 0));
    legend->setLayer(QStringLiteral("legend"));
    legend->setFont(QFont(font().family(), 9));
    for (const core::SessionChannel* c : by_unit[order[r]]) {
      QCPGraph* g = plot_->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
      g->setName(QString::fromStdString(c->name));
      g->setProperty("channel", QString::fromStdString(c->name));
      g->setProperty("factor", displayUnit(c->unit).factor);
      g->setPen(QPen(traceColour(colour++, palette()), 1.2));
      g->setAdaptiveSampling(false);
      g->removeFromLegend();
      g->addToLegend(legend);
    }
    rects.push_back(rect);
  }
  plot_->plotLayout()->setColumnStretchFactor(1, 0.01);
  for (QCPAxisRect* from : rects) {
    from->axis(QCPAxis::atBottom)->setRange(span_from_s_, span_to_s_);
    for (QCPAxisRect* to : rects) {
      if (to != from) {
        connect(from->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged),
                to->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::setRange));
      }
    }
  }
  connect(rects.back()->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged),
          this, [this] { reload_timer_.start(); });
  addMarkers();
  stylePlot(*plot_, palette());
  reload();
}

void ReviewPlot::addMarkers() {
  const QPalette& pal = palette();
  int labelled = 0;
  const auto line_at = [&](double t_s, const QColor& colour, Qt::PenStyle style,
                           const QString& label) {
    if (markers_ >= kMaxMarkers) return;
    ++markers_;
    for (QCPAxisRect* rect : plot_->axisRects()) {
      auto* line = new QCPItemStraightLine(plot_);
      line->setClipAxisRect(rect);
      for (QCPItemPosition* p : {line->point1, line->point2})
        p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
      line->point1->setCoords(t_s, 0.0);
      line->point2->setCoords(t_s, 1.0);
      line->setPen(QPen(colour, 1.0, style));
    }
    if (label.isEmpty()) return;
    QCPAxisRect* top = plot_->axisRect(0);
    auto* text = new QCPItemText(plot_);
    text->setClipAxisRect(top);
    text->position->setAxes(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
    text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
    text->position->setAxisRect(top);
    // Three staggered rows keep labels of nearby markers apart.
    text->position->setCoords(t_s, 0.02 + 0.075 * static_cast<double>(labelled++ % 3));
    // Labels of the last fifth of the session hang to the left of their line, inside the plot.
    const bool late = t_s > span_from_s_ + 0.8 * (span_to_s_ - span_from_s_);
    text->setPositionAlignment((late ? Qt::AlignRight : Qt::AlignLeft) | Qt::AlignTop);
    text->setText(label);
    text->setColor(colour);
    text->setFont(QFont(font().family(), 8));
    text->setPadding(QMargins(3, 0, 3, 0));
  };
  const auto t_of = [this](std::int64_t t_ns) {
    return static_cast<double>(t_ns - origin_ns_) * 1e-9;
  };
  const QColor fault = limitColour(pal, true);
  for (const core::SessionEvent& e : events_) {
    switch (e.kind) {
      case core::EventKind::kFault:
        line_at(t_of(e.t_ns), fault, Qt::SolidLine,
                e.code == static_cast<std::int64_t>(core::FaultCode::kEmergencyStop)
                    ? tr("emergency stop")
                    : QString::fromStdString(e.text)
                          .section(QLatin1Char(':'), 0, 0)
                          .replace(QLatin1Char('_'), QLatin1Char(' ')));
        break;
      case core::EventKind::kEmergencyStop:
        line_at(t_of(e.t_ns), fault, Qt::DashLine, {});
        break;  // the fault is labelled
      case core::EventKind::kModeSwitch:
        line_at(t_of(e.t_ns), traceColour(0, pal), Qt::SolidLine, modeText(e.text));
        break;
      case core::EventKind::kLimitHit:
        line_at(t_of(e.t_ns), limitColour(pal, false), Qt::DotLine, {});
        break;
      case core::EventKind::kNote:
        break;
    }
  }
  for (std::size_t i = 0; i < changes_.size();) {
    std::size_t j = i;
    QStringList names;
    while (j < changes_.size() && changes_[j].t_ns == changes_[i].t_ns)
      names << shortSetting(changes_[j++].name);
    if (names.size() > 3)
      names = QStringList{names.mid(0, 3).join(QStringLiteral(", ")) + QStringLiteral("…")};
    line_at(t_of(changes_[i].t_ns), traceColour(3, pal), Qt::DashDotLine,
            tr("set %1").arg(names.join(QStringLiteral(", "))));
    i = j;
  }
}

void ReviewPlot::reload() {
  if (review_ == nullptr || session_id_ <= 0 || plot_->graphCount() == 0) {
    plot_->replot();
    return;
  }
  const QCPRange x = plot_->axisRect(0)->axis(QCPAxis::atBottom)->range();
  core::TimeRange range;
  range.from_ns = origin_ns_ + static_cast<std::int64_t>(std::max(0.0, x.lower) * 1e9);
  range.to_ns = origin_ns_ + static_cast<std::int64_t>(std::max(0.0, x.upper) * 1e9);
  std::vector<std::string> names;
  for (int i = 0; i < plot_->graphCount(); ++i)
    names.push_back(plot_->graph(i)->property("channel").toString().toStdString());
  const auto buckets = static_cast<std::size_t>(std::max(16, plot_->axisRect(0)->width()));
  try {
    const auto series = review_->loadDecimated(session_id_, names, range, buckets);
    ++loads_;
    for (std::size_t k = 0; k < series.size() && static_cast<int>(k) < plot_->graphCount(); ++k) {
      const core::DecimatedSeries& s = series[k];
      QCPGraph* g = plot_->graph(static_cast<int>(k));
      const double f = g->property("factor").toDouble();
      QVector<QCPGraphData> points;
      points.reserve(static_cast<qsizetype>(2 * s.count.size()));
      for (std::size_t b = 0; b < s.count.size(); ++b) {
        if (s.count[b] == 0) continue;
        const double t = (static_cast<double>(s.from_ns - origin_ns_) +
                          (static_cast<double>(b) + 0.5) * s.bucket_ns) *
                         1e-9;
        points.push_back({t, s.min[b] * f});
        if (s.max[b] != s.min[b]) points.push_back({t, s.max[b] * f});
      }
      g->data()->set(points, true);
    }
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
  }
  for (QCPAxisRect* rect : plot_->axisRects()) {
    QCPRange y;
    bool found = false;
    for (QCPGraph* g : rect->graphs()) {
      bool ok = false;
      const QCPRange r = g->getValueRange(ok);
      if (ok) y = found ? QCPRange(std::min(y.lower, r.lower), std::max(y.upper, r.upper)) : r;
      found = found || ok;
    }
    if (!found) continue;
    const double pad = std::max(1e-6, 0.08 * y.size());
    rect->axis(QCPAxis::atLeft)->setRange(y.lower - pad, y.upper + pad);
  }
  plot_->replot();
}

void ReviewPlot::setTimeRange(double from_s, double to_s) {
  if (plot_->axisRectCount() == 0) return;
  plot_->axisRect(0)->axis(QCPAxis::atBottom)->setRange(from_s, to_s);
  reload();
}

bool ReviewPlot::savePlot(const QString& path, QString* error) {
  const bool pdf = path.endsWith(QLatin1String(".pdf"), Qt::CaseInsensitive);
  const bool ok =
      pdf ? plot_->savePdf(path, plot_->width(), plot_->height()) : plot_->savePng(path, 0, 0, 2.0);
  if (!ok && error != nullptr) *error = tr("Cannot write %1").arg(path);
  return ok;
}

void ReviewPlot::changeEvent(QEvent* event) {
  if (event->type() == QEvent::PaletteChange) rebuild();
  QWidget::changeEvent(event);
}

}  // namespace hybridarm::ui
