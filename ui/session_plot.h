#pragma once
/// The review's drawing of a stored session on a QCustomPlot, shared by the review tab
/// (ReviewPlot), `hybridarm-cli sessions plot` and the session report (#17): the chosen channels
/// as one stacked axis rect per display unit on a shared time axis (the session's time, 0 at its
/// first sample; angles in degrees), events and parameter changes as marked vertical lines, and
/// each pixel column of the visible range drawn as exactly the min and the max of its samples
/// (SessionReview::loadDecimated on a BucketGrid of one bucket per pixel column). Holds no
/// widget of its own. GUI thread (or the CLI's main thread with a QApplication); the
/// SessionReview must outlive its use here. load() catches the store's errors into lastError().

#include <QPalette>
#include <QString>
#include <QStringList>

#include <cstdint>
#include <functional>
#include <string>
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

namespace hybridarm::ui {

class SessionPlot {
 public:
  explicit SessionPlot(QCustomPlot& plot);

  /// Reads session `id`'s channels, events, parameter changes and sample span (nullptr or id 0:
  /// none). Throws core::StoreError as SessionReview does.
  void setSession(core::SessionReview* review, std::int64_t id);
  /// How a recorded mode ("robot_in_charge") is labelled; default: the name with spaces.
  void setModeTitle(std::function<QString(const std::string&)> title);
  /// Builds the axis rects of `channels` (names; those the session lacks are left out) in the
  /// palette's colours, the time axis on the whole session. No data until load().
  void build(const QStringList& channels, const QPalette& palette);
  /// The time axis of the first axis rect (the others follow it), nullptr before build().
  [[nodiscard]] QCPAxisRect* timeRect() const;
  /// One bucket per pixel column of the visible time range as the axis rect is laid out now.
  [[nodiscard]] core::BucketGrid visibleGrid() const;
  /// Lays the plot out, loads visibleGrid() and draws it; false (lastError()) when the store
  /// refused. Does not replot.
  bool load();
  /// load(), then replot and load again while the replot moved the pixel columns (the value
  /// axes' labels take their width from the data), at most three times: for a plot no resize
  /// event reloads (the CLI, the report). Replots.
  bool loadSettled();

  [[nodiscard]] const std::vector<core::SessionChannel>& channels() const noexcept {
    return channels_;
  }
  /// The names of `wanted` the session does not have.
  [[nodiscard]] QStringList missingChannels(const QStringList& wanted) const;
  [[nodiscard]] std::int64_t sessionId() const noexcept { return session_id_; }
  [[nodiscard]] double spanFromS() const noexcept { return span_from_s_; }
  [[nodiscard]] double spanToS() const noexcept { return span_to_s_; }
  [[nodiscard]] std::int64_t originNs() const noexcept { return origin_ns_; }
  [[nodiscard]] const core::BucketGrid& loadedGrid() const noexcept { return loaded_grid_; }
  [[nodiscard]] int markerCount() const noexcept { return markers_; }
  [[nodiscard]] const QString& lastError() const noexcept { return error_; }

 private:
  struct UnitGroup {
    QString unit;
    std::vector<const core::SessionChannel*> channels;
  };

  [[nodiscard]] std::vector<UnitGroup> byUnit(const QStringList& names) const;
  QCPAxisRect* addUnitPlot(int row, const UnitGroup& group, bool last, QCPMarginGroup* margins,
                           int& colour);
  void linkTimeAxes(const std::vector<QCPAxisRect*>& rects);
  void drawColumns(const std::vector<core::DecimatedSeries>& series);
  void fitValueAxes();
  void addEventMarkers();
  void addChangeMarkers();
  void addMarker(double t_s, const QColor& colour, Qt::PenStyle style, const QString& label);
  [[nodiscard]] double sessionTime(std::int64_t t_ns) const noexcept;

  QCustomPlot& plot_;
  QPalette palette_;
  std::function<QString(const std::string&)> mode_title_;
  core::SessionReview* review_ = nullptr;
  std::int64_t session_id_ = 0;
  std::vector<core::SessionChannel> channels_;
  std::vector<core::SessionEvent> events_;
  std::vector<core::ParameterChange> changes_;
  double span_from_s_ = 0.0;
  double span_to_s_ = 1.0;
  std::int64_t origin_ns_ = 0;
  int markers_ = 0;
  int labelled_markers_ = 0;
  core::BucketGrid loaded_grid_{0, 1.0, 0};
  QString error_;
};

/// The display unit of a stored unit ("rad" -> "deg") and the factor to it.
struct DisplayUnit {
  QString unit;
  double factor = 1.0;
};
[[nodiscard]] DisplayUnit displayUnit(const std::string& unit);

}  // namespace hybridarm::ui
