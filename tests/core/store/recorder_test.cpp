#include "core/store/recorder.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <random>
#include <thread>

#include "core/store/session_review.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

using test::TempDir;
using test::waitFor;

// The test's producer: like the loop it never blocks, but it only pushes when the ring has room,
// so that no drop is counted where the test wants none.
void pushAll(SpscRing<TelemetrySample>& ring, const std::vector<TelemetrySample>& samples) {
  for (const TelemetrySample& s : samples) {
    ASSERT_TRUE(waitFor([&] { return ring.sizeApprox() < ring.capacity(); }));
    ASSERT_TRUE(ring.push(s));
  }
}

class RecorderTest : public ::testing::Test {
 protected:
  // Reopens the store so that a write blocked by another program's lock fails after 20 ms.
  void reopenWithShortBusyTimeout() {
    store_.reset();
    OpenOptions quick;
    quick.busy_timeout_ms = 20;
    store_ = SessionStore::open(path_, quick);
  }

  // Pushes the next n synthetic samples, their cycles going on from the last call; the ring
  // must have room for them.
  void pushNext(SpscRing<TelemetrySample>& ring, std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) ASSERT_TRUE(ring.push(synth_.sample(next_++)));
  }

  testing::SyntheticTelemetry synth_;
  std::uint64_t next_ = 0;
  TempDir dir_;
  fs::path path_ = dir_.file("rec.sqlite");
  std::unique_ptr<SessionStore> store_ = SessionStore::open(path_);
};

TEST_F(RecorderTest, EveryChannelOfEveryCycleRoundTripsBitExact) {
  std::mt19937_64 rng(21);
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 10'000; ++i) {
    TelemetrySample s = testing::randomSample(rng, kMaxJoints);
    s.cycle = i;  // consecutive cycles; every other field random bits, loop_time included
    samples.push_back(s);
  }
  // The chunks' columns encoded on the recorder's thread alone, and shared with helpers (the
  // default on a machine with two cores).
  for (const std::size_t threads : {1U, 3U}) {
    SCOPED_TRACE(threads);
    const std::int64_t id =
        test::beginTestSession(*store_, "P-" + std::to_string(threads), {"J1", "J2", "J3", "J4"});
    SpscRing<TelemetrySample> ring(2048);
    RecorderOptions options;
    options.encode_threads = threads;
    Recorder recorder(*store_, id, ring, options);
    recorder.start();
    pushAll(ring, samples);
    recorder.stop();
    const RecorderStatus st = recorder.status();
    EXPECT_EQ(st.state, RecorderState::kStopped);
    EXPECT_EQ(st.samples_received, samples.size());
    EXPECT_EQ(st.samples_written, samples.size());
    EXPECT_EQ(st.samples_dropped, 0U);
    EXPECT_EQ(st.samples_lost, 0U);
    EXPECT_FALSE(st.incomplete);
    EXPECT_TRUE(st.last_error.empty()) << st.last_error;
    EXPECT_GE(st.commits, 1U);

    auto review = SessionReview::open(path_);
    const auto back = review->loadSamples(id);
    ASSERT_EQ(back.size(), samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i)
      ASSERT_EQ(test::sampleDifference(back[i], samples[i]), "") << "sample " << i;
    EXPECT_EQ(review->session(id).summary.samples_written, 10'000);
  }
}

TEST_F(RecorderTest, ChunksHoldConsecutiveCyclesAndARestartAppends) {
  const std::int64_t id = test::beginTestSession(*store_);
  testing::SyntheticTelemetry synth;
  SpscRing<TelemetrySample> ring(8192);
  std::vector<TelemetrySample> first;
  for (std::uint64_t i = 0; i < 5000; ++i) first.push_back(synth.sample(i));
  {
    RecorderOptions small;
    small.chunk_samples = 1000;
    Recorder recorder(*store_, id, ring, small);
    recorder.start();
    pushAll(ring, first);
    recorder.stop();
  }
  std::vector<TelemetrySample> second;
  for (std::uint64_t i = 7000; i < 8500; ++i)
    second.push_back(synth.sample(i));  // a gap of 2000 cycles
  {
    Recorder recorder(*store_, id, ring);
    recorder.start();
    pushAll(ring, second);
    recorder.stop();
  }
  sqlite::Database db(path_.string(), SQLITE_OPEN_READONLY);
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM sample_chunk"), 6);
  EXPECT_EQ(db.queryInt("SELECT sum(sample_count) FROM sample_chunk"), 6500);
  EXPECT_EQ(db.queryInt("SELECT first_cycle FROM sample_chunk WHERE chunk_index = 5"), 7000);
  auto review = SessionReview::open(path_);
  EXPECT_EQ(review->session(id).summary.samples_written, 6500);
  const auto back = review->loadSamples(id);
  ASSERT_EQ(back.size(), 6500U);
  EXPECT_EQ(test::sampleDifference(back[4999], first.back()), "");
  EXPECT_EQ(test::sampleDifference(back[5000], second.front()), "");
}

