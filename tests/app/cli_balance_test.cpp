#include <gtest/gtest.h>

#include <cstdio>

#include "core/control/pressure_allocation.h"
#include "core/model/units.h"
#include "core/profile/device_profile.h"
#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

TEST(BalanceCommand, PrintsThePressuresTheCoreComputes) {
  const auto r = runProcess({HYBRIDARM_CLI, "balance", "--q0", "235", "--load", "robot"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j2 = core::defaultProfile().joints.front();
  const auto p = core::balanceGravity(
      j2.params.pneumatics, 0.0315, {core::degToRad(180.0), core::degToRad(290.0)},
      j2.loads.exoskeleton_with_arm, 9.81, core::degToRad(235.0), 0.0);
  char expected[64];
  std::snprintf(expected, sizeof expected, "pb = %.2f kPa", p.pb_kpa);
  EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pa = 0.00 kPa"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("residual = 0.0000"), std::string::npos) << r.out;
}

TEST(BalanceCommand, OutOfReachIsReportedWithExitCodeOne) {
  const auto r = runProcess(
      {HYBRIDARM_CLI, "balance", "--q0", "285", "--load", "robot", "--cocontraction", "50"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("not balanced"), std::string::npos) << r.out;
}

TEST(BalanceCommand, BadArgumentsAreUsageErrors) {
  const auto range = runProcess({HYBRIDARM_CLI, "balance", "--q0", "300"});
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_NE(range.err.find("outside the joint's range [180, 290] deg"), std::string::npos)
      << range.err;
  const auto load = runProcess({HYBRIDARM_CLI, "balance", "--q0", "235", "--load", "heavy"});
  EXPECT_EQ(load.exit_code, 2);
  const auto missing = runProcess({HYBRIDARM_CLI, "balance"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--q0 is required"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace hybridarm
