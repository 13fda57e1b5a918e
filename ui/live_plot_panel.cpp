#include "ui/live_plot_panel.h"

#include <qcustomplot.h>

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "ui/plot_style.h"

namespace hybridarm::ui {
namespace {

constexpr std::size_t kBufferSamples = 32'768;  // > 30 s at 1 kHz

struct Scale {
  double min_span;  // autoscale never zooms in further than this
};
constexpr std::array<Scale, 4> kScales{{{4.0}, {0.5}, {0.2}, {10.0}}};

}  // namespace

LivePlotPanel::LivePlotPanel(const LivePlotLimits& limits, QWidget* parent)
    : QWidget(parent), limits_(limits), buffer_(kBufferSamples) {
  plot_ = new QCustomPlot(this);
  plot_->setMinimumSize(560, 420);
  plot_->setNotAntialiasedElements(QCP::aeAll);  // crisp 1-px traces and much cheaper frames
  plot_->setPlottingHint(QCP::phFastPolylines, false);
  plot_->setPlottingHint(QCP::phCacheLabels, true);
  plot_->setPlottingHint(QCP::phImmediateRefresh, false);  // repaint with the next paint event
  buildPlot();

  window_box_ = new QSpinBox(this);
  window_box_->setRange(static_cast<int>(kMinWindowS), static_cast<int>(kMaxWindowS));
  window_box_->setValue(static_cast<int>(window_s_));
  window_box_->setSuffix(tr(" s"));
  window_box_->setToolTip(tr("How many seconds the plots show (5 to 30 s)"));
  pause_button_ = new QToolButton(this);
  pause_button_->setCheckable(true);
  pause_button_->setText(tr("Pause"));
  pause_button_->setToolTip(
      tr("Freeze the plots to look closer (the session continues); drag and zoom while paused"));
  autoscale_box_ = new QCheckBox(tr("Autoscale"), this);
  autoscale_box_->setChecked(autoscale_);
  autoscale_box_->setToolTip(
      tr("Fit the vertical axes to the data; off: the joint's range and the device's limits"));
  hint_ = new QLabel(tr("Click a legend entry to hide or show its trace."), this);
  hint_->setEnabled(false);

  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Time window"), this));
  bar->addWidget(window_box_);
  bar->addWidget(pause_button_);
  bar->addWidget(autoscale_box_);
  bar->addStretch();
  bar->addWidget(hint_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(bar);
  layout->addWidget(plot_, 1);

  connect(window_box_, &QSpinBox::valueChanged, this, [this](int s) { setWindowSeconds(s); });
  connect(pause_button_, &QToolButton::toggled, this, &LivePlotPanel::setPaused);
  connect(autoscale_box_, &QCheckBox::toggled, this, &LivePlotPanel::setAutoscale);
  connect(plot_, &QCustomPlot::legendClick, this,
          [this](QCPLegend*, QCPAbstractLegendItem* item, QMouseEvent*) { onLegendClick(item); });
  frame_timer_.setInterval(kFrameIntervalMs);
  frame_timer_.setTimerType(Qt::PreciseTimer);
  connect(&frame_timer_, &QTimer::timeout, this, &LivePlotPanel::onFrameTimer);
  frame_timer_.start();
  fps_clock_.start();
  renderFrame();
}

void LivePlotPanel::buildPlot() {
  plot_->plotLayout()->clear();
  auto* margins = new QCPMarginGroup(plot_);
  const std::array<QString, 4> labels{tr("Angle [deg]"), tr("Joint torque [N·m]"),
                                      tr("Motor torque [N·m]"), tr("Pressure [kPa]")};
  for (int i = 0; i < 4; ++i) {
    auto* rect = new QCPAxisRect(plot_);
    plot_->plotLayout()->addElement(i, 0, rect);
    rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    rect->axis(QCPAxis::atLeft)->setLabel(labels[static_cast<std::size_t>(i)]);
    rect->axis(QCPAxis::atBottom)->setTickLabels(i == 3);
    if (i == 3) rect->axis(QCPAxis::atBottom)->setLabel(tr("Time [s]"));
    rect->setRangeZoom(Qt::Vertical);
    rect->setRangeDrag(Qt::Vertical);
    auto* legend = new QCPLegend;
    rect->insetLayout()->addElement(legend, Qt::AlignTop | Qt::AlignLeft);
    legend->setLayer(QStringLiteral("legend"));
    legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    legend->setWrap(0);
    legend->setIconSize(18, 8);
    legend->setFont(QFont(font().family(), 9));
    legend->setRowSpacing(0);
    legend->setColumnSpacing(6);
    rects_[static_cast<std::size_t>(i)] = rect;
  }
  // One time axis: dragging or zooming any plot's moves all four (setRange ends the echo: it
  // emits only on a change). While paused a new range needs a new decimation.
  for (QCPAxisRect* from : rects_) {
    QCPAxis* source = from->axis(QCPAxis::atBottom);
    for (QCPAxisRect* to : rects_) {
      if (to == from) continue;
      connect(source, qOverload<const QCPRange&>(&QCPAxis::rangeChanged),
              to->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::setRange));
    }
    connect(source, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, [this] {
      if (paused_) dirty_ = true;
    });
  }
  // Colours: index into the Okabe-Ito table (0 blue, 1 vermillion, 2 green, 3 pink, 4 orange,
  // 5 sky, 6 grey); each plot uses clearly different hues.
  addTrace(Trace::kAngle, 0, tr("q measured"), 0, false);
  addTrace(Trace::kTargetAngle, 0, tr("q target"), 4, true);
  addTrace(Trace::kQr, 1, tr("Qr model"), 6, false);
  addTrace(Trace::kQp, 1, tr("Qp pneumatic"), 2, false);
  addTrace(Trace::kQe, 1, tr("Qe electric"), 0, false);
  addTrace(Trace::kQh, 1, tr("Qh interaction"), 1, false);
  addTrace(Trace::kQhEstimate, 1, tr("Qh estimate"), 3, true);
  addTrace(Trace::kQm, 2, tr("Qm command"), 0, false);
  addTrace(Trace::kMotorMeasured, 2, tr("measured"), 5, true);
  addTrace(Trace::kPa, 3, tr("pa bundle a"), 1, false);
  addTrace(Trace::kPb, 3, tr("pb bundle b"), 0, false);
  addLimitLines();
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  restyle();
}

void LivePlotPanel::addTrace(Trace trace, int rect_index, const QString& name, int colour,
                             bool dashed) {
  QCPAxisRect* rect = rects_[static_cast<std::size_t>(rect_index)];
  QCPGraph* g = plot_->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
  g->setName(name);
  g->setProperty("colour", colour);
  g->setProperty("dashed", dashed);
  g->setAdaptiveSampling(false);  // the data is decimated already
  g->removeFromLegend();
  auto* legend = qobject_cast<QCPLegend*>(rect->insetLayout()->elementAt(0));
  g->addToLegend(legend);
  const auto t = static_cast<std::size_t>(trace);
  graphs_[t] = g;
  rect_of_[t] = rect_index;
}

void LivePlotPanel::addLimitLines() {
  QCPAxisRect* rect = rects_[2];
  limit_labels_.clear();
  plot_->clearItems();
  const std::array<std::pair<double, bool>, 4> lines{{{limits_.motor_nominal_nm, false},
                                                      {-limits_.motor_nominal_nm, false},
                                                      {limits_.motor_peak_nm, true},
                                                      {-limits_.motor_peak_nm, true}}};
  for (const auto& [value, peak] : lines) {
    auto* line = new QCPItemStraightLine(plot_);
    line->setClipAxisRect(rect);
    for (QCPItemPosition* p : {line->point1, line->point2})
      p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    line->point1->setCoords(0.0, value);
    line->point2->setCoords(1.0, value);
    line->setProperty("peak", peak);
    if (value < 0.0) continue;
    auto* text = new QCPItemText(plot_);
    text->setClipAxisRect(rect);
    text->position->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    text->position->setTypeX(QCPItemPosition::ptAxisRectRatio);
    text->position->setAxisRect(rect);
    text->position->setCoords(0.995, value);
    text->setPositionAlignment(Qt::AlignRight | Qt::AlignBottom);
    text->setText(peak ? tr("peak ±%1 N·m").arg(value, 0, 'f', 3)
                       : tr("continuous ±%1 N·m").arg(value, 0, 'f', 3));
    text->setFont(QFont(font().family(), 8));
    text->setProperty("peak", peak);
    limit_labels_.push_back(text);
  }
}

void LivePlotPanel::restyle() {
  const QPalette& pal = palette();
  stylePlot(*plot_, pal);
  for (QCPGraph* g : graphs_) {
    QPen pen(traceColour(g->property("colour").toInt(), pal), 1.0);
    if (g->property("dashed").toBool()) pen.setStyle(Qt::DashLine);
    g->setPen(pen);
  }
  for (int i = 0; i < plot_->itemCount(); ++i) {
    QCPAbstractItem* item = plot_->item(i);
    const QColor c = limitColour(pal, item->property("peak").toBool());
    if (auto* line = qobject_cast<QCPItemStraightLine*>(item))
      line->setPen(QPen(c, 1.0, Qt::DashDotLine));
    if (auto* text = qobject_cast<QCPItemText*>(item)) text->setColor(c);
  }
  dirty_ = true;
}

void LivePlotPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::PaletteChange) restyle();
  QWidget::changeEvent(event);
}

