// The simulated plant's own truth (#20): the patient's arm and the joint's friction may differ
// from the profile, the plant integrates them, the controller never sees them, the record keeps
// them. Hand-computed values from resources/profiles/paper-j2.json's loads (4.1, 4.2).
#include "core/session/plant_truth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/load.h"
#include "core/model/units.h"
#include "core/session/therapy_session.h"

namespace hybridarm {
namespace {

const core::JointProfile& paperJoint() {
  static const core::DeviceProfile profile = core::defaultProfile();
  return profile.drivenJoint();
}

TEST(PlantTruth, TheArmIsTheLoadWithTheArmLessTheExoskeleton) {
  // M = 4.354 - 0.882 = 3.472 kg; rho = (4.354 [0.283, 0.008] - 0.882 [0.219, 0.039]) / 3.472
  //   = [1.039024, 0.000434] / 3.472 = [0.299258, 0.000125] m; J = 0.594 - 0.061 = 0.533 kg m^2.
  const core::LoadParams arm = core::armOf(paperJoint());
  EXPECT_NEAR(arm.mass_kg, 3.472, 1e-12);
  EXPECT_NEAR(arm.com_m.x(), 1.039024 / 3.472, 1e-9);
  EXPECT_NEAR(arm.com_m.y(), 0.000434 / 3.472, 1e-9);
  EXPECT_NEAR(arm.inertia_kgm2, 0.533, 1e-12);
  // And back: the exoskeleton with that arm is the profile's 4.2 load.
  const core::LoadParams sum = core::withArm(paperJoint().loads.exoskeleton, arm);
  const core::LoadParams& wa = paperJoint().loads.exoskeleton_with_arm;
  EXPECT_NEAR(sum.mass_kg, wa.mass_kg, 1e-12);
  EXPECT_NEAR((sum.com_m - wa.com_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(sum.inertia_kgm2, wa.inertia_kgm2, 1e-12);
}

TEST(PlantTruth, NoTruthIsTheProfileItself) {
  const core::DeviceProfile p = core::plantTruthProfile(core::defaultProfile(), {});
  const core::LoadParams& wa = p.drivenJoint().loads.exoskeleton_with_arm;
  EXPECT_EQ(wa.mass_kg, paperJoint().loads.exoskeleton_with_arm.mass_kg);
  EXPECT_EQ(wa.com_m, paperJoint().loads.exoskeleton_with_arm.com_m);
  EXPECT_EQ(p.drivenJoint().params.drive_train.coulomb_friction_nm,
            paperJoint().params.drive_train.coulomb_friction_nm);
}

// #20's mismatched arm: 30 % heavier, its centre of mass 20 % further out, friction 50 % higher.
core::PlantTruth mismatchedArm() {
  const core::LoadParams arm = core::armOf(paperJoint());
  core::PlantTruth t;
  t.arm_mass_kg = 1.3 * arm.mass_kg;
  t.arm_com_m = 1.2 * arm.com_m.norm();
  t.friction_scale = 1.5;
  return t;
}

TEST(PlantTruth, AHeavierArmFurtherOutWeighsAsMuchMoreAsItsMomentSays) {
  const core::DeviceProfile p = core::plantTruthProfile(core::defaultProfile(), mismatchedArm());
  const core::JointProfile& j = p.drivenJoint();
  // M = 0.882 + 1.3 x 3.472 = 5.3956 kg. The arm's inertia, not given, scales as m l^2:
  // 0.533 x 1.3 x 1.2^2 = 0.997776 kg m^2, plus the exoskeleton's 0.061.
  EXPECT_NEAR(j.loads.exoskeleton_with_arm.mass_kg, 5.3956, 1e-12);
  EXPECT_NEAR(j.loads.exoskeleton_with_arm.inertia_kgm2, 0.061 + 0.997776, 1e-9);
  // Gravity (10) is linear in M rho: at any q, Qg = Qg_exo + 1.3 x 1.2 x Qg_arm.
  const core::LoadParams arm = core::armOf(paperJoint());
  for (const double q_deg : {190.0, 235.0, 270.0}) {
    const double q = core::degToRad(q_deg);
    const double expected = core::gravityTorque(paperJoint().loads.exoskeleton, 9.81, q) +
                            1.56 * core::gravityTorque(arm, 9.81, q);
    EXPECT_NEAR(core::gravityTorque(j.loads.exoskeleton_with_arm, 9.81, q), expected, 1e-9)
        << q_deg;
  }
  // Friction (11): Tc 0.36 -> 0.54 N m, N 0.25 -> 0.375 N m s/rad. The exoskeleton alone is not
  // the patient's: unchanged.
  EXPECT_NEAR(j.params.drive_train.coulomb_friction_nm, 0.54, 1e-12);
  EXPECT_NEAR(j.params.drive_train.viscous_friction_nms, 0.375, 1e-12);
  EXPECT_EQ(j.loads.exoskeleton.mass_kg, paperJoint().loads.exoskeleton.mass_kg);
}

TEST(PlantTruth, AnExplicitFrictionWinsOverTheScale) {
  core::PlantTruth t;
  t.friction_scale = 2.0;
  t.coulomb_friction_nm = 0.1;
  const core::DeviceProfile p = core::plantTruthProfile(core::defaultProfile(), t);
  EXPECT_DOUBLE_EQ(p.drivenJoint().params.drive_train.coulomb_friction_nm, 0.1);
  EXPECT_DOUBLE_EQ(p.drivenJoint().params.drive_train.viscous_friction_nms, 0.5);
}

TEST(PlantTruth, AValueOutsideItsRangeIsRefusedByName) {
  const auto refused = [](core::PlantTruth t, const char* field) {
    try {
      (void)core::plantTruthProfile(core::defaultProfile(), t);
      ADD_FAILURE() << field << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(field));
    }
  };
  core::PlantTruth t;
  t.arm_mass_kg = -1.0;
  refused(t, "arm_mass_kg");
  t = {};
  t.arm_com_m = std::numeric_limits<double>::quiet_NaN();
  refused(t, "arm_com_m");
  t = {};
  t.friction_scale = 11.0;
  refused(t, "friction_scale");
  t = {};
  t.viscous_friction_nms = -0.1;
  refused(t, "viscous_friction_nms");
}

core::SessionRequest robotHold(const core::PlantTruth& truth) {
  app::RunRequest r;
  r.mode = app::RunMode::kRobot;
  r.duration_s = 0.5;
  r.qm_rad = core::degToRad(10.0);
  r.plant_truth = truth;
  return app::sessionRequestFor(r, core::defaultProfile(), std::string(core::defaultProfileText()),
                                "built-in");
}

// The plant's gravity is the truth's; the controller's profile is the request's, untouched.
TEST(PlantTruth, TheSimulationWeighsTheTruthsArmAndTheRequestKeepsTheProfile) {
  const core::SessionRequest r = robotHold(mismatchedArm());
  auto plant = app::makeSimulation(r);
  const std::size_t j = plant->jointIndex("J2");
  const core::JointProfile& truth = plant->dynamics(j).profile();
  EXPECT_NEAR(truth.loads.exoskeleton_with_arm.mass_kg, 5.3956, 1e-12);
  EXPECT_NEAR(plant->dynamics(j).load().mass_kg, 5.3956, 1e-12);  // the relaxed arm is carried
  EXPECT_EQ(r.profile.drivenJoint().loads.exoskeleton_with_arm.mass_kg, 4.354);
  const auto params = app::DevicePlantFactory().open(r)->parameters();
  EXPECT_NEAR(params["plant_truth"]["arm_mass_kg"].get<double>(), 1.3 * 3.472, 1e-12);
  EXPECT_NEAR(params["plant_truth"]["arm_com_m"].get<double>(),
              1.2 * core::armOf(paperJoint()).com_m.norm(), 1e-12);
  EXPECT_EQ(params["plant_truth"]["differs_from_profile"],
            (nlohmann::json{"arm_mass_kg", "arm_com_m", "friction_scale"}));
}

TEST(PlantTruth, TheRealDeviceRefusesASimulatedTruth) {
  core::SessionRequest r = robotHold(mismatchedArm());
  r.device = core::DeviceKind::kCan;
  r.clock = core::ClockMode::kRealtime;
  app::DevicePlantFactory factory;
  try {
    (void)core::TherapySession::open(r, factory);
    ADD_FAILURE() << "the real device took a simulated arm";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("simulated devices"));
  }
}

}  // namespace
}  // namespace hybridarm
