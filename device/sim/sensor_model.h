#pragma once
/// The joint's sensors as the controller sees them: an absolute joint-angle encoder (quantised to
/// 2 pi / 2^bits) and a pressure sensor per bundle (Gaussian noise, quantised, saturating at its
/// range). Noise from std::mt19937_64 through Box-Muller, written out here so that a seed gives
/// the same sequence with every standard library. Units rad, kPa gauge.
/// Real-time safe, noexcept, allocation-free; not thread-safe (one owner).

#include <cstdint>
#include <random>

#include "device/sim/sim_config.h"

namespace hybridarm::device {

class SensorModel {
 public:
  explicit SensorModel(const SensorParams& params);

  /// The encoder's reading of q: round(q / lsb) lsb [rad].
  [[nodiscard]] double angleRad(double q_rad) const noexcept;
  /// One noisy, quantised, saturated reading of a gauge pressure [kPa]. Draws one normal variate.
  [[nodiscard]] double pressureKpa(double pressure_kpa) noexcept;
  [[nodiscard]] double encoderLsbRad() const noexcept { return lsb_rad_; }

 private:
  [[nodiscard]] double standardNormal() noexcept;

  SensorParams params_;
  double lsb_rad_ = 0.0;
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hybridarm::device
