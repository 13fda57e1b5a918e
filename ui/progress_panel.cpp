#include "ui/progress_panel.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QDateTime>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QTableWidget>
#include <QTimeZone>
#include <QVBoxLayout>

#include <cmath>

#include "core/store/session_review.h"
#include "ui/plot_style.h"
#include "ui/progress_plots.h"
#include "ui/session_database.h"
#include "ui/session_list_model.h"

namespace hybridarm::ui {
namespace {

QString number(double v, int decimals) {
  return std::isfinite(v) ? QLocale().toString(v, 'f', decimals) : QStringLiteral("–");
}

QString setting(const std::optional<double>& start, const std::optional<double>& end) {
  const auto text = [](const std::optional<double>& v) {
    return v ? number(*v, 1) : QStringLiteral("–");
  };
  return start == end ? text(start) : QStringLiteral("%1 → %2").arg(text(start), text(end));
}

QString dateText(std::int64_t unix_ns) {
  return QDateTime::fromMSecsSinceEpoch(unix_ns / 1'000'000, QTimeZone::utc())
      .toString(QStringLiteral("yyyy-MM-dd HH:mm"));
}

QStringList rowTexts(const core::ProgressRow& r) {
  const core::SummaryFigures& f = r.figures.figures;
  return {QString::number(r.session_id),
          dateText(r.started_unix_ns),
          modeText(r.mode),
          number(r.figures.duration_s, 1),
          number(core::progressValue(r, core::ProgressColumn::kRangeOfMotion), 2),
          number(f.peak_qh_nm, 3),
          number(f.rms_qh_nm, 3),
          number(100.0 * f.device_work_share, 1),
          setting(r.settings_at_start.stiffness_nm_per_rad, r.settings_at_end.stiffness_nm_per_rad),
          setting(r.settings_at_start.damping_nms_per_rad, r.settings_at_end.damping_nms_per_rad),
          setting(r.settings_at_start.resist_viscous_nms_per_rad,
                  r.settings_at_end.resist_viscous_nms_per_rad),
          QString::number(r.figures.faults),
          QString::number(r.figures.emergency_stops)};
}

QCustomPlot* makePlot(QWidget* parent) {
  auto* plot = new QCustomPlot(parent);
  plot->setMinimumSize(360, 220);
  plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  stylePlot(*plot, plot->palette());
  return plot;
}

}  // namespace

ProgressPanel::ProgressPanel(SessionDatabase& database, QWidget* parent)
    : QWidget(parent),
      database_(database),
      patient_(new QComboBox(this)),
      column_(new QComboBox(this)),
      session_a_(new QComboBox(this)),
      session_b_(new QComboBox(this)),
      channel_(new QComboBox(this)),
      message_(new QLabel(this)),
      table_(new QTableWidget(this)),
      trend_(makePlot(this)),
      overlay_(makePlot(this)) {
  workers_.setMaxThreadCount(1);
  table_->setColumnCount(13);
  table_->setHorizontalHeaderLabels(
      {tr("Session"), tr("Started (UTC)"), tr("Mode"), tr("Duration [s]"), tr("Range [deg]"),
       tr("Peak |Qh| [N·m]"), tr("RMS Qh [N·m]"), tr("Device's work [%]"), tr("Kd [N·m/rad]"),
       tr("Bd [N·m·s/rad]"), tr("Resist [N·m·s/rad]"), tr("Faults"), tr("E-stops")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->hide();
  table_->setAlternatingRowColors(true);
  for (int c = 0; c < core::kProgressColumnCount; ++c) {
    column_->addItem(
        QString::fromUtf8(core::progressColumnName(static_cast<core::ProgressColumn>(c)).data()),
        c);
  }
  column_->setCurrentIndex(static_cast<int>(core::ProgressColumn::kRangeOfMotion));
  for (const OverlayChannel& c : overlayChannels()) channel_->addItem(tr(c.title));
  for (QComboBox* box : {patient_, session_a_, session_b_})
    box->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  message_->setWordWrap(true);
  auto* split = new QSplitter(Qt::Vertical, this);
  split->addWidget(table_);
  auto* plots = new QSplitter(Qt::Horizontal, split);
  plots->addWidget(trend_);
  plots->addWidget(overlay_);
  split->addWidget(plots);
  split->setStretchFactor(1, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(makeControls());
  layout->addWidget(message_);
  layout->addWidget(split, 1);
  connect(patient_, &QComboBox::currentIndexChanged, this, &ProgressPanel::loadRows);
  connect(column_, &QComboBox::currentIndexChanged, this, &ProgressPanel::redrawTrend);
  for (QComboBox* box : {session_a_, session_b_, channel_})
    connect(box, &QComboBox::currentIndexChanged, this, &ProgressPanel::redrawOverlay);
  connect(&database_, &SessionDatabase::changed, this, &ProgressPanel::reloadPatients);
  reloadPatients();
}

ProgressPanel::~ProgressPanel() { workers_.waitForDone(); }

QWidget* ProgressPanel::makeControls() {
  auto* box = new QWidget(this);
  auto* row = new QHBoxLayout(box);
  row->setContentsMargins(0, 0, 0, 0);
  const auto labelled = [&](const QString& text, QWidget* w) {
    row->addWidget(new QLabel(text, box));
    row->addWidget(w);
  };
  labelled(tr("Patient"), patient_);
  labelled(tr("Trend of"), column_);
  labelled(tr("Overlay"), session_a_);
  labelled(tr("with"), session_b_);
  row->addWidget(channel_);
  row->addStretch(1);
  return box;
}

void ProgressPanel::reloadPatients() {
  const QString current = patient_->currentData().toString();
  {
    const QSignalBlocker block(patient_);
    patient_->clear();
    for (const core::Patient& p : database_.patients()) {
      const QString code = QString::fromStdString(p.info.code);
      patient_->addItem(code, code);
    }
    patient_->setCurrentIndex(std::max(0, patient_->findData(current)));
  }
  loadRows();
}

bool ProgressPanel::showPatient(const QString& code) {
  const int index = patient_->findData(code);
  if (index < 0) return false;
  if (index == patient_->currentIndex()) {
    loadRows();
  } else {
    patient_->setCurrentIndex(index);
  }
  return true;
}

void ProgressPanel::loadRows() {
  const QString code = patient_->currentData().toString();
  const int generation = ++generation_;
  if (code.isEmpty()) {
    showRows(code, {}, database_.available() ? tr("No patients yet.") : database_.error());
    return;
  }
  message_->setText(tr("Reading the sessions of %1…").arg(code));
  const std::filesystem::path path = database_.path();
  workers_.start([this, path, code, generation] {
    std::vector<core::ProgressRow> rows;
    QString error;
    try {
      core::OpenOptions o;
      o.quick_check = false;
      auto review = core::SessionReview::open(path, o);
      rows = core::patientProgress(*review, code.toStdString());
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(
        this,
        [this, code, generation, rows = std::move(rows), error]() mutable {
          if (generation == generation_) showRows(code, std::move(rows), error);
        },
        Qt::QueuedConnection);
  });
}

void ProgressPanel::showRows(const QString& code, std::vector<core::ProgressRow> rows,
                             const QString& error) {
  rows_ = std::move(rows);
  message_->setText(error.isEmpty() ? tr("%n session(s) of %1, oldest first.", nullptr,
                                         static_cast<int>(rows_.size()))
                                          .arg(code)
                                    : error);
  fillTable();
  fillSessionChoosers();
  redrawTrend();
  redrawOverlay();
  Q_EMIT rowsReady(code);
}

void ProgressPanel::fillTable() {
  table_->setRowCount(static_cast<int>(rows_.size()));
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const QStringList texts = rowTexts(rows_[r]);
    for (int c = 0; c < texts.size(); ++c) {
      auto* item = new QTableWidgetItem(texts[c]);
      if (c >= 3) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(static_cast<int>(r), c, item);
    }
  }
  table_->resizeColumnsToContents();
}

void ProgressPanel::fillSessionChoosers() {
  const QSignalBlocker block_a(session_a_);
  const QSignalBlocker block_b(session_b_);
  for (QComboBox* box : {session_a_, session_b_}) {
    box->clear();
    box->addItem(tr("none"), qint64{0});
    for (const core::ProgressRow& r : rows_) {
      box->addItem(tr("#%1 %2").arg(r.session_id).arg(dateText(r.started_unix_ns)),
                   QVariant::fromValue<qint64>(r.session_id));
    }
  }
  // The first and the last session: where the patient started and where they are now.
  if (!rows_.empty()) {
    session_a_->setCurrentIndex(1);
    session_b_->setCurrentIndex(rows_.size() > 1 ? static_cast<int>(rows_.size()) : 0);
  }
}

void ProgressPanel::setTrendColumn(core::ProgressColumn column) {
  column_->setCurrentIndex(static_cast<int>(column));
  redrawTrend();
}

void ProgressPanel::setOverlay(std::int64_t a, std::int64_t b, int channel) {
  const QSignalBlocker block_a(session_a_);
  const QSignalBlocker block_b(session_b_);
  const QSignalBlocker block_c(channel_);
  session_a_->setCurrentIndex(std::max(0, session_a_->findData(QVariant::fromValue<qint64>(a))));
  session_b_->setCurrentIndex(std::max(0, session_b_->findData(QVariant::fromValue<qint64>(b))));
  channel_->setCurrentIndex(channel);
  redrawOverlay();
}

void ProgressPanel::redrawTrend() {
  drawTrend(*trend_, rows_, static_cast<core::ProgressColumn>(column_->currentData().toInt()));
}

void ProgressPanel::redrawOverlay() {
  core::SessionReview* review = database_.review();
  const int channel = std::max(0, channel_->currentIndex());
  overlay_->yAxis->setLabel(tr(overlayChannels()[static_cast<std::size_t>(channel)].title));
  if (review == nullptr) return;
  try {
    drawOverlay(*overlay_, *review, session_a_->currentData().value<qint64>(),
                session_b_->currentData().value<qint64>(),
                overlayChannels()[static_cast<std::size_t>(channel)].suffix);
  } catch (const std::exception& e) {
    message_->setText(QString::fromStdString(e.what()));
  }
}

}  // namespace hybridarm::ui
