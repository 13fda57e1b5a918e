#include "core/safety/motor_thermal_budget.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {

MotorThermalBudget::MotorThermalBudget(double nominal_nm, double peak_nm, double peak_duration_s,
                                       double release_fraction, double period_s) noexcept
    : nominal_nm_(nominal_nm),
      peak_nm_(peak_nm),
      period_s_(period_s),
      budget_((peak_nm * peak_nm - nominal_nm * nominal_nm) * peak_duration_s),
      release_(release_fraction * budget_) {}

void MotorThermalBudget::account(double torque_nm) noexcept {
  const double tau = std::isfinite(torque_nm) ? torque_nm : peak_nm_;
  energy_ = std::max(0.0, energy_ + (tau * tau - nominal_nm_ * nominal_nm_) * period_s_);
  // A peak equal to nominal leaves no budget: the limit is nominal from the start.
  if (energy_ >= budget_ && !folded_back_) {
    folded_back_ = true;
  } else if (folded_back_ && energy_ < release_) {
    folded_back_ = false;
  }
}

}  // namespace hybridarm::core
