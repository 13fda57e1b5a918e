#include "device/sim/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hybridarm::device {

SensorModel::SensorModel(const SensorParams& params)
    : params_(params),
      lsb_rad_(2.0 * std::numbers::pi / std::ldexp(1.0, params.encoder_bits)),
      rng_(params.seed) {}

double SensorModel::angleRad(double q_rad) const noexcept {
  return std::round(q_rad / lsb_rad_) * lsb_rad_;
}

double SensorModel::standardNormal() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 53-bit uniforms; u1 in (0, 1] keeps log() finite.
  constexpr double kScale = 0x1.0p-53;
  const double u1 = static_cast<double>((rng_() >> 11) + 1) * kScale;
  const double u2 = static_cast<double>(rng_() >> 11) * kScale;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

double SensorModel::pressureKpa(double pressure_kpa) noexcept {
  double v = pressure_kpa;
  if (params_.pressure_noise_stddev_kpa > 0.0)
    v += params_.pressure_noise_stddev_kpa * standardNormal();
  if (params_.pressure_resolution_kpa > 0.0) {
    v = std::round(v / params_.pressure_resolution_kpa) * params_.pressure_resolution_kpa;
  }
  return std::clamp(v, params_.pressure_range_min_kpa, params_.pressure_range_max_kpa);
}

}  // namespace hybridarm::device
