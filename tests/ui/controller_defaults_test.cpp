#include "ui/controller_defaults.h"

#include <gtest/gtest.h>

#include "core/profile/device_profile.h"

namespace hybridarm::ui {
namespace {

TEST(ControllerDefaults, DefaultSettingsOfEveryModeAreAccepted) {
  const core::DeviceProfile profile = core::defaultProfile();
  for (const auto m : {core::ControlMode::kPatientInCharge, core::ControlMode::kRobotInCharge,
                       core::ControlMode::kAssistResist}) {
    EXPECT_FALSE(
        core::checkControllerConfig(defaultConfigFor(m), profile.drivenJoint()).has_value());
  }
}

}  // namespace
}  // namespace hybridarm::ui
