#include "ui/review_plot.h"

#include <qcustomplot.h>

#include <QHBoxLayout>
#include <QLineEdit>
#include <QListWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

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
  // A resize moves the pixel columns: QCustomPlot lays itself out again on its replot.
  connect(plot_, &QCustomPlot::afterLayout, this, &ReviewPlot::reloadIfColumnsMoved);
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
  labelled_markers_ = 0;
  loaded_grid_.count = 0;
  const std::vector<UnitGroup> groups = selectedByUnit();
  if (groups.empty()) {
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
  for (std::size_t r = 0; r < groups.size(); ++r) {
    rects.push_back(
        addUnitPlot(static_cast<int>(r), groups[r], r + 1 == groups.size(), margins, colour));
  }
  plot_->plotLayout()->setColumnStretchFactor(1, 0.01);
  linkTimeAxes(rects);
  addMarkers();
  stylePlot(*plot_, palette());
  reload();
}

std::vector<ReviewPlot::UnitGroup> ReviewPlot::selectedByUnit() const {
  std::vector<UnitGroup> groups;
  for (const QString& name : selected_) {
    const auto it = std::find_if(channels_.begin(), channels_.end(),
                                 [&](const auto& c) { return c.name == name.toStdString(); });
    if (it == channels_.end()) continue;
    const QString unit = displayUnit(it->unit).unit;
    auto group = std::find_if(groups.begin(), groups.end(),
                              [&](const UnitGroup& g) { return g.unit == unit; });
    if (group == groups.end()) group = groups.insert(groups.end(), UnitGroup{unit, {}});
    group->channels.push_back(&*it);
  }
  return groups;
}

QCPAxisRect* ReviewPlot::addUnitPlot(int row, const UnitGroup& group, bool last,
                                     QCPMarginGroup* margins, int& colour) {
  auto* rect = new QCPAxisRect(plot_);
  plot_->plotLayout()->addElement(row, 0, rect);
  rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
  rect->setRangeDrag(Qt::Horizontal);
  rect->setRangeZoom(Qt::Horizontal);
  rect->axis(QCPAxis::atLeft)->setLabel(axisLabel(group.unit));
  rect->axis(QCPAxis::atBottom)->setTickLabels(last);
  if (last) rect->axis(QCPAxis::atBottom)->setLabel(tr("Session time [s]"));
  // The legend beside its plot, not over it: the markers' labels run along the plot's top.
  auto* side = new QCPLayoutGrid;
  plot_->plotLayout()->addElement(row, 1, side);
  auto* legend = new QCPLegend;
  side->addElement(0, 0, legend);
  side->addElement(1, 0, new QCPLayoutElement(plot_));  // takes the rest of the height
  side->setRowStretchFactor(0, 0.001);
  side->setMargins(QMargins(8, 12, 0, 0));
  legend->setLayer(QStringLiteral("legend"));
  legend->setFont(QFont(font().family(), 9));
  for (const core::SessionChannel* c : group.channels) {
    QCPGraph* g = plot_->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    g->setName(QString::fromStdString(c->name));
    g->setProperty("channel", QString::fromStdString(c->name));
    g->setProperty("factor", displayUnit(c->unit).factor);
    g->setPen(QPen(traceColour(colour++, palette()), 1.2));
    g->setAdaptiveSampling(false);  // the data already is one min and one max per pixel column
    g->removeFromLegend();
    g->addToLegend(legend);
  }
  return rect;
}

void ReviewPlot::linkTimeAxes(const std::vector<QCPAxisRect*>& rects) {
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
}

double ReviewPlot::sessionTime(std::int64_t t_ns) const noexcept {
  return static_cast<double>(t_ns - origin_ns_) * 1e-9;
}

void ReviewPlot::addMarkers() {
  addEventMarkers();
  addChangeMarkers();
}

void ReviewPlot::addMarker(double t_s, const QColor& colour, Qt::PenStyle style,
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
  text->position->setCoords(t_s, 0.02 + 0.075 * static_cast<double>(labelled_markers_++ % 3));
  // Labels of the last fifth of the session hang to the left of their line, inside the plot.
  const bool late = t_s > span_from_s_ + 0.8 * (span_to_s_ - span_from_s_);
  text->setPositionAlignment((late ? Qt::AlignRight : Qt::AlignLeft) | Qt::AlignTop);
  text->setText(label);
  text->setColor(colour);
  text->setFont(QFont(font().family(), 8));
  text->setPadding(QMargins(3, 0, 3, 0));
}

