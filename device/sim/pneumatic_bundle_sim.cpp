#include "device/sim/pneumatic_bundle_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hybridarm::device {
namespace {

constexpr double kPaPerKpa = 1000.0;

double clamp01(double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0; }

}  // namespace

PneumaticBundleSim::PneumaticBundleSim(const core::PamBundleParams& bundle,
                                       const PneumaticSimParams& p)
    : ln_m_(bundle.rest_length_m),
      cmax_m_(bundle.max_contraction_m),
      k0_(bundle.k0_n_per_m2),
      k1_per_pa_(bundle.k1_n_per_m2_kpa / kPaPerKpa),
      p_atm_pa_(p.gas.atmospheric_pressure_kpa * kPaPerKpa),
      p_supply_pa_((p.gas.supply_pressure_kpa + p.gas.atmospheric_pressure_kpa) * kPaPerKpa),
      n_(p.gas.polytropic_index),
      rt_j_per_kg_(p.gas.gas_constant_j_per_kg_k * p.gas.temperature_k),
      inv_band_per_pa_(1.0 / (p.regulator.proportional_band_kpa * kPaPerKpa)),
      inlet_(p.inlet_valve, p.laminar_pressure_ratio, p.gas.temperature_k),
      exhaust_(p.exhaust_valve, p.laminar_pressure_ratio, p.gas.temperature_k),
      leak_(p.leak, p.laminar_pressure_ratio, p.gas.temperature_k),
      regulator_supply_(p.regulator.supply_valve, p.laminar_pressure_ratio, p.gas.temperature_k),
      regulator_relief_(p.regulator.relief_valve, p.laminar_pressure_ratio, p.gas.temperature_k) {
  const double inner_d = bundle.diameter_m - 2.0 * p.volume.muscle_wall_thickness_m;
  if (!(inner_d > 0.0)) {
    throw std::invalid_argument("SimConfig.pneumatics.volume.muscle_wall_thickness_m = " +
                                std::to_string(p.volume.muscle_wall_thickness_m) +
                                " leaves no inner diameter for muscles of D = " +
                                std::to_string(bundle.diameter_m) + " m; allowed < D/2");
  }
  const double muscle_rest_m3 = std::numbers::pi / 4.0 * inner_d * inner_d * bundle.rest_length_m;
  const double tube_m3 = std::numbers::pi / 4.0 * p.volume.tube_inner_diameter_m *
                         p.volume.tube_inner_diameter_m * p.volume.tube_length_m;
  dead_volume_m3_ = bundle.muscle_count * muscle_rest_m3 + tube_m3;
  max_setpoint_abs_pa_ = (std::min(p.gas.supply_pressure_kpa, bundle.max_pressure_kpa) +
                          p.gas.atmospheric_pressure_kpa) *
                         kPaPerKpa;
}

BundleDrive PneumaticBundleSim::resolve(const core::BundleCommand& cmd) const noexcept {
  BundleDrive d;
  d.mode = cmd.mode;
  if (cmd.mode == core::BundleCommandMode::kValves) {
    d.inlet_opening = clamp01(cmd.inlet_opening);
    d.exhaust_opening = clamp01(cmd.exhaust_opening);
  } else {
    const double sp = std::isfinite(cmd.pressure_setpoint_kpa) ? cmd.pressure_setpoint_kpa : 0.0;
    d.setpoint_abs_pa = std::clamp(sp * kPaPerKpa + p_atm_pa_, p_atm_pa_, max_setpoint_abs_pa_);
  }
  return d;
}

double PneumaticBundleSim::phi(double x) const noexcept {
  // Phi(x) = integral_0^x (Ln - s)(Cmax - s) ds, continued as bundleForce() clamps x: linearly with
  // the x = 0 slope below 0, constant beyond Cmax (no force, no volume change).
  if (x <= 0.0) return ln_m_ * cmax_m_ * x;
  const double xc = std::min(x, cmax_m_);
  return ln_m_ * cmax_m_ * xc - 0.5 * (ln_m_ + cmax_m_) * xc * xc + xc * xc * xc / 3.0;
}

double PneumaticBundleSim::volumeM3(double x) const noexcept {
  return dead_volume_m3_ + k1_per_pa_ * phi(x);
}

double PneumaticBundleSim::slopeFactor(double x) const noexcept {
  if (x >= cmax_m_) return 0.0;
  const double xc = std::max(x, 0.0);
  return (ln_m_ - xc) * (cmax_m_ - xc);
}

double PneumaticBundleSim::volumeSlopeM2(double x) const noexcept {
  return k1_per_pa_ * slopeFactor(x);
}

double PneumaticBundleSim::massFlowKgS(double p, const BundleDrive& d) const noexcept {
  double m_dot = 0.0;
  if (d.mode == core::BundleCommandMode::kValves) {
    if (d.inlet_opening > 0.0) m_dot += d.inlet_opening * inlet_.massFlowKgS(p_supply_pa_, p);
    if (d.exhaust_opening > 0.0) m_dot -= d.exhaust_opening * exhaust_.massFlowKgS(p, p_atm_pa_);
  } else {
    // The regulator node's own loop: proportional opening of its supply or relief valve on the
    // pressure error, evaluated at every integrator stage (a loop much faster than 1 kHz).
    const double u = (d.setpoint_abs_pa - p) * inv_band_per_pa_;
    if (u > 0.0) {
      m_dot += std::min(u, 1.0) * regulator_supply_.massFlowKgS(p_supply_pa_, p);
    } else if (u < 0.0) {
      m_dot -= std::min(-u, 1.0) * regulator_relief_.massFlowKgS(p, p_atm_pa_);
    }
  }
  if (leak_.open()) m_dot -= leak_.massFlowKgS(p, p_atm_pa_);
  return m_dot;
}

double PneumaticBundleSim::pressureRatePaS(double p, double x, double x_rate,
                                           const BundleDrive& d) const noexcept {
  const double m_dot = massFlowKgS(p, d);
  // A closed, still bundle: p' = 0 exactly, without the volume's polynomial and the division.
  if (m_dot == 0.0 && x_rate == 0.0) return 0.0;
  const double v = volumeM3(x);
  const double v_rate = volumeSlopeM2(x) * x_rate;
  return n_ / v * (rt_j_per_kg_ * m_dot - p * v_rate);
}

double PneumaticBundleSim::laminarRatePerS() const noexcept {
  const double g = std::max({inlet_.laminarConductanceKgSPa(), exhaust_.laminarConductanceKgSPa(),
                             regulator_supply_.laminarConductanceKgSPa(),
                             regulator_relief_.laminarConductanceKgSPa()}) +
                   leak_.laminarConductanceKgSPa();
  return n_ * rt_j_per_kg_ * g / volumeM3(0.0);
}

double PneumaticBundleSim::regulatorRatePerS() const noexcept {
  return n_ * rt_j_per_kg_ * regulator_supply_.chokedFlowKgS(p_supply_pa_) * inv_band_per_pa_ /
         volumeM3(0.0);
}

double PneumaticBundleSim::passiveElasticEnergyJ(double x) const noexcept { return -k0_ * phi(x); }

double PneumaticBundleSim::gasEnergyJ(double p, double x) const noexcept {
  const double v = volumeM3(x);
  const double internal = n_ > 1.0 + 1.0e-12 ? p * v / (n_ - 1.0) : p * v * std::log(1.0 / v);
  return internal + p_atm_pa_ * v;
}

}  // namespace hybridarm::device