TEST_F(RecorderTest, CommitsAtLeastEveryCommitIntervalWhileRecording) {
  const std::int64_t id = test::beginTestSession(*store_);
  testing::SyntheticTelemetry synth;
  SpscRing<TelemetrySample> ring(4096);
  Recorder recorder(*store_, id, ring);
  recorder.start();
  // 1 kHz for 0.8 s of wall time, pushed in 1 ms steps like the loop would.
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t pushed = 0;
  std::uint64_t worst_lag = 0;
  std::uint64_t seen_by_reader = 0;
  auto review = SessionReview::open(path_);
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(800)) {
    const auto due =
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                       std::chrono::steady_clock::now() - start)
                                       .count());
    while (pushed <= due) ring.push(synth.sample(pushed++));
    const RecorderStatus st = recorder.status();
    if (pushed > 300) worst_lag = std::max(worst_lag, pushed - st.samples_written);
    seen_by_reader = static_cast<std::uint64_t>(review->session(id).summary.samples_written);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  recorder.stop();
  // 250 ms of samples at 1 kHz, plus the scheduler's slack on a shared machine.
  EXPECT_LE(worst_lag, 250U + 200U);
  EXPECT_GE(recorder.status().commits, 3U);
  EXPECT_GT(seen_by_reader, 0U) << "a reader sees commits while the recording goes on";
  EXPECT_EQ(recorder.status().samples_written, pushed);
}

TEST_F(RecorderTest, FallingBehindMarksTheSessionIncompleteAndTheProducerCarriesOn) {
  const std::int64_t id = test::beginTestSession(*store_);
  testing::SyntheticTelemetry synth;
  SpscRing<TelemetrySample> ring(64);
  RecorderOptions slow;
  slow.idle_wait = std::chrono::milliseconds(300);
  Recorder recorder(*store_, id, ring, slow);
  recorder.start();
  std::uint64_t refused = 0;
  for (std::uint64_t i = 0; i < 2000; ++i) refused += ring.push(synth.sample(i)) ? 0 : 1;
  ASSERT_GT(refused, 0U);
  ASSERT_TRUE(waitFor([&] { return recorder.status().incomplete; }));
  recorder.stop();
  const RecorderStatus st = recorder.status();
  EXPECT_EQ(st.samples_dropped, refused);
  EXPECT_EQ(st.samples_received + st.samples_dropped, 2000U);
  EXPECT_EQ(st.samples_written, st.samples_received);
  EXPECT_NE(st.incomplete_reason.find("fell behind"), std::string::npos) << st.incomplete_reason;
  const auto s = SessionReview::open(path_)->session(id).summary;
  EXPECT_NE(s.incomplete_reason.find("fell behind"), std::string::npos);
  EXPECT_EQ(s.samples_dropped, static_cast<std::int64_t>(refused));
  EXPECT_EQ(s.samples_written, static_cast<std::int64_t>(st.samples_written));
}

