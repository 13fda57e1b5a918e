#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

TEST(RunCommand, PassiveSessionOnTheSimulationClock) {
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--plant", "sim", "--mode", "passive", "--duration", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2000 cycles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("interaction torque Qh (simulated)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("supervisor: final state passive"), std::string::npos) << r.out;
}

TEST(RunCommand, RobotInChargeFiguresAsJson) {
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "7", "--velocity-limit", "6.5",
                             "--json", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cycles"], 7000);
  EXPECT_LE(j["rms_tracking_error_deg"].get<double>(), 1.0);
  EXPECT_LE(j["peak_motor_torque_nm"].get<double>(), 0.7866);
  EXPECT_EQ(j["faults"], 0);
  EXPECT_EQ(j["final_state"], "running");
}

TEST(RunCommand, ASweepFasterThanTheVelocityLimitIsRefused) {
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "7"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exceeds the supervisor's joint-velocity limit"), std::string::npos) << r.err;
}

TEST(RunCommand, BadArgumentsAreUsageErrors) {
  const auto mode = runProcess({HYBRIDARM_CLI, "run", "--mode", "fast", "--duration", "1"});
  EXPECT_EQ(mode.exit_code, 2);
  EXPECT_NE(mode.err.find("'fast' is not one of passive, patient, robot, assist"), std::string::npos) << mode.err;
  const auto duration = runProcess({HYBRIDARM_CLI, "run", "--duration", "-1"});
  EXPECT_EQ(duration.exit_code, 2);
  EXPECT_NE(duration.err.find("--duration must lie in"), std::string::npos) << duration.err;
  const auto plant = runProcess({HYBRIDARM_CLI, "run", "--plant", "can", "--duration", "1"});
  EXPECT_EQ(plant.exit_code, 2);
  EXPECT_NE(plant.err.find("'can' is not available"), std::string::npos) << plant.err;
  const auto kd = runProcess({HYBRIDARM_CLI, "run", "--mode", "patient", "--kd", "50", "--duration", "1"});
  EXPECT_EQ(kd.exit_code, 2);
  EXPECT_NE(kd.err.find("stiffness Kd = 50"), std::string::npos) << kd.err;
}

}  // namespace
}  // namespace hybridarm
