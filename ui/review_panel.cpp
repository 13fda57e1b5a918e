#include "ui/review_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateEdit>
#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QTableView>
#include <QVBoxLayout>

#include <fstream>
#include <memory>

#include "core/control/controller_config_json.h"
#include "core/store/csv_export.h"
#include "core/store/session_report.h"
#include "core/store/session_review.h"
#include "ui/controller_defaults.h"
#include "ui/report_dialog.h"
#include "ui/review_plot.h"
#include "ui/session_database.h"
#include "ui/session_list_model.h"
#include "ui/session_report.h"

namespace hybridarm::ui {
namespace {

std::int64_t dayStartNs(const QDate& d) { return d.startOfDay().toMSecsSinceEpoch() * 1'000'000; }

QString number(double v, int decimals) { return QLocale().toString(v, 'f', decimals); }

}  // namespace

ReviewPanel::ReviewPanel(SessionDatabase& database, QWidget* parent)
    : QWidget(parent),
      database_(database),
      model_(new SessionListModel(this)),
      table_(new QTableView(this)),
      patient_filter_(new QComboBox(this)),
      mode_filter_(new QComboBox(this)),
      end_filter_(new QComboBox(this)),
      from_(new QDateEdit(this)),
      to_(new QDateEdit(this)),
      title_(new QLabel(this)),
      pseudonymize_(new QCheckBox(tr("Pseudonymise"), this)),
      export_csv_(new QPushButton(tr("Export CSV…"), this)),
      save_plot_(new QPushButton(tr("Save plot…"), this)),
      report_(new QPushButton(tr("Report…"), this)),
      message_(new QLabel(this)),
      plot_(new ReviewPlot(this)) {
  workers_.setMaxThreadCount(1);
  setUpTableAndFilters();
  pseudonymize_->setChecked(true);
  pseudonymize_->setToolTip(tr("Leave out names and free text: the patient's code stays"));
  title_->setTextFormat(Qt::RichText);
  title_->setWordWrap(true);
  message_->setWordWrap(true);
  layOut();
  connectControls();
  reloadFilters();
  refresh();
  showSummary({});
}

void ReviewPanel::setUpTableAndFilters() {
  table_->setModel(model_);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setAlternatingRowColors(true);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  mode_filter_->addItem(tr("All modes"));
  for (const auto m : {core::ControlMode::kPatientInCharge, core::ControlMode::kRobotInCharge,
                       core::ControlMode::kAssistResist}) {
    mode_filter_->addItem(
        modeTitle(m), QString::fromUtf8(core::modeRecordName(m).data(),
                                        static_cast<qsizetype>(core::modeRecordName(m).size())));
  }
  end_filter_->addItem(tr("Any ending"));
  end_filter_->addItem(tr("Stopped"), static_cast<int>(core::EndReason::kStopped));
  end_filter_->addItem(tr("Completed"), static_cast<int>(core::EndReason::kCompleted));
  end_filter_->addItem(tr("Fault"), static_cast<int>(core::EndReason::kFault));
  end_filter_->addItem(tr("Interrupted (crash)"), static_cast<int>(core::EndReason::kCrashed));
  for (QDateEdit* d : {from_, to_}) {
    d->setCalendarPopup(true);
    d->setDisplayFormat(QStringLiteral("yyyy-MM-dd"));
    d->setSpecialValueText(tr("any"));
    d->setMinimumDate(QDate(2000, 1, 1));
    d->setDate(d->minimumDate());
  }
}

QGroupBox* ReviewPanel::makeSummaryBox() {
  auto* summary_box = new QGroupBox(tr("Summary"), this);
  auto* summary_form = new QFormLayout(summary_box);
  summary_form->addRow(title_);
  const std::array<QString, 7> names{tr("Duration"),
                                     tr("Range of motion"),
                                     tr("Interaction torque Qh"),
                                     tr("Peak motor torque Qm"),
                                     tr("Pneumatic share"),
                                     tr("Device's share of the work"),
                                     tr("Faults")};
  for (std::size_t i = 0; i < figures_.size(); ++i) {
    figures_[i] = new QLabel(summary_box);
    figures_[i]->setTextInteractionFlags(Qt::TextSelectableByMouse);
    figures_[i]->setWordWrap(true);
    QFont f = figures_[i]->font();
    f.setBold(true);
    figures_[i]->setFont(f);
    summary_form->addRow(names[i], figures_[i]);
  }
  return summary_box;
}

QWidget* ReviewPanel::makeListSide() {
  auto* filters = new QFormLayout;
  filters->addRow(tr("Patient"), patient_filter_);
  filters->addRow(tr("Mode"), mode_filter_);
  filters->addRow(tr("Ended"), end_filter_);
  auto* dates = new QHBoxLayout;
  dates->addWidget(from_);
  dates->addWidget(new QLabel(tr("to"), this));
  dates->addWidget(to_);
  filters->addRow(tr("From"), dates);
  auto* left = new QWidget(this);
  auto* left_layout = new QVBoxLayout(left);
  left_layout->setContentsMargins(0, 0, 0, 0);
  auto* filter_box = new QGroupBox(tr("Find sessions"), left);
  filter_box->setLayout(filters);
  left_layout->addWidget(filter_box);
  left_layout->addWidget(table_, 1);
  left_layout->addWidget(makeSummaryBox());
  left->setMinimumWidth(420);
  return left;
}

void ReviewPanel::layOut() {
  auto* actions = new QHBoxLayout;
  actions->addWidget(pseudonymize_);
  actions->addWidget(export_csv_);
  actions->addWidget(save_plot_);
  actions->addWidget(report_);
  actions->addWidget(message_, 1);
  auto* right = new QWidget(this);
  auto* right_layout = new QVBoxLayout(right);
  right_layout->setContentsMargins(0, 0, 0, 0);
  right_layout->addLayout(actions);
  right_layout->addWidget(plot_, 1);

  auto* split = new QSplitter(this);
  split->addWidget(makeListSide());
  split->addWidget(right);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setChildrenCollapsible(false);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(split);
}

void ReviewPanel::connectControls() {
  for (QComboBox* box : {patient_filter_, mode_filter_, end_filter_}) {
    connect(box, &QComboBox::currentIndexChanged, this, &ReviewPanel::refresh);
  }
  for (QDateEdit* d : {from_, to_})
    connect(d, &QDateEdit::dateChanged, this, &ReviewPanel::refresh);
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &ReviewPanel::onSelection);
  connect(&database_, &SessionDatabase::changed, this, [this] {
    reloadFilters();
    refresh();
  });
  connect(export_csv_, &QPushButton::clicked, this, &ReviewPanel::chooseCsv);
  connect(save_plot_, &QPushButton::clicked, this, &ReviewPanel::choosePlotFile);
  connect(report_, &QPushButton::clicked, this, &ReviewPanel::chooseReport);
  connect(this, &ReviewPanel::exportFinished, this, [this](bool ok, const QString& text) {
    message_->setText(text);
    message_->setStyleSheet(ok ? QString() : QStringLiteral("color: #d1453b;"));
  });
}

