#pragma once
/// A stored session drawn into a file as `hybridarm-cli sessions plot` writes it (#17): the
/// review's drawing (SessionPlot) on a QCustomPlot of a given size, over a chosen time range, and
/// the PNG or PDF of it. Needs a QApplication (the offscreen platform is enough); the CLI's main
/// thread or the GUI thread.

#include <QString>
#include <QStringList>

#include <cstdint>
#include <optional>

#include "core/store/store_types.h"

class QCustomPlot;

namespace hybridarm::core {
class SessionReview;
}  // namespace hybridarm::core

namespace hybridarm::ui {

/// A stored session's plot as `hybridarm-cli sessions plot` draws it.
struct SessionPlotRequest {
  std::int64_t session_id = 0;
  QStringList channels;          ///< names, as the record has them ("J2.q")
  std::optional<double> from_s;  ///< session time [s], default: the first sample
  std::optional<double> to_s;    ///< default: the last sample
  int width_px = 1600;
  int height_px = 900;
};

/// Resizes `plot` and draws the request on it with SessionPlot in the light palette: one bucket
/// per pixel column of [from, to]. Returns the columns loaded (the loop clock). Throws
/// core::StoreError: kNotFound for an unknown session or a channel the session lacks (named),
/// kInvalidArgument for a range that does not overlap the session's samples (with the span).
core::BucketGrid drawStoredSession(QCustomPlot& plot, core::SessionReview& review,
                                   const SessionPlotRequest& request);

/// Writes the plot as it is drawn to `path`: PNG (width x height pixels, scale 1, so that each
/// pixel column is one bucket) or PDF, by the suffix. The file is created 0600. False and
/// *error for another suffix or a file that cannot be written.
bool writePlotFile(QCustomPlot& plot, const QString& path, QString* error);

}  // namespace hybridarm::ui
