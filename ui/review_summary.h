#pragma once
/// The figures a researcher reads first about a stored session: its duration, the range of motion
/// reached, peak and RMS interaction torque Qh, peak motor torque, the pneumatic drive's share of
/// the joint torque, and the faults. Computed chunk by chunk from the store (bounded memory, any
/// session length); the torque figures are over the cycles the controller drove (supervisor
/// Running), or over every cycle when it never drove.
/// Units: s, deg, N m; share 0..1. Thread: the caller's, with its own SessionReview (the review
/// panel runs it on a worker). Throws core::StoreError as SessionReview does.

#include <cstdint>
#include <string>

namespace hybridarm::core {
class SessionReview;
}  // namespace hybridarm::core

namespace hybridarm::ui {

struct ReviewSummary {
  std::int64_t session_id = 0;
  std::int64_t samples = 0;
  std::int64_t driven_samples = 0;
  double duration_s = 0.0;
  double q_min_deg = 0.0;   ///< range of motion reached: lowest angle
  double q_max_deg = 0.0;   ///< highest angle
  double peak_qh_nm = 0.0;  ///< max |Qh|
  double rms_qh_nm = 0.0;
  bool qh_is_truth = false;      ///< Qh from the simulation's truth, not the estimate
  double peak_qm_nm = 0.0;       ///< max |Qm| at the motor axis
  double pneumatic_share = 0.0;  ///< sum |Qp| / (sum |Qp| + sum |Qe|)
  int faults = 0;
  int emergency_stops = 0;
  std::string first_fault;  ///< its text, "" when none
};

[[nodiscard]] ReviewSummary computeReviewSummary(core::SessionReview& review,
                                                 std::int64_t session_id);

}  // namespace hybridarm::ui
