#pragma once
/// The pressure loop of one bundle: drives its inlet and exhaust valves to a pressure set-point
/// with a PI law, a deadband that lets both valves rest closed near the set-point (no chatter, no
/// air wasted), and anti-windup. Units: kPa, s; valve openings 0..1.
/// Real-time safe: no allocation, no throw after construction.

#include "core/plant/plant.h"

namespace hybridarm::core {

struct PressureLoopParams {
  double proportional_band_kpa = 40.0;  ///< error at which a valve opens fully (Kp = 1 / band)
  double integral_time_s = 0.25;        ///< Ti of the PI law; 0 disables the integral
  double deadband_kpa = 1.0;            ///< |error| below it: both valves closed, integral frozen
};

class PressureController {
 public:
  /// Throws std::invalid_argument for non-positive band, negative Ti or deadband, or period.
  PressureController(const PressureLoopParams& params, double period_s);

  void reset() noexcept { integral_ = 0.0; }
  /// Valve openings that move `measured_kpa` towards `setpoint_kpa`.
  BundleCommand update(double setpoint_kpa, double measured_kpa) noexcept;

 private:
  PressureLoopParams params_;
  double period_s_;
  double integral_ = 0.0;  ///< in units of valve opening
};

}  // namespace hybridarm::core
