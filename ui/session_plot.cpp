#include "ui/session_plot.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

#include "core/model/units.h"
#include "core/safety/fault_code.h"
#include "core/store/session_review.h"
#include "ui/plot_style.h"

namespace hybridarm::ui {
namespace {

constexpr int kMaxMarkers = 300;

QString tr(const char* text) { return QCoreApplication::translate("ReviewPlot", text); }

QString axisLabel(const QString& unit) {
  if (unit == QStringLiteral("deg")) return tr("Angle [deg]");
  if (unit == QStringLiteral("N·m")) return tr("Torque [N·m]");
  if (unit == QStringLiteral("kPa")) return tr("Pressure [kPa]");
  if (unit == QStringLiteral("deg/s")) return tr("Velocity [deg/s]");
  if (unit == QStringLiteral("-")) return tr("Code / count [-]");
  return QStringLiteral("[%1]").arg(unit);
}

QString shortSetting(const std::string& name) {
  const QString n = QString::fromStdString(name).section(QLatin1Char('.'), 1);
  if (n == QLatin1String("stiffness_nm_per_rad")) return QStringLiteral("Kd");
  if (n == QLatin1String("damping_nms_per_rad")) return QStringLiteral("Bd");
  return n.section(QLatin1Char('.'), -1);
}

}  // namespace

DisplayUnit displayUnit(const std::string& unit) {
  if (unit == "rad") return {QStringLiteral("deg"), core::radToDeg(1.0)};
  if (unit == "rad/s") return {QStringLiteral("deg/s"), core::radToDeg(1.0)};
  if (unit == "rad/s^2") return {QStringLiteral("deg/s²"), core::radToDeg(1.0)};
  if (unit == "N m") return {QStringLiteral("N·m"), 1.0};
  return {QString::fromStdString(unit), 1.0};
}

SessionPlot::SessionPlot(QCustomPlot& plot)
    : plot_(plot), mode_title_([](const std::string& mode) {
        return QString::fromStdString(mode).replace(QLatin1Char('_'), QLatin1Char(' '));
      }) {}

void SessionPlot::setModeTitle(std::function<QString(const std::string&)> title) {
  mode_title_ = std::move(title);
}

void SessionPlot::setSession(core::SessionReview* review, std::int64_t id) {
  review_ = review;
  session_id_ = id;
  channels_.clear();
  events_.clear();
  changes_.clear();
  error_.clear();
  span_from_s_ = 0.0;
  span_to_s_ = 1.0;
  origin_ns_ = 0;
  if (review_ == nullptr || id <= 0) return;
  channels_ = review_->channels(id);
  events_ = review_->events(id);
  changes_ = review_->parameterChanges(id);
  if (const auto span = review_->sampleSpan(id)) {
    origin_ns_ = span->from_ns;
    span_to_s_ = std::max(1e-3, static_cast<double>(span->to_ns - span->from_ns) * 1e-9);
  }
}

QStringList SessionPlot::missingChannels(const QStringList& wanted) const {
  QStringList missing;
  for (const QString& name : wanted) {
    if (std::none_of(channels_.begin(), channels_.end(),
                     [&](const auto& c) { return c.name == name.toStdString(); }))
      missing << name;
  }
  return missing;
}

void SessionPlot::build(const QStringList& channels, const QPalette& palette) {
  palette_ = palette;
  plot_.clearItems();
  plot_.clearPlottables();
  plot_.plotLayout()->clear();
  markers_ = 0;
  labelled_markers_ = 0;
  loaded_grid_.count = 0;
  const std::vector<UnitGroup> groups = byUnit(channels);
  if (groups.empty()) {
    auto* rect = new QCPAxisRect(&plot_);
    plot_.plotLayout()->addElement(0, 0, rect);
    rect->axis(QCPAxis::atBottom)->setLabel(tr("Time [s]"));
    stylePlot(plot_, palette_);
    return;
  }
  auto* margins = new QCPMarginGroup(&plot_);
  std::vector<QCPAxisRect*> rects;
  plot_.plotLayout()->setColumnSpacing(8);
  int colour = 0;
  for (std::size_t r = 0; r < groups.size(); ++r) {
    rects.push_back(
        addUnitPlot(static_cast<int>(r), groups[r], r + 1 == groups.size(), margins, colour));
  }
  plot_.plotLayout()->setColumnStretchFactor(1, 0.01);
  linkTimeAxes(rects);
  addEventMarkers();
  addChangeMarkers();
  stylePlot(plot_, palette_);
}

QCPAxisRect* SessionPlot::timeRect() const {
  return plot_.axisRectCount() > 0 ? plot_.axisRect(0) : nullptr;
}

std::vector<SessionPlot::UnitGroup> SessionPlot::byUnit(const QStringList& names) const {
  std::vector<UnitGroup> groups;
  for (const QString& name : names) {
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

QCPAxisRect* SessionPlot::addUnitPlot(int row, const UnitGroup& group, bool last,
                                      QCPMarginGroup* margins, int& colour) {
  auto* rect = new QCPAxisRect(&plot_);
  plot_.plotLayout()->addElement(row, 0, rect);
  rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
  rect->setRangeDrag(Qt::Horizontal);
  rect->setRangeZoom(Qt::Horizontal);
  rect->axis(QCPAxis::atLeft)->setLabel(axisLabel(group.unit));
  rect->axis(QCPAxis::atBottom)->setTickLabels(last);
  if (last) rect->axis(QCPAxis::atBottom)->setLabel(tr("Session time [s]"));
  // The legend beside its plot, not over it: the markers' labels run along the plot's top.
  auto* side = new QCPLayoutGrid;
  plot_.plotLayout()->addElement(row, 1, side);
  auto* legend = new QCPLegend;
  side->addElement(0, 0, legend);
  side->addElement(1, 0, new QCPLayoutElement(&plot_));  // takes the rest of the height
  side->setRowStretchFactor(0, 0.001);
  // The gap to the plot is the layout's column spacing: a grid's own side margins are not in its
  // minimum size, and the legend was clipped at the right edge by as much.
  side->setMargins(QMargins(0, 12, 6, 0));
  legend->setLayer(QStringLiteral("legend"));
  legend->setFont(QFont(plot_.font().family(), 9));
  for (const core::SessionChannel* c : group.channels) {
    QCPGraph* g = plot_.addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    g->setName(QString::fromStdString(c->name));
    g->setProperty("channel", QString::fromStdString(c->name));
    g->setProperty("factor", displayUnit(c->unit).factor);
    g->setPen(QPen(traceColour(colour++, palette_), 1.2));
    g->setAdaptiveSampling(false);  // the data already is one min and one max per pixel column
    g->removeFromLegend();
    g->addToLegend(legend);
  }
  // The column is as wide as its minimum: give the legend its own width and a few pixels for its
  // border, which its size hint leaves out (the box ran past the image's right edge).
  side->setMinimumSize(legend->minimumOuterSizeHint().width() + 6, 0);
  return rect;
}

void SessionPlot::linkTimeAxes(const std::vector<QCPAxisRect*>& rects) {
  for (QCPAxisRect* from : rects) {
    from->axis(QCPAxis::atBottom)->setRange(span_from_s_, span_to_s_);
    for (QCPAxisRect* to : rects) {
      if (to != from) {
        QObject::connect(
            from->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged),
            to->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::setRange));
      }
    }
  }
}

double SessionPlot::sessionTime(std::int64_t t_ns) const noexcept {
  return static_cast<double>(t_ns - origin_ns_) * 1e-9;
}

void SessionPlot::addMarker(double t_s, const QColor& colour, Qt::PenStyle style,
                            const QString& label) {
  if (markers_ >= kMaxMarkers) return;
  ++markers_;
  for (QCPAxisRect* rect : plot_.axisRects()) {
    auto* line = new QCPItemStraightLine(&plot_);
    line->setClipAxisRect(rect);
    for (QCPItemPosition* p : {line->point1, line->point2})
      p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    line->point1->setCoords(t_s, 0.0);
    line->point2->setCoords(t_s, 1.0);
    line->setPen(QPen(colour, 1.0, style));
  }
  if (label.isEmpty()) return;
  QCPAxisRect* top = plot_.axisRect(0);
  auto* text = new QCPItemText(&plot_);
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
  text->setFont(QFont(plot_.font().family(), 8));
  text->setPadding(QMargins(3, 0, 3, 0));
}

void SessionPlot::addEventMarkers() {
  const QColor fault = limitColour(palette_, true);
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
        addMarker(t_s, traceColour(0, palette_), Qt::SolidLine, mode_title_(e.text));
        break;
      case core::EventKind::kLimitHit:
        addMarker(t_s, limitColour(palette_, false), Qt::DotLine, {});
        break;
      case core::EventKind::kNote:
        break;
    }
  }
}

