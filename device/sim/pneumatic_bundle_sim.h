#pragma once
/// The air in one PAM bundle (its muscles in parallel plus the tube from its valves): volume as a
/// function of contraction, mass flow through the inlet, exhaust, leak or the pressure regulator
/// node, and the polytropic pressure ODE  p' = n/V (R T m' - p V'(x) x').
/// Units: absolute pressure Pa inside (kPa gauge only at the command interface), volume m^3,
/// contraction m, mass flow kg/s, energy J. Immutable after construction; the evaluation methods
/// are real-time safe, noexcept and allocation-free. The constructor throws std::invalid_argument.

#include "core/model/pam_bundle.h"
#include "core/plant/plant.h"
#include "device/sim/sim_config.h"
#include "device/sim/valve_flow.h"

namespace hybridarm::device {

/// The valve drive of one bundle for one control period, resolved (clamped) from a BundleCommand.
struct BundleDrive {
  core::BundleCommandMode mode = core::BundleCommandMode::kValves;
  double inlet_opening = 0.0;    ///< [0, 1], scales the inlet's sonic conductance (kValves)
  double exhaust_opening = 0.0;  ///< [0, 1], scales the exhaust's sonic conductance (kValves)
  double setpoint_abs_pa = 0.0;  ///< regulator set-point, absolute (kPressureSetpoint)
};

class PneumaticBundleSim {
 public:
  PneumaticBundleSim() = default;
  /// Throws std::invalid_argument when the wall thickness leaves no inner diameter (t >= D/2).
  PneumaticBundleSim(const core::PamBundleParams& bundle, const PneumaticSimParams& params);

  /// Clamps openings to [0, 1] and the set-point to [0, min(supply, max_pressure)] kPa gauge; a
  /// non-finite value becomes 0 (valve closed, or vent to atmosphere).
  [[nodiscard]] BundleDrive resolve(const core::BundleCommand& cmd) const noexcept;

  /// V(x) = dead volume + (k1 / 1000 Pa/kPa) Phi(x), Phi = integral of (Ln - s)(Cmax - s) ds [m^3].
  [[nodiscard]] double volumeM3(double contraction_m) const noexcept;
  /// dV/dx [m^2]: the effective area that makes the pressure term of (1)/(2) equal p_gauge dV/dx.
  [[nodiscard]] double volumeSlopeM2(double contraction_m) const noexcept;
  /// Net mass flow into the bundle [kg/s] at absolute pressure p.
  [[nodiscard]] double massFlowKgS(double p_abs_pa, const BundleDrive& drive) const noexcept;
  /// dp/dt [Pa/s] for contraction x changing at x_rate [m/s].
  [[nodiscard]] double pressureRatePaS(double p_abs_pa, double contraction_m,
                                       double contraction_rate_m_s,
                                       const BundleDrive& drive) const noexcept;

  /// Potential of the passive (k0) part of (1)/(2): -k0 Phi(x) [J].
  [[nodiscard]] double passiveElasticEnergyJ(double contraction_m) const noexcept;
  /// Energy stored in the closed gas against the atmosphere, U with dU/dV = -(p - p_atm) along
  /// p V^n = const: p V / (n - 1) + p_atm V (n > 1), p V ln(1 m^3 / V) + p_atm V (n = 1) [J].
  [[nodiscard]] double gasEnergyJ(double p_abs_pa, double contraction_m) const noexcept;

  /// Fastest pressure rates at volume V(0) [1/s]: an orifice in its laminar region, and the
  /// regulator's proportional loop with its supply valve choked.
  [[nodiscard]] double laminarRatePerS() const noexcept;
  [[nodiscard]] double regulatorRatePerS() const noexcept;

  [[nodiscard]] double atmosphericPa() const noexcept { return p_atm_pa_; }
  [[nodiscard]] double supplyAbsPa() const noexcept { return p_supply_pa_; }
  [[nodiscard]] double polytropicIndex() const noexcept { return n_; }
  [[nodiscard]] double gasConstantTimesTemperature() const noexcept { return rt_j_per_kg_; }
  [[nodiscard]] const Iso6358Orifice& inletValve() const noexcept { return inlet_; }
  [[nodiscard]] const Iso6358Orifice& exhaustValve() const noexcept { return exhaust_; }

 private:
  [[nodiscard]] double phi(double x) const noexcept;
  [[nodiscard]] double slopeFactor(
      double x) const noexcept;  // (Ln - x)(Cmax - x), clamped like phi

  double ln_m_ = 0.0;
  double cmax_m_ = 0.0;
  double k0_ = 0.0;         // N/m^2
  double k1_per_pa_ = 0.0;  // k1 / 1000: dimensionless area factor
  double dead_volume_m3_ = 0.0;
  double max_setpoint_abs_pa_ = 0.0;
  double p_atm_pa_ = 0.0;
  double p_supply_pa_ = 0.0;
  double n_ = 1.0;
  double rt_j_per_kg_ = 0.0;
  double inv_band_per_pa_ = 0.0;
  Iso6358Orifice inlet_;
  Iso6358Orifice exhaust_;
  Iso6358Orifice leak_;
  Iso6358Orifice regulator_supply_;
  Iso6358Orifice regulator_relief_;
};

}  // namespace hybridarm::device
