// Calibrating the arm (#20): the calibration's motion and the ranges it refuses, the model the
// controller takes from a fit, and the profile it then runs with. The whole calibration on the
// simulated exoskeleton: tests/app/cli_calibrate_test.cpp.
#include "core/session/arm_calibration.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/control/controller_config.h"
#include "core/model/units.h"
#include "core/session/device_safety_rules.h"

namespace hybridarm {
namespace {

using core::degToRad;

core::SafetyLimits simulatedLimits() {
  return core::sessionSafetyLimits(core::defaultProfile(), core::DeviceKind::kSimulated, {});
}

std::string refusalOf(const core::CalibrationRange& range, const core::SafetyLimits& limits) {
  try {
    (void)core::calibrationMotion(range, limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ArmCalibration, TheMotionSweepsTheRangeBelowTheVelocityAndAccelerationBounds) {
  const core::SafetyLimits limits = simulatedLimits();
  const core::CalibrationMotion m =
      core::calibrationMotion(core::defaultCalibrationRange(), limits);
  const core::TrajectorySpec& t = m.trajectory;
  EXPECT_EQ(t.kind, core::TrajectoryKind::kSweep);
  EXPECT_NEAR(core::radToDeg(t.q0_rad), 235.0, 1e-9);
  EXPECT_NEAR(core::radToDeg(t.qm_rad), 25.0, 1e-9);
  // qm w^2 <= 5 rad/s^2 decides here: w_end = sqrt(5 / 0.436) = 3.39 rad/s (velocity 1.48 rad/s).
  EXPECT_NEAR(t.omega_end_rad_s, std::sqrt(5.0 / t.qm_rad), 1e-12);
  EXPECT_LE(core::peakTrajectoryVelocity(t), 0.8 * limits.velocity.limit_rad_s);
  EXPECT_GT(m.duration_s, t.duration_s + t.fade_out_s);
  // The adaptation may carry what lies between the reflex's yield and stop thresholds.
  EXPECT_EQ(m.load_adaptation_max_nm, limits.interaction.stop_nm - limits.interaction.yield_nm);
  EXPECT_GT(m.load_adaptation_s, 0.0);
  core::ControllerConfig c;
  c.mode = core::ControlMode::kRobotInCharge;
  c.stiffness_nm_per_rad = m.stiffness_nm_per_rad;
  c.damping_nms_per_rad = m.damping_nms_per_rad;
  c.trajectory = t;
  c.load_adaptation_s = m.load_adaptation_s;
  c.load_adaptation_max_nm = m.load_adaptation_max_nm;
  EXPECT_EQ(core::checkControllerConfig(c, core::defaultProfile().drivenJoint()), std::nullopt);

  // A low velocity limit lowers the final frequency.
  core::SafetyLimits slow = limits;
  slow.velocity.limit_rad_s = 1.0;
  const core::CalibrationMotion s = core::calibrationMotion(core::defaultCalibrationRange(), slow);
  EXPECT_NEAR(core::peakTrajectoryVelocity(s.trajectory), 0.8, 1e-9);
}

TEST(ArmCalibration, RangesItCannotUseAreRefusedInTheClinciansWords) {
  const core::SafetyLimits limits = simulatedLimits();
  EXPECT_NE(refusalOf({degToRad(230), degToRad(240)}, limits).find("spans 10.0 deg"),
            std::string::npos);
  EXPECT_NE(refusalOf({degToRad(250), degToRad(220)}, limits).find("from the lower angle up"),
            std::string::npos);
  EXPECT_NE(refusalOf({degToRad(180), degToRad(230)}, limits).find("leaves the joint's free range"),
            std::string::npos);
  EXPECT_NE(refusalOf({std::nan(""), degToRad(230)}, limits).find("finite"), std::string::npos);
  core::SafetyLimits crawl = limits;
  crawl.velocity.limit_rad_s = 0.3;  // 0.8 x 0.3 / 0.436 < 1 rad/s: no sweep
  EXPECT_NE(refusalOf(core::defaultCalibrationRange(), crawl).find("too low"), std::string::npos);
}

TEST(ArmCalibration, TheControllersProfileTakesTheFittedLoadAndFriction) {
  core::IdentifiedLoad fit;
  fit.inertia_kgm2.value = 1.06;
  fit.mass_com_x_kgm.value = 1.81;
  fit.mass_com_y_kgm.value = 0.05;
  fit.viscous_nms.value = 0.48;
  fit.coulomb_nm.value = -0.01;  // noise around a joint without Coulomb friction
  const core::ArmModel arm = core::armModelOf(fit);
  EXPECT_EQ(arm.coulomb_friction_nm, 0.0);
  const core::DeviceProfile profile = core::defaultProfile();
  const core::DeviceProfile calibrated = core::calibratedProfile(profile, arm);
  const core::JointProfile& before = profile.drivenJoint();
  const core::JointProfile& after = calibrated.drivenJoint();
  const core::LoadParams& wa = after.loads.exoskeleton_with_arm;
  EXPECT_EQ(wa.mass_kg, before.loads.exoskeleton_with_arm.mass_kg);
  EXPECT_NEAR(wa.mass_kg * wa.com_m.x(), 1.81, 1e-12);
  EXPECT_NEAR(wa.mass_kg * wa.com_m.y(), 0.05, 1e-12);
  EXPECT_EQ(wa.inertia_kgm2, 1.06);
  // N holds the relaxed arm's own 0.1 N m s/rad, the controller's only while it carries the arm.
  EXPECT_NEAR(after.params.drive_train.viscous_friction_nms, 0.38, 1e-12);
  EXPECT_EQ(after.loads.arm_viscous_nms, 0.1);
  EXPECT_EQ(before.loads.arm_viscous_nms, 0.0);
  EXPECT_EQ(after.params.drive_train.coulomb_friction_nm, 0.0);
  // The exoskeleton alone (4.1) is the device's own: the fit cannot part it from the arm.
  EXPECT_EQ(after.loads.exoskeleton.inertia_kgm2, before.loads.exoskeleton.inertia_kgm2);
  EXPECT_EQ(after.loads.exoskeleton.com_m, before.loads.exoskeleton.com_m);

  core::SessionRequest request;
  request.profile = profile;
  EXPECT_EQ(core::controllerProfile(request).drivenJoint().loads.exoskeleton_with_arm.inertia_kgm2,
            before.loads.exoskeleton_with_arm.inertia_kgm2);
  request.arm_calibration = core::ArmCalibration{7, 1, 3, 0, arm, "{}"};
  EXPECT_EQ(core::controllerProfile(request).drivenJoint().loads.exoskeleton_with_arm.inertia_kgm2,
            1.06);
  const nlohmann::json record = core::armCalibrationJson(request.arm_calibration);
  EXPECT_EQ(record["id"], 7);
  EXPECT_EQ(record["session_id"], 3);
  EXPECT_TRUE(core::armCalibrationJson(std::nullopt).is_null());
}

TEST(ArmCalibration, TheLoadAdaptationIsTheCalibrationsOnly) {
  const core::DeviceProfile profile = core::defaultProfile();
  const core::JointProfile& joint = profile.drivenJoint();
  core::ControllerConfig c;
  c.mode = core::ControlMode::kPatientInCharge;
  c.load_adaptation_s = 0.1;
  const auto patient = core::checkControllerConfig(c, joint);
  ASSERT_TRUE(patient);
  EXPECT_NE(patient->find("robot in charge only"), std::string::npos);
  c.mode = core::ControlMode::kRobotInCharge;
  c.load_adaptation_max_nm = 20.0;
  EXPECT_TRUE(core::checkControllerConfig(c, joint));
}

}  // namespace
}  // namespace hybridarm