ReviewPanel::~ReviewPanel() { workers_.waitForDone(); }

void ReviewPanel::reloadFilters() {
  const QString current = patient_filter_->currentData().toString();
  const QSignalBlocker block(patient_filter_);
  patient_filter_->clear();
  patient_filter_->addItem(tr("All patients"));
  for (const core::Patient& p : database_.patients()) {
    const QString code = QString::fromStdString(p.info.code);
    patient_filter_->addItem(code, code);
  }
  const int index = patient_filter_->findData(current);
  patient_filter_->setCurrentIndex(std::max(0, index));
}

void ReviewPanel::refresh() {
  core::SessionReview* review = database_.review();
  if (review == nullptr) {
    model_->setSessions({});
    title_->setText(tr("<b>No database</b>: %1").arg(database_.error().toHtmlEscaped()));
    return;
  }
  core::SessionFilter f;
  if (patient_filter_->currentIndex() > 0)
    f.patient_code = patient_filter_->currentData().toString().toStdString();
  if (mode_filter_->currentIndex() > 0)
    f.mode = mode_filter_->currentData().toString().toStdString();
  if (end_filter_->currentIndex() > 0)
    f.end_reason = static_cast<core::EndReason>(end_filter_->currentData().toInt());
  if (from_->date() != from_->minimumDate()) f.started_from_unix_ns = dayStartNs(from_->date());
  if (to_->date() != to_->minimumDate())
    f.started_to_unix_ns = dayStartNs(to_->date().addDays(1)) - 1;
  std::vector<core::SessionSummary> sessions;
  try {
    sessions = review->listSessions(f);
  } catch (const std::exception& e) {
    message_->setText(QString::fromStdString(e.what()));
  }
  std::reverse(sessions.begin(), sessions.end());  // newest first
  const std::int64_t keep = open_id_;
  model_->setSessions(std::move(sessions));
  table_->resizeColumnsToContents();
  const int row = model_->rowOf(keep);
  if (row >= 0) {
    const QSignalBlocker block(table_->selectionModel());
    table_->selectRow(row);
  }
}

