#include "device/sim/sim_config.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/plant/plant.h"
#include "core/profile/value_range.h"

namespace hybridarm::device {
namespace {

using core::formatNumber;
using Range = core::ValueRange;

void check(std::string_view field, double value, const Range& range, std::string_view unit) {
  if (range.contains(value)) return;
  throw std::invalid_argument("SimConfig." + std::string(field) + " = " + formatNumber(value) +
                              " is out of range, allowed " + range.describe() +
                              (unit.empty() ? "" : " " + std::string(unit)));
}

void checkValve(const std::string& field, const ValveParams& v, bool allow_zero) {
  check(field + ".sonic_conductance_dm3_per_s_bar", v.sonic_conductance_dm3_per_s_bar,
        {0.0, 100.0, !allow_zero, false}, "dm^3/(s bar)");
  check(field + ".critical_pressure_ratio", v.critical_pressure_ratio, {0.0, 0.95}, "");
}

void checkJointNames(const std::vector<std::string>& names) {
  if (names.empty() || names.size() > core::kMaxJoints) {
    throw std::invalid_argument("SimConfig.joint_names has " + std::to_string(names.size()) +
                                " entries, allowed 1.." + std::to_string(core::kMaxJoints));
  }
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (n.empty() || !seen.insert(n).second) {
      throw std::invalid_argument("SimConfig.joint_names: \"" + n + "\" is empty or repeated");
    }
  }
}

void checkPneumatics(const PneumaticSimParams& p) {
  const auto& g = p.gas;
  check("pneumatics.gas.supply_pressure_kpa", g.supply_pressure_kpa, {0.0, 1000.0, true, false},
        "kPa");
  check("pneumatics.gas.atmospheric_pressure_kpa", g.atmospheric_pressure_kpa, {50.0, 120.0},
        "kPa");
  check("pneumatics.gas.temperature_k", g.temperature_k, {250.0, 350.0}, "K");
  check("pneumatics.gas.polytropic_index", g.polytropic_index, {1.0, 1.4}, "");
  check("pneumatics.gas.gas_constant_j_per_kg_k", g.gas_constant_j_per_kg_k, {200.0, 400.0},
        "J/(kg K)");
  checkValve("pneumatics.inlet_valve", p.inlet_valve, false);
  checkValve("pneumatics.exhaust_valve", p.exhaust_valve, false);
  checkValve("pneumatics.leak", p.leak, true);
  checkValve("pneumatics.regulator.supply_valve", p.regulator.supply_valve, false);
  checkValve("pneumatics.regulator.relief_valve", p.regulator.relief_valve, false);
  check("pneumatics.laminar_pressure_ratio", p.laminar_pressure_ratio, {0.99, 0.9999}, "");
  check("pneumatics.regulator.proportional_band_kpa", p.regulator.proportional_band_kpa,
        {0.1, 500.0}, "kPa");
  check("pneumatics.volume.muscle_wall_thickness_m", p.volume.muscle_wall_thickness_m, {0.0, 0.01},
        "m");
  check("pneumatics.volume.tube_inner_diameter_m", p.volume.tube_inner_diameter_m, {0.0, 0.02},
        "m");
  check("pneumatics.volume.tube_length_m", p.volume.tube_length_m, {0.0, 10.0}, "m");
}

void checkSensors(const SensorParams& s) {
  check("sensors.encoder_bits", s.encoder_bits, {10.0, 24.0}, "bit");
  check("sensors.pressure_resolution_kpa", s.pressure_resolution_kpa, {0.0, 100.0}, "kPa");
  check("sensors.pressure_noise_stddev_kpa", s.pressure_noise_stddev_kpa, {0.0, 100.0}, "kPa");
  check("sensors.pressure_range_min_kpa", s.pressure_range_min_kpa, {-101.325, 0.0}, "kPa");
  check("sensors.pressure_range_max_kpa", s.pressure_range_max_kpa, {100.0, 10000.0}, "kPa");
}

void checkIntegrator(const IntegratorParams& i) {
  check("integrator.period_s", i.period_s, {1.0e-5, 0.1}, "s");
  const double period_ns = i.period_s * 1.0e9;
  if (std::abs(period_ns - std::round(period_ns)) > 1.0e-6) {
    throw std::invalid_argument("SimConfig.integrator.period_s = " + formatNumber(i.period_s) +
                                " is not a whole number of nanoseconds: plant time is kept in ns");
  }
  check("integrator.substeps", i.substeps, {1.0, 1000.0}, "");
}

}  // namespace

void validateSimConfig(const SimConfig& c) {
  checkJointNames(c.joint_names);
  checkPneumatics(c.pneumatics);
  check("drive.torque_bandwidth_hz", c.drive.torque_bandwidth_hz, {0.0, 1.0e5, true, false}, "Hz");
  checkSensors(c.sensors);
  check("end_stop.stiffness_nm_per_rad", c.end_stop.stiffness_nm_per_rad, {0.0, 1.0e7, true, false},
        "N m/rad");
  check("end_stop.damping_nms_per_rad", c.end_stop.damping_nms_per_rad, {0.0, 1.0e5}, "N m s/rad");
  check("end_stop.damping_ramp_rad", c.end_stop.damping_ramp_rad, {0.0, 0.1, true, false}, "rad");
  check("friction.coulomb_velocity_band_rad_s", c.friction.coulomb_velocity_band_rad_s,
        {0.0, 1.0, true, false}, "rad/s");
  check("friction.efficiency_velocity_band_rad_s", c.friction.efficiency_velocity_band_rad_s,
        {0.0, 1.0, true, false}, "rad/s");
  checkIntegrator(c.integrator);
}

}  // namespace hybridarm::device
