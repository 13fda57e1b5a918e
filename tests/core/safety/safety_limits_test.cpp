#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/model/units.h"
#include "core/safety/fault_code.h"
#include "core/safety/safety_limits.h"
#include "core/safety/supervisor_status.h"
#include "tests/core/safety/synthetic_cycle.h"

namespace hybridarm::core {
namespace {

using testing::j2;

std::string messageOf(const SafetyLimits& l) {
  try {
    validate(l);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SafetyLimits, DefaultsFollowTheProfile) {
  const SafetyLimits l = defaultSafetyLimits(j2());
  // Range 180..290 deg: walls 10 deg inside, hard limits 1 deg inside.
  EXPECT_NEAR(radToDeg(l.range.soft_min_rad), 190.0, 1e-9);
  EXPECT_NEAR(radToDeg(l.range.soft_max_rad), 280.0, 1e-9);
  EXPECT_NEAR(radToDeg(l.range.hard_min_rad), 181.0, 1e-9);
  EXPECT_NEAR(radToDeg(l.range.hard_max_rad), 289.0, 1e-9);
  // Joint torque: the gearhead's 7 N m through the 2:1 belt.
  EXPECT_NEAR(l.torque.joint_torque_nm, 14.0, 1e-12);
  // The wall's onset is 4 deg; beyond it K = 2 F / (sqrt(r^2 + d^2/3) + r) with F = 14 N m,
  // d = 4 deg = 0.06981 rad, r = 9 - 4 deg = 0.08727 rad: 28 / (0.09613 + 0.08727) = 152.68
  // N m/rad.
  EXPECT_NEAR(radToDeg(l.range.wall_onset_rad), 4.0, 1e-9);
  EXPECT_NEAR(l.range.wall_stiffness_nm_per_rad, 152.68, 0.01);
  // Damped critically for the linear spring 14 N m / 9 deg = 89.13 N m/rad it replaces:
  // J = 0.594 + (1.70e-5 + 5.1e-7) 20^2 = 0.601 kg m^2; D = 2 sqrt(89.13 * 0.601) = 14.64.
  EXPECT_NEAR(l.range.wall_damping_nms_per_rad, 14.64, 0.01);
  EXPECT_NEAR(l.torque.motor_nominal_nm, 0.434, 1e-12);
  // min(0.868, 7 / (10 * 0.89) = 0.7865).
  EXPECT_NEAR(l.torque.motor_peak_nm, 7.0 / 8.9, 1e-12);
  EXPECT_NEAR(l.velocity.limit_rad_s, std::numbers::pi, 1e-12);
  EXPECT_NEAR(l.velocity.fault_rad_s, 1.5 * std::numbers::pi, 1e-12);
  // 14 N m at 0.5 pi rad/s over the limit: 8.91 N m s/rad.
  EXPECT_NEAR(l.velocity.brake_damping_nms_per_rad, 14.0 / (0.5 * std::numbers::pi), 1e-9);
  EXPECT_DOUBLE_EQ(l.pressure.max_a_kpa, 600.0);
  EXPECT_DOUBLE_EQ(l.pressure.max_b_kpa, 600.0);
  EXPECT_DOUBLE_EQ(l.pressure.fault_margin_kpa, 60.0);
  EXPECT_DOUBLE_EQ(l.plausibility.pressure_max_kpa, 900.0);
  EXPECT_NO_THROW(validateForJoint(l, j2()));
}

// #16: the profile's rating bounds the default velocity limit too: a profile rated for 60 deg/s
// gets a 60 deg/s limit (fault at 1.5 x 60 = 90 deg/s), not the 180 deg/s default; a rating above
// the default leaves the default.
TEST(SafetyLimits, TheProfilesVelocityRatingBoundsTheDefaultLimit) {
  ProfileSafety slow;
  slow.velocity_limit_max_rad_s = degToRad(60.0);
  const SafetyLimits l = defaultSafetyLimits(j2(), slow);
  EXPECT_NEAR(radToDeg(l.velocity.limit_rad_s), 60.0, 1e-9);
  EXPECT_NEAR(radToDeg(l.velocity.fault_rad_s), 90.0, 1e-9);
  // The brake still reaches the joint torque limit at the fault threshold: 14 / (pi / 6).
  EXPECT_NEAR(l.velocity.brake_damping_nms_per_rad, 14.0 / degToRad(30.0), 1e-9);
  EXPECT_NO_THROW(validateForJoint(l, j2()));
  ProfileSafety fast;
  fast.velocity_limit_max_rad_s = degToRad(400.0);
  EXPECT_NEAR(defaultSafetyLimits(j2(), fast).velocity.limit_rad_s, std::numbers::pi, 1e-12);
}

// The wall's spring (docs/safety.md, "Limits"): it starts with neither force nor stiffness, its
// force and stiffness are continuous where the onset ends, and up to the hard limit, capped at the
// joint torque limit, it stores what the linear spring reaching that limit at the hard limit does.
TEST(SafetyLimits, TheWallStartsSoftAndStoresTheLinearWallsEnergy) {
  const RangeLimits r = defaultSafetyLimits(j2()).range;
  const double k = r.wall_stiffness_nm_per_rad;
  const double d = r.wall_onset_rad;
  EXPECT_EQ(wallSpringTorque(r, 0.0), 0.0);
  EXPECT_EQ(wallSpringTorque(r, -0.01), 0.0);
  EXPECT_EQ(wallSpringTorque(r, std::nan("")), 0.0);
  const double h = 1e-7;
  EXPECT_LT(wallSpringTorque(r, h) / h, 1e-3);  // no stiffness at the wall's start (K h / 2d)
  // 0.05 rad: 152.68 x 0.05^2 / (2 x 0.06981) = 2.734 N m.
  EXPECT_NEAR(wallSpringTorque(r, 0.05), 2.734, 1e-3);
  EXPECT_NEAR(wallSpringTorque(r, d - h), wallSpringTorque(r, d + h), 1e-4);
  const double slope_in = (wallSpringTorque(r, d - h) - wallSpringTorque(r, d - 2 * h)) / h;
  const double slope_out = (wallSpringTorque(r, d + 2 * h) - wallSpringTorque(r, d + h)) / h;
  EXPECT_NEAR(slope_in, k, 1e-3 * k);
  EXPECT_NEAR(slope_out, k, 1e-3 * k);
  // It reaches 14 N m at d/2 + 14/K = 2 deg + 5.254 deg = 7.25 deg, before the hard limit (9 deg).
  const double zone = r.soft_min_rad - r.hard_min_rad;
  EXPECT_NEAR(radToDeg(0.5 * d + 14.0 / k), 7.254, 1e-3);
  EXPECT_GT(wallSpringTorque(r, degToRad(7.3)), 14.0);
  EXPECT_LT(wallSpringTorque(r, degToRad(7.2)), 14.0);
  // Weaker than the linear wall (89.13 N m/rad) up to K d / 2 / (K - 89.13) = 4.80 deg, stronger
  // beyond.
  const double linear = 14.0 / zone;
  EXPECT_LT(wallSpringTorque(r, degToRad(4.75)), linear * degToRad(4.75));
  EXPECT_GT(wallSpringTorque(r, degToRad(4.85)), linear * degToRad(4.85));
  // The energy up to the hard limit, the force capped at 14 N m: the linear wall's 14 x zone / 2.
  const int steps = 100000;
  double energy = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double x = (i + 0.5) * zone / steps;
    energy += std::min(wallSpringTorque(r, x), 14.0) * zone / steps;
  }
  EXPECT_NEAR(energy, 0.5 * 14.0 * zone, 1e-6);
  // Without an onset: the linear spring.
  EXPECT_NEAR(equalEnergyWallStiffness(14.0, zone, 0.0), linear, 1e-12);
  EXPECT_NEAR(equalEnergyWallStiffness(14.0, zone, 1e-9), linear, 1e-6);
  RangeLimits lin = r;
  lin.wall_onset_rad = 0.0;
  lin.wall_stiffness_nm_per_rad = linear;
  EXPECT_NEAR(wallSpringTorque(lin, 0.05), linear * 0.05, 1e-12);
}

TEST(SafetyLimits, AWallOnsetOutsideTheZoneIsRefused) {
  const SafetyLimits good = defaultSafetyLimits(j2());
  for (const double onset : {-0.01, degToRad(9.0), degToRad(20.0), std::nan("")}) {
    SafetyLimits l = good;
    l.range.wall_onset_rad = onset;
    EXPECT_NE(messageOf(l).find("SafetyLimits.range.wall_onset_rad"), std::string::npos) << onset;
  }
  SafetyLimits l = good;
  l.range.wall_onset_rad = 0.0;  // a linear wall is allowed
  EXPECT_NO_THROW(validate(l));
}

TEST(SafetyLimits, ValidateNamesTheField) {
  const SafetyLimits good = defaultSafetyLimits(j2());
  SafetyLimits l = good;
  l.range.soft_min_rad = l.range.hard_min_rad - 0.01;
  EXPECT_NE(messageOf(l).find("SafetyLimits.range.soft_min_rad"), std::string::npos)
      << messageOf(l);
  l = good;
  l.velocity.fault_rad_s = l.velocity.limit_rad_s;
  EXPECT_NE(messageOf(l).find("SafetyLimits.velocity.fault_rad_s"), std::string::npos);
  l = good;
  l.torque.motor_peak_nm = 0.3;
  EXPECT_NE(messageOf(l).find("SafetyLimits.torque.motor_peak_nm"), std::string::npos);
  l = good;
  l.pressure.max_b_kpa = std::nan("");
  EXPECT_NE(messageOf(l).find("SafetyLimits.pressure.max_b_kpa"), std::string::npos);
  l = good;
  l.plausibility.frozen_cycles = 0;
  EXPECT_NE(messageOf(l).find("SafetyLimits.plausibility.frozen_cycles"), std::string::npos);
  l = good;
  l.watchdog.max_bad_exchanges = 0;
  EXPECT_NE(messageOf(l).find("SafetyLimits.watchdog.max_bad_exchanges"), std::string::npos);
  l = good;
  l.safe_state.vent_exhaust_opening = 1.5;
  EXPECT_NE(messageOf(l).find("SafetyLimits.safe_state.vent_exhaust_opening"), std::string::npos);
}

TEST(SafetyLimits, ValidateForJointRejectsLimitsAboveTheRatings) {
  const SafetyLimits good = defaultSafetyLimits(j2());
  SafetyLimits l = good;
  l.torque.motor_peak_nm = 0.85;  // above the gearhead-limited 0.787
  EXPECT_THROW(validateForJoint(l, j2()), std::invalid_argument);
  l = good;
  l.pressure.max_a_kpa = 700.0;
  l.plausibility.pressure_max_kpa = 1000.0;
  EXPECT_NO_THROW(validate(l));
  EXPECT_THROW(validateForJoint(l, j2()), std::invalid_argument);
  l = good;
  l.range.hard_min_rad = j2().params.geometry.range_min_rad - 0.01;
  EXPECT_THROW(validateForJoint(l, j2()), std::invalid_argument);
}

TEST(SafetyLimits, SupervisorConstructorRejectsBadArguments) {
  const SafetyLimits good = defaultSafetyLimits(j2());
  EXPECT_THROW(SafetySupervisor(j2(), good, 0.0), std::invalid_argument);
  EXPECT_THROW(SafetySupervisor(j2(), good, 1e-3, kMaxJoints), std::invalid_argument);
  SafetyLimits l = good;
  l.velocity.filter_cutoff_hz = 600.0;  // above Nyquist at 1 kHz
  EXPECT_THROW(SafetySupervisor(j2(), l, 1e-3), std::invalid_argument);
}

TEST(FaultCodes, EveryCodeHasAUniqueNameAndAMessage) {
  for (std::size_t i = 0; i < kFaultCodeCount; ++i) {
    const auto code = static_cast<FaultCode>(i);
    EXPECT_FALSE(technicalName(code).empty());
    if (code != FaultCode::kNone) {
      EXPECT_GT(clinicianMessage(code).size(), 60U);
    }
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_NE(technicalName(code), technicalName(static_cast<FaultCode>(j)));
  }
  EXPECT_EQ(technicalName(FaultCode::kEmergencyStop), "emergency_stop");
  EXPECT_NE(clinicianMessage(FaultCode::kEmergencyStop).find("Reset"), std::string_view::npos);
}

TEST(FaultCodes, FirstFaultIsTheHighestPriority) {
  EXPECT_EQ(firstFault(0), FaultCode::kNone);
  EXPECT_EQ(firstFault(faultBit(FaultCode::kSensorJump) | faultBit(FaultCode::kEmergencyStop)),
            FaultCode::kEmergencyStop);
  EXPECT_EQ(firstFault(faultBit(FaultCode::kControllerOutput)), FaultCode::kControllerOutput);
  EXPECT_TRUE(cutsMotorAtOnce(FaultCode::kDriveFault));
  EXPECT_FALSE(cutsMotorAtOnce(FaultCode::kEmergencyStop));  // configured: SafeStateParams
  EXPECT_FALSE(cutsMotorAtOnce(FaultCode::kSensorInvalid));
}

TEST(SupervisorStatus, Names) {
  EXPECT_EQ(stateName(SupervisorState::kFault), "fault");
  EXPECT_EQ(requestName(SupervisorRequest::kReset), "reset");
  EXPECT_EQ(phaseName(SafeStatePhase::kVent), "vent");
  EXPECT_EQ(limitName(SafetyLimit::kUnsupervisedJoint), "unsupervised_joint");
}

}  // namespace
}  // namespace hybridarm::core
