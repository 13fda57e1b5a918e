#include "core/model/drive_train.h"

#include <gtest/gtest.h>

#include "core/profile/device_profile.h"

namespace hybridarm::core {
namespace {

DriveTrainParams paperDriveTrain() { return defaultProfile().joints.front().params.drive_train; }

TEST(DriveTrain, GearRatioIsGearheadTimesBelt) {
  EXPECT_DOUBLE_EQ(paperDriveTrain().gearRatio(), 20.0);
}

TEST(DriveTrain, GearheadLimitedMotorTorque) {
  // 7 / (10 * 0.89) = 0.786517 N m
  EXPECT_NEAR(paperDriveTrain().gearheadLimitedMotorTorqueNm(), 0.786517, 1e-6);
}

TEST(EfficiencyFunction, FollowsThePowerFlow) {
  EXPECT_DOUBLE_EQ(efficiencyFunction(PowerFlow::kMotorDrivesLoad, 0.89), 1.0 / 0.89);
  EXPECT_DOUBLE_EQ(efficiencyFunction(PowerFlow::kLoadDrivesMotor, 0.89), 0.89);
}

TEST(PowerFlowDirection, SignOfTorqueTimesVelocity) {
  EXPECT_EQ(powerFlowDirection(2.0, 1.0), PowerFlow::kMotorDrivesLoad);
  EXPECT_EQ(powerFlowDirection(-2.0, -1.0), PowerFlow::kMotorDrivesLoad);
  EXPECT_EQ(powerFlowDirection(2.0, -1.0), PowerFlow::kLoadDrivesMotor);
  EXPECT_EQ(powerFlowDirection(-2.0, 1.0), PowerFlow::kLoadDrivesMotor);
}

TEST(PowerFlowDirection, ZeroPowerCountsAsMotorDriving) {
  // Documented choice: at zero power C = 1/eta, the larger |Qm| in (16).
  EXPECT_EQ(powerFlowDirection(0.0, 1.0), PowerFlow::kMotorDrivesLoad);
  EXPECT_EQ(powerFlowDirection(1.0, 0.0), PowerFlow::kMotorDrivesLoad);
  EXPECT_EQ(powerFlowDirection(0.0, 0.0), PowerFlow::kMotorDrivesLoad);
}

TEST(Friction, Equation11ByHand) {
  const auto d = paperDriveTrain();
  // 0.25 * 2 + 0.36 = 0.86 N m; -(0.25 * 2 + 0.36) for the opposite direction.
  EXPECT_DOUBLE_EQ(frictionTorque(d, 2.0), 0.86);
  EXPECT_DOUBLE_EQ(frictionTorque(d, -2.0), -0.86);
  EXPECT_DOUBLE_EQ(frictionTorque(d, 0.0), 0.0);  // sign(0) = 0
}

TEST(MotorInertia, Equation12ByHand) {
  const auto d = paperDriveTrain();
  // (170e-7 + 5.1e-7) * 20^2 / 0.89 * 10 = 1.751e-5 * 400 / 0.89 * 10 = 0.0786966 N m
  EXPECT_NEAR(motorInertiaTorque(d, 20.0, 0.89, 10.0), 0.0786966, 1e-7);
  // C = 1/eta: 1.751e-5 * 400 * 0.89 * 10 = 0.0623356 N m
  EXPECT_NEAR(motorInertiaTorque(d, 20.0, 1.0 / 0.89, 10.0), 0.0623356, 1e-7);
  // n = 90 raises it by (90/20)^2 = 20.25
  EXPECT_NEAR(motorInertiaTorque(d, 90.0, 0.89, 10.0), 0.0786966 * 20.25, 1e-6);
}

TEST(MotorTorque, Equation16ByHand) {
  // Qe = 5 N m, C = 1/0.89, n = 20: 5 / 0.89 / 20 = 0.280899 N m
  EXPECT_NEAR(motorTorqueFromJoint(5.0, 1.0 / 0.89, 20.0), 0.280899, 1e-6);
  // Load drives: 5 * 0.89 / 20 = 0.2225 N m
  EXPECT_NEAR(motorTorqueFromJoint(5.0, 0.89, 20.0), 0.2225, 1e-12);
}

TEST(GearheadOutput, MotorTorqueTimesRatioAndEfficiency) {
  // 0.434 * 10 * 0.89 = 3.8626 N m
  EXPECT_NEAR(gearheadOutputTorque(paperDriveTrain(), 0.434), 3.8626, 1e-12);
}

}  // namespace
}  // namespace hybridarm::core
