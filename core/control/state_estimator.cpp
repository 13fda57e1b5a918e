#include "core/control/state_estimator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hybridarm::core {

JointStateEstimator::JointStateEstimator(const EstimatorParams& params, double period_s)
    : period_s_(period_s) {
  if (!(period_s > 0.0)) throw std::invalid_argument("estimator: period must be positive");
  if (!(params.bandwidth_hz > 0.0) || params.bandwidth_hz * period_s >= 0.5) {
    throw std::invalid_argument(
        "estimator: bandwidth_hz must be positive and below half the sample rate");
  }
  // Error dynamics of predict-then-correct on [q, v T, a T^2]: (w + d)^3 with w = z - 1 and
  // d = 1 - p gives the gains below (docs/control.md).
  const double p = std::exp(-2.0 * std::numbers::pi * params.bandwidth_hz * period_s);
  const double d = 1.0 - p;
  k1_ = 1.0 - p * p * p;
  k2_ = 1.5 * d * d * (1.0 + p);
  k3_ = d * d * d;
}

void JointStateEstimator::reset(double q_rad) noexcept { x_ = {q_rad, 0.0, 0.0}; }

void JointStateEstimator::coast() noexcept {
  const double t = period_s_;
  x_.q_rad += x_.qd_rad_s * t + 0.5 * x_.qdd_rad_s2 * t * t;
  x_.qd_rad_s += x_.qdd_rad_s2 * t;
}

const JointEstimate& JointStateEstimator::update(double q_measured_rad) noexcept {
  const double t = period_s_;
  // Predict with constant acceleration, then correct with the innovation.
  const double q_pred = x_.q_rad + x_.qd_rad_s * t + 0.5 * x_.qdd_rad_s2 * t * t;
  const double v_pred = x_.qd_rad_s + x_.qdd_rad_s2 * t;
  const double e = q_measured_rad - q_pred;
  x_.q_rad = q_pred + k1_ * e;
  x_.qd_rad_s = v_pred + k2_ * e / t;
  x_.qdd_rad_s2 += k3_ * e / (t * t);
  return x_;
}

}  // namespace hybridarm::core