void SessionPlot::addChangeMarkers() {
  for (std::size_t i = 0; i < changes_.size();) {
    std::size_t j = i;
    QStringList names;
    while (j < changes_.size() && changes_[j].t_ns == changes_[i].t_ns)
      names << shortSetting(changes_[j++].name);
    if (names.size() > 3)
      names = QStringList{names.mid(0, 3).join(QStringLiteral(", ")) + QStringLiteral("…")};
    addMarker(sessionTime(changes_[i].t_ns), traceColour(3, palette_), Qt::DashDotLine,
              tr("set %1").arg(names.join(QStringLiteral(", "))));
    i = j;
  }
}

core::BucketGrid SessionPlot::visibleGrid() const {
  const QCPAxisRect* rect = plot_.axisRect(0);
  const QCPRange x = rect->axis(QCPAxis::atBottom)->range();
  const int columns = std::max(1, rect->width());
  return {origin_ns_ + std::llround(x.lower * 1e9), x.size() * 1e9 / columns,
          static_cast<std::size_t>(columns)};
}

bool SessionPlot::load() {
  if (review_ == nullptr || session_id_ <= 0 || plot_.graphCount() == 0) return true;
  std::vector<std::string> names;
  for (int i = 0; i < plot_.graphCount(); ++i)
    names.push_back(plot_.graph(i)->property("channel").toString().toStdString());
  // A rect just built has no width until QCustomPlot lays it out: a load at that moment drew the
  // whole session in the 16 buckets of a floor, and nothing loaded again (#17).
  for (const auto phase :
       {QCPLayoutElement::upPreparation, QCPLayoutElement::upMargins, QCPLayoutElement::upLayout})
    plot_.plotLayout()->update(phase);
  const core::BucketGrid grid = visibleGrid();
  bool ok = true;
  try {
    drawColumns(review_->loadDecimated(session_id_, names, grid));
    loaded_grid_ = grid;
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
    ok = false;
  }
  fitValueAxes();
  return ok;
}

bool SessionPlot::loadSettled() {
  for (int i = 0; i < 3; ++i) {
    if (!load()) return false;
    plot_.replot();
    if (visibleGrid() == loaded_grid_) return true;
  }
  return load();
}

// Each pixel column as its min and max at the column's centre, so that the column is drawn
// min..max and nothing beyond it. Of the two, the one nearer the previous column's last point
// comes first: a smooth trace then joins column to column instead of zigzagging.
void SessionPlot::drawColumns(const std::vector<core::DecimatedSeries>& series) {
  for (std::size_t k = 0; k < series.size() && static_cast<int>(k) < plot_.graphCount(); ++k) {
    const core::DecimatedSeries& s = series[k];
    QCPGraph* g = plot_.graph(static_cast<int>(k));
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

void SessionPlot::fitValueAxes() {
  for (QCPAxisRect* rect : plot_.axisRects()) {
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

}  // namespace hybridarm::ui
