#include "core/control/control_figures.h"

#include <algorithm>
#include <cmath>

#include "core/control/hybrid_controller.h"

namespace hybridarm::core {

SummarySample ControlFiguresAccumulator::summarySample(const TelemetrySample& s,
                                                       std::size_t joint) noexcept {
  const JointControllerOutputs& out = s.outputs.joints[joint];
  SummarySample x;
  x.q_rad = s.sensors.joints[joint].q_rad;
  x.qh_from_truth = s.sensors.truth_valid;
  x.qh_nm =
      s.sensors.truth_valid ? s.sensors.truth[joint].interaction_torque_nm : out.qh_estimate_nm;
  x.motor_torque_nm = s.command.joints[joint].motor_torque_nm;
  x.qp_nm = out.qp_nm;
  x.qe_nm = out.qe_nm;
  x.driven =
      s.command.joints[joint].enable && s.outputs.supervisor_state == SupervisorState::kRunning;
  return x;
}

void ControlFiguresAccumulator::add(const TelemetrySample& s) noexcept {
  if (joint_ >= s.sensors.joint_count) return;
  const SummarySample x = summarySample(s, joint_);
  summary_.add(x);
  if (x.q_rad >= free_min_rad_ && x.q_rad <= free_max_rad_) {
    ++f_.free_samples;
    f_.peak_qh_free_nm = std::max(f_.peak_qh_free_nm, std::abs(x.qh_nm));
    sum_qh2_free_ += x.qh_nm * x.qh_nm;
  }
  const JointControllerOutputs& out = s.outputs.joints[joint_];
  // Tracking is measured while following the trajectory, not in its ramp or approach.
  if (x.driven && out.phase == static_cast<std::uint32_t>(ControllerPhase::kFollowing)) {
    ++f_.following_samples;
    const double err = x.q_rad - out.target_q_rad;
    f_.peak_tracking_error_rad = std::max(f_.peak_tracking_error_rad, std::abs(err));
    sum_err2_ += err * err;
  }
}

ControlFigures ControlFiguresAccumulator::figures() const noexcept {
  ControlFigures f = f_;
  const SummaryFigures sf = summary_.figures();
  const auto rms = [](double sum, std::uint64_t n) {
    return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  };
  f.samples = sf.samples;
  f.driven_samples = sf.driven_samples;
  f.qh_from_truth = sf.qh_from_truth;
  f.peak_qh_nm = sf.peak_qh_nm;
  f.rms_qh_nm = sf.rms_qh_nm;
  f.rms_qh_free_nm = rms(sum_qh2_free_, f.free_samples);
  f.rms_tracking_error_rad = rms(sum_err2_, f.following_samples);
  f.peak_motor_torque_nm = sf.peak_motor_torque_nm;
  f.rms_motor_torque_nm = sf.rms_motor_torque_nm;
  f.rms_qp_nm = sf.rms_qp_nm;
  f.rms_qe_nm = sf.rms_qe_nm;
  f.pneumatic_share = sf.pneumatic_share;
  f.q_min_rad = sf.q_min_rad;
  f.q_max_rad = sf.q_max_rad;
  return f;
}

}  // namespace hybridarm::core