void LivePlotPanel::setLimits(const LivePlotLimits& limits) {
  limits_ = limits;
  addLimitLines();
  restyle();
}

void LivePlotPanel::append(std::span<const core::TelemetrySample> samples) {
  if (samples.empty()) return;
  buffer_.append(samples);
  if (!paused_) dirty_ = true;
}

void LivePlotPanel::clear() {
  buffer_.clear();
  dirty_ = true;
}

void LivePlotPanel::setWindowSeconds(double seconds) {
  window_s_ = std::clamp(seconds, kMinWindowS, kMaxWindowS);
  if (window_box_->value() != static_cast<int>(window_s_))
    window_box_->setValue(static_cast<int>(window_s_));
  dirty_ = true;
}

void LivePlotPanel::setPaused(bool paused) {
  if (paused_ == paused) return;
  paused_ = paused;
  pause_button_->setChecked(paused);
  pause_button_->setText(paused ? tr("Resume") : tr("Pause"));
  for (QCPAxisRect* r : rects_) {
    r->setRangeDrag(paused ? Qt::Horizontal | Qt::Vertical : Qt::Vertical);
    r->setRangeZoom(paused ? Qt::Horizontal | Qt::Vertical : Qt::Vertical);
  }
  dirty_ = true;
  Q_EMIT pausedChanged(paused);
}

