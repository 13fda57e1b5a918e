// The regularised friction does not chatter at q' = 0: a joint released where the net torque is
// below Tc creeps smoothly towards equilibrium, its velocity never changing sign, at the velocity
// at which tanh(q'/band) Tc balances the net torque.

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/load.h"
#include "core/model/pneumatic_drive.h"
#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

/// Net static torque on the exoskeleton at 0 kPa: Qp (3) of the muscles' passive elasticity minus
/// the torque Qg (10) that gravity demands.
double staticTorque(double q_rad) {
  const auto& j = test::paperJ2();
  const auto& p = j.params;
  return core::pneumaticTorque(p.pneumatics, p.geometry.pulley_radius_m,
                               {p.geometry.bundle_q_min_rad, p.geometry.bundle_q_max_rad}, 0.0, 0.0,
                               q_rad)
             .torque_nm -
         core::gravityTorque(j.loads.exoskeleton, test::paperProfile().gravity_m_s2, q_rad);
}

TEST(Friction, SubCoulombTorqueCreepsWithoutChatter) {
  // The passive muscles (Qp = 1.63 N m at 190 deg, 0.90 at 235 deg) balance the exoskeleton's
  // gravity (Qg = 0.00 N m at 190 deg, 1.36 at 235 deg) at one angle in between; bisect for it.
  double lo = core::degToRad(190.0);
  double hi = core::degToRad(235.0);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (staticTorque(mid) > 0.0 ? lo : hi) = mid;
  }
  const double q_eq = 0.5 * (lo + hi);
  // Start 3 deg above it, where the net torque is well below Tc = 0.36 N m. The (sticking) real
  // joint would stay; the regularised one creeps at the v where Tc tanh(v / 0.005) balances it.
  const double q0 = q_eq + core::degToRad(3.0);
  const double qp0 = staticTorque(q0);
  ASSERT_LT(qp0, 0.0);
  ASSERT_GT(qp0, -0.5 * 0.36);
  SimulatedPlant plant(test::paperProfile());
  plant.setJointState(0, {q0, 0.0, 0.0, 0.0});
  const core::CommandFrame cmd = test::closedCommand();
  core::SensorFrame f;
  double max_speed = 0.0;
  for (int k = 0; k < 5000; ++k) {
    plant.write(cmd);
    plant.read(f);
    const double qd = f.truth[0].qd_rad_s;
    ASSERT_LE(qd, 0.0) << "velocity changed sign at step " << k;  // creeps towards q_eq < q0
    max_speed = std::max(max_speed, std::abs(qd));
  }
  // The creep speed from the balance at the start, band atanh(|Q| / Tc) (viscous part < 1e-3 Tc).
  const double creep = 0.005 * std::atanh(std::abs(qp0) / 0.36);
  EXPECT_NEAR(max_speed, creep, 0.05 * creep);
  EXPECT_LT(f.truth[0].q_rad, q0);
  EXPECT_GT(f.truth[0].q_rad, q_eq);
}

TEST(Friction, ReleasedArmComesToRestWithoutLimitCycle) {
  // The arm released off balance swings, loses its energy to friction and settles; near rest the
  // velocity decays instead of oscillating around 0 at the integrator's step.
  SimulatedPlant plant(test::paperProfile());
  plant.setLoad(0, LoadChoice::kExoskeletonWithArm);
  plant.setJointState(0, {core::degToRad(235.0), 0.0, 100.0, 400.0});
  const core::CommandFrame cmd = test::closedCommand();
  core::SensorFrame f;
  int sign_changes_last_second = 0;
  double previous = 0.0;
  for (int k = 0; k < 20000; ++k) {
    plant.write(cmd);
    plant.read(f);
    const double qd = f.truth[0].qd_rad_s;
    if (k >= 19000 && qd * previous < 0.0) ++sign_changes_last_second;
    previous = qd;
  }
  EXPECT_EQ(sign_changes_last_second, 0);
  EXPECT_LT(std::abs(f.truth[0].qd_rad_s), 0.01);
}

}  // namespace
}  // namespace hybridarm::device
