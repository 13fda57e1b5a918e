#include "ui/review_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/model/units.h"
#include "core/safety/supervisor_status.h"
#include "core/store/session_review.h"

namespace hybridarm::ui {
namespace {

struct Accumulator {
  double q_min = std::numeric_limits<double>::infinity();
  double q_max = -std::numeric_limits<double>::infinity();
  double peak_qh = 0.0;
  double sum_qh2 = 0.0;
  double peak_qm = 0.0;
  double sum_qp = 0.0;
  double sum_qe = 0.0;
  std::int64_t n = 0;

  void add(double q, double qh, double qm, double qp, double qe) {
    if (std::isfinite(q)) {
      q_min = std::min(q_min, q);
      q_max = std::max(q_max, q);
    }
    if (std::isfinite(qh)) {
      peak_qh = std::max(peak_qh, std::abs(qh));
      sum_qh2 += qh * qh;
    }
    if (std::isfinite(qm)) peak_qm = std::max(peak_qm, std::abs(qm));
    if (std::isfinite(qp)) sum_qp += std::abs(qp);
    if (std::isfinite(qe)) sum_qe += std::abs(qe);
    ++n;
  }
};

}  // namespace

ReviewSummary computeReviewSummary(core::SessionReview& review, std::int64_t session_id) {
  ReviewSummary s;
  s.session_id = session_id;
  const core::SessionDetails details = review.session(session_id);
  if (details.joint_names.empty()) return s;
  const std::string& j = details.joint_names.front();
  const std::vector<std::string> names{j + ".q",      j + ".truth.Qh", j + ".Qh_estimate",
                                       j + ".Qm",     j + ".Qp",       j + ".Qe",
                                       "truth_valid", "state_code"};
  Accumulator driven;
  Accumulator all;
  bool truth = false;
  review.forEachChunk(session_id, names, {}, [&](const core::RawSeries& chunk) {
    const auto& c = chunk.channels;
    for (std::size_t i = 0; i < chunk.t_ns.size(); ++i) {
      ++s.samples;
      const bool has_truth = c[6].words[i] != 0;
      truth = truth || has_truth;
      const double qh = has_truth ? c[1].value(i) : c[2].value(i);
      const double q = core::radToDeg(c[0].value(i));
      all.add(q, qh, c[3].value(i), c[4].value(i), c[5].value(i));
      if ((c[7].words[i] & 0xffU) == static_cast<std::uint64_t>(core::SupervisorState::kRunning)) {
        driven.add(q, qh, c[3].value(i), c[4].value(i), c[5].value(i));
      }
    }
  });
  s.driven_samples = driven.n;
  s.qh_is_truth = truth;
  const Accumulator& a = driven.n > 0 ? driven : all;
  s.duration_s = core::sessionDurationS(details.summary);
  if (a.n > 0) {
    s.q_min_deg = a.q_min;
    s.q_max_deg = a.q_max;
    s.peak_qh_nm = a.peak_qh;
    s.rms_qh_nm = std::sqrt(a.sum_qh2 / static_cast<double>(a.n));
    s.peak_qm_nm = a.peak_qm;
    const double total = a.sum_qp + a.sum_qe;
    s.pneumatic_share = total > 0.0 ? a.sum_qp / total : 0.0;
  }
  for (const core::SessionEvent& e : review.events(session_id)) {
    if (e.kind == core::EventKind::kFault) {
      if (s.faults++ == 0) s.first_fault = e.text;
    }
    if (e.kind == core::EventKind::kEmergencyStop) ++s.emergency_stops;
  }
  return s;
}

}  // namespace hybridarm::ui
