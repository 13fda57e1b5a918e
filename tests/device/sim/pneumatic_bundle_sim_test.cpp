#include "device/sim/pneumatic_bundle_sim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/pam_bundle.h"
#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

const core::PamBundleParams& bundleA() { return test::paperJ2().params.pneumatics.bundle_a; }

TEST(PneumaticBundleSim, RestVolumeIsMusclesPlusTube) {
  // 2 * pi/4 * 0.013^2 * 0.39 + pi/4 * 0.004^2 * 1.0 = 1.0353119e-4 + 1.2566371e-5 = 1.1609756e-4
  // m^3
  const PneumaticBundleSim a(bundleA(), PneumaticSimParams{});
  EXPECT_NEAR(a.volumeM3(0.0), 1.1609756e-4, 1e-11);
}

TEST(PneumaticBundleSim, VolumeGrowsWithContractionAsThePressureTermOfEquation1Requires) {
  // Virtual work: the pressure part of (1), k1 p (Ln - x)(Cmax - x), must equal p dV/dx, so
  // dV/dx = k1 / 1000 (Ln - x)(Cmax - x) with p in Pa. Over the whole stroke of bundle a:
  // 8.61e-3 * (0.39 * 0.156^2 - 0.546 * 0.156^2 / 2 + 0.156^3 / 3) = 3.541107e-5 m^3.
  const PneumaticBundleSim a(bundleA(), PneumaticSimParams{});
  EXPECT_NEAR(a.volumeM3(0.156) - a.volumeM3(0.0), 3.541107e-5, 1e-11);
  for (const double x : {0.0, 0.03, 0.06, 0.12}) {
    const double h = 1e-7;
    const double numeric = (a.volumeM3(x + h) - a.volumeM3(x - h)) / (2 * h);
    EXPECT_NEAR(a.volumeSlopeM2(x), numeric, 1e-9) << x;
    // The force the gauge pressure adds in core::bundleForce is p dV/dx.
    const double p_kpa = 250.0;
    const double added = core::bundleForce(bundleA(), p_kpa, x).force_n -
                         core::bundleForce(bundleA(), 0.0, x).force_n;
    EXPECT_NEAR(added, p_kpa * 1000.0 * a.volumeSlopeM2(x), 1e-9) << x;
  }
  // Beyond Cmax the muscle neither pulls nor grows.
  EXPECT_EQ(a.volumeSlopeM2(0.2), 0.0);
  EXPECT_DOUBLE_EQ(a.volumeM3(0.2), a.volumeM3(0.156));
}

TEST(PneumaticBundleSim, EnergiesAreThePotentialsOfTheBundleForce) {
  // d/dx of the passive potential is -F(p = 0); along p V^n = const the gas energy changes by
  // -(p - p_atm) dV.
  const PneumaticBundleSim a(bundleA(), PneumaticSimParams{});
  const double x = 0.04;
  const double h = 1e-6;
  const double dpassive =
      (a.passiveElasticEnergyJ(x + h) - a.passiveElasticEnergyJ(x - h)) / (2 * h);
  EXPECT_NEAR(dpassive, -core::bundleForce(bundleA(), 0.0, x).force_n, 1e-6);
  const double n = a.polytropicIndex();
  const double p0 = 3.0e5 + a.atmosphericPa();
  const double c = p0 * std::pow(a.volumeM3(x), n);
  auto gas = [&](double xx) { return a.gasEnergyJ(c / std::pow(a.volumeM3(xx), n), xx); };
  const double dgas = (gas(x + h) - gas(x - h)) / (2 * h);
  EXPECT_NEAR(dgas, -(p0 - a.atmosphericPa()) * a.volumeSlopeM2(x), 1e-5);
}

TEST(PneumaticBundleSim, CommandsAreClampedToWhatTheHardwareCanDo) {
  const PneumaticBundleSim a(bundleA(), PneumaticSimParams{});
  core::BundleCommand cmd;
  cmd.inlet_opening = 1.7;
  cmd.exhaust_opening = std::nan("");
  BundleDrive d = a.resolve(cmd);
  EXPECT_EQ(d.inlet_opening, 1.0);
  EXPECT_EQ(d.exhaust_opening, 0.0);
  cmd.mode = core::BundleCommandMode::kPressureSetpoint;
  cmd.pressure_setpoint_kpa = 900.0;  // above the supply and the muscles' 600 kPa
  d = a.resolve(cmd);
  EXPECT_DOUBLE_EQ(d.setpoint_abs_pa, a.supplyAbsPa());
  cmd.pressure_setpoint_kpa = -50.0;  // the node cannot make a vacuum
  EXPECT_DOUBLE_EQ(a.resolve(cmd).setpoint_abs_pa, a.atmosphericPa());
}

TEST(PneumaticBundleSim, WallThicknessMustLeaveABore) {
  PneumaticSimParams p;
  p.volume.muscle_wall_thickness_m = 0.008;  // D / 2
  EXPECT_THROW(PneumaticBundleSim(bundleA(), p), std::invalid_argument);
}

}  // namespace
}  // namespace hybridarm::device
