#include "device/sim/human_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridarm::device {
namespace {

void requireNonNegative(const char* field, double v, double hi) {
  if (!std::isfinite(v) || v < 0.0 || v > hi) {
    throw std::invalid_argument(std::string("HumanParams.") + field + " = " + std::to_string(v) +
                                " is out of range, allowed [0, " + std::to_string(hi) + "]");
  }
}

}  // namespace

TargetPoint TargetMotion::at(double t_s) const noexcept {
  if (kind == TargetKind::kHold) return {hold_angle_rad, 0.0};
  if (kind == TargetKind::kTrajectory) {
    if (t_s < start_s) return {core::evaluateTrajectory(trajectory, 0.0).q_rad, 0.0};
    const core::TrajectorySample r = core::evaluateTrajectory(trajectory, t_s - start_s);
    return {r.q_rad, r.qd_rad_s};
  }
  const double w = sweep.omega(t_s);
  const double w_rate =
      (sweep.omega_end_rad_s - sweep.omega_start_rad_s) / (sweep.t_end_s - sweep.t_start_s);
  const double phase = w * t_s;
  return {sweep.qm_rad * std::sin(phase) + sweep.q0_rad,  // (6)
          sweep.qm_rad * std::cos(phase) * (w + w_rate * t_s)};
}

double HumanParams::spasmTorqueNm(double t_s) const noexcept {
  if (spasm_torque_nm == 0.0 || mode == HumanMode::kAbsent) return 0.0;
  const double from = t_s - spasm_start_s;
  const double to = spasm_start_s + spasm_duration_s - t_s;
  if (from <= 0.0 || to <= 0.0) return 0.0;
  const auto smooth = [](double x) { return x >= 1.0 ? 1.0 : x * x * (3.0 - 2.0 * x); };
  const double rise = spasm_rise_s > 0.0 ? spasm_rise_s : 1e-9;
  return spasm_torque_nm * smooth(from / rise) * smooth(to / rise);
}

void HumanModel::configure(const HumanParams& params, double period_s) {
  requireNonNegative("passive_viscosity_nms_per_rad", params.passive_viscosity_nms_per_rad, 100.0);
  requireNonNegative("stiffness_nm_per_rad", params.stiffness_nm_per_rad, 1.0e4);
  requireNonNegative("damping_nms_per_rad", params.damping_nms_per_rad, 1.0e3);
  requireNonNegative("max_torque_nm", params.max_torque_nm, 200.0);
  requireNonNegative("reaction_delay_s", params.reaction_delay_s, 1.0);
  requireNonNegative("weakness", params.weakness, 1.0);
  if (!std::isfinite(params.spasm_torque_nm) || std::abs(params.spasm_torque_nm) > 200.0) {
    throw std::invalid_argument(
        "HumanParams.spasm_torque_nm = " + std::to_string(params.spasm_torque_nm) +
        " is out of range, allowed [-200, 200]");
  }
  requireNonNegative("spasm_start_s", params.spasm_start_s, 1.0e6);
  requireNonNegative("spasm_duration_s", params.spasm_duration_s, 1.0e6);
  requireNonNegative("spasm_rise_s", params.spasm_rise_s, 1.0);
  params_ = params;
  delay_periods_ = static_cast<std::size_t>(std::llround(params.reaction_delay_s / period_s));
  const TargetPoint newest = history_.empty() ? TargetPoint{} : history_[head_];
  history_.assign(delay_periods_ + 1, newest);
  head_ = 0;
}

void HumanModel::reset(double q_rad, double qd_rad_s) noexcept {
  std::fill(history_.begin(), history_.end(), TargetPoint{q_rad, qd_rad_s});
}

void HumanModel::record(double q_rad, double qd_rad_s) noexcept {
  if (history_.empty()) return;
  head_ = head_ + 1 == history_.size() ? 0 : head_ + 1;
  history_[head_] = {q_rad, qd_rad_s};
}

double HumanModel::torqueNm(double q_rad, double qd_rad_s,
                            const TargetPoint& target) const noexcept {
  const double passive = -params_.passive_viscosity_nms_per_rad * qd_rad_s;
  switch (params_.mode) {
    case HumanMode::kAbsent:
      return 0.0;
    case HumanMode::kPassiveArm:
      return passive;
    case HumanMode::kActivePatient:
      break;
  }
  double q_fb = q_rad;
  double qd_fb = qd_rad_s;
  if (delay_periods_ > 0) {
    // The oldest entry of a ring of delay + 1 is the one right after the newest.
    const TargetPoint& old = history_[head_ + 1 == history_.size() ? 0 : head_ + 1];
    q_fb = old.q_rad;
    qd_fb = old.qd_rad_s;
  }
  const double muscle = params_.stiffness_nm_per_rad * (target.q_rad - q_fb) +
                        params_.damping_nms_per_rad * (target.qd_rad_s - qd_fb);
  return (1.0 - params_.weakness) *
             std::clamp(muscle, -params_.max_torque_nm, params_.max_torque_nm) +
         passive;
}

}  // namespace hybridarm::device
