#include "core/model/pam_bundle.h"

#include <gtest/gtest.h>

#include "core/model/pneumatic_drive.h"
#include "core/model/units.h"
#include "core/profile/device_profile.h"

namespace hybridarm::core {
namespace {

PneumaticDriveParams paperDrive() { return defaultProfile().joints.front().params.pneumatics; }

TEST(PamBundle, Equation1ByHand) {
  // Bundle a, pa = 10 kPa, contraction x = 0.03 m:
  // (603 + 8.61*10)(0.390 - 0.03)(0.156 - 0.03) = 689.1 * 0.36 * 0.126 = 31.257576 N
  const auto f = bundleForce(paperDrive().bundle_a, 10.0, 0.03);
  EXPECT_NEAR(f.force_n, 31.257576, 1e-6);
  EXPECT_EQ(f.validity, BundleValidity::kValid);
}

TEST(PamBundle, Equation2ByHand) {
  // Bundle b, pb = 300 kPa, x = 0.02 m:
  // (1245 + 17.43*300)(0.156 - 0.02)(0.390 - 0.02) = 6474 * 0.136 * 0.37 = 325.77 N
  const auto f = bundleForce(paperDrive().bundle_b, 300.0, 0.02);
  EXPECT_NEAR(f.force_n, 325.77168, 1e-4);
}

TEST(PamBundle, ForceVanishesAtMaximumContraction) {
  const auto b = paperDrive().bundle_a;
  EXPECT_NEAR(bundleForce(b, 500.0, b.max_contraction_m).force_n, 0.0, 1e-12);
}

TEST(PamBundle, BeyondMaximumContractionTheMuscleDoesNotPush) {
  const auto b = paperDrive().bundle_a;
  const auto f = bundleForce(b, 300.0, b.max_contraction_m + 0.01);
  EXPECT_EQ(f.force_n, 0.0);
  EXPECT_EQ(f.validity, BundleValidity::kBeyondMaxContraction);
}

TEST(PamBundle, StretchBeyondRestIsClampedToFullExtension) {
  const auto b = paperDrive().bundle_b;
  const auto clamped = bundleForce(b, 100.0, -0.02);
  EXPECT_EQ(clamped.validity, BundleValidity::kStretchedBeyondRest);
  EXPECT_DOUBLE_EQ(clamped.force_n, bundleForce(b, 100.0, 0.0).force_n);
}

TEST(PamBundle, VacuumIsClampedToZeroGauge) {
  const auto b = paperDrive().bundle_a;
  const auto f = bundleForce(b, -50.0, 0.03);
  EXPECT_EQ(f.validity, BundleValidity::kNegativePressure);
  EXPECT_DOUBLE_EQ(f.force_n, bundleForce(b, 0.0, 0.03).force_n);
}

TEST(PamBundle, ForceGrowsWithPressureAndFallsWithContraction) {
  const auto b = paperDrive().bundle_b;
  EXPECT_GT(bundleForce(b, 200.0, 0.03).force_n, bundleForce(b, 100.0, 0.03).force_n);
  EXPECT_GT(bundleForce(b, 200.0, 0.02).force_n, bundleForce(b, 200.0, 0.04).force_n);
}

TEST(PneumaticTorque, Equation3ByHandAtTheCentreOfThePaperMotion) {
  // q = q0 = 235 deg, mounting q0 +/- 55 deg: both contractions r * 55 deg = 0.0315 * 0.959931 =
  // 0.0302378 m. Pa = 689.1 * 0.3597622 * 0.1257622 = 31.1777 N; Pb = 1245 * 0.1257622 * 0.3597622
  // = 56.3292 N; Qp = (56.3292 - 31.1777) * 0.0315 = 0.792272 N m.
  const BundleMounting m{degToRad(180.0), degToRad(290.0)};
  const auto t = pneumaticTorque(paperDrive(), 0.0315, m, 10.0, 0.0, degToRad(235.0));
  EXPECT_NEAR(t.force_a_n, 31.1777, 1e-3);
  EXPECT_NEAR(t.force_b_n, 56.3292, 1e-3);
  EXPECT_NEAR(t.torque_nm, 0.792272, 1e-5);
  EXPECT_TRUE(t.valid());
}

TEST(PneumaticTorque, IsARestoringSpring) {
  // Both bundles make Qp fall as q rises: dQp/dq < 0 everywhere inside the mounted range.
  const BundleMounting m{degToRad(180.0), degToRad(290.0)};
  double previous = pneumaticTorque(paperDrive(), 0.0315, m, 200.0, 200.0, m.q_min_rad).torque_nm;
  for (double deg = 181.0; deg <= 290.0; deg += 1.0) {
    const double qp =
        pneumaticTorque(paperDrive(), 0.0315, m, 200.0, 200.0, degToRad(deg)).torque_nm;
    EXPECT_LT(qp, previous) << deg;
    previous = qp;
  }
}

TEST(PneumaticTorque, AngleOutsideTheMountedRangeIsFlagged) {
  const BundleMounting m{degToRad(180.0), degToRad(290.0)};
  const auto t = pneumaticTorque(paperDrive(), 0.0315, m, 10.0, 10.0, degToRad(295.0));
  EXPECT_EQ(t.validity_a, BundleValidity::kStretchedBeyondRest);
  EXPECT_FALSE(t.valid());
}

}  // namespace
}  // namespace hybridarm::core
