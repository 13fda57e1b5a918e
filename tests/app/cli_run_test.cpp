#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

TEST(RunCommand, PassiveSessionOnTheSimulationClock) {
  const auto r =
      runProcess({HYBRIDARM_CLI, "run", "--plant", "sim", "--mode", "passive", "--duration", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2000 cycles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("interaction torque Qh (simulated)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("supervisor: final state passive"), std::string::npos) << r.out;
}

// A session's summary figures read the same from its run as from its record: `run` prints them in
// the words `sessions show` (and the review and the report) use, with the same numbers.
TEST(RunCommand, TheRunPrintsTheSummaryFiguresAsTheRecordDoes) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hybridarm-run-figures-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "s.sqlite").string();
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "patient", "--patient", "active",
                             "--duration", "3", "--db", db, "--patient-code", "P-9"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto show = runProcess({HYBRIDARM_CLI, "sessions", "show", "1", "--db", db});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  for (const char* figure :
       {"range reached: ", "interaction torque Qh (simulated): ", "joint torque RMS: ",
        "device's share of the work: ", "motor torque Qm: "}) {
    const std::size_t at = show.out.find(std::string("  ") + figure);
    ASSERT_NE(at, std::string::npos) << figure << "\n" << show.out;
    const std::string line = show.out.substr(at + 2, show.out.find('\n', at) - at - 2);
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
  std::filesystem::remove_all(dir);
}

TEST(RunCommand, RobotInChargeFiguresAsJson) {
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "7",
                             "--velocity-limit", "6.5", "--json", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // 7 s of therapy, then the stop that ends every session (#16): the arm is at rest, so it takes
  // a few cycles; it brakes and ramps within ControlLoopOptions::wind_down_s.
  EXPECT_GE(j["cycles"].get<int>(), 7000);
  EXPECT_LT(j["cycles"].get<int>(), 7000 + 3000);
  EXPECT_LE(j["rms_tracking_error_deg"].get<double>(), 1.0);
  EXPECT_LE(j["peak_motor_torque_nm"].get<double>(), 0.7866);
  EXPECT_EQ(j["faults"], 0);
  EXPECT_EQ(j["final_state"], "ready");  // stopped: the device holds the arm
}

// The transparency figure the acceptance is judged on, Qh between the soft limits, is printed
// beside the whole run's; the paper's 55 deg sweep enters the walls, where the patient feels them.
TEST(RunCommand, PatientInChargePrintsQhInsideTheSoftLimits) {
  const std::vector<std::string> args = {HYBRIDARM_CLI, "run", "--mode",           "patient",
                                         "--duration",  "4",   "--velocity-limit", "6.5",
                                         "--seed",      "3"};
  auto json_args = args;
  json_args.push_back("--json");
  const auto r = runProcess(json_args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["free_range_min_deg"].get<double>(), 190.0, 1e-9);
  EXPECT_NEAR(j["free_range_max_deg"].get<double>(), 280.0, 1e-9);
  const auto free = j["free_range_samples"].get<std::int64_t>();
  EXPECT_GT(free, 1000);
  EXPECT_LT(free, j["cycles"].get<std::int64_t>());  // the walls' samples are not in the figure
  EXPECT_GT(j["peak_qh_free_nm"].get<double>(), 0.0);
  EXPECT_LT(j["peak_qh_free_nm"].get<double>(), j["peak_qh_nm"].get<double>());
  EXPECT_LT(j["rms_qh_free_nm"].get<double>(), j["rms_qh_nm"].get<double>());

  const auto text = runProcess(args);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  char expected[160];
  std::snprintf(expected, sizeof expected,
                "  inside the soft limits (190.0 .. 280.0 deg, %lld samples, no wall acting): peak "
                "%.3f N m, RMS "
                "%.3f N m\n",
                static_cast<long long>(free), j["peak_qh_free_nm"].get<double>(),
                j["rms_qh_free_nm"].get<double>());
  EXPECT_NE(text.out.find(expected), std::string::npos) << text.out;
}

TEST(RunCommand, RecordsTheSessionSoThatSessionsShowsAndExportsIt) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hybridarm-run-db-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "s.sqlite").string();
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "2", "--qm",
                             "10", "--omega-max", "2", "--json", "--db", db, "--patient-code",
                             "P-7", "--therapist", "T. Test"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["recorded_session_id"], 1);
  const auto cycles = j["cycles"].get<std::size_t>();  // 2 s, then the stop: 2144 cycles
  EXPECT_GE(cycles, 2000U);
  EXPECT_EQ(j["samples_written"].get<std::size_t>(), cycles);
  EXPECT_EQ(j["samples_dropped"], 0);
  EXPECT_EQ(j["recording_incomplete"], false);

  const auto show = runProcess({HYBRIDARM_CLI, "sessions", "show", "1", "--db", db});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("P-7"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("T. Test"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("completed"), std::string::npos) << show.out;

  const std::string csv = (dir / "s.csv").string();
  const auto exported =
      runProcess({HYBRIDARM_CLI, "sessions", "export", "1", "--db", db, "--csv", csv});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::ifstream in(csv);
  std::size_t rows = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && (std::isdigit(static_cast<unsigned char>(line[0])) != 0 || line[0] == '-'))
      ++rows;
  }
  EXPECT_EQ(rows, cycles) << "one CSV row per control cycle";

  // A database that cannot be opened is refused before the session runs.
  const auto bad = runProcess({HYBRIDARM_CLI, "run", "--duration", "1", "--db",
                               (dir / "no" / "such" / "x.sqlite").string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("x.sqlite"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

TEST(RunCommand, TheEmulatedCanPathGivesTheSimulationsFigures) {
  // The same robot-in-charge run on --plant sim and through the CANopen frames to the emulated
  // nodes: PDO quantisation (docs/can-protocol.md) is all that differs.
  const auto run = [](const char* plant) {
    const auto r =
        runProcess({HYBRIDARM_CLI, "run", "--plant", plant, "--mode", "robot", "--duration", "7",
                    "--velocity-limit", "6.5", "--json", "--seed", "3"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto sim = run("sim");
  const auto can = run("can-emulated");
  EXPECT_EQ(can["plant"], "can-emulated");
  // 7 s, then the stop, whose ramp takes the motor torque of that moment to zero in steps of
  // 0.787 N m x 1 ms / 0.2 s = 3.9 mN m: the arm rests at 7 s, held by |Qm| <= ~0.01 N m that
  // differ with the PDO quantisation, so the ramps may differ by up to 0.01 / 0.0039 = 3 cycles
  // (#17: since the device arms 40 ms earlier, once its sensors have settled, seed 3 stops in 2
  // cycles on sim and in 3 on can-emulated).
  EXPECT_GE(can["cycles"].get<long long>(), 7001);
  EXPECT_GE(sim["cycles"].get<long long>(), 7001);
  EXPECT_LE(std::abs(can["cycles"].get<long long>() - sim["cycles"].get<long long>()), 3);
  EXPECT_EQ(can["faults"], 0);
  EXPECT_EQ(can["final_state"], "ready");
  EXPECT_LE(can["rms_tracking_error_deg"].get<double>(), 1.0);
  EXPECT_LE(can["peak_tracking_error_deg"].get<double>(), 3.0);
  EXPECT_LE(can["peak_motor_torque_nm"].get<double>(), 0.7866);
  EXPECT_NEAR(can["rms_tracking_error_deg"].get<double>(),
              sim["rms_tracking_error_deg"].get<double>(), 0.05);
  EXPECT_NEAR(can["pneumatic_share"].get<double>(), sim["pneumatic_share"].get<double>(), 0.05);
}

TEST(RunCommand, TheRealCanPlantNamesTheInterfaceItCannotOpen) {
  // The built-in profile's interface is can0. This machine's kernel has no SocketCAN at all;
  // elsewhere can0 may be missing or down: every case must name the interface and the cause.
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--plant", "can", "--realtime", "--mode",
                             "robot", "--duration", "1", "--qm", "5", "--omega-max", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("can0"), std::string::npos) << r.err;
  // Without --realtime the real bus is refused before anything is opened (#16).
  const auto sim_clock = runProcess({HYBRIDARM_CLI, "run", "--plant", "can", "--mode", "robot",
                                     "--duration", "1", "--qm", "5", "--omega-max", "1"});
  EXPECT_EQ(sim_clock.exit_code, 2) << sim_clock.out;
  EXPECT_NE(sim_clock.err.find("wall clock only"), std::string::npos) << sim_clock.err;
  const auto bad = runProcess({HYBRIDARM_CLI, "run", "--plant", "warp", "--duration", "1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("sim, can-emulated, can"), std::string::npos) << bad.err;
}

TEST(RunCommand, ASweepFasterThanTheVelocityLimitIsRefused) {
  const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "7"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exceeds the supervisor's joint-velocity limit"), std::string::npos)
      << r.err;
}

TEST(RunCommand, BadArgumentsAreUsageErrors) {
  const auto mode = runProcess({HYBRIDARM_CLI, "run", "--mode", "fast", "--duration", "1"});
  EXPECT_EQ(mode.exit_code, 2);
  EXPECT_NE(mode.err.find("'fast' is not one of passive, patient, robot, assist"),
            std::string::npos)
      << mode.err;
  const auto duration = runProcess({HYBRIDARM_CLI, "run", "--duration", "-1"});
  EXPECT_EQ(duration.exit_code, 2);
  EXPECT_NE(duration.err.find("--duration must lie in"), std::string::npos) << duration.err;
  const auto kd =
      runProcess({HYBRIDARM_CLI, "run", "--mode", "patient", "--kd", "50", "--duration", "1"});
  EXPECT_EQ(kd.exit_code, 2);
  EXPECT_NE(kd.err.find("stiffness Kd = 50"), std::string::npos) << kd.err;
  // The GUI offers the friction observer only where the patient leads; the CLI refuses it alike.
  const auto observer = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--qm", "10",
                                    "--duration", "1", "--friction-observer", "on"});
  EXPECT_EQ(observer.exit_code, 2);
  EXPECT_NE(observer.err.find("the friction observer is for where the patient leads"),
            std::string::npos)
      << observer.err;
}

// #20: the simulated arm and friction are the plant's own, refused by name when out of range and
// refused for the real exoskeleton, whose patient is whoever sits in it.
TEST(RunCommand, ThePlantsTruthIsCheckedAndIsForTheSimulationOnly) {
  const auto mass = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--qm", "10", "--duration",
                                "1", "--arm-mass-kg", "-1"});
  EXPECT_EQ(mass.exit_code, 2);
  EXPECT_NE(mass.err.find("arm_mass_kg = -1 must lie in (0, 50]"), std::string::npos) << mass.err;
  const auto can = runProcess({HYBRIDARM_CLI, "run", "--plant", "can", "--realtime", "--mode",
                               "robot", "--duration", "1", "--friction-scale", "1.5"});
  EXPECT_EQ(can.exit_code, 2);
  EXPECT_NE(can.err.find("the real exoskeleton (--plant can) has the patient's own"),
            std::string::npos)
      << can.err;
  const auto word = runProcess(
      {HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "1", "--arm-com-m", "far"});
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_NE(word.err.find("--arm-com-m: 'far' is not a number"), std::string::npos) << word.err;
}

}  // namespace
// Ctrl-C ends a run as Stop does (#16): the stop ramp, the safe frame, a record closed as stopped.
// `timeout` sends SIGINT after 2 s of a 60 s real-time run and passes the exit status on.
TEST(RunCommand, CtrlCStopsTheRunAndClosesTheRecord) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hybridarm-run-sigint-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  const std::string db = (dir / "s.sqlite").string();
  const auto r = runProcess({"/usr/bin/timeout",
                             "--preserve-status",
                             "-s",
                             "INT",
                             "2",
                             HYBRIDARM_CLI,
                             "run",
                             "--realtime",
                             "--mode",
                             "robot",
                             "--duration",
                             "60",
                             "--qm",
                             "10",
                             "--omega-max",
                             "2",
                             "--json",
                             "--db",
                             db,
                             "--patient-code",
                             "P-8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("stopped by SIGINT"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["cycles"].get<int>(), 30000);
  EXPECT_NE(j["final_state"], "running");
  const auto show = runProcess({HYBRIDARM_CLI, "sessions", "show", "1", "--db", db});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("stopped"), std::string::npos) << show.out;
  // The last recorded command is the safe frame: the drive disabled.
  const std::string csv = (dir / "s.csv").string();
  const auto exported = runProcess({HYBRIDARM_CLI, "sessions", "export", "1", "--db", db,
                                    "--channels", "J2.cmd.enable", "--csv", csv});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::ifstream in(csv);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) != 0) last = line;
  }
  EXPECT_EQ(last.substr(last.find(',') + 1), "0") << last;
  std::filesystem::remove_all(dir);
}

}  // namespace hybridarm
