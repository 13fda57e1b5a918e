#include "core/control/pressure_allocation.h"

#include <gtest/gtest.h>

#include "core/model/units.h"
#include "core/profile/device_profile.h"

namespace hybridarm::core {
namespace {

class Allocation : public ::testing::Test {
 protected:
  JointProfile j2_ = defaultProfile().joints.front();
  const PneumaticDriveParams& drive() const { return j2_.params.pneumatics; }
  double r() const { return j2_.params.geometry.pulley_radius_m; }
  BundleMounting mount() const {
    return {j2_.params.geometry.bundle_q_min_rad, j2_.params.geometry.bundle_q_max_rad};
  }
};

TEST_F(Allocation, SensitivityReproducesEquation3) {
  const double q = degToRad(250.0);
  const auto s = pneumaticSensitivity(drive(), r(), mount(), q);
  const double expected = pneumaticTorque(drive(), r(), mount(), 120.0, 45.0, q).torque_nm;
  EXPECT_NEAR(s.qp0_nm + s.sb_nm_per_kpa * 45.0 - s.sa_nm_per_kpa * 120.0, expected, 1e-12);
}

TEST_F(Allocation, InvertsEquation3WithTheCocontractionOnTheLessLoadedBundle) {
  for (double deg : {190.0, 235.0, 280.0}) {
    const double q = degToRad(deg);
    // The reachable interval at this angle with 30 kPa co-contraction: a at its maximum or b.
    const double lo = pneumaticTorque(drive(), r(), mount(), 600.0, 30.0, q).torque_nm;
    const double hi = pneumaticTorque(drive(), r(), mount(), 30.0, 600.0, q).torque_nm;
    for (double share : {0.05, 0.5, 0.95}) {
      const double wanted = lo + share * (hi - lo);
      const auto p = allocatePressures(drive(), r(), mount(), q, wanted, 30.0);
      ASSERT_FALSE(p.saturated);
      EXPECT_NEAR(pneumaticTorque(drive(), r(), mount(), p.pa_kpa, p.pb_kpa, q).torque_nm, wanted,
                  1e-9);
      EXPECT_NEAR(std::min(p.pa_kpa, p.pb_kpa), 30.0, 1e-9) << deg << " " << wanted;
      EXPECT_GE(std::max(p.pa_kpa, p.pb_kpa), 30.0);
    }
  }
}

TEST_F(Allocation, SaturatesAtTheMaximumPressure) {
  const auto p = allocatePressures(drive(), r(), mount(), degToRad(235.0), 100.0, 0.0);
  EXPECT_TRUE(p.saturated);
  EXPECT_DOUBLE_EQ(p.pb_kpa, 600.0);
  EXPECT_LT(p.qp_nm, 100.0);
}

TEST_F(Allocation, GravityBalanceForTheArmAt235Degrees) {
  // Qg(235 deg) = 9.705676 N m (tests/core/model/load_test.cpp): bundle b must carry it,
  // pressurising a would pull the wrong way (docs/model.md, the paper's 4.2 configuration).
  const auto p = balanceGravity(drive(), r(), mount(), j2_.loads.exoskeleton_with_arm, 9.81,
                                degToRad(235.0), 0.0);
  EXPECT_NEAR(p.qp_nm, 9.705676, 1e-5);
  EXPECT_DOUBLE_EQ(p.pa_kpa, 0.0);
  EXPECT_GT(p.pb_kpa, 0.0);
  EXPECT_LT(p.pb_kpa, 600.0);
}

TEST_F(Allocation, StiffnessGrowsWithCocontraction) {
  const double q = degToRad(235.0);
  const double soft = pneumaticStiffness(drive(), r(), mount(), 0.0, 0.0, q);
  const double stiff = pneumaticStiffness(drive(), r(), mount(), 300.0, 300.0, q);
  EXPECT_GT(soft, 0.0);  // a restoring spring even at 0 kPa (the k0 terms)
  EXPECT_GT(stiff, 3.0 * soft);
}

}  // namespace
}  // namespace hybridarm::core
