#pragma once
/// Mass flow of air through a valve or orifice by ISO 6358: choked above the critical pressure
/// ratio b, subsonic (elliptic law) below it, and linear in the pressure drop above the laminar
/// ratio so that the flow has a finite slope at equal pressures (as Simscape's ISO 6358 orifice).
/// Units: absolute pressures Pa, mass flow kg/s. Immutable after construction; real-time safe,
/// noexcept, no allocation.

#include <cmath>

#include "device/sim/sim_config.h"

namespace hybridarm::device {

inline constexpr double kAnrDensityKgM3 = 1.185;         ///< ISO 8778 reference air density
inline constexpr double kAnrTemperatureK = 293.15;       ///< ISO 8778 reference temperature
inline constexpr double kDm3PerSBarToM3PerSPa = 1.0e-8;  ///< 1 dm^3/(s bar) = 1e-3 m^3 / (s 1e5 Pa)

class Iso6358Orifice {
 public:
  Iso6358Orifice() = default;
  /// `valve` as in a datasheet, `laminar_ratio` in (b, 1), the gas at `temperature_k` upstream.
  Iso6358Orifice(const ValveParams& valve, double laminar_ratio, double temperature_k);

  /// Mass flow from port 1 to port 2 [kg/s] at full opening; negative when p2 > p1. Inline: it is
  /// evaluated for every valve at every integrator stage.
  [[nodiscard]] double massFlowKgS(double p1_abs_pa, double p2_abs_pa) const noexcept {
    if (choked_kg_s_pa_ <= 0.0 || p1_abs_pa == p2_abs_pa) return 0.0;
    return p1_abs_pa > p2_abs_pa ? forwardFlowKgS(p1_abs_pa, p2_abs_pa)
                                 : -forwardFlowKgS(p2_abs_pa, p1_abs_pa);
  }
  /// The flow at full opening into a vacuum: C rho0 p1 sqrt(T0/T) [kg/s].
  [[nodiscard]] double chokedFlowKgS(double p1_abs_pa) const noexcept {
    return choked_kg_s_pa_ * p1_abs_pa;
  }
  [[nodiscard]] bool open() const noexcept { return choked_kg_s_pa_ > 0.0; }
  /// d(mass flow)/d(pressure drop) at equal pressures, in the laminar region [kg/(s Pa)].
  [[nodiscard]] double laminarConductanceKgSPa() const noexcept {
    return choked_kg_s_pa_ * laminar_slope_;
  }

 private:
  [[nodiscard]] double forwardFlowKgS(double p_up, double p_down) const noexcept {
    const double ratio = p_down / p_up;
    double psi = 1.0;  // choked
    if (ratio > laminar_ratio_) {
      // Linear continuation of the subsonic law to zero flow at equal pressures: the elliptic law's
      // slope is infinite there, which would make the pressure ODE infinitely stiff at equilibrium.
      psi = laminar_slope_ * (1.0 - ratio);
    } else if (ratio > b_) {
      const double u = (ratio - b_) / (1.0 - b_);
      psi = std::sqrt(1.0 - u * u);
    }
    return choked_kg_s_pa_ * p_up * psi;
  }

  double choked_kg_s_pa_ = 0.0;  // C rho0 sqrt(T0 / T)
  double b_ = 0.0;
  double laminar_ratio_ = 0.999;
  double laminar_slope_ = 0.0;  // psi(laminar_ratio) / (1 - laminar_ratio)
};

}  // namespace hybridarm::device
