// A database written before the store moved to zstd (#18) stays readable, and a writer that opens
// it keeps its data while it adds zstd sessions.
//
// fixtures/zlib_session_v2.sqlite was written by the store at commit f96b54b (schema version 2,
// the current one then; that code could not write a version 1 file with samples), every column
// coded with codec 0 (raw deflate): one patient; session 1 of SyntheticTelemetry's default
// options (1 kHz, joint J2, truth channels, seed 1), cycles 0..2999 through the Recorder (one
// chunk row of 3000 samples, written when it stopped), a note at 1.0 s, a parameter change at
// 1.5 s, a fault at 2.999 s with a black box of cycles 2900..2999, ended as a fault. The
// checksums below were computed with that code's decoder when the file was written.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "core/rt/spsc_ring.h"
#include "core/store/csv_export.h"
#include "core/store/recorder.h"
#include "core/store/schema.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "core/store/sqlite_db.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"
#include "tests/support/run_process.h"

#include <sqlite3.h>

namespace hybridarm::core {
namespace {

/// The synthetic sample as the fixture recorded it: the fields added since (#16: the motor
/// position, the device's e-stop contact) were not channels then and read back as their defaults.
TelemetrySample asInTheFixture(TelemetrySample s) {
  s.sensors.emergency_stop_contact = false;
  for (auto& j : s.sensors.joints) {
    j.motor_position_rad = 0.0;
    j.motor_position_valid = false;
  }
  return s;
}

constexpr std::size_t kFixtureSamples = 3000;
constexpr std::size_t kFixtureBlackBoxFirst = 2900;
// Recorded from the file with the deflate-era decoder (FNV-1a 64 of the decoded words).
constexpr std::uint64_t kFixtureAllChannelsFnv = 0xa48772b967372085ULL;  // channel after channel
constexpr std::uint64_t kFixtureLoopTimeFnv = 0xfc2ecea88d42cbd8ULL;
constexpr std::uint64_t kFixtureJ2QFnv = 0x4395b97f65e1feafULL;
// hex of the first blob byte: count. 90 chunk and black-box columns plain, 12 grids, all codec 0.
constexpr const char* kFixtureFormats = "01:90 02:12";

std::uint64_t fnv1a(std::uint64_t h, std::uint64_t word) {
  for (int b = 0; b < 8; ++b) {
    h ^= (word >> (8 * b)) & 0xffU;
    h *= 1099511628211ULL;
  }
  return h;
}
constexpr std::uint64_t kFnvBasis = 1469598103934665603ULL;

std::filesystem::path fixtureCopy(const test::TempDir& dir) {
  const auto from = std::filesystem::path(HYBRIDARM_SOURCE_DIR) /
                    "tests/core/store/fixtures/zlib_session_v2.sqlite";
  const auto to = dir.file("fixture.sqlite");
  std::filesystem::copy_file(from, to);
  std::filesystem::permissions(
      to, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  return to;
}

/// The first byte of every column blob of the file, counted by value ("1:12 2:30").
std::string formatsOf(const std::filesystem::path& path) {
  sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
  std::string out;
  sqlite::Statement st(db,
                       "SELECT hex(substr(data, 1, 1)), count(*) FROM ("
                       "SELECT data FROM chunk_column UNION ALL SELECT data FROM black_box_column)"
                       " GROUP BY 1 ORDER BY 1");
  while (st.step())
    out += (out.empty() ? "" : " ") + st.columnText(0) + ":" + std::to_string(st.columnInt(1));
  return out;
}

/// FNV-1a of every column blob of session 1, in (chunk, channel) order: the old bytes themselves.
std::uint64_t oldBlobsHash(const std::filesystem::path& path) {
  sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
  sqlite::Statement st(db,
                       "SELECT data FROM chunk_column WHERE session_id = 1 "
                       "ORDER BY chunk_index, channel_index");
  std::uint64_t h = kFnvBasis;
  while (st.step()) {
    for (const std::uint8_t b : st.columnBlob(0)) h = fnv1a(h, b);
  }
  return h;
}

/// Session 1 of the fixture read back as its writer recorded it.
void expectFixtureSession(SessionReview& review) {
  std::vector<std::string> names;
  for (const auto& c : review.channels(1)) names.push_back(c.name);
  const RawSeries raw = review.loadRaw(1, names);
  ASSERT_EQ(raw.t_ns.size(), kFixtureSamples);
  ASSERT_EQ(raw.channels.size(), 51U);
  std::uint64_t all = kFnvBasis;
  for (const auto& c : raw.channels) {
    std::uint64_t one = kFnvBasis;
    for (const std::uint64_t w : c.words) {
      all = fnv1a(all, w);
      one = fnv1a(one, w);
    }
    if (c.channel.name == "loop_time") {
      EXPECT_EQ(one, kFixtureLoopTimeFnv);
    }
    if (c.channel.name == "J2.q") {
      EXPECT_EQ(one, kFixtureJ2QFnv);
    }
  }
  EXPECT_EQ(all, kFixtureAllChannelsFnv);

  testing::SyntheticTelemetry synth;  // what was recorded, regenerated bit for bit
  const auto samples = review.loadSamples(1);
  ASSERT_EQ(samples.size(), kFixtureSamples);
  for (std::size_t i = 0; i < samples.size(); ++i)
    ASSERT_EQ(test::sampleDifference(samples[i], asInTheFixture(synth.sample(i))), "")
        << "sample " << i;
  const auto boxes = review.blackBoxes(1);
  ASSERT_EQ(boxes.size(), 1U);
  ASSERT_EQ(boxes[0].samples.size(), kFixtureSamples - kFixtureBlackBoxFirst);
  for (std::size_t i = 0; i < boxes[0].samples.size(); ++i) {
    ASSERT_EQ(test::sampleDifference(boxes[0].samples[i],
                                     asInTheFixture(synth.sample(kFixtureBlackBoxFirst + i))),
              "")
        << "black box sample " << i;
  }
  const auto events = review.events(1);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].text, "patient tired");
  EXPECT_EQ(events[1].kind, EventKind::kFault);
  const auto changes = review.parameterChanges(1);
  ASSERT_EQ(changes.size(), 1U);
  EXPECT_EQ(changes[0].new_value_json, "3");
}

TEST(ZlibFixture, ADatabaseOfDeflateColumnsOpensAndReadsBitForBit) {  // #18
  test::TempDir dir;
  const auto path = fixtureCopy(dir);
  // Every blob is codec 0 (formats 1 and 2): the test reads the deflate path, nothing else.
  EXPECT_EQ(formatsOf(path), kFixtureFormats);
  // The fixture is schema version 2: a reader asks for the upgrade, which a writer makes once
  // (it adds tables and leaves the samples alone).
  EXPECT_THROW((void)SessionReview::open(path), StoreError);
  (void)SessionStore::open(path);
  EXPECT_EQ(formatsOf(path), kFixtureFormats);
  auto review = SessionReview::open(path);
  const auto sessions = review->listSessions();
  ASSERT_EQ(sessions.size(), 1U);
  EXPECT_EQ(sessions[0].samples_written, static_cast<std::int64_t>(kFixtureSamples));
  expectFixtureSession(*review);
}

TEST(ZlibFixture, AWriterKeepsTheOldColumnsAndAddsZstdOnes) {  // #18
  test::TempDir dir;
  const auto path = fixtureCopy(dir);
  const std::uint64_t before = oldBlobsHash(path);
  testing::SyntheticTelemetry synth({1000.0, 1, false, 7});
  std::int64_t added = 0;
  {
    auto store = SessionStore::open(path);  // migrates to this build's schema
    added = test::beginTestSession(*store, "P-0002");
    SpscRing<TelemetrySample> ring(4096);
    Recorder recorder(*store, added, ring);
    recorder.start();
    for (std::uint64_t i = 0; i < 2000; ++i) ASSERT_TRUE(ring.push(synth.sample(i)));
    recorder.stop();
    ASSERT_EQ(recorder.status().samples_written, 2000U) << recorder.status().last_error;
  }
  EXPECT_EQ(oldBlobsHash(path), before);
  {
    sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
    EXPECT_EQ(db.queryInt("PRAGMA user_version"), kSchemaVersion);
    // The new session's columns are codec 1 (zstd): formats 0x11 and 0x12, and 0x13 for a
    // column that repeats an earlier one; none of 1 or 2.
    EXPECT_EQ(db.queryInt("SELECT count(*) FROM chunk_column WHERE session_id <> 1 AND "
                          "hex(substr(data, 1, 1)) NOT IN ('11', '12', '13')"),
              0);
    EXPECT_GT(db.queryInt("SELECT count(*) FROM chunk_column WHERE session_id <> 1"), 0);
  }
  auto review = SessionReview::open(path);
  expectFixtureSession(*review);
  const auto back = review->loadSamples(added);
  ASSERT_EQ(back.size(), 2000U);
  for (std::size_t i = 0; i < back.size(); ++i)
    ASSERT_EQ(test::sampleDifference(back[i], synth.sample(i)), "") << "sample " << i;
}

// The Python reader that docs/storage.md gives researchers reads both codecs: the fixture's
// deflate session and a zstd session recorded into the same file, each against our CSV export.
TEST(ZlibFixture, ThePythonReaderFromTheDocsReadsDeflateAndZstdSessions) {  // #18
  const std::string python = HYBRIDARM_PYTHON3;
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and zstandard at configure time";
  test::TempDir dir;
  const auto path = fixtureCopy(dir);
  std::int64_t added = 0;
  {
    auto store = SessionStore::open(path);
    added = test::beginTestSession(*store, "P-0002");
    testing::SyntheticTelemetry synth;
    SpscRing<TelemetrySample> ring(4096);
    Recorder recorder(*store, added, ring);
    recorder.start();
    for (std::uint64_t i = 0; i < 1500; ++i) ASSERT_TRUE(ring.push(synth.sample(i)));
    recorder.stop();
  }
  const std::string docs = test::fileBytes(std::string(HYBRIDARM_SOURCE_DIR) + "/docs/storage.md");
  const std::string marker = "<!-- snippet: read_channel -->\n```python\n";
  const auto begin = docs.find(marker);
  ASSERT_NE(begin, std::string::npos) << "docs/storage.md lost its reader snippet";
  const auto end = docs.find("```", begin + marker.size());
  const auto snippet = dir.file("read_channel.py");
  test::writeBytes(snippet, docs.substr(begin + marker.size(), end - begin - marker.size()));
  auto review = SessionReview::open(path);
  for (const auto& [id, rows] : {std::pair<std::int64_t, std::size_t>{1, kFixtureSamples},
                                 std::pair<std::int64_t, std::size_t>{added, 1500}}) {
    std::ostringstream csv_text;
    exportSamplesCsv(*review, id, {}, csv_text);
    const auto csv = dir.file("samples-" + std::to_string(id) + ".csv");
    test::writeBytes(csv, csv_text.str());
    const auto r = test::runProcess(
        {python, std::string(HYBRIDARM_SOURCE_DIR) + "/tests/core/store/python_reader_check.py",
         snippet.string(), path.string(), std::to_string(id), csv.string()});
    ASSERT_EQ(r.exit_code, 0) << "session " << id << ": " << r.out << r.err;
    EXPECT_EQ(r.out, "OK " + std::to_string(review->channels(id).size()) + " " +
                         std::to_string(rows) + "\n")
        << r.err;
  }
}

}  // namespace
}  // namespace hybridarm::core