void ReviewPlot::addEventMarkers() {
  const QPalette& pal = palette();
  const QColor fault = limitColour(pal, true);
  for (const core::SessionEvent& e : events_) {
    const double t_s = sessionTime(e.t_ns);
    switch (e.kind) {
      case core::EventKind::kFault:
        addMarker(t_s, fault, Qt::SolidLine,
                  e.code == static_cast<std::int64_t>(core::FaultCode::kEmergencyStop)
                      ? tr("emergency stop")
                      : QString::fromStdString(e.text)
                            .section(QLatin1Char(':'), 0, 0)
                            .replace(QLatin1Char('_'), QLatin1Char(' ')));
        break;
      case core::EventKind::kEmergencyStop:
        addMarker(t_s, fault, Qt::DashLine, {});
        break;  // the fault is labelled
      case core::EventKind::kModeSwitch:
        addMarker(t_s, traceColour(0, pal), Qt::SolidLine, modeText(e.text));
        break;
      case core::EventKind::kLimitHit:
        addMarker(t_s, limitColour(pal, false), Qt::DotLine, {});
        break;
      case core::EventKind::kNote:
        break;
    }
  }
}

void ReviewPlot::addChangeMarkers() {
  for (std::size_t i = 0; i < changes_.size();) {
    std::size_t j = i;
    QStringList names;
    while (j < changes_.size() && changes_[j].t_ns == changes_[i].t_ns)
      names << shortSetting(changes_[j++].name);
    if (names.size() > 3)
      names = QStringList{names.mid(0, 3).join(QStringLiteral(", ")) + QStringLiteral("…")};
    addMarker(sessionTime(changes_[i].t_ns), traceColour(3, palette()), Qt::DashDotLine,
              tr("set %1").arg(names.join(QStringLiteral(", "))));
    i = j;
  }
}

// One bucket per pixel column of the visible time range, as the axis rect is laid out now.
core::BucketGrid ReviewPlot::visibleGrid() const {
  const QCPAxisRect* rect = plot_->axisRect(0);
  const QCPRange x = rect->axis(QCPAxis::atBottom)->range();
  const int columns = std::max(1, rect->width());
  return {origin_ns_ + std::llround(x.lower * 1e9), x.size() * 1e9 / columns,
          static_cast<std::size_t>(columns)};
}

void ReviewPlot::reloadIfColumnsMoved() {
  if (review_ == nullptr || plot_->graphCount() == 0 || reload_timer_.isActive()) return;
  if (visibleGrid() != loaded_grid_) reload_timer_.start();
}

void ReviewPlot::reload() {
  reload_timer_.stop();  // this load answers the zoom or resize that started it
  if (review_ == nullptr || session_id_ <= 0 || plot_->graphCount() == 0) {
    plot_->replot();
    return;
  }
  std::vector<std::string> names;
  for (int i = 0; i < plot_->graphCount(); ++i)
    names.push_back(plot_->graph(i)->property("channel").toString().toStdString());
  // A rect just built by rebuild() has no width until QCustomPlot lays it out: a load at that
  // moment drew the whole session in the 16 buckets of a floor, and nothing loaded again (#17).
  for (const auto phase :
       {QCPLayoutElement::upPreparation, QCPLayoutElement::upMargins, QCPLayoutElement::upLayout})
    plot_->plotLayout()->update(phase);
  const core::BucketGrid grid = visibleGrid();
  try {
    drawColumns(review_->loadDecimated(session_id_, names, grid));
    loaded_grid_ = grid;
    ++loads_;
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
  }
  fitValueAxes();
  plot_->replot();
}

// Each pixel column as its min and max at the column's centre, so that the column is drawn
// min..max and nothing beyond it. Of the two, the one nearer the previous column's last point
// comes first: a smooth trace then joins column to column instead of zigzagging.
void ReviewPlot::drawColumns(const std::vector<core::DecimatedSeries>& series) {
  for (std::size_t k = 0; k < series.size() && static_cast<int>(k) < plot_->graphCount(); ++k) {
    const core::DecimatedSeries& s = series[k];
    QCPGraph* g = plot_->graph(static_cast<int>(k));
    const double f = g->property("factor").toDouble();
    QVector<QCPGraphData> points;
    points.reserve(2 * static_cast<qsizetype>(s.count.size()));
    for (std::size_t b = 0; b < s.count.size(); ++b) {
      if (s.count[b] == 0 || std::isnan(s.min[b])) continue;
      const double t = sessionTime(s.from_ns) + (static_cast<double>(b) + 0.5) * s.bucket_ns * 1e-9;
      const double lo = s.min[b] * f;
      const double hi = s.max[b] * f;
      const bool low_first = points.isEmpty() || std::abs(points.back().value - lo) <=
                                                     std::abs(points.back().value - hi);
      points.push_back({t, low_first ? lo : hi});
      if (hi != lo) points.push_back({t, low_first ? hi : lo});
    }
    g->data()->set(points, true);
  }
}

void ReviewPlot::fitValueAxes() {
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
