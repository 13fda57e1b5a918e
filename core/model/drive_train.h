#pragma once
/// The electric drive train: Maxon EC-i 52 motor, 10:1 planetary gearhead, 2:1 belt, Bowden cables
/// to the joint pulley (paper Table 1), with the transmission's friction (11), the reflected motor
/// inertia (12), the efficiency function C and the motor torque (16).
/// Units: torque N m, inertia kg m^2, velocity rad/s. Pure functions, real-time safe, no throw.

namespace hybridarm::core {

struct DriveTrainParams {
  double rotor_inertia_kgm2 = 0.0;       ///< Jm
  double gearhead_inertia_kgm2 = 0.0;    ///< Jtr
  double gearhead_ratio = 0.0;           ///< 10 (:1)
  double belt_ratio = 0.0;               ///< 2 (:1)
  double gearhead_efficiency = 0.0;      ///< eta, in (0, 1]
  double motor_efficiency = 0.0;         ///< eta_m (Table 1; not used by the paper's equations)
  double coulomb_friction_nm = 0.0;      ///< Tc, at the joint
  double viscous_friction_nms = 0.0;     ///< N [N m s/rad], at the joint
  double motor_nominal_torque_nm = 0.0;  ///< continuous limit at the motor axis (434 mNm)
  double motor_peak_torque_nm = 0.0;     ///< the drive's configured peak limit, motor axis
  double gearhead_max_output_torque_nm = 0.0;  ///< 7 N m at the gearhead's output shaft
  double nominal_power_w = 0.0;
  double nominal_voltage_v = 0.0;

  /// n = gearhead ratio x belt ratio (the paper's overall 20:1).
  [[nodiscard]] double gearRatio() const { return gearhead_ratio * belt_ratio; }
  /// The motor torque at which the gearhead's output reaches its maximum: 7 / (10 eta) [N m].
  [[nodiscard]] double gearheadLimitedMotorTorqueNm() const {
    return gearhead_max_output_torque_nm / (gearhead_ratio * gearhead_efficiency);
  }
};

/// Which side delivers mechanical power through the gearhead (Giberti 2010, paper section 4).
enum class PowerFlow {
  kMotorDrivesLoad,  ///< C = 1/eta
  kLoadDrivesMotor,  ///< C = eta
};

/// Power-flow direction from the torque the motor side applies at the joint and the joint
/// velocity. At zero power (zero torque or zero velocity) the motor is taken to drive the load:
/// that choice gives the larger motor torque in (16), so a limit check made with it is on the safe
/// side, and it is the direction in which a motor at standstill must first act.
PowerFlow powerFlowDirection(double joint_torque_nm, double joint_velocity_rad_s);

/// The gearhead efficiency function C: 1/eta when the motor drives the load, eta when driven.
double efficiencyFunction(PowerFlow flow, double gearhead_efficiency);

/// (11) Qfr = N q' + Tc sign(q'), with sign(0) = 0: at rest the printed model has no friction.
double frictionTorque(const DriveTrainParams& drive, double joint_velocity_rad_s);

/// (12) QJm = (Jm + Jtr) n^2 / C q'' : motor and gearhead inertia seen at the joint.
double motorInertiaTorque(const DriveTrainParams& drive, double gear_ratio, double c,
                          double joint_accel_rad_s2);

/// (16) Qm = Qe C / n : the torque at the motor axis for a joint torque Qe.
double motorTorqueFromJoint(double joint_torque_nm, double c, double gear_ratio);

/// The gearhead's output torque for a motor torque: Qm x gearhead ratio x eta [N m].
double gearheadOutputTorque(const DriveTrainParams& drive, double motor_torque_nm);

}  // namespace hybridarm::core
