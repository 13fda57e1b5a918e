// `hybridarm-cli sessions list|show|export` (#5), run as a process against a database the test
// writes through the store.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/store/recorder.h"
#include "core/store/session_store.h"
#include "tests/core/store/store_test_support.h"
#include "tests/support/run_process.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;
using test::runProcess;

class SessionsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    auto store = SessionStore::open(db_);
    id_ = test::beginTestSession(*store, "P-0042");
    recordSamples(*store);
    store->logEvent(id_, {0, 5'000'000, EventKind::kNote, std::nullopt, "patient reports pain",
                          Actor::kTherapist, "Dr. Example"});
    store->logParameterChange(
        id_, {0, 7'000'000, "controller.gain", "1", "2", Actor::kTherapist, "Dr. Example"});
    store->endSession(id_, EndReason::kCompleted, 1'797'000'600'000'000'000);
    other_ = test::beginTestSession(*store, "P-0099");
  }

  void recordSamples(SessionStore& store) {
    SpscRing<TelemetrySample> ring(1024);
    Recorder recorder(store, id_, ring);
    recorder.start();
    for (std::uint64_t i = 0; i < 500; ++i) {
      TelemetrySample s{};
      s.cycle = i;
      s.loop_time_ns = static_cast<std::int64_t>(i) * 1'000'000;
      s.sensors.joints[0].q_rad = 0.001 * static_cast<double>(i);
      ring.push(s);
    }
    recorder.stop();
  }

  std::vector<std::string> cli(std::vector<std::string> args) {
    std::vector<std::string> argv{HYBRIDARM_CLI, "sessions"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  test::TempDir dir_;
  fs::path db_ = dir_.file("clinic.sqlite");
  std::int64_t id_ = 0;
  std::int64_t other_ = 0;
};

TEST_F(SessionsCli, ListsAndFiltersByPatient) {
  auto r = runProcess(cli({"list", "--db", db_.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("P-0042"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("P-0099"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 sessions"), std::string::npos) << r.out;
  r = runProcess(cli({"list", "--db", db_.string(), "--patient", "P-0042"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("P-0099"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("completed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 session\n"), std::string::npos) << r.out;
}

TEST_F(SessionsCli, ShowsSetupChannelsAndEvents) {
  const auto r = runProcess(cli({"show", std::to_string(id_), "--db", db_.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* text : {"P-0042", "Dr. Example", "J2.truth.Qh", "rad", "patient reports pain",
                           "controller.gain", "complete, 500 samples written"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
}

TEST_F(SessionsCli, ExportsCsvWithUnitsAndPseudonymizes) {
  const auto csv = dir_.file("s.csv");
  const auto events = dir_.file("e.csv");
  const auto r =
      runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--csv", csv.string(),
                      "--channels", "J2.q,cycle", "--events", events.string(), "--pseudonymize"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 500 samples"), std::string::npos) << r.out;
  const std::string text = test::fileBytes(csv);
  EXPECT_NE(text.find("\nt [s],J2.q [rad],cycle [-]\n0.000000000,0,0\n0.001000000,0.001,1\n"),
            std::string::npos)
      << text.substr(0, 600);
  const std::string all = text + test::fileBytes(events);
  EXPECT_EQ(all.find("Example"), std::string::npos);
  EXPECT_EQ(all.find("patient reports pain"), std::string::npos);
  EXPECT_NE(all.find("controller.gain"), std::string::npos);
}

// #17: --decimate N from the command line; the min/max per bucket are checked against the raw
// samples in csv_export_test.cpp. 500 samples 1 ms apart in 5 buckets of (499 ms + 1 ns) / 5 =
// 99.8 ms: the first holds samples 0..99, from 0 to 99.8 ms.
TEST_F(SessionsCli, ExportsDecimatedCsvAndRefusesABadBucketCount) {
  const auto csv = dir_.file("d.csv");
  auto r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--csv",
                           csv.string(), "--channels", "J2.q", "--decimate", "5"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 5 buckets"), std::string::npos) << r.out;
  const std::string text = test::fileBytes(csv);
  EXPECT_NE(text.find("\nbucket_start [s],bucket_end [s],samples [-],J2.q min [rad],J2.q max "
                      "[rad]\n0.000000000,0.099800000,100,0,"),
            std::string::npos)
      << text;
  for (const char* bad : {"0", "-3", "many"}) {
    r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--csv",
                        dir_.file("bad.csv").string(), "--decimate", bad}));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
  }
  r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--hdf5",
                      dir_.file("d.h5").string(), "--decimate", "5"}));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--decimate needs --csv"), std::string::npos) << r.err;
}

// #18: the HDF5 export from the command line; its content is checked in hdf5_export_test.cpp.
TEST_F(SessionsCli, ExportsHdf5AndCsvTogetherPseudonymized) {
  const auto h5 = dir_.file("s.h5");
  const auto csv = dir_.file("s.csv");
  const auto r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--hdf5",
                                 h5.string(), "--csv", csv.string(), "--pseudonymize"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 500 samples, 1 events and 1 parameter changes of session"),
            std::string::npos)
      << r.out;
  const std::string bytes = test::fileBytes(h5);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89HDF\r\n\x1a\n", 8)) << "not an HDF5 file";
  EXPECT_EQ(bytes.find("Example"), std::string::npos);
  EXPECT_EQ(bytes.find("patient reports pain"), std::string::npos);
  EXPECT_NE(bytes.find("controller.gain"), std::string::npos);
  EXPECT_NE(test::fileBytes(csv).find("J2.q [rad]"), std::string::npos);
  const auto e = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--hdf5",
                                 h5.string(), "--events", dir_.file("e.csv").string()}));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("--events needs --csv FILE"), std::string::npos) << e.err;
}

// #18: the CLI says when patient data is open to other users, and still does its work.
TEST_F(SessionsCli, WarnsOnStderrOfADatabaseOthersMayRead) {
  auto r = runProcess(cli({"list", "--db", db_.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  fs::permissions(db_, fs::perms::others_read | fs::perms::group_read, fs::perm_options::add);
  r = runProcess(cli({"list", "--db", db_.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("hybridarm-cli: warning: " + db_.string() +
                       " holds patient data but has mode 0644"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("2 sessions"), std::string::npos) << r.out;
  const auto csv = dir_.file("s.csv");
  test::writeBytes(csv, "old");
  fs::permissions(csv, fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
  r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--csv", csv.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(csv.string() + " holds patient data but has mode 0604"), std::string::npos)
      << r.err;
  const auto fresh = dir_.file("fresh.csv");
  r = runProcess(
      cli({"export", std::to_string(id_), "--db", db_.string(), "--csv", fresh.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::status(fresh).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(SessionsCli, ErrorsHaveTheirExitCodes) {
  auto r = runProcess(cli({"show", "999", "--db", db_.string()}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no session 999"), std::string::npos) << r.err;
  r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string()}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--csv FILE or --hdf5 FILE is required"), std::string::npos) << r.err;
  r = runProcess(cli({"export", std::to_string(id_), "--db", db_.string(), "--csv",
                      dir_.file("x.csv").string(), "--channels", "J2.nope"}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no channel 'J2.nope'"), std::string::npos) << r.err;
  r = runProcess(cli({"list", "--db", db_.string(), "--end-reason", "exploded"}));
  EXPECT_EQ(r.exit_code, 2);
  r = runProcess(cli({"frobnicate"}));
  EXPECT_EQ(r.exit_code, 2);
  r = runProcess(cli({"show", "abc", "--db", db_.string()}));
  EXPECT_EQ(r.exit_code, 2);
}

// #17: a patient's progress from the command line: the table, the CSV and the refusals. The rows'
// figures are checked in patient_progress_test.cpp. 500 samples, q rising 1 mrad a cycle: a range
// of 0.499 rad = 28.59 deg in 0.5 s.
TEST_F(SessionsCli, PrintsAPatientsProgressAndWritesItAsCsv) {
  const auto csv = dir_.file("progress.csv");
  auto r = runProcess(
      cli({"progress", "--patient", "P-0042", "--db", db_.string(), "--csv", csv.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* text : {"patient P-0042: 1 session", "ROM", "device", "28.59", "0.5"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("wrote 1 sessions to " + csv.string()), std::string::npos) << r.out;
  const std::string text = test::fileBytes(csv);
  EXPECT_EQ(text.rfind("session,started (UTC),mode,end,duration [s],", 0), 0U) << text;
  EXPECT_NE(text.find("\n" + std::to_string(id_) + ","), std::string::npos) << text;
  EXPECT_NE(text.find(",patient_in_charge,completed,0.500,0.000000,28.590594,28.590594,"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("Example"), std::string::npos) << "no names in the progress CSV";
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
  EXPECT_EQ(fs::status(csv).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);

  r = runProcess(cli({"progress", "--patient", "P-NOPE", "--db", db_.string()}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no patient with the code 'P-NOPE'"), std::string::npos) << r.err;
  r = runProcess(cli({"progress", "--db", db_.string()}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--patient CODE is required"), std::string::npos) << r.err;
  r = runProcess(cli({"progress", "--patient", "P-0042", "--db", db_.string(), "extra"}));
  EXPECT_EQ(r.exit_code, 2);
  r = runProcess(cli({"progress", "--patient", "P-0042", "--db", db_.string(), "--csv",
                      (dir_.file("missing") / "p.csv").string()}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("p.csv"), std::string::npos) << r.err;
}

TEST_F(SessionsCli, TheDefaultDatabaseIsTheGuisAppDataFile) {
  const auto xdg = dir_.file("xdg");
  const auto r = runProcess(
      {"/usr/bin/env", "XDG_DATA_HOME=" + xdg.string(), HYBRIDARM_CLI, "sessions", "list"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(xdg.string() + "/HybridArm/hybridarm/hybridarm.sqlite"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(xdg)) << "listing creates nothing";
}

}  // namespace
}  // namespace hybridarm::core
