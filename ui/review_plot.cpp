#include "ui/review_plot.h"

#include <qcustomplot.h>

#include <QHBoxLayout>
#include <QLineEdit>
#include <QListWidget>
#include <QVBoxLayout>

#include <algorithm>

#include "core/store/session_review.h"
#include "ui/session_list_model.h"
#include "ui/session_plot.h"

namespace hybridarm::ui {

ReviewPlot::ReviewPlot(QWidget* parent)
    : QWidget(parent),
      plot_(new QCustomPlot(this)),
      drawing_(std::make_unique<SessionPlot>(*plot_)),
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
  drawing_->setModeTitle(modeText);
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

ReviewPlot::~ReviewPlot() = default;

void ReviewPlot::setSession(core::SessionReview* review, std::int64_t id) {
  review_ = review;
  session_id_ = id;
  error_.clear();
  try {
    drawing_->setSession(review, id);
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
    drawing_->setSession(nullptr, 0);
  }
  fillChannelList();
  rebuild();
}

int ReviewPlot::markerCount() const noexcept { return drawing_->markerCount(); }
const core::BucketGrid& ReviewPlot::loadedGrid() const noexcept { return drawing_->loadedGrid(); }
std::int64_t ReviewPlot::originNs() const noexcept { return drawing_->originNs(); }

void ReviewPlot::fillChannelList() {
  const QSignalBlocker block(channel_list_);
  channel_list_->clear();
  // The joints' channels first (what a researcher plots), the loop's housekeeping after them.
  std::vector<const core::SessionChannel*> ordered;
  for (const auto& c : drawing_->channels()) {
    if (c.name.find('.') != std::string::npos) ordered.push_back(&c);
  }
  for (const auto& c : drawing_->channels()) {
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
  drawing_->build(selected_, palette());
  if (plot_->graphCount() == 0) {
    plot_->replot();
    return;
  }
  connect(drawing_->timeRect()->axis(QCPAxis::atBottom),
          qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
          [this] { reload_timer_.start(); });
  reload();
}

void ReviewPlot::reloadIfColumnsMoved() {
  if (review_ == nullptr || plot_->graphCount() == 0 || reload_timer_.isActive()) return;
  if (drawing_->visibleGrid() != drawing_->loadedGrid()) reload_timer_.start();
}

void ReviewPlot::reload() {
  reload_timer_.stop();  // this load answers the zoom or resize that started it
  if (review_ != nullptr && session_id_ > 0 && plot_->graphCount() > 0) {
    if (drawing_->load()) {
      ++loads_;
    } else {
      error_ = drawing_->lastError();
    }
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
