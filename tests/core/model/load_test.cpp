#include "core/model/load.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/units.h"
#include "core/profile/device_profile.h"

namespace hybridarm::core {
namespace {

TEST(Gravity, Equation10ByHandForTheExoskeleton) {
  const auto load = defaultProfile().joints.front().loads.exoskeleton;
  // q = 235 deg: sin = -0.819152, cos = -0.573576.
  // 0.882 * 9.81 * (-0.219 * -0.819152 + 0.039 * -0.573576) = 8.65242 * (0.179394 - 0.022369)
  // = 8.65242 * 0.157025 = 1.358646 N m
  EXPECT_NEAR(gravityTorque(load, 9.81, degToRad(235.0)), 1.358646, 1e-5);
}

TEST(Gravity, Equation10ByHandForExoskeletonAndArm) {
  const auto load = defaultProfile().joints.front().loads.exoskeleton_with_arm;
  // 4.354 * 9.81 * (0.283 * 0.819152 - 0.008 * 0.573576) = 42.71274 * 0.2272318 = 9.705676 N m
  EXPECT_NEAR(gravityTorque(load, 9.81, degToRad(235.0)), 9.705676, 1e-5);
}

TEST(Gravity, VanishesWhereTheCentreOfMassIsBelowTheAxis) {
  // -rho1 sin q + rho2 cos q = 0 at tan q = rho2 / rho1.
  const auto load = defaultProfile().joints.front().loads.exoskeleton;
  const double q = std::atan2(load.com_m.y(), load.com_m.x());
  EXPECT_NEAR(gravityTorque(load, 9.81, q), 0.0, 1e-12);
  EXPECT_NEAR(gravityTorque(load, 9.81, q + std::numbers::pi), 0.0, 1e-12);
}

TEST(Gravity, PeakIsMgTimesTheLeverArm) {
  const auto load = defaultProfile().joints.front().loads.exoskeleton;
  double peak = 0.0;
  for (int i = 0; i < 3600; ++i)
    peak = std::max(peak, std::abs(gravityTorque(load, 9.81, degToRad(i / 10.0))));
  EXPECT_NEAR(peak, load.mass_kg * 9.81 * load.com_m.norm(), 1e-4);
}

TEST(LoadInertia, Equation13ByHand) {
  const auto load = defaultProfile().joints.front().loads.exoskeleton_with_arm;
  EXPECT_DOUBLE_EQ(loadInertiaTorque(load, 10.0), 5.94);  // 0.594 * 10
}

}  // namespace
}  // namespace hybridarm::core
