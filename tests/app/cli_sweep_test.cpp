#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

namespace fs = std::filesystem;
using test::runProcess;

TEST(SweepCommand, GearRatioSweepWritesOneRowPerValue) {
  const auto csv =
      fs::temp_directory_path() / ("hybridarm-sweep-" + std::to_string(::getpid()) + ".csv");
  const auto r = runProcess({HYBRIDARM_CLI, "sweep", "--param", "n", "--from", "10", "--to", "90",
                             "--steps", "5", "--out", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("n,peak Qh [N m],peak Qe [N m],peak Qm [N m]", 0), 0u) << header;
  std::vector<double> peak_qh;
  for (std::string line; std::getline(in, line);)
    peak_qh.push_back(std::stod(line.substr(line.find(',') + 1)));
  fs::remove(csv);
  ASSERT_EQ(peak_qh.size(), 5u);
  EXPECT_LT(peak_qh.front(), peak_qh.back());  // reflected inertia grows with n^2 (12)
}

TEST(SweepCommand, RobotModePressureSweepInDegreesAndKpa) {
  const auto r = runProcess({HYBRIDARM_CLI, "sweep", "--param", "qm", "--from", "10", "--to", "40",
                             "--steps", "4", "--mode", "robot"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("qm [deg]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("robot in charge"), std::string::npos) << r.out;
}

struct BadSweep {
  std::vector<std::string> args;
  std::string message;
};

class SweepCommandErrors : public ::testing::TestWithParam<BadSweep> {};

TEST_P(SweepCommandErrors, ExitCodeTwoWithAClearMessage) {
  std::vector<std::string> argv{HYBRIDARM_CLI, "sweep"};
  argv.insert(argv.end(), GetParam().args.begin(), GetParam().args.end());
  const auto r = runProcess(argv);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SweepCommandErrors,
    ::testing::Values(
        BadSweep{{"--param", "gear", "--from", "1", "--to", "2", "--steps", "3"},
                 "unknown parameter 'gear'"},
        BadSweep{{"--param", "pa", "--from", "200", "--to", "100", "--steps", "3"},
                 "--from must not be greater"},
        BadSweep{{"--param", "pa", "--from", "0", "--to", "100", "--steps", "1"},
                 "--steps must be at least 2"},
        BadSweep{{"--param", "pa", "--from", "x", "--to", "100", "--steps", "3"},
                 "'x' is not a number"},
        BadSweep{{"--param", "pa", "--from", "0", "--to", "100", "--steps", "3", "--mode", "fast"},
                 "'fast' is not one of patient, robot"},
        BadSweep{{"--param", "pa", "--from", "0", "--to", "100", "--steps", "3", "--out",
                  "/nonexistent/dir/x.csv"},
                 "cannot open '/nonexistent/dir/x.csv'"},
        BadSweep{{"--from", "0", "--to", "100", "--steps", "3"}, "--param NAME is required"},
        BadSweep{{"--param", "pa", "--from", "0", "--to", "100", "--steps", "3", "--bogus"},
                 "Unknown option 'bogus'"}));

}  // namespace
}  // namespace hybridarm
