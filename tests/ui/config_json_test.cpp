#include "ui/config_json.h"

#include <gtest/gtest.h>

#include "core/profile/device_profile.h"

namespace hybridarm::ui {
namespace {

TEST(ConfigJson, EveryFieldHasAStableName) {
  const auto values = flattenConfig(core::ControllerConfig{});
  EXPECT_EQ(values.front().name, "controller.mode");
  EXPECT_EQ(values.front().json, "\"patient_in_charge\"");
  for (const auto& v : values) EXPECT_EQ(v.name.rfind("controller.", 0), 0U) << v.name;
}

TEST(ConfigJson, DiffListsOnlyTheChangedFieldsWithOldAndNewValues) {
  core::ControllerConfig a = defaultConfigFor(core::ControlMode::kAssistResist);
  core::ControllerConfig b = a;
  b.mode = core::ControlMode::kRobotInCharge;
  b.stiffness_nm_per_rad = 250.0;
  const auto changes = diffConfigs(a, b);
  ASSERT_EQ(changes.size(), 2U);
  EXPECT_EQ(changes[0].name, "controller.mode");
  EXPECT_EQ(changes[0].old_json, "\"assist_resist\"");
  EXPECT_EQ(changes[0].new_json, "\"robot_in_charge\"");
  EXPECT_EQ(changes[1].name, "controller.stiffness_nm_per_rad");
  EXPECT_EQ(changes[1].old_json, "20");
  EXPECT_EQ(changes[1].new_json, "250");
  EXPECT_TRUE(diffConfigs(a, a).empty());
}

TEST(ConfigJson, TheWholeConfigIsOneJsonObject) {
  const std::string json = configJson(defaultConfigFor(core::ControlMode::kRobotInCharge));
  EXPECT_EQ(json.front(), '{');
  EXPECT_NE(json.find("\"controller.stiffness_nm_per_rad\":300"), std::string::npos) << json;
  EXPECT_NE(json.find("\"controller.use_arm_load\":false"), std::string::npos) << json;
}

TEST(ConfigJson, DefaultSettingsOfEveryModeAreAccepted) {
  const core::DeviceProfile profile = core::defaultProfile();
  for (const auto m : {core::ControlMode::kPatientInCharge, core::ControlMode::kRobotInCharge,
                       core::ControlMode::kAssistResist}) {
    EXPECT_FALSE(
        core::checkControllerConfig(defaultConfigFor(m), *profile.findJoint("J2")).has_value());
  }
}

}  // namespace
}  // namespace hybridarm::ui
