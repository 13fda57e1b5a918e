#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/store/session_review.h"
#include "core/version.h"
#include "tests/support/run_process.h"

extern char** environ;

// The GUI executable, started as a user would (offscreen, or with no display at all).
namespace hybridarm {
namespace {

using test::runProcess;
using Clock = std::chrono::steady_clock;

/// The GUI started in the background, its output in files of `dir`; killed if still running at
/// destruction.
class BackgroundGui {
 public:
  BackgroundGui(const std::filesystem::path& dir, std::vector<std::string> args) : dir_(dir) {
    args.insert(args.begin(), HYBRIDARM_GUI);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Settings and data of its own: the test must not read or change the user's.
    std::vector<std::string> env{"XDG_CONFIG_HOME=" + dir.string(),
                                 "XDG_DATA_HOME=" + dir.string()};
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string v(*e);
      if (v.rfind("XDG_CONFIG_HOME=", 0) != 0 && v.rfind("XDG_DATA_HOME=", 0) != 0)
        env.push_back(v);
    }
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, (dir / "out.txt").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&files, 2, (dir / "err.txt").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int rc = posix_spawn(&pid_, argv[0], &files, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&files);
    if (rc != 0) pid_ = -1;
  }
  BackgroundGui(const BackgroundGui&) = delete;
  BackgroundGui& operator=(const BackgroundGui&) = delete;
  ~BackgroundGui() {
    if (pid_ > 0 && !exit_code_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  [[nodiscard]] bool started() const noexcept { return pid_ > 0; }
  void signal(int signal_number) const { ::kill(pid_, signal_number); }
  /// The exit status (128 + signal when killed), or nullopt if it still runs at the deadline.
  std::optional<int> waitForExit(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!exit_code_ && Clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a poll, not a wait for time
      }
    }
    return exit_code_;
  }
  [[nodiscard]] std::string err() const {
    std::ifstream in(dir_ / "err.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

/// The first session of `db` once it has committed at least `samples`, or nullopt at the deadline.
std::optional<core::SessionSummary> waitForSamples(const std::filesystem::path& db,
                                                   std::int64_t samples,
                                                   std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    try {
      if (std::filesystem::exists(db)) {
        const auto sessions = core::SessionReview::open(db)->listSessions();
        if (!sessions.empty() && sessions.front().samples_written >= samples)
          return sessions.front();
      }
    } catch (const std::exception&) {
      // created but not yet migrated: read again
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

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

// #16: a system shutdown (SIGTERM) with a session running: the supervisor's stop ramp, the safe
// frame (the drive disabled is the last recorded command), the record closed as stopped with its
// samples, and the program exits with 0.
TEST(GuiExecutable, SigtermStopsTheRunningSessionAndClosesTheRecord) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hybridarm-gui-sigterm-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  const std::filesystem::path db = dir / "sessions.sqlite";
  BackgroundGui gui(dir, {"--plant", "sim", "--db", db.string(), "--demo"});
  ASSERT_TRUE(gui.started());
  // A second of the session recorded (the recorder commits at least every 200 ms).
  const auto open = waitForSamples(db, 1000, std::chrono::seconds(60));
  ASSERT_TRUE(open.has_value()) << gui.err();
  EXPECT_TRUE(open->isOpen());
  gui.signal(SIGTERM);
  const auto exit_code = gui.waitForExit(std::chrono::seconds(30));
  ASSERT_TRUE(exit_code.has_value()) << "still running 30 s after SIGTERM: " << gui.err();
  EXPECT_EQ(*exit_code, 0) << gui.err();
  EXPECT_NE(gui.err().find("SIGTERM: stopping the session"), std::string::npos) << gui.err();

  auto review = core::SessionReview::open(db);
  const auto sessions = review->listSessions();
  ASSERT_EQ(sessions.size(), 1u);
  const core::SessionSummary& s = sessions.front();
  ASSERT_TRUE(s.end_reason.has_value()) << "the record was left open";
  EXPECT_EQ(*s.end_reason, core::EndReason::kStopped);
  EXPECT_GE(s.samples_written, open->samples_written);
  EXPECT_TRUE(s.recordingComplete()) << s.incomplete_reason;
  const std::vector<std::string> channels{"J2.cmd.enable"};
  const core::RawSeries raw = review->loadRaw(s.id, channels);
  ASSERT_FALSE(raw.t_ns.empty());
  EXPECT_EQ(raw.channels.front().words.back(), 0u) << "the last command is not the safe frame";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hybridarm
