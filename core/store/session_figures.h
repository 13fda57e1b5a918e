#pragma once
/// The summary figures of a stored session: core/analysis/summary_figures.h's definitions over the
/// recorded samples of its first joint, with its duration (sessionDurationS) and its faults. What
/// `hybridarm-cli sessions show` and the review print; `hybridarm-cli run` prints the same
/// figures from the same samples as they are run (#17). Read chunk by chunk (bounded memory, any
/// length). Units: s, rad, N m. Thread: the caller's, with its own SessionReview. Throws
/// StoreError as SessionReview does.

#include <cstdint>
#include <string>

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

}  // namespace hybridarm::core
