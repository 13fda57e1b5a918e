#include "core/model/drive_train.h"

namespace hybridarm::core {

PowerFlow powerFlowDirection(double joint_torque_nm, double joint_velocity_rad_s) {
  return joint_torque_nm * joint_velocity_rad_s < 0.0 ? PowerFlow::kLoadDrivesMotor
                                                      : PowerFlow::kMotorDrivesLoad;
}

double efficiencyFunction(PowerFlow flow, double gearhead_efficiency) {
  return flow == PowerFlow::kMotorDrivesLoad ? 1.0 / gearhead_efficiency : gearhead_efficiency;
}

double frictionTorque(const DriveTrainParams& drive, double joint_velocity_rad_s) {
  const double sign = joint_velocity_rad_s > 0.0 ? 1.0 : (joint_velocity_rad_s < 0.0 ? -1.0 : 0.0);
  return drive.viscous_friction_nms * joint_velocity_rad_s +
         drive.coulomb_friction_nm * sign;  // (11)
}

double motorInertiaTorque(const DriveTrainParams& drive, double gear_ratio, double c,
                          double joint_accel_rad_s2) {
  // (12) QJm = (Jm + Jtr) n^2 / C q''
  return (drive.rotor_inertia_kgm2 + drive.gearhead_inertia_kgm2) * gear_ratio * gear_ratio / c *
         joint_accel_rad_s2;
}

double motorTorqueFromJoint(double joint_torque_nm, double c, double gear_ratio) {
  return joint_torque_nm * c / gear_ratio;  // (16) Qm = Qe C / n
}

double gearheadOutputTorque(const DriveTrainParams& drive, double motor_torque_nm) {
  return motor_torque_nm * drive.gearhead_ratio * drive.gearhead_efficiency;
}

}  // namespace hybridarm::core
