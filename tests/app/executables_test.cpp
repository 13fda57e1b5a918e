#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/version.h"
#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

TEST(Executables, CliVersionAndHelp) {
  const auto v = runProcess({HYBRIDARM_CLI, "--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find(std::string(core::kSoftwareVersion)), std::string::npos) << v.out;
  const auto h = runProcess({HYBRIDARM_CLI, "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("reproduce"), std::string::npos);
  EXPECT_NE(h.out.find("sweep"), std::string::npos);
  const auto sub = runProcess({HYBRIDARM_CLI, "reproduce", "--help"});
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("--out"), std::string::npos);
}

// #19: a command's help names the command as the user types it (the man page shows these), not
// the path the executable was started from.
TEST(Executables, ACommandsHelpNamesTheCommand) {
  const std::vector<std::vector<std::string>> commands{
      {"reproduce"}, {"run"}, {"sessions", "export"}, {"can", "decode"}};
  for (const auto& command : commands) {
    std::vector<std::string> argv{HYBRIDARM_CLI};
    std::string typed = "hybridarm-cli";
    for (const auto& word : command) {
      argv.push_back(word);
      typed += " " + word;
    }
    argv.push_back("--help");
    const auto r = runProcess(argv);
    EXPECT_EQ(r.exit_code, 0) << typed << ": " << r.err;
    EXPECT_EQ(r.out.rfind("Usage: " + typed + " [options]", 0), 0U) << r.out;
  }
}

TEST(Executables, CliWithoutOrWithUnknownCommandIsAUsageError) {
  EXPECT_EQ(runProcess({HYBRIDARM_CLI}).exit_code, 2);
  const auto r = runProcess({HYBRIDARM_CLI, "frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos);
}

// #14: a clean headless CLI run says nothing on stderr (Qt's XDG_RUNTIME_DIR warning included)
// and leaves nothing beside its database but the database.
TEST(Executables, CliRunIsQuietOnStderrAndLeavesOnlyTheDatabase) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hybridarm-cli-quiet-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // A private folder, as patient data's belongs: a folder others may look into is warned of (#18).
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  const test::EnvChanges headless{
      {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM", "XDG_RUNTIME_DIR"}, {}};
  const auto run =
      runProcess({HYBRIDARM_CLI, "run", "--mode", "passive", "--duration", "1"}, headless);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::string db = (dir / "s.sqlite").string();
  const auto rec = runProcess(
      {HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "0.5", "--qm", "10", "--db", db},
      headless);
  EXPECT_EQ(rec.exit_code, 0) << rec.err;
  EXPECT_EQ(rec.err, "");
  const auto list = runProcess({HYBRIDARM_CLI, "sessions", "list", "--db", db}, headless);
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(list.err, "");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files.push_back(e.path().filename());
  EXPECT_EQ(files, std::vector<std::string>{"s.sqlite"});
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hybridarm
