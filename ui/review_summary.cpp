#include "ui/review_summary.h"

#include "core/model/units.h"
#include "core/store/session_figures.h"

namespace hybridarm::ui {

ReviewSummary computeReviewSummary(core::SessionReview& review, std::int64_t session_id) {
  const core::StoredSessionFigures stored = core::computeSessionFigures(review, session_id);
  const core::SummaryFigures& f = stored.figures;
  ReviewSummary s;
  s.session_id = session_id;
  s.samples = static_cast<std::int64_t>(f.samples);
  s.driven_samples = static_cast<std::int64_t>(f.driven_samples);
  s.duration_s = stored.duration_s;
  s.q_min_deg = core::radToDeg(f.q_min_rad);
  s.q_max_deg = core::radToDeg(f.q_max_rad);
  s.peak_qh_nm = f.peak_qh_nm;
  s.rms_qh_nm = f.rms_qh_nm;
  s.qh_is_truth = f.samples > 0 && f.qh_from_truth;
  s.peak_qm_nm = f.peak_motor_torque_nm;
  s.pneumatic_share = f.pneumatic_share;
  s.device_work_share = f.device_work_share;
  s.device_work_j = f.device_work_j;
  s.patient_work_j = f.patient_work_j;
  s.faults = stored.faults;
  s.emergency_stops = stored.emergency_stops;
  s.first_fault = stored.first_fault;
  return s;
}

}  // namespace hybridarm::ui