void LivePlotPanel::setAutoscale(bool on) {
  autoscale_ = on;
  autoscale_box_->setChecked(on);
  if (!on) {
    rects_[0]->axis(QCPAxis::atLeft)->setRange(limits_.angle_min_deg, limits_.angle_max_deg);
    rects_[1]->axis(QCPAxis::atLeft)->setRange(-10.0, 10.0);
    rects_[2]
        ->axis(QCPAxis::atLeft)
        ->setRange(-1.15 * limits_.motor_peak_nm, 1.15 * limits_.motor_peak_nm);
    rects_[3]->axis(QCPAxis::atLeft)->setRange(0.0, limits_.pressure_max_kpa);
  }
  dirty_ = true;
}

void LivePlotPanel::setTraceVisible(Trace trace, bool visible) {
  QCPGraph* g = graphs_[static_cast<std::size_t>(trace)];
  g->setVisible(visible);
  if (auto* legend = qobject_cast<QCPLegend*>(
          rects_[static_cast<std::size_t>(rect_of_[static_cast<std::size_t>(trace)])]
              ->insetLayout()
              ->elementAt(0))) {
    if (QCPPlottableLegendItem* item = legend->itemWithPlottable(g)) {
      QFont f = item->font();
      f.setStrikeOut(!visible);
      item->setFont(f);
      item->setTextColor(visible ? palette().color(QPalette::Text)
                                 : palette().color(QPalette::Disabled, QPalette::Text));
    }
  }
  dirty_ = true;
}

