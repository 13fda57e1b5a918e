#pragma once
/// A stored session as plots: any of its channels over the whole session, one stacked plot per
/// unit on a shared time axis, with zoom and pan (wheel and drag along time). Every view loads
/// min/max per pixel column from the store for the visible range only (SessionReview's decimated
/// load on a BucketGrid of one bucket per pixel column), so an hour-long session draws as fast as
/// a minute; each column is drawn as its min and its max, nothing else. A resize, a zoom or a pan
/// loads the columns again (coalesced). Events (faults, e-stops, mode switches, limit hits) and
/// parameter changes are drawn as marked vertical lines. Angles are shown in degrees.
/// The drawing is SessionPlot's (ui/session_plot.h), which `hybridarm-cli sessions plot` and the
/// session report use too. GUI thread only; the SessionReview must outlive setSession()'s use of
/// it.

#include <QStringList>
#include <QTimer>
#include <QWidget>

#include <cstdint>
#include <memory>
#include <vector>

#include "core/store/channels.h"
#include "core/store/store_types.h"

namespace hybridarm::core {
class SessionReview;
struct DecimatedSeries;
}  // namespace hybridarm::core

class QCustomPlot;
class QLineEdit;
class QListWidget;

namespace hybridarm::ui {

class SessionPlot;

class ReviewPlot : public QWidget {
  Q_OBJECT

 public:
  explicit ReviewPlot(QWidget* parent = nullptr);
  ~ReviewPlot() override;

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
  [[nodiscard]] int markerCount() const noexcept;
  /// The pixel columns of the last load, on the loop clock (count 0 before the first).
  [[nodiscard]] const core::BucketGrid& loadedGrid() const noexcept;
  /// The session's time 0 on the loop clock: its first sample.
  [[nodiscard]] std::int64_t originNs() const noexcept;
  [[nodiscard]] const QString& lastError() const noexcept { return error_; }

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void rebuild();
  void reload();
  void reloadIfColumnsMoved();
  void fillChannelList();

  core::SessionReview* review_ = nullptr;
  std::int64_t session_id_ = 0;
  QCustomPlot* plot_;
  std::unique_ptr<SessionPlot> drawing_;  // the drawing the CLI and the report share (#17)
  QListWidget* channel_list_;
  QLineEdit* channel_filter_;
  QTimer reload_timer_;
  QStringList selected_;
  int loads_ = 0;
  QString error_;
};

}  // namespace hybridarm::ui