bool ReviewPanel::openSession(std::int64_t session_id) {
  const int row = model_->rowOf(session_id);
  if (row < 0) return false;
  table_->selectRow(row);
  return true;
}

void ReviewPanel::onSelection() {
  const QModelIndexList rows = table_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return;
  const std::int64_t id = model_->data(rows.front(), Qt::UserRole).value<qint64>();
  if (id == open_id_) return;
  open_id_ = id;
  summary_.reset();
  const core::SessionSummary& s = model_->sessions()[static_cast<std::size_t>(rows.front().row())];
  title_->setText(tr("<b>Session %1</b> · patient %2 · %3 · %4")
                      .arg(id)
                      .arg(QString::fromStdString(s.patient_code).toHtmlEscaped(), modeText(s.mode),
                           endText(s)));
  for (QLabel* f : figures_) f->setText(tr("…"));
  if (plot_->selectedChannels().isEmpty()) {
    plot_->setSelectedChannels({QStringLiteral("J2.q"), QStringLiteral("J2.target_q"),
                                QStringLiteral("J2.truth.Qh"), QStringLiteral("J2.Qp"),
                                QStringLiteral("J2.Qe"), QStringLiteral("J2.pa"),
                                QStringLiteral("J2.pb")});
  }
  plot_->setSession(database_.review(), id);
  const std::filesystem::path path = database_.path();
  workers_.start([this, path, id] {
    std::optional<ReviewSummary> result;
    QString error;
    try {
      core::OpenOptions o;
      o.quick_check = false;
      auto review = core::SessionReview::open(path, o);
      result = computeReviewSummary(*review, id);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(
        this,
        [this, result, error, id] {
          if (id != open_id_) return;
          if (result) {
            summary_ = result;
            showSummary(*result);
          } else {
            figures_[0]->setText(error);
          }
          Q_EMIT summaryReady(id);
        },
        Qt::QueuedConnection);
  });
}

void ReviewPanel::showSummary(const ReviewSummary& s) {
  export_csv_->setEnabled(s.session_id > 0);
  save_plot_->setEnabled(s.session_id > 0);
  report_->setEnabled(s.session_id > 0);
  if (s.session_id <= 0) {
    title_->setText(tr("<b>Choose a session</b> in the list to see its summary and plots."));
    for (QLabel* f : figures_) f->clear();
    return;
  }
  // The decimals `hybridarm-cli run` and `sessions show` print, so that the figures read alike.
  figures_[0]->setText(tr("%1 s").arg(number(s.duration_s, 1)));
  figures_[1]->setText(tr("%1° – %2° (%3°)")
                           .arg(number(s.q_min_deg, 2), number(s.q_max_deg, 2),
                                number(s.q_max_deg - s.q_min_deg, 2)));
  figures_[2]->setText(tr("peak %1 N·m, RMS %2 N·m (%3)")
                           .arg(number(s.peak_qh_nm, 3), number(s.rms_qh_nm, 3),
                                s.qh_is_truth ? tr("simulated") : tr("estimated")));
  figures_[3]->setText(tr("%1 N·m").arg(number(s.peak_qm_nm, 4)));
  figures_[4]->setText(
      s.driven_samples > 0
          ? tr("%1 % of the joint torque").arg(number(100.0 * s.pneumatic_share, 1))
          : tr("not driven"));
  figures_[5]->setText(tr("%1 % (device %2 J, patient %3 J)")
                           .arg(number(100.0 * s.device_work_share, 1), number(s.device_work_j, 3),
                                number(s.patient_work_j, 3)));
  figures_[6]->setText(
      s.faults == 0 ? tr("none")
                    : tr("%1, of which e-stops pressed: %2").arg(s.faults).arg(s.emergency_stops));
  figures_[6]->setToolTip(QString::fromStdString(s.first_fault));
}

QString ReviewPanel::summaryText() const {
  QStringList lines;
  for (const QLabel* f : figures_) lines << f->text();
  return lines.join(QLatin1Char('\n'));
}

void ReviewPanel::exportCsv(const QString& base_path, bool pseudonymize) {
  if (open_id_ <= 0) return;
  const std::filesystem::path db = database_.path();
  const std::int64_t id = open_id_;
  workers_.start([this, db, id, base_path, pseudonymize] {
    bool ok = false;
    QString text;
    try {
      core::OpenOptions o;
      o.quick_check = false;
      auto review = core::SessionReview::open(db, o);
      core::CsvExportOptions options;
      options.pseudonymize = pseudonymize;
      std::ofstream samples(base_path.toStdString() + ".csv");
      std::ofstream events(base_path.toStdString() + "-events.csv");
      if (!samples || !events)
        throw std::runtime_error("cannot create " + base_path.toStdString() + ".csv");
      const auto rows = core::exportSamplesCsv(*review, id, options, samples);
      const auto event_rows = core::exportEventsCsv(*review, id, options, events);
      samples.close();
      events.close();
      if (!samples || !events)
        throw std::runtime_error("writing " + base_path.toStdString() + ".csv failed");
      ok = true;
      text = tr("Exported %1 samples and %2 events to %3.csv%4")
                 .arg(rows)
                 .arg(event_rows)
                 .arg(base_path, pseudonymize ? tr(" (pseudonymised)") : QString());
    } catch (const std::exception& e) {
      text = tr("Export failed: %1").arg(QString::fromStdString(e.what()));
    }
    QMetaObject::invokeMethod(
        this, [this, ok, text] { Q_EMIT exportFinished(ok, text); }, Qt::QueuedConnection);
  });
}

void ReviewPanel::chooseCsv() {
  QString path =
      QFileDialog::getSaveFileName(this, tr("Export session as CSV"),
                                   tr("session-%1.csv").arg(open_id_), tr("CSV files (*.csv)"));
  if (path.isEmpty()) return;
  if (path.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive)) path.chop(4);
  message_->setText(tr("Exporting…"));
  exportCsv(path, pseudonymize_->isChecked());
}

