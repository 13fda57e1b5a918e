#include "core/control/control_figures.h"

#include <algorithm>
#include <cmath>

#include "core/control/hybrid_controller.h"

namespace hybridarm::core {

void ControlFiguresAccumulator::add(const TelemetrySample& s) noexcept {
  if (joint_ >= s.sensors.joint_count) return;
  const JointSensors& sensor = s.sensors.joints[joint_];
  const JointControllerOutputs& out = s.outputs.joints[joint_];
  const double q = sensor.q_rad;
  if (f_.samples == 0) {
    f_.q_min_rad = q;
    f_.q_max_rad = q;
  }
  ++f_.samples;
  f_.q_min_rad = std::min(f_.q_min_rad, q);
  f_.q_max_rad = std::max(f_.q_max_rad, q);
  const double qh =
      s.sensors.truth_valid ? s.sensors.truth[joint_].interaction_torque_nm : out.qh_estimate_nm;
  f_.qh_from_truth = f_.qh_from_truth && s.sensors.truth_valid;
  f_.peak_qh_nm = std::max(f_.peak_qh_nm, std::abs(qh));
  sum_qh2_ += qh * qh;
  if (q >= free_min_rad_ && q <= free_max_rad_) {
    ++f_.free_samples;
    f_.peak_qh_free_nm = std::max(f_.peak_qh_free_nm, std::abs(qh));
    sum_qh2_free_ += qh * qh;
  }
  const double qm = s.command.joints[joint_].motor_torque_nm;
  f_.peak_motor_torque_nm = std::max(f_.peak_motor_torque_nm, std::abs(qm));
  sum_qm2_ += qm * qm;
  if (s.command.joints[joint_].enable && s.outputs.supervisor_state == SupervisorState::kRunning) {
    ++f_.driven_samples;
    if (out.phase ==
        static_cast<std::uint32_t>(ControllerPhase::kFollowing)) {  // not ramp or approach
      ++f_.following_samples;
      const double err = q - out.target_q_rad;
      f_.peak_tracking_error_rad = std::max(f_.peak_tracking_error_rad, std::abs(err));
      sum_err2_ += err * err;
    }
    const double total = out.qp_nm + out.qe_nm;
    sum_qp2_ += out.qp_nm * out.qp_nm;
    sum_qe2_ += out.qe_nm * out.qe_nm;
    sum_qp_q_ += out.qp_nm * total;
    sum_q2_ += total * total;
  }
}

ControlFigures ControlFiguresAccumulator::figures() const noexcept {
  ControlFigures f = f_;
  const auto rms = [](double sum, std::uint64_t n) {
    return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  };
  f.rms_qh_nm = rms(sum_qh2_, f.samples);
  f.rms_qh_free_nm = rms(sum_qh2_free_, f.free_samples);
  f.rms_motor_torque_nm = rms(sum_qm2_, f.samples);
  f.rms_tracking_error_rad = rms(sum_err2_, f.following_samples);
  f.rms_qp_nm = rms(sum_qp2_, f.driven_samples);
  f.rms_qe_nm = rms(sum_qe2_, f.driven_samples);
  f.pneumatic_share = sum_q2_ > 0.0 ? sum_qp_q_ / sum_q2_ : 0.0;
  return f;
}

}  // namespace hybridarm::core
