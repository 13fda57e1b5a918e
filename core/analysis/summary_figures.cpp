#include "core/analysis/summary_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

template <typename... Args>
std::string format(const char* pattern, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, pattern, args...);
  return buf;
}

}  // namespace

SummaryFigureText summaryFigureText(const SummaryFigures& f) {
  SummaryFigureText t;
  t.range = format("range reached: %.2f .. %.2f deg", radToDeg(f.q_min_rad), radToDeg(f.q_max_rad));
  t.interaction =
      format("interaction torque Qh%s: peak %.3f N m, RMS %.3f N m",
             f.qh_from_truth ? " (simulated)" : " (estimated)", f.peak_qh_nm, f.rms_qh_nm);
  if (f.driven_samples > 0) {
    t.joint_torque = format(
        "joint torque RMS: pneumatic Qp %.3f N m, electric Qe %.3f N m; pneumatic share %.1f %%",
        f.rms_qp_nm, f.rms_qe_nm, 100.0 * f.pneumatic_share);
  }
  t.work_share = format("device's share of the work: %.1f %% (device %.3f J, patient %.3f J)",
                        100.0 * f.device_work_share, f.device_work_j, f.patient_work_j);
  t.motor_torque = format("motor torque Qm: peak %.4f N m, RMS %.4f N m", f.peak_motor_torque_nm,
                          f.rms_motor_torque_nm);
  return t;
}

void SummaryFiguresAccumulator::addWork(const SummarySample& s, double dq_rad) noexcept {
  if (std::isfinite(s.qh_nm)) f_.patient_work_j += std::abs(s.qh_nm * dq_rad);
  if (s.driven && std::isfinite(s.qp_nm) && std::isfinite(s.qe_nm))
    f_.device_work_j += std::abs((s.qp_nm + s.qe_nm) * dq_rad);
}

void SummaryFiguresAccumulator::add(const SummarySample& s) noexcept {
  ++f_.samples;
  if (std::isfinite(s.q_rad)) {
    if (any_q_) addWork(s, s.q_rad - last_q_rad_);
    last_q_rad_ = s.q_rad;
    f_.q_min_rad = any_q_ ? std::min(f_.q_min_rad, s.q_rad) : s.q_rad;
    f_.q_max_rad = any_q_ ? std::max(f_.q_max_rad, s.q_rad) : s.q_rad;
    any_q_ = true;
  }
  f_.qh_from_truth = f_.qh_from_truth && s.qh_from_truth;
  if (std::isfinite(s.qh_nm)) {
    ++n_qh_;
    f_.peak_qh_nm = std::max(f_.peak_qh_nm, std::abs(s.qh_nm));
    sum_qh2_ += s.qh_nm * s.qh_nm;
  }
  if (std::isfinite(s.motor_torque_nm)) {
    ++n_qm_;
    f_.peak_motor_torque_nm = std::max(f_.peak_motor_torque_nm, std::abs(s.motor_torque_nm));
    sum_qm2_ += s.motor_torque_nm * s.motor_torque_nm;
  }
  if (!s.driven) return;
  ++f_.driven_samples;
  if (!std::isfinite(s.qp_nm) || !std::isfinite(s.qe_nm)) return;
  ++n_drive_;
  const double total = s.qp_nm + s.qe_nm;
  sum_qp2_ += s.qp_nm * s.qp_nm;
  sum_qe2_ += s.qe_nm * s.qe_nm;
  sum_qp_q_ += s.qp_nm * total;
  sum_q2_ += total * total;
}

SummaryFigures SummaryFiguresAccumulator::figures() const noexcept {
  SummaryFigures f = f_;
  const auto rms = [](double sum, std::uint64_t n) {
    return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  };
  f.rms_qh_nm = rms(sum_qh2_, n_qh_);
  f.rms_motor_torque_nm = rms(sum_qm2_, n_qm_);
  f.rms_qp_nm = rms(sum_qp2_, n_drive_);
  f.rms_qe_nm = rms(sum_qe2_, n_drive_);
  f.pneumatic_share = sum_q2_ > 0.0 ? sum_qp_q_ / sum_q2_ : 0.0;
  const double work = f.device_work_j + f.patient_work_j;
  f.device_work_share = work > 0.0 ? f.device_work_j / work : 0.0;
  return f;
}

}  // namespace hybridarm::core
