#pragma once
/// A patient's progress for clinicians (#17): a patient chooser, one row per session
/// (core::patientProgress: date, mode, duration, range of motion, interaction torque Qh, the
/// device's share of the work, Kd and Bd, faults and e-stops), a trend of a chosen column over
/// the sessions, and two chosen sessions' angle or torque overlaid against the time within each.
/// The rows are computed on a worker thread with its own read-only connection (each reads every
/// sample of its session), so the GUI thread and the e-stop keys stay responsive. GUI thread
/// only.

#include <QThreadPool>
#include <QWidget>

#include <cstdint>
#include <vector>

#include "core/store/patient_progress.h"

class QComboBox;
class QCustomPlot;
class QLabel;
class QTableWidget;

namespace hybridarm::ui {

class SessionDatabase;

class ProgressPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ProgressPanel(SessionDatabase& database, QWidget* parent = nullptr);
  ~ProgressPanel() override;

  /// Shows the patient with `code` (rowsReady() follows); false when the chooser lacks it.
  bool showPatient(const QString& code);
  /// The trend's column.
  void setTrendColumn(core::ProgressColumn column);
  /// Overlays sessions `a` and `b` (ids of the rows; 0: none) and the overlay's channel
  /// (an index into overlayChannels()).
  void setOverlay(std::int64_t a, std::int64_t b, int channel);

  [[nodiscard]] const std::vector<core::ProgressRow>& rows() const noexcept { return rows_; }
  [[nodiscard]] QTableWidget* table() const noexcept { return table_; }
  [[nodiscard]] QCustomPlot* trendPlot() const noexcept { return trend_; }
  [[nodiscard]] QCustomPlot* overlayPlot() const noexcept { return overlay_; }
  [[nodiscard]] QComboBox* patientChooser() const noexcept { return patient_; }

 signals:
  void rowsReady(const QString& patient_code);

 private:
  void reloadPatients();
  void loadRows();
  void showRows(const QString& code, std::vector<core::ProgressRow> rows, const QString& error);
  void fillTable();
  void fillSessionChoosers();
  void redrawTrend();
  void redrawOverlay();
  QWidget* makeControls();

  SessionDatabase& database_;
  QComboBox* patient_;
  QComboBox* column_;
  QComboBox* session_a_;
  QComboBox* session_b_;
  QComboBox* channel_;
  QLabel* message_;
  QTableWidget* table_;
  QCustomPlot* trend_;
  QCustomPlot* overlay_;
  std::vector<core::ProgressRow> rows_;
  int generation_ = 0;   // the latest load; older results are dropped
  QThreadPool workers_;  // last: waited for before the members it reports to go away
};

}  // namespace hybridarm::ui
