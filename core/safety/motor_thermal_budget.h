#pragma once
/// The motor's continuous-torque limit as an I^2 t budget (torque stands for current: the motor's
/// torque constant makes them proportional). The bucket fills with (tau^2 - tau_nom^2) dt above the
/// nominal torque and empties at the same rate below it, floored at zero:
///   E_k+1 = max(0, E_k + (tau_k^2 - tau_nom^2) T),   budget B = (tau_peak^2 - tau_nom^2) t_peak,
/// so a cold motor may deliver the peak torque for t_peak, any torque tau above nominal for
/// B / (tau^2 - tau_nom^2), the nominal torque for ever. While E >= B the torque folds back to
/// nominal, until E falls below the release fraction of B. Units N m, s.
/// Real-time safe: noexcept, allocation-free; one owner thread. No throw (SafetyLimits are
/// validated before construction).

namespace hybridarm::core {

class MotorThermalBudget {
 public:
  MotorThermalBudget(double nominal_nm, double peak_nm, double peak_duration_s,
                     double release_fraction, double period_s) noexcept;

  /// Accounts the torque delivered over one period [N m]. A non-finite value counts as the peak.
  void account(double torque_nm) noexcept;
  /// The torque limit for the next period: peak, or nominal while folded back [N m].
  [[nodiscard]] double limitNm() const noexcept { return folded_back_ ? nominal_nm_ : peak_nm_; }
  [[nodiscard]] bool foldedBack() const noexcept { return folded_back_; }
  /// E / B: 0 cold, 1 spent.
  [[nodiscard]] double load() const noexcept { return budget_ > 0.0 ? energy_ / budget_ : 0.0; }

 private:
  double nominal_nm_;
  double peak_nm_;
  double period_s_;
  double budget_;        // N^2 m^2 s
  double release_;       // N^2 m^2 s
  double energy_ = 0.0;  // N^2 m^2 s
  bool folded_back_ = false;
};

}  // namespace hybridarm::core
