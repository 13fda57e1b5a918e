#pragma once
/// The Progress view's two plots (#17): a trend of one column of a patient's progress rows over
/// the sessions, and two sessions' channel overlaid against the time within each session. Pure
/// drawing on a given QCustomPlot in the plot style (ui/plot_style.h); the data come from
/// core::patientProgress and the store's decimated load. GUI thread only; the overlay throws
/// core::StoreError as SessionReview does.

#include <QString>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/store/patient_progress.h"

class QCustomPlot;

namespace hybridarm::core {
class SessionReview;
}  // namespace hybridarm::core

namespace hybridarm::ui {

/// Buckets of one overlaid session: each is drawn as its min and its max at its centre.
inline constexpr std::size_t kOverlayBuckets = 1000;

/// One point per row: x the row's place (1 = the oldest session), y progressValue(row, column);
/// rows without a value are left out. Tick labels give each session's number and date.
void drawTrend(QCustomPlot& plot, const std::vector<core::ProgressRow>& rows,
               core::ProgressColumn column);

/// `channel` of the joint ("q", "Qh_estimate", "Qp", "Qe") of sessions `a` and `b` (0: none)
/// against the time since each one's first sample [s], in kOverlayBuckets buckets each; angles
/// in degrees. One graph per session, its property "session" the session's id.
void drawOverlay(QCustomPlot& plot, core::SessionReview& review, std::int64_t a, std::int64_t b,
                 const std::string& channel);

/// The overlay's choices of channel: the record's suffix and its title.
struct OverlayChannel {
  const char* suffix;
  const char* title;
};
[[nodiscard]] const std::vector<OverlayChannel>& overlayChannels();

}  // namespace hybridarm::ui
