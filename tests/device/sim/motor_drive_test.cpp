// The simulated motor drive through the plant: torque lag, limits, disable, and the values it
// reports at the motor axis.

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

core::CommandFrame motorCommand(bool enable, double torque_nm) {
  core::CommandFrame cmd = test::closedCommand();
  cmd.joints[0].enable = enable;
  cmd.joints[0].motor_torque_nm = torque_nm;
  return cmd;
}

TEST(MotorDrive, TorqueFollowsAFirstOrderLagOfTheBandwidth) {
  // tau = 1 / (2 pi 500 Hz) = 3.18310e-4 s; after one 1 ms period 0.5 (1 - exp(-1e-3 / tau))
  // = 0.5 * (1 - exp(-3.14159)) = 0.5 * 0.956786 = 0.478393 N m, after two 0.5 (1 - exp(-2 pi)).
  SimulatedPlant plant(test::paperProfile());
  plant.setJointLocked(0, true);
  core::SensorFrame f;
  plant.write(motorCommand(true, 0.5));
  plant.read(f);
  EXPECT_NEAR(f.joints[0].motor_torque_actual_nm, 0.478393, 1e-6);
  EXPECT_EQ(f.joints[0].drive_state, core::DriveState::kEnabled);
  plant.write(motorCommand(true, 0.5));
  plant.read(f);
  EXPECT_NEAR(f.joints[0].motor_torque_actual_nm, 0.5 * (1.0 - std::exp(-2.0 * 3.14159265358979)),
              1e-6);
  EXPECT_DOUBLE_EQ(f.truth[0].motor_torque_nm, f.joints[0].motor_torque_actual_nm);
}

TEST(MotorDrive, CommandIsLimitedByTheGearhead) {
  // min(peak 0.868, 7 / (10 * 0.89) = 0.786517) N m
  SimulatedPlant plant(test::paperProfile());
  plant.setJointLocked(0, true);
  core::SensorFrame f;
  for (int k = 0; k < 20; ++k) plant.write(motorCommand(true, -3.0));
  plant.read(f);
  EXPECT_NEAR(f.joints[0].motor_torque_actual_nm, -7.0 / 8.9, 1e-9);
}

TEST(MotorDrive, DisabledDriveGivesNoTorque) {
  SimulatedPlant plant(test::paperProfile());
  plant.setJointLocked(0, true);
  core::SensorFrame f;
  for (int k = 0; k < 5; ++k) plant.write(motorCommand(true, 0.5));
  plant.write(motorCommand(false, 0.5));
  plant.read(f);
  EXPECT_EQ(f.joints[0].motor_torque_actual_nm, 0.0);
  EXPECT_EQ(f.joints[0].drive_state, core::DriveState::kDisabled);
  EXPECT_EQ(f.truth[0].motor_torque_nm, 0.0);
}

TEST(MotorDrive, NonFiniteCommandGivesNoTorque) {
  SimulatedPlant plant(test::paperProfile());
  core::SensorFrame f;
  plant.write(motorCommand(true, std::nan("")));
  plant.read(f);
  EXPECT_EQ(f.joints[0].motor_torque_actual_nm, 0.0);
  EXPECT_TRUE(std::isfinite(f.truth[0].q_rad));
}

TEST(MotorDrive, ReportsVelocityAtTheMotorAxis) {
  SimulatedPlant plant(test::paperProfile());
  plant.setGravity(0.0);
  plant.setJointState(0, {core::degToRad(235.0), 1.5, 0.0, 0.0});
  core::SensorFrame f;
  plant.write(motorCommand(false, 0.0));
  plant.read(f);
  EXPECT_DOUBLE_EQ(f.joints[0].motor_velocity_rad_s, 20.0 * f.truth[0].qd_rad_s);
}

TEST(MotorDrive, MotorTorqueReachesTheJointThroughNAndC) {
  // The motor drives the load (torque and q' both positive, q' far outside the 0.05 rad/s blend):
  // the gearhead passes n eta (Qm - Jr n q''), (16) with C = 1/eta. Gravity off, pressures 0, the
  // joint moving up at 1 rad/s under 0.5 N m.
  SimulatedPlant plant(test::paperProfile());
  plant.setGravity(0.0);
  plant.setJointState(0, {core::degToRad(230.0), 1.0, 0.0, 0.0});
  for (int k = 0; k < 10; ++k) plant.write(motorCommand(true, 0.5));
  const JointForces& fr = plant.lastForces(0);
  EXPECT_DOUBLE_EQ(fr.efficiency_factor, 0.89);
  const double jr_n = (1.70e-5 + 5.1e-7) * 20.0;
  EXPECT_NEAR(fr.transmission_nm, 20.0 * 0.89 * (fr.motor_nm - jr_n * fr.qdd_rad_s2), 1e-12);
}

}  // namespace
}  // namespace hybridarm::device