bool LivePlotPanel::traceVisible(Trace trace) const {
  return graphs_[static_cast<std::size_t>(trace)]->visible();
}

int LivePlotPanel::pointCount(Trace trace) const {
  return graphs_[static_cast<std::size_t>(trace)]->dataCount();
}

void LivePlotPanel::onLegendClick(QCPAbstractLegendItem* item) {
  auto* pli = qobject_cast<QCPPlottableLegendItem*>(item);
  if (pli == nullptr) return;
  for (std::size_t t = 0; t < kTraceCount; ++t) {
    if (graphs_[t] == pli->plottable())
      setTraceVisible(static_cast<Trace>(t), !graphs_[t]->visible());
  }
}

void LivePlotPanel::updateQhName() {
  if (buffer_.empty() || buffer_.truthKnown() == truth_label_) return;
  truth_label_ = buffer_.truthKnown();
  graphs_[static_cast<std::size_t>(Trace::kQh)]->setName(truth_label_ ? tr("Qh interaction")
                                                                      : tr("Qh (estimated)"));
}

void LivePlotPanel::onFrameTimer() {
  if (dirty_) renderFrame();
  if (fps_clock_.elapsed() >= 1000) {
    fps_ = 1000.0 * frames_ / static_cast<double>(fps_clock_.restart());
    frames_ = 0;
  }
}

void LivePlotPanel::updateRanges(double from_s, double to_s) {
  // One column per two pixels: half the points of one per pixel, indistinguishable at a 1-px pen.
  const int columns = std::max(1, rects_[3]->width() / 2);
  std::array<LiveTraceBuffer::Range, 4> seen{};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (auto& r : seen) r = {kInf, -kInf};
  buffer_.columnsFor(from_s, to_s, static_cast<std::size_t>(columns), columns_);
  QVector<QCPGraphData> points;
  for (std::size_t t = 0; t < kTraceCount; ++t) {
    QCPGraph* g = graphs_[t];
    if (!g->visible()) continue;
    const auto r = buffer_.decimate(static_cast<Trace>(t), columns_, scratch_);
    points.resize(static_cast<qsizetype>(scratch_.size()));
    for (std::size_t i = 0; i < scratch_.size(); ++i)
      points[static_cast<qsizetype>(i)] = {scratch_[i].t_s, scratch_[i].value};
    g->data()->set(points, true);
    auto& s = seen[static_cast<std::size_t>(rect_of_[t])];
    s.lo = std::min(s.lo, r.lo);
    s.hi = std::max(s.hi, r.hi);
  }
  if (!autoscale_) return;
  seen[2].lo = std::min(seen[2].lo, -1.1 * limits_.motor_peak_nm);  // the limit lines stay in view
  seen[2].hi = std::max(seen[2].hi, 1.1 * limits_.motor_peak_nm);
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(seen[i].hi >= seen[i].lo)) continue;
    const double mid = 0.5 * (seen[i].lo + seen[i].hi);
    const double span = std::max(seen[i].hi - seen[i].lo, kScales[i].min_span);
    const QCPRange want(mid - 0.55 * span, mid + 0.55 * span);
    QCPAxis* axis = rects_[i]->axis(QCPAxis::atLeft);
    const QCPRange now = axis->range();
    // Grow at once, shrink only when the data uses less than half: steady axes, no jitter.
    const bool outside = want.lower < now.lower || want.upper > now.upper;
    if (outside || want.size() < 0.5 * now.size()) axis->setRange(want);
  }
}

double LivePlotPanel::renderFrame() {
  QElapsedTimer timer;
  timer.start();
  dirty_ = false;
  updateQhName();
  QCPAxis* x = rects_[3]->axis(QCPAxis::atBottom);
  if (!paused_) {
    const double end = std::max(buffer_.newestTime(), window_s_);
    x->setRange(end - window_s_, end);
  }
  updateRanges(x->range().lower, x->range().upper);
  plot_->replot();
  ++frames_;
  return static_cast<double>(timer.nsecsElapsed()) * 1e-6;
}

}  // namespace hybridarm::ui
