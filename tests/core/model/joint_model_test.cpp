#include "core/model/joint_model.h"

#include <gtest/gtest.h>

#include "core/model/units.h"
#include "core/profile/device_profile.h"

namespace hybridarm::core {
namespace {

TEST(JointModel, Equation9IsTheSumOfItsParts) {
  const auto p = defaultProfile().joints.front();
  EvaluationConditions c;
  c.gear_ratio = 20.0;
  c.c = 0.89;
  c.mounting = {degToRad(180.0), degToRad(290.0)};
  const JointKinematics k{degToRad(250.0), 1.5, -12.0};
  const auto r = resistanceTorque(p.params, p.loads.exoskeleton, c, k);
  EXPECT_DOUBLE_EQ(r.total_nm,
                   r.motor_inertia_nm + r.load_inertia_nm + r.friction_nm + r.gravity_nm);
  EXPECT_DOUBLE_EQ(r.load_inertia_nm, 0.061 * -12.0);
  EXPECT_DOUBLE_EQ(r.friction_nm, 0.25 * 1.5 + 0.36);
}

TEST(JointModel, AtRestAtTheCentreByHand) {
  // q = 235 deg, q' = q'' = 0, robot-in-charge load, pa = 300 kPa, pb = 0, mounting 235 +/- 40 deg:
  // x = 0.0315 * 40 deg = 0.0219911 m. Pa = (603 + 2583) * 0.3680089 * 0.1340089 = 157.12219 N;
  // Pb = 1245 * 0.1340089 * 0.3680089 = 61.39897 N; Qp = (61.39897 - 157.12219) * 0.0315 =
  // -3.015281. Qr = Qg = 9.705676 (load_test). Qe = 9.705676 + 3.015281 = 12.720958 N m. Qm
  // = 12.720958 / 0.89 / 20 = 0.714661 N m.
  const auto p = defaultProfile().joints.front();
  EvaluationConditions c;
  c.gear_ratio = 20.0;
  c.c = 1.0 / 0.89;
  c.mounting = {degToRad(195.0), degToRad(275.0)};
  c.pa_kpa = 300.0;
  const auto t =
      evaluateJoint(p.params, p.loads.exoskeleton_with_arm, c, {degToRad(235.0), 0.0, 0.0});
  EXPECT_NEAR(t.pneumatic.torque_nm, -3.015281, 1e-5);
  EXPECT_NEAR(t.resistance.total_nm, 9.705676, 1e-5);
  EXPECT_NEAR(t.net_nm, 12.720958, 1e-5);
  EXPECT_NEAR(t.motor_nm, 0.714661, 1e-6);
}

}  // namespace
}  // namespace hybridarm::core
