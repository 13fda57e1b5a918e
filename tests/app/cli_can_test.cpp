// `hybridarm-cli can load|decode` and `run --can-log` (issue #7 §6).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "device/can/canopen/project_dbc.h"
#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

class CanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hybridarm-can-cli-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CanDbc, TheCompiledInDbcIsTheResourceFile) {
  EXPECT_EQ(std::string(device::can::projectDbcText()),
            slurp(std::filesystem::path(HYBRIDARM_SOURCE_DIR) / "resources/can/hybridarm.dbc"));
}

TEST_F(CanCli, LoadOfTheDefaultProfileAndARefusedSlowBus) {
  const auto r = runProcess({HYBRIDARM_CLI, "can", "load"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("can0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("% of 1000 kbit/s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SYNC"), std::string::npos) << r.out;

  // The same profile at 500 kbit/s carries the same PDOs at 1 kHz over twice the load: refused.
  std::string profile =
      slurp(std::filesystem::path(HYBRIDARM_SOURCE_DIR) / "resources/profiles/paper-j2.json");
  const auto at = profile.find("1000000");
  ASSERT_NE(at, std::string::npos) << "the default profile's bitrate";
  profile.replace(at, 7, "500000");
  const auto slow = dir_ / "slow.json";
  std::ofstream(slow) << profile;
  const auto refused = runProcess({HYBRIDARM_CLI, "can", "load", "--profile", slow.string()});
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.err.find("can.bitrate_bit_s"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("limit 80 %"), std::string::npos) << refused.err;
}

TEST_F(CanCli, ARecordedEmulatedSessionDecodesWithTheProjectsDbc) {
  const auto log = dir_ / "bus.log";
  const auto db = dir_ / "s.sqlite";
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--plant", "can-emulated", "--mode", "robot",
                             "--duration", "1", "--qm", "10", "--omega-max", "2", "--can-log",
                             log.string(), "--db", db.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dropped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", 0 dropped"), std::string::npos) << r.out;
  // Every line is candump's log format.
  std::istringstream lines(slurp(log));
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    ++n;
    ASSERT_EQ(line.front(), '(') << line;
    ASSERT_NE(line.find(") emulated "), std::string::npos) << line;
    ASSERT_NE(line.find('#'), std::string::npos) << line;
  }
  EXPECT_GT(n, 1000U * 5) << "SYNC, RPDOs and TPDOs of 1000 cycles, and the start-up";

  const auto summary = runProcess({HYBRIDARM_CLI, "can", "decode", log.string(), "--summary"});
  ASSERT_EQ(summary.exit_code, 0) << summary.err;
  EXPECT_NE(summary.out.find(std::to_string(n) + " frames"), std::string::npos) << summary.out;
  EXPECT_NE(summary.out.find("SYNC"), std::string::npos) << summary.out;
  const auto each = runProcess({HYBRIDARM_CLI, "can", "decode", log.string()});
  ASSERT_EQ(each.exit_code, 0) << each.err;
  EXPECT_NE(each.out.find("kPa"), std::string::npos) << "pressures decoded with their unit";

  // The session says where its capture is.
  const auto show = runProcess({HYBRIDARM_CLI, "sessions", "show", "1", "--db", db.string()});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("raw CAN traffic"), std::string::npos) << show.out;
}

TEST_F(CanCli, BadCapturesAndOptionsAreRefusedClearly) {
  const auto bad = dir_ / "bad.log";
  std::ofstream(bad) << "(1.000000) can0 123#00\nthis is not candump\n";
  const auto r = runProcess({HYBRIDARM_CLI, "can", "decode", bad.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
  EXPECT_EQ(runProcess({HYBRIDARM_CLI, "can", "decode", (dir_ / "missing.log").string()}).exit_code,
            2);
  EXPECT_EQ(runProcess({HYBRIDARM_CLI, "can", "frobnicate"}).exit_code, 2);
  const auto simlog =
      runProcess({HYBRIDARM_CLI, "run", "--duration", "1", "--can-log", (dir_ / "x.log").string()});
  EXPECT_EQ(simlog.exit_code, 2);
  EXPECT_NE(simlog.err.find("--can-log needs --plant can-emulated or can"), std::string::npos)
      << simlog.err;
}

}  // namespace
}  // namespace hybridarm
