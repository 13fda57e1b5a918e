#pragma once
/// A stored session as plots: any of its channels over the whole session, one stacked plot per
/// unit on a shared time axis, with zoom and pan (wheel and drag along time). Every view loads
/// min/max per pixel column from the store for the visible range only (SessionReview's decimated
/// load on a BucketGrid of one bucket per pixel column), so an hour-long session draws as fast as
/// a minute; each column is drawn as its min and its max, nothing else. A resize, a zoom or a pan
/// loads the columns again (coalesced). Events (faults, e-stops, mode switches, limit hits) and
/// parameter changes are drawn as marked vertical lines. Angles are shown in degrees.
/// GUI thread only; the SessionReview must outlive setSession()'s use of it.

#include <QStringList>
#include <QTimer>
#include <QWidget>

#include <cstdint>
#include <vector>

#include "core/store/channels.h"
#include "core/store/store_types.h"

namespace hybridarm::core {
class SessionReview;
struct DecimatedSeries;
}  // namespace hybridarm::core

class QCPAxisRect;
class QCPMarginGroup;
class QCustomPlot;
class QLineEdit;
class QListWidget;

namespace hybridarm::ui {

class ReviewPlot : public QWidget {
  Q_OBJECT

 public:
  explicit ReviewPlot(QWidget* parent = nullptr);

  /// Shows session `id` of `review` (nullptr clears the view).
  void setSession(core::SessionReview* review, std::int64_t id);
  [[nodiscard]] std::int64_t sessionId() const noexcept { return session_id_; }
  void setSelectedChannels(const QStringList& names);
  [[nodiscard]] QStringList selectedChannels() const;
  /// Shows [from_s, to_s] of the session's time.
  void setTimeRange(double from_s, double to_s);
  /// Writes the plot as PNG or PDF (by the file's suffix); false and *error when it cannot.
  bool savePlot(const QString& path, QString* error);

  [[nodiscard]] QCustomPlot* plot() const noexcept { return plot_; }
  /// Decimated loads done (each zoom or pan that needs new data is one).
  [[nodiscard]] int loads() const noexcept { return loads_; }
  [[nodiscard]] int markerCount() const noexcept { return markers_; }
  /// The pixel columns of the last load, on the loop clock (count 0 before the first).
  [[nodiscard]] const core::BucketGrid& loadedGrid() const noexcept { return loaded_grid_; }
  /// The session's time 0 on the loop clock: its first sample.
  [[nodiscard]] std::int64_t originNs() const noexcept { return origin_ns_; }
  [[nodiscard]] const QString& lastError() const noexcept { return error_; }

 protected:
  void changeEvent(QEvent* event) override;

 private:
  struct UnitGroup {
    QString unit;
    std::vector<const core::SessionChannel*> channels;
  };

  void rebuild();
  [[nodiscard]] std::vector<UnitGroup> selectedByUnit() const;
  QCPAxisRect* addUnitPlot(int row, const UnitGroup& group, bool last, QCPMarginGroup* margins,
                           int& colour);
  void linkTimeAxes(const std::vector<QCPAxisRect*>& rects);
  void reload();
  [[nodiscard]] core::BucketGrid visibleGrid() const;
  void reloadIfColumnsMoved();
  void drawColumns(const std::vector<core::DecimatedSeries>& series);
  void fitValueAxes();
  void addMarkers();
  void addEventMarkers();
  void addChangeMarkers();
  void addMarker(double t_s, const QColor& colour, Qt::PenStyle style, const QString& label);
  [[nodiscard]] double sessionTime(std::int64_t t_ns) const noexcept;
  void fillChannelList();

  core::SessionReview* review_ = nullptr;
  std::int64_t session_id_ = 0;
  std::vector<core::SessionChannel> channels_;
  std::vector<core::SessionEvent> events_;
  std::vector<core::ParameterChange> changes_;
  double span_from_s_ = 0.0;
  double span_to_s_ = 1.0;
  std::int64_t origin_ns_ = 0;
  QCustomPlot* plot_;
  QListWidget* channel_list_;
  QLineEdit* channel_filter_;
  QTimer reload_timer_;
  QStringList selected_;
  int loads_ = 0;
  int markers_ = 0;
  int labelled_markers_ = 0;
  core::BucketGrid loaded_grid_{0, 1.0, 0};
  QString error_;
};

}  // namespace hybridarm::ui
