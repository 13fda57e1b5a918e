#pragma once
/// Parameters of the simulated plant that the device profile does not hold: air supply and gas law,
/// valves, muscle volume, motor drive, sensors, end stops, friction regularisation, integrator.
/// Every default and its source: docs/simulation.md. Units in the names; pressures are kPa gauge
/// unless a name says _abs. Not real-time: validate once, at construction of the plant.

#include <cstdint>
#include <string>
#include <vector>

namespace hybridarm::device {

/// The air: supply, atmosphere, temperature and the polytropic law p V^n = const of a closed
/// volume.
struct GasParams {
  double supply_pressure_kpa = 600.0;         ///< gauge, at the valve inlets
  double atmospheric_pressure_kpa = 101.325;  ///< absolute; gauge pressures are relative to it
  double temperature_k = 293.15;              ///< supply, muscles and flow (no heat model)
  double polytropic_index = 1.2;              ///< n: 1 isothermal .. 1.4 adiabatic
  double gas_constant_j_per_kg_k = 287.05;    ///< R of dry air
};

/// One flow path by ISO 6358: sonic conductance C and critical pressure ratio b. C in the
/// datasheet unit dm^3/(s bar) at ANR reference conditions (ISO 8778: 100 kPa, 293.15 K).
struct ValveParams {
  double sonic_conductance_dm3_per_s_bar = 0.39;
  double critical_pressure_ratio = 0.3;
};

/// The node behind BundleCommandMode::kPressureSetpoint: its own supply and relief valves and a
/// proportional law on the pressure error (full opening at proportional_band_kpa of error).
struct RegulatorParams {
  ValveParams supply_valve{0.35, 0.3};
  ValveParams relief_valve{0.35, 0.3};
  double proportional_band_kpa = 5.0;
};

/// Volume of a bundle besides the work-consistent change with contraction (docs/simulation.md).
struct VolumeParams {
  double muscle_wall_thickness_m = 0.0015;  ///< braid + bladder; inner diameter = D - 2 t
  double tube_inner_diameter_m = 0.004;     ///< 6/4 mm polyurethane tube
  double tube_length_m = 1.0;               ///< valve to bundle, per bundle
};

struct PneumaticSimParams {
  GasParams gas;
  ValveParams inlet_valve;                ///< supply -> bundle, kValves mode
  ValveParams exhaust_valve;              ///< bundle -> atmosphere, kValves mode
  ValveParams leak{0.0, 0.3};             ///< bundle -> atmosphere, always open; 0: tight
  double laminar_pressure_ratio = 0.999;  ///< above it the flow is linear in the pressure drop
  RegulatorParams regulator;
  VolumeParams volume;
};

/// The motor drive's torque (current) loop, a first-order lag. Limits come from the profile.
struct DriveSimParams {
  double torque_bandwidth_hz = 500.0;  ///< -3 dB of the closed current loop
};

/// Joint angle and pressure sensors. The noise stream is std::mt19937_64 seeded with `seed`.
struct SensorParams {
  int encoder_bits = 17;                   ///< absolute single-turn joint sensor, 2^bits per turn
  double pressure_resolution_kpa = 0.25;   ///< 0: not quantised
  double pressure_noise_stddev_kpa = 0.3;  ///< Gaussian, white
  double pressure_range_min_kpa = -100.0;  ///< the sensor saturates outside its range
  double pressure_range_max_kpa = 1000.0;
  std::uint64_t seed = 1;
};

/// End stops at the profile's range_min / range_max: a one-sided spring-damper whose damping
/// ramps in over the first damping_ramp_rad of penetration so the contact force starts at zero.
struct EndStopParams {
  double stiffness_nm_per_rad = 1.0e5;
  double damping_nms_per_rad = 80.0;
  double damping_ramp_rad = 1.0e-3;
};

/// Regularisation of the drive train's two discontinuities at q' = 0 (docs/simulation.md): the
/// Coulomb term Tc sign(q') -> Tc tanh(q' / band), and C switching between 1/eta and eta, blended
/// by a smoothstep of |q'| / band.
struct FrictionSimParams {
  double coulomb_velocity_band_rad_s = 0.005;
  double efficiency_velocity_band_rad_s = 0.05;
};

struct IntegratorParams {
  double period_s = 1.0e-3;  ///< control period: one write() advances exactly this much
  int substeps = 2;          ///< classical RK4 steps per period (h = 0.5 ms by default)
};

struct SimConfig {
  std::vector<std::string> joint_names{"J2"};  ///< joints of the profile to simulate, in order
  PneumaticSimParams pneumatics;
  DriveSimParams drive;
  SensorParams sensors;
  EndStopParams end_stop;
  FrictionSimParams friction;
  IntegratorParams integrator;
};

/// Checks every field against its allowed range. Throws std::invalid_argument whose what() names
/// the field (as "SimConfig.<path>"), its value and the allowed range. Checks that need the
/// profile (joint names, wall thickness against D, stability with the joint's inertia) are made by
/// the SimulatedPlant constructor.
void validateSimConfig(const SimConfig& config);

}  // namespace hybridarm::device