TEST_F(RecorderTest, AnUnwritableDatabaseMarksTheSessionAndRecordingResumesAfterwards) {
  reopenWithShortBusyTimeout();
  const std::int64_t id = test::beginTestSession(*store_);
  SpscRing<TelemetrySample> ring(8192);
  RecorderOptions options;
  options.commit_interval = std::chrono::milliseconds(20);
  options.retry_interval = std::chrono::milliseconds(20);
  Recorder recorder(*store_, id, ring, options);
  recorder.start();
  pushNext(ring, 500);
  ASSERT_TRUE(waitFor([&] { return recorder.status().samples_written == 500; }));
  // Another program takes the write lock: the recorder's commits fail with "locked".
  sqlite::Database other(path_.string(), SQLITE_OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  pushNext(ring, 500);
  ASSERT_TRUE(waitFor([&] { return recorder.status().state == RecorderState::kFailed; }));
  pushNext(ring, 300);  // the loop carries on; these are drained and counted as lost
  ASSERT_TRUE(waitFor([&] { return recorder.status().samples_received == 1300; }));
  RecorderStatus st = recorder.status();
  EXPECT_TRUE(st.incomplete);
  EXPECT_NE(st.last_error.find("locked"), std::string::npos) << st.last_error;
  EXPECT_NE(st.incomplete_reason.find("writing the samples failed"), std::string::npos)
      << st.incomplete_reason;
  // Retries fail while the lock is held: the error says what failed, and why, as clearly.
  ASSERT_TRUE(waitFor([&] {
    return recorder.status().last_error.find("resuming after a failed write failed (locked)") !=
           std::string::npos;
  })) << recorder.status().last_error;
  EXPECT_NE(recorder.status().last_error.find("database is locked"), std::string::npos)
      << recorder.status().last_error;
  other.exec("ROLLBACK");
  ASSERT_TRUE(waitFor([&] { return recorder.status().state == RecorderState::kRecording; }));
  pushNext(ring, 400);
  recorder.stop();
  st = recorder.status();
  EXPECT_EQ(st.samples_dropped, 0U);
  EXPECT_EQ(st.samples_written + st.samples_lost, 1700U);
  EXPECT_EQ(st.samples_written, 900U);  // the 500 before, the 400 after
  auto review = SessionReview::open(path_);
  const auto s = review->session(id).summary;
  EXPECT_NE(s.incomplete_reason.find("writing the samples failed"), std::string::npos)
      << s.incomplete_reason;
  EXPECT_EQ(s.samples_written, 900);
  EXPECT_EQ(s.samples_lost, 800);
  const auto back = review->loadSamples(id);
  ASSERT_EQ(back.size(), 900U);
  EXPECT_EQ(back[499].cycle, 499U);
  EXPECT_EQ(back[500].cycle, 1300U);
  for (const auto& b : back)
    ASSERT_EQ(test::sampleDifference(b, synth_.sample(b.cycle)), "") << b.cycle;
}

// Commits are written on the writer thread and found failed only at the next commit: by then
// the chunk whose piece the failed commit held has filled and been sealed. What no commit wrote
// is counted lost once, what earlier commits wrote stays, and the chunk rows stay consistent.
TEST_F(RecorderTest, ACommitThatFailsOnTheWriterThreadLosesOnlyWhatItAndLaterSamplesHeld) {
  reopenWithShortBusyTimeout();
  const std::int64_t id = test::beginTestSession(*store_);
  SpscRing<TelemetrySample> ring(8192);
  RecorderOptions options;
  options.chunk_samples = 100;
  options.commit_interval = std::chrono::milliseconds(150);
  options.retry_interval = std::chrono::milliseconds(20);
  Recorder recorder(*store_, id, ring, options);
  recorder.start();
  pushNext(ring, 250);  // two full chunks and a piece of the third
  ASSERT_TRUE(waitFor([&] { return recorder.status().samples_written == 250; }));
  sqlite::Database other(path_.string(), SQLITE_OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  // The third chunk fills and a fourth begins; the commit that holds them fails on the writer.
  pushNext(ring, 100);
  ASSERT_TRUE(waitFor([&] { return recorder.status().commits_failed == 1; }));  // #15: no sleep
  pushNext(ring, 100);  // the fourth fills before that failure is collected
  ASSERT_TRUE(waitFor([&] { return recorder.status().state == RecorderState::kFailed; }));
  ASSERT_TRUE(waitFor([&] { return recorder.status().samples_received == 450; }));
  other.exec("ROLLBACK");
  ASSERT_TRUE(waitFor([&] { return recorder.status().state == RecorderState::kRecording; }));
  pushNext(ring, 250);
  recorder.stop();
  const RecorderStatus st = recorder.status();
  EXPECT_EQ(st.samples_received, 700U);
  EXPECT_EQ(st.samples_written, 500U);  // the 250 before, the 250 after
  EXPECT_EQ(st.samples_lost, 200U);
  auto review = SessionReview::open(path_);
  const auto s = review->session(id).summary;
  EXPECT_EQ(s.samples_written, 500);
  EXPECT_EQ(s.samples_lost, 200);
  sqlite::Database db(path_.string(), SQLITE_OPEN_READONLY);
  EXPECT_EQ(db.queryInt("SELECT sum(sample_count) FROM sample_chunk"), 500);
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM chunk_column c LEFT JOIN sample_chunk k USING "
                        "(session_id, chunk_index) WHERE k.chunk_index IS NULL"),
            0);
  const auto back = review->loadSamples(id);
  ASSERT_EQ(back.size(), 500U);
  EXPECT_EQ(back[249].cycle, 249U);
  EXPECT_EQ(back[250].cycle, 450U);
  for (std::size_t i = 0; i < back.size(); ++i) {
    if (i > 0) {
      ASSERT_LT(back[i - 1].cycle, back[i].cycle) << i;
    }
    ASSERT_EQ(test::sampleDifference(back[i], synth_.sample(back[i].cycle)), "") << back[i].cycle;
  }
}

}  // namespace
}  // namespace hybridarm::core
