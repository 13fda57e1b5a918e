#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/version.h"
#include "tests/support/run_process.h"

// The GUI executable, started as a user would (offscreen, or with no display at all).
namespace hybridarm {
namespace {

using test::runProcess;

TEST(GuiExecutable, VersionAndHelp) {
  const auto v = runProcess({HYBRIDARM_GUI, "--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find(std::string(core::kSoftwareVersion)), std::string::npos) << v.out;
  const auto h = runProcess({HYBRIDARM_GUI, "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--profile"), std::string::npos);
}

// #14: a headless machine (no display, no platform chosen) gets help, the version and usage
// errors, not "could not connect to display" and an abort.
TEST(GuiExecutable, HelpVersionAndUsageErrorsNeedNoDisplay) {
  const test::EnvChanges headless{{"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}, {}};
  const auto h = runProcess({HYBRIDARM_GUI, "--help"}, headless);
  EXPECT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NE(h.out.find("--plant"), std::string::npos) << h.out;
  EXPECT_EQ(h.err, "");
  const auto v = runProcess({HYBRIDARM_GUI, "--version"}, headless);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find(std::string(core::kSoftwareVersion)), std::string::npos) << v.out;
  const auto typo = runProcess({HYBRIDARM_GUI, "--plnt", "sim"}, headless);
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("Unknown option 'plnt'"), std::string::npos) << typo.err;
  const auto plant = runProcess({HYBRIDARM_GUI, "--plant", "warp"}, headless);
  EXPECT_EQ(plant.exit_code, 2);
  EXPECT_NE(plant.err.find("'warp' is not available"), std::string::npos) << plant.err;
  EXPECT_EQ(plant.err.find("display"), std::string::npos) << plant.err;
}

// Qt's own options still reach QApplication (here: the platform), and ours are parsed after it.
TEST(GuiExecutable, TakesQtsOwnOptions) {
  const test::EnvChanges headless{{"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}, {}};
  const auto r = runProcess({HYBRIDARM_GUI, "-platform", "offscreen", "--plant", "warp"}, headless);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("'warp' is not available"), std::string::npos) << r.err;
}

TEST(GuiExecutable, StartsOnTheSimulatedPlantAndQuits) {
  // QT_QPA_PLATFORM=offscreen is set for every test by CTest.
  // A database of its own: the test must not write into the user's data location.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hybridarm-gui-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "sessions.sqlite").string();
  const auto r = runProcess({HYBRIDARM_GUI, "--plant", "sim", "--db", db, "--quit-after", "300"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(db)) << "the GUI opens (creates) its database at start";
  std::filesystem::remove_all(dir);
}

TEST(GuiExecutable, RecordsADemoSessionThroughTheEmulatedCanBus) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hybridarm-gui-can-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "sessions.sqlite").string();
  const auto r = runProcess(
      {HYBRIDARM_GUI, "--plant", "can-emulated", "--db", db, "--demo", "--quit-after", "1500"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("--demo:"), std::string::npos)
      << "the demo session did not start: " << r.err;
  const auto list = runProcess({HYBRIDARM_CLI, "sessions", "show", "1", "--db", db});
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("can-emulated"), std::string::npos) << list.out;
  std::filesystem::remove_all(dir);
}

TEST(GuiExecutable, ExplainsWhyTheRealCanBusCannotBeOpened) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hybridarm-gui-realcan-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "sessions.sqlite").string();
  const auto r =
      runProcess({HYBRIDARM_GUI, "--plant", "can", "--db", db, "--demo", "--quit-after", "300"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("could not be opened"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("can0"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(GuiExecutable, RefusesAnUnknownPlantAndABadProfile) {
  const auto plant = runProcess({HYBRIDARM_GUI, "--plant", "warp"});
  EXPECT_EQ(plant.exit_code, 2);
  EXPECT_NE(plant.err.find("'warp' is not available"), std::string::npos) << plant.err;
  const auto profile = runProcess({HYBRIDARM_GUI, "--profile", "/nonexistent/p.json"});
  EXPECT_EQ(profile.exit_code, 2);
  EXPECT_NE(profile.err.find("cannot open"), std::string::npos) << profile.err;
}

}  // namespace
}  // namespace hybridarm