void ReviewPanel::choosePlotFile() {
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Save plot"), tr("session-%1.png").arg(open_id_),
                                   tr("PNG image (*.png);;PDF document (*.pdf)"));
  if (path.isEmpty()) return;
  QString error;
  if (plot_->savePlot(path, &error)) {
    Q_EMIT exportFinished(true, tr("Plot saved to %1").arg(path));
  } else {
    Q_EMIT exportFinished(false, error);
  }
}

bool ReviewPanel::openPatientHasName() const {
  const int row = model_->rowOf(open_id_);
  if (row < 0) return false;
  const std::int64_t patient = model_->sessions()[static_cast<std::size_t>(row)].patient_id;
  for (const core::Patient& p : database_.patients()) {
    if (p.id == patient) return !p.info.name.empty();
  }
  return false;
}

void ReviewPanel::writeReport(const QString& path, bool with_name) {
  if (open_id_ <= 0) return;
  const std::filesystem::path db = database_.path();
  const std::int64_t id = open_id_;
  message_->setText(tr("Writing the report…"));
  workers_.start([this, db, id, path, with_name] {
    std::optional<core::SessionReportData> report;
    QString error;
    try {
      core::OpenOptions o;
      o.quick_check = false;
      auto review = core::SessionReview::open(db, o);
      report = core::collectSessionReport(*review, id, core::SessionReportOptions{with_name});
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(
        this,
        [this, report = std::move(report), error, path, with_name]() mutable {
          QString why = error;
          QString warning;
          core::SessionReview* review = database_.review();
          if (report && review != nullptr &&
              writeSessionReportPdf(*review, *report, path, &why, &warning)) {
            Q_EMIT exportFinished(true,
                                  tr("Report written to %1%2%3")
                                      .arg(path, with_name ? QString() : tr(" (pseudonymised)"),
                                           warning.isEmpty() ? QString() : "\n" + warning));
          } else {
            Q_EMIT exportFinished(false, tr("Report failed: %1").arg(why));
          }
        },
        Qt::QueuedConnection);
  });
}

void ReviewPanel::chooseReport() {
  ReportDialog dialog(open_id_, openPatientHasName(), QDir::homePath(), this);
  if (dialog.exec() != QDialog::Accepted) return;
  writeReport(dialog.path(), dialog.withName());
}

}  // namespace hybridarm::ui
