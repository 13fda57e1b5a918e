// `hybridarm-cli identify` (#20): the load of a recorded robot-in-charge sweep with a relaxed arm
// whose weight and friction the controller does not know (the plant's truth), identified from
// the record alone, and the sessions it must refuse.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/session/plant_truth.h"
#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

class IdentifyCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hybridarm_identify_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::filesystem::permissions(dir_, std::filesystem::perms::owner_all);
    db_ = (dir_ / "s.sqlite").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Records `hybridarm-cli run ARGS... --db`, then identifies that session (its number `id`).
  nlohmann::json recordAndIdentify(std::vector<std::string> run, int id, int expected_exit) {
    run.insert(run.begin(), {HYBRIDARM_CLI, "run", "--duration", "7", "--velocity-limit", "6.5"});
    run.insert(run.end(), {"--db", db_});
    const auto recorded = runProcess(run);
    EXPECT_EQ(recorded.exit_code, 0) << recorded.err;
    const auto r = runProcess(
        {HYBRIDARM_CLI, "identify", "--db", db_, "--session", std::to_string(id), "--json"});
    EXPECT_EQ(r.exit_code, expected_exit) << r.err;
    return nlohmann::json::parse(r.out);
  }

  std::filesystem::path dir_;
  std::string db_;
};

TEST_F(IdentifyCommand, FindsTheHiddenArmAndFrictionOfARecordedSweep) {
  // The arm 5 % heavier than the profile's 3.472 kg, the friction 1.5 times Table 1's.
  const auto j = recordAndIdentify(
      {"--mode", "robot", "--arm-mass-kg", "3.6456", "--friction-scale", "1.5"}, 1, 0);
  core::PlantTruth truth;
  truth.arm_mass_kg = 3.6456;
  truth.friction_scale = 1.5;
  const core::JointProfile hidden =
      core::plantTruthProfile(core::defaultProfile(), truth).drivenJoint();
  const core::LoadParams& wa = hidden.loads.exoskeleton_with_arm;
  ASSERT_TRUE(j["accepted"].get<bool>()) << j.dump(2);
  // M g |rho| = 9.81 x |0.882 [0.219, 0.039] + 3.6456 [0.29926, 0.000125]| = 12.602 N m.
  const double moment = 9.81 * wa.mass_kg * wa.com_m.norm();
  EXPECT_NEAR(j["gravity_moment_nm"]["value"].get<double>(), moment, 0.01 * moment);
  EXPECT_NEAR(j["inertia_kgm2"]["value"].get<double>(), wa.inertia_kgm2, 0.03 * wa.inertia_kgm2);
  EXPECT_NEAR(j["coulomb_nm"]["value"].get<double>(), 0.54, 0.1 * 0.54);
  // The relaxed arm's own viscosity (0.1 N m s/rad, device/sim/human_model.h) is in N.
  EXPECT_NEAR(j["viscous_nms"]["value"].get<double>(), 0.375 + 0.1, 0.1 * 0.475);
  // The profile's numbers are reported beside, and are not what was found.
  EXPECT_GT(std::abs(j["gravity_moment_nm"]["value"].get<double>() -
                     j["profile"]["gravity_moment_nm"].get<double>()),
            0.3);
}

TEST_F(IdentifyCommand, APatientWhoMovesOnTheirOwnIsRefused) {
  const auto j = recordAndIdentify({"--mode", "robot", "--patient", "active"}, 1, 1);
  EXPECT_FALSE(j["accepted"].get<bool>());
  EXPECT_NE(j["refusal"].get<std::string>().find("was the patient relaxed"), std::string::npos)
      << j.dump(2);
}

TEST_F(IdentifyCommand, ASmallMotionIsRefusedWithItsRange) {
  const auto j = recordAndIdentify({"--mode", "robot", "--qm", "5"}, 1, 1);
  EXPECT_NE(j["refusal"].get<std::string>().find("too small a range of motion"), std::string::npos)
      << j.dump(2);
}

TEST_F(IdentifyCommand, AMissingSessionIsAnError) {
  const auto r = runProcess({HYBRIDARM_CLI, "identify", "--db", db_, "--session", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no session database"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hybridarm
