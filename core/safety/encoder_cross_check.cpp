#include "core/safety/encoder_cross_check.h"

#include <cmath>

namespace hybridarm::core {

EncoderCrossCheck::EncoderCrossCheck(double gear_ratio, double limit_rad) noexcept
    : gear_ratio_(gear_ratio), limit_rad_(limit_rad) {}

bool EncoderCrossCheck::assess(const JointSensors& s) noexcept {
  if (!s.motor_position_valid || !std::isfinite(s.motor_position_rad) || !std::isfinite(s.q_rad) ||
      !(gear_ratio_ > 0.0)) {
    run_ = 0;
    return false;
  }
  const double motor_at_joint_rad = s.motor_position_rad / gear_ratio_;
  if (!zeroed_) {
    offset_rad_ = s.q_rad - motor_at_joint_rad;
    zeroed_ = true;
  }
  disagreement_rad_ = s.q_rad - (motor_at_joint_rad + offset_rad_);
  run_ = std::abs(disagreement_rad_) > limit_rad_ ? run_ + 1 : 0;
  return run_ >= kCycles;
}

void EncoderCrossCheck::rezero() noexcept {
  zeroed_ = false;
  run_ = 0;
  disagreement_rad_ = 0.0;
}

}  // namespace hybridarm::core
