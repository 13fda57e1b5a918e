#pragma once
/// The stored sessions as a table: start, patient code, therapist, mode, duration, how it ended,
/// samples recorded. A plain model over core::SessionSummary values; the review panel fills it
/// from SessionReview::listSessions() (newest first). GUI thread only.

#include <QAbstractTableModel>

#include <vector>

#include "core/store/store_types.h"

namespace hybridarm::ui {

class SessionListModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kStarted, kPatient, kMode, kDuration, kEnd, kTherapist, kSamples, kColumnCount };

  explicit SessionListModel(QObject* parent = nullptr);

  void setSessions(std::vector<core::SessionSummary> sessions);
  [[nodiscard]] const std::vector<core::SessionSummary>& sessions() const noexcept {
    return sessions_;
  }
  /// The row of a session id, -1 when not listed.
  [[nodiscard]] int rowOf(std::int64_t session_id) const;

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role) const override;

 private:
  std::vector<core::SessionSummary> sessions_;
};

/// How a session ended, in words ("stopped", "fault", "still recording", ...), translated.
[[nodiscard]] QString endText(const core::SessionSummary& s);
/// A mode's store name ("robot_in_charge") in words.
[[nodiscard]] QString modeText(const std::string& record_name);

}  // namespace hybridarm::ui
