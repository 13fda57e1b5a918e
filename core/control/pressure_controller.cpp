#include "core/control/pressure_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hybridarm::core {

PressureController::PressureController(const PressureLoopParams& params, double period_s)
    : params_(params), period_s_(period_s) {
  if (!(params.proportional_band_kpa > 0.0) || params.integral_time_s < 0.0 ||
      params.deadband_kpa < 0.0 || !(period_s > 0.0)) {
    throw std::invalid_argument(
        "pressure loop: proportional_band_kpa and the period must be positive, integral_time_s and "
        "deadband_kpa not negative");
  }
}

BundleCommand PressureController::update(double setpoint_kpa, double measured_kpa) noexcept {
  BundleCommand cmd;
  cmd.mode = BundleCommandMode::kValves;
  cmd.pressure_setpoint_kpa = setpoint_kpa;
  const double error = setpoint_kpa - measured_kpa;
  if (!std::isfinite(error) || std::abs(error) < params_.deadband_kpa) return cmd;  // both closed
  const double p_term = error / params_.proportional_band_kpa;
  if (params_.integral_time_s > 0.0) {
    integral_ += p_term * period_s_ / params_.integral_time_s;
    integral_ = std::clamp(integral_, -1.0, 1.0);
  }
  const double u = std::clamp(p_term + integral_, -1.0, 1.0);
  // Anti-windup: while saturated, do not let the integral push further into the limit.
  if (std::abs(p_term + integral_) > 1.0) integral_ = std::clamp(u - p_term, -1.0, 1.0);
  cmd.inlet_opening = std::max(u, 0.0);
  cmd.exhaust_opening = std::max(-u, 0.0);
  return cmd;
}

}  // namespace hybridarm::core
