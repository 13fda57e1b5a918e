#pragma once
/// Session review for researchers: the stored sessions, filtered by patient, mode, how they ended
/// and date; the selected one's summary (duration, range of motion, peak and RMS interaction
/// torque, peak motor torque, pneumatic share, faults), its channels as zoomable plots with events
/// and parameter changes marked, CSV export (pseudonymised by default), the plot as PNG or
/// PDF and the session's report (PDF). The summary and the export run on a worker thread with their
/// own read-only connection, so the GUI thread (and the e-stop keys) stay responsive. GUI thread
/// only.

#include <QThreadPool>
#include <QWidget>

#include <array>
#include <cstdint>
#include <optional>

#include "ui/review_summary.h"

class QCheckBox;
class QComboBox;
class QDateEdit;
class QGroupBox;
class QLabel;
class QPushButton;
class QTableView;

namespace hybridarm::ui {

class ReviewPlot;
class SessionDatabase;
class SessionListModel;

class ReviewPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ReviewPanel(SessionDatabase& database, QWidget* parent = nullptr);
  ~ReviewPanel() override;

  /// Reloads the list with the current filter.
  void refresh();
  /// Opens a session (selects its row; its summary follows on summaryReady()).
  bool openSession(std::int64_t session_id);
  [[nodiscard]] std::int64_t openSessionId() const noexcept { return open_id_; }
  /// Writes "<base>.csv" (samples) and "<base>-events.csv"; asynchronous, exportFinished() follows.
  void exportCsv(const QString& base_path, bool pseudonymize);
  /// Writes the open session's report (PDF, ui/session_report.h) to `path`, the patient's name
  /// only with `with_name`: the record is read on the worker, the page drawn on the GUI thread;
  /// exportFinished() follows (#17). Report… asks for both (ReportDialog).
  void writeReport(const QString& path, bool with_name);
  /// The patient of the open session has a name recorded.
  [[nodiscard]] bool openPatientHasName() const;

  [[nodiscard]] SessionListModel* model() const noexcept { return model_; }
  [[nodiscard]] ReviewPlot* reviewPlot() const noexcept { return plot_; }
  [[nodiscard]] const std::optional<ReviewSummary>& summary() const noexcept { return summary_; }
  [[nodiscard]] QComboBox* patientFilter() const noexcept { return patient_filter_; }
  /// The summary as shown (one line per figure), for tests.
  [[nodiscard]] QString summaryText() const;

 signals:
  void summaryReady(std::int64_t session_id);
  void exportFinished(bool ok, const QString& message);

 private:
  void setUpTableAndFilters();
  QGroupBox* makeSummaryBox();
  QWidget* makeListSide();
  void layOut();
  void connectControls();
  void reloadFilters();
  void onSelection();
  void showSummary(const ReviewSummary& s);
  void chooseCsv();
  void choosePlotFile();
  void chooseReport();

  SessionDatabase& database_;
  SessionListModel* model_;
  QTableView* table_;
  QComboBox* patient_filter_;
  QComboBox* mode_filter_;
  QComboBox* end_filter_;
  QDateEdit* from_;
  QDateEdit* to_;
  QLabel* title_;
  std::array<QLabel*, 7> figures_{};
  QCheckBox* pseudonymize_;
  QPushButton* export_csv_;
  QPushButton* save_plot_;
  QPushButton* report_;
  QLabel* message_;
  ReviewPlot* plot_;
  std::int64_t open_id_ = 0;
  std::optional<ReviewSummary> summary_;
  QThreadPool workers_;  // last: waited for before the members it reports to go away
};

}  // namespace hybridarm::ui
