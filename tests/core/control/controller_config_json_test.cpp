#include "core/control/controller_config_json.h"

#include <gtest/gtest.h>

#include <limits>

#include <nlohmann/json.hpp>

#include "core/profile/device_profile.h"

namespace hybridarm::core {
namespace {

TEST(ConfigJson, EveryFieldHasAStableName) {
  const auto values = flattenConfig(core::ControllerConfig{});
  EXPECT_EQ(values.front().name, "controller.mode");
  EXPECT_EQ(values.front().json, "\"patient_in_charge\"");
  for (const auto& v : values) EXPECT_EQ(v.name.rfind("controller.", 0), 0U) << v.name;
}

TEST(ConfigJson, DiffListsOnlyTheChangedFieldsWithOldAndNewValues) {
  core::ControllerConfig a;
  a.mode = core::ControlMode::kAssistResist;
  a.stiffness_nm_per_rad = 20.0;
  core::ControllerConfig b = a;
  b.mode = core::ControlMode::kRobotInCharge;
  b.stiffness_nm_per_rad = 250.0;
  const auto changes = diffConfigs(a, b);
  ASSERT_EQ(changes.size(), 2U);
  EXPECT_EQ(changes[0].name, "controller.mode");
  EXPECT_EQ(changes[0].old_json, "\"assist_resist\"");
  EXPECT_EQ(changes[0].new_json, "\"robot_in_charge\"");
  EXPECT_EQ(changes[1].name, "controller.stiffness_nm_per_rad");
  EXPECT_EQ(changes[1].old_json, "20.0");
  EXPECT_EQ(changes[1].new_json, "250.0");
  EXPECT_TRUE(diffConfigs(a, a).empty());
}

TEST(ConfigJson, TheWholeConfigIsOneJsonObject) {
  core::ControllerConfig c;
  c.mode = core::ControlMode::kRobotInCharge;
  c.stiffness_nm_per_rad = 300.0;
  const nlohmann::json j = controllerConfigJson(c);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), flattenConfig(c).size());
  EXPECT_EQ(j["controller.mode"], "robot_in_charge");
  EXPECT_EQ(j["controller.stiffness_nm_per_rad"], 300.0);
  EXPECT_EQ(j["controller.use_arm_load"], false);
}

// A value JSON cannot hold is recorded as null, not as text that no reader expects.
TEST(ConfigJson, ANonFiniteNumberIsNull) {
  core::ControllerConfig c;
  c.stiffness_nm_per_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(controllerConfigJson(c)["controller.stiffness_nm_per_rad"].is_null());
}

}  // namespace
}  // namespace hybridarm::core
