#include "device/sim/motor_drive_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hybridarm::device {

MotorDriveSim::MotorDriveSim(const core::DriveTrainParams& drive, double bandwidth_hz,
                             double period_s, std::size_t stage_count)
    : limit_nm_(std::min(drive.motor_peak_torque_nm, drive.gearheadLimitedMotorTorqueNm())),
      decay_(std::max<std::size_t>(stage_count, 2)) {
  const double tau_s = 1.0 / (2.0 * std::numbers::pi * bandwidth_hz);
  const double dt = period_s / static_cast<double>(decay_.size() - 1);
  for (std::size_t i = 0; i < decay_.size(); ++i)
    decay_[i] = std::exp(-static_cast<double>(i) * dt / tau_s);
}

void MotorDriveSim::beginPeriod(bool enable, double command_nm) noexcept {
  enabled_ = enable;
  if (!enable) {
    torque_nm_ = start_nm_ = target_nm_ = 0.0;
    return;
  }
  const double cmd = std::isfinite(command_nm) ? command_nm : 0.0;
  start_nm_ = torque_nm_;
  target_nm_ = std::clamp(cmd, -limit_nm_, limit_nm_);
}

}  // namespace hybridarm::device
