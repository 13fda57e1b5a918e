#pragma once
/// The summary figures of a stored session: core/analysis/summary_figures.h's definitions over the
/// recorded samples of its first joint, with its duration (sessionDurationS) and its faults. What
/// `hybridarm-cli sessions show` and the review print; `hybridarm-cli run` prints the same
/// figures from the same samples as they are run (#17). Read chunk by chunk (bounded memory, any
/// length). Units: s, rad, N m. Thread: the caller's, with its own SessionReview. Throws
/// StoreError as SessionReview does.

#include <cstdint>
#include <string>
#include <vector>

#include "core/analysis/summary_figures.h"

namespace hybridarm::core {

class SessionReview;

struct StoredSessionFigures {
  std::int64_t session_id = 0;
  std::string joint;  ///< whose figures ("" when the session has no joint: all figures 0)
  double duration_s = 0.0;
  SummaryFigures figures;
  int faults = 0;
  int emergency_stops = 0;
  std::string first_fault;  ///< its text, "" when none
};

[[nodiscard]] StoredSessionFigures computeSessionFigures(SessionReview& review,
                                                         std::int64_t session_id);

/// The figures as text lines, in the words and decimals `hybridarm-cli run` prints them
/// ("range reached: 195.00 .. 275.00 deg"): what `sessions show` and the session report print,
/// so that both read alike (#17). Angles in degrees.
[[nodiscard]] std::vector<std::string> summaryFigureLines(const StoredSessionFigures& stored);

}  // namespace hybridarm::core
