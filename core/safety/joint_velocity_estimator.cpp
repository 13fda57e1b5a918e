#include "core/safety/joint_velocity_estimator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hybridarm::core {

JointVelocityEstimator::JointVelocityEstimator(double cutoff_hz, double period_s)
    : period_s_(period_s),
      decay_per_period_(std::exp(-2.0 * std::numbers::pi * cutoff_hz * period_s)) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw std::invalid_argument("JointVelocityEstimator: period_s must be finite and > 0");
  }
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 / period_s)) {
    throw std::invalid_argument(
        "SafetyLimits.velocity.filter_cutoff_hz must be in (0, 0.5 / period_s)");
  }
}

void JointVelocityEstimator::reset() noexcept {
  has_reference_ = false;
  valid_ = false;
  velocity_rad_s_ = 0.0;
}

void JointVelocityEstimator::rebase(double q_rad) noexcept {
  last_q_rad_ = q_rad;
  has_reference_ = true;
}

void JointVelocityEstimator::update(double q_rad, std::uint64_t periods) noexcept {
  if (!has_reference_ || periods == 0) {
    rebase(q_rad);
    return;
  }
  const double k = static_cast<double>(periods);
  const double raw_rad_s = (q_rad - last_q_rad_) / (k * period_s_);
  // The pole over `periods` periods is the one-period pole to that power: a lost frame then
  // weighs its longer difference as a continuous-time filter would.
  const double decay = periods == 1 ? decay_per_period_ : std::pow(decay_per_period_, k);
  velocity_rad_s_ = valid_ ? decay * velocity_rad_s_ + (1.0 - decay) * raw_rad_s : raw_rad_s;
  valid_ = true;
  last_q_rad_ = q_rad;
}

}  // namespace hybridarm::core
