#pragma once
/// The figures a researcher reads first about a stored session: its duration, the range of motion
/// reached, peak and RMS interaction torque Qh, peak motor torque, the pneumatic drive's share of
/// the joint torque, and the faults: core::computeSessionFigures (core/store/session_figures.h),
/// the definitions `hybridarm-cli run` and `sessions show` print too (#17), in the review's
/// units. Units: s, deg, N m; share a fraction. Thread: the caller's, with its own SessionReview
/// (the review panel runs it on a worker). Throws core::StoreError as SessionReview does.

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
  double duration_s = 0.0;  ///< core::sessionDurationS
  double q_min_deg = 0.0;   ///< range of motion reached: lowest angle
  double q_max_deg = 0.0;   ///< highest angle
  double peak_qh_nm = 0.0;  ///< max |Qh|
  double rms_qh_nm = 0.0;
  bool qh_is_truth = false;        ///< Qh from the simulation's truth, not the estimate
  double peak_qm_nm = 0.0;         ///< max |Qm| commanded, at the motor axis
  double pneumatic_share = 0.0;    ///< core::SummaryFigures::pneumatic_share
  double device_work_share = 0.0;  ///< core::SummaryFigures::device_work_share
  double device_work_j = 0.0;
  double patient_work_j = 0.0;
  int faults = 0;
  int emergency_stops = 0;
  std::string first_fault;  ///< its text, "" when none
};

[[nodiscard]] ReviewSummary computeReviewSummary(core::SessionReview& review,
                                                 std::int64_t session_id);

}  // namespace hybridarm::ui
