#include "core/store/session_review.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <limits>

#include "core/store/recorder.h"
#include "core/store/sample_chunk.h"
#include "core/store/sample_codec.h"
#include "core/store/sqlite_db.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

constexpr std::int64_t kDay = 86'400'000'000'000;

void record(SessionStore& store, std::int64_t id, const std::vector<TelemetrySample>& samples) {
  SpscRing<TelemetrySample> ring(8192);
  Recorder recorder(store, id, ring);
  recorder.start();
  for (const auto& s : samples) {
    ASSERT_TRUE(test::waitFor([&] { return ring.sizeApprox() < ring.capacity(); }));
    ring.push(s);
  }
  recorder.stop();
  ASSERT_EQ(recorder.status().samples_written, samples.size());
}

class ReviewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto anna = store_->createPatient({"P-A", "Anna", 1950, AffectedSide::kLeft, ""});
    const auto bert = store_->createPatient({"P-B", "Bert", 1960, AffectedSide::kRight, ""});
    auto info = test::sessionInfoFor(anna);
    info.started_unix_ns = 100 * kDay;
    s1_ = store_->beginSession(info);
    store_->endSession(s1_, EndReason::kCompleted, 100 * kDay + 1);
    info.started_unix_ns = 101 * kDay;
    info.mode = "robot_in_charge";
    s2_ = store_->beginSession(info);
    store_->endSession(s2_, EndReason::kFault, 101 * kDay + 1);
    info = test::sessionInfoFor(bert);
    info.started_unix_ns = 102 * kDay;
    s3_ = store_->beginSession(info);
    store_->logEvent(s3_, {0, 5, EventKind::kModeSwitch, std::nullopt, "robot_in_charge",
                           Actor::kTherapist, ""});
  }

  TempDir dir_;
  fs::path path_ = dir_.file("review.sqlite");
  std::unique_ptr<SessionStore> store_ = SessionStore::open(path_);
  std::int64_t s1_ = 0;
  std::int64_t s2_ = 0;
  std::int64_t s3_ = 0;
};

std::vector<std::int64_t> ids(const std::vector<SessionSummary>& list) {
  std::vector<std::int64_t> out;
  for (const auto& s : list) out.push_back(s.id);
  return out;
}

TEST_F(ReviewTest, ListsAndFiltersSessions) {
  auto review = SessionReview::open(path_);
  using V = std::vector<std::int64_t>;
  EXPECT_EQ(ids(review->listSessions()), (V{s1_, s2_, s3_}));
  SessionFilter f;
  f.patient_code = "P-A";
  EXPECT_EQ(ids(review->listSessions(f)), (V{s1_, s2_}));
  f = {};
  f.started_from_unix_ns = 101 * kDay;
  f.started_to_unix_ns = 102 * kDay - 1;
  EXPECT_EQ(ids(review->listSessions(f)), (V{s2_}));
  f = {};
  f.mode = "robot_in_charge";  // s2 started in it, s3 switched to it
  EXPECT_EQ(ids(review->listSessions(f)), (V{s2_, s3_}));
  f = {};
  f.end_reason = EndReason::kFault;
  EXPECT_EQ(ids(review->listSessions(f)), (V{s2_}));
  f = {};
  f.open_only = true;
  EXPECT_EQ(ids(review->listSessions(f)), (V{s3_}));
  f.patient_code = "nobody";
  EXPECT_TRUE(review->listSessions(f).empty());
  EXPECT_EQ(review->patients().size(), 2U);
  EXPECT_EQ(review->patient(review->listSessions()[0].patient_id)->info.code, "P-A");
}

TEST_F(ReviewTest, LoadsAnyChannelsOverATimeRangeBitExact) {
  testing::SyntheticTelemetry synth;
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 9000; ++i) samples.push_back(synth.sample(i));
  record(*store_, s3_, samples);
  auto review = SessionReview::open(path_);
  const std::vector<std::string> names{"J2.q", "J2.truth.Qh", "cycle", "wake_latency"};
  // [1.5 s, 6 s] at 1 kHz: cycles 1500..6000 inclusive, across chunk boundaries (4096 cycles).
  const RawSeries r = review->loadRaw(s3_, names, {1'500'000'000, 6'000'000'000});
  ASSERT_EQ(r.t_ns.size(), 4501U);
  ASSERT_EQ(r.channels.size(), 4U);
  for (std::size_t i = 0; i < r.t_ns.size(); ++i) {
    const TelemetrySample& s = samples[1500 + i];
    ASSERT_EQ(r.t_ns[i], s.loop_time_ns);
    ASSERT_EQ(r.cycle[i], s.cycle);
    ASSERT_TRUE(
        test::sameBits(std::bit_cast<double>(r.channels[0].words[i]), s.sensors.joints[0].q_rad));
    ASSERT_TRUE(test::sameBits(r.channels[1].value(i), s.sensors.truth[0].interaction_torque_nm));
    ASSERT_EQ(r.channels[2].words[i], s.cycle);
    ASSERT_EQ(static_cast<std::int64_t>(r.channels[3].words[i]), s.wake_latency_ns);
  }
  EXPECT_EQ(review->loadRaw(s3_, names, {20'000'000'000, 30'000'000'000}).t_ns.size(), 0U);
  EXPECT_EQ(review->sampleSpan(s3_)->to_ns, 8'999'000'000);
  EXPECT_FALSE(review->sampleSpan(s1_));
  try {
    (void)review->loadRaw(s3_, std::vector<std::string>{"J2.nope"});
    ADD_FAILURE();
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("J2.truth.Qh"), std::string::npos)
        << "the message lists the channels";
  }
}

// The decimation against a brute-force min/max over the same samples, for bucket counts that
// take the per-chunk shortcut (few buckets) and that decode every chunk (many).
TEST_F(ReviewTest, DecimatedMinMaxMatchesBruteForce) {
  testing::SyntheticTelemetry synth;
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 30'000; ++i) {
    TelemetrySample s = synth.sample(i);
    if (i % 997 == 0) s.sensors.joints[0].pa_kpa = std::numeric_limits<double>::quiet_NaN();
    samples.push_back(s);
  }
  record(*store_, s3_, samples);
  auto review = SessionReview::open(path_);
  const std::vector<std::string> names{"J2.pa", "J2.Qe"};
  for (const std::size_t buckets : {1UL, 3UL, 7UL, 100UL, 2000UL}) {
    for (const TimeRange range : {TimeRange{}, TimeRange{2'345'000'000, 17'654'000'000}}) {
      const auto d = review->loadDecimated(s3_, names, range, buckets);
      ASSERT_EQ(d.size(), 2U);
      const std::int64_t from = std::max<std::int64_t>(range.from_ns, 0);
      const std::int64_t to = std::min<std::int64_t>(range.to_ns, 29'999'000'000);
      ASSERT_EQ(d[0].from_ns, from);
      std::vector<double> lo(buckets, std::numeric_limits<double>::quiet_NaN());
      std::vector<double> hi(buckets, std::numeric_limits<double>::quiet_NaN());
      std::vector<std::uint64_t> count(buckets, 0);
      for (const auto& s : samples) {
        if (s.loop_time_ns < from || s.loop_time_ns > to) continue;
        const auto b = std::min(
            buckets - 1,
            static_cast<std::size_t>(static_cast<double>(s.loop_time_ns - from) / d[0].bucket_ns));
        ++count[b];
        const double v = s.sensors.joints[0].pa_kpa;
        if (std::isnan(v)) continue;
        lo[b] = std::isnan(lo[b]) ? v : std::min(lo[b], v);
        hi[b] = std::isnan(hi[b]) ? v : std::max(hi[b], v);
      }
      for (std::size_t b = 0; b < buckets; ++b) {
        ASSERT_EQ(d[0].count[b], count[b]) << buckets << " buckets, bucket " << b;
        ASSERT_TRUE(test::sameBits(d[0].min[b], lo[b])) << buckets << " buckets, bucket " << b;
        ASSERT_TRUE(test::sameBits(d[0].max[b], hi[b])) << buckets << " buckets, bucket " << b;
        ASSERT_EQ(d[1].count[b], count[b]);
      }
    }
  }
  EXPECT_THROW((void)review->loadDecimated(s3_, names, {}, 0), StoreError);
  EXPECT_TRUE(review->loadDecimated(s1_, names, {}, 10)[0].count.empty());
}

// #17: a grid as given, not clipped to the samples' span: a plot's pixel columns start before the
// first sample and end after the last when zoomed out or panned. Each bucket is the brute-force
// min/max of the samples inside [from + b w, from + (b + 1) w), computed here without indexOf().
TEST_F(ReviewTest, DecimatedOnAGridIsTheMinMaxOfEachBucketsSpan) {
  testing::SyntheticTelemetry synth;
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 12'000; ++i) samples.push_back(synth.sample(i));
  record(*store_, s3_, samples);
  auto review = SessionReview::open(path_);
  const std::vector<std::string> names{"J2.Qe"};
  // 2.5 ms wide from -1 s (400 empty buckets first), 700 px of 4.7 ms, 13 of 1 s, and a grid that
  // reaches past the last sample (at 11.999 s).
  for (const BucketGrid grid :
       {BucketGrid{-1'000'000'000, 2.5e6, 2000}, BucketGrid{1'234'567'891, 4.7e6, 700},
        BucketGrid{0, 1e9, 13}, BucketGrid{11'000'000'000, 0.37e6, 5000}}) {
    const auto d = review->loadDecimated(s3_, names, grid);
    ASSERT_EQ(d.size(), 1U);
    ASSERT_EQ(d[0].from_ns, grid.from_ns);
    ASSERT_EQ(d[0].count.size(), grid.count);
    for (std::size_t b = 0; b < grid.count; ++b) {
      const double lo_t =
          static_cast<double>(grid.from_ns) + static_cast<double>(b) * grid.bucket_ns;
      const double hi_t = lo_t + grid.bucket_ns;
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
      std::uint64_t count = 0;
      for (const auto& s : samples) {
        const auto t = static_cast<double>(s.loop_time_ns);
        if (t < lo_t || t >= hi_t) continue;
        ++count;
        lo = std::min(lo, s.outputs.joints[0].qe_nm);
        hi = std::max(hi, s.outputs.joints[0].qe_nm);
      }
      ASSERT_EQ(d[0].count[b], count) << grid.count << " buckets, bucket " << b;
      if (count == 0) {
        EXPECT_TRUE(std::isnan(d[0].min[b]));
        continue;
      }
      ASSERT_EQ(d[0].min[b], lo) << grid.count << " buckets, bucket " << b;
      ASSERT_EQ(d[0].max[b], hi) << grid.count << " buckets, bucket " << b;
    }
  }
  // lastNs() and indexOf() at the edges: 3 buckets of 2.5 ns from 10 cover 10..17.
  const BucketGrid g{10, 2.5, 3};
  EXPECT_EQ(g.lastNs(), 17);
  EXPECT_EQ(g.indexOf(9), 3U);
  EXPECT_EQ(g.indexOf(10), 0U);
  EXPECT_EQ(g.indexOf(12), 0U);
  EXPECT_EQ(g.indexOf(13), 1U);
  EXPECT_EQ(g.indexOf(17), 2U);
  EXPECT_EQ(g.indexOf(18), 3U);
  EXPECT_THROW((void)review->loadDecimated(s3_, names, BucketGrid{0, 0.0, 10}), StoreError);
  EXPECT_THROW((void)review->loadDecimated(s3_, names, BucketGrid{0, 1.0, 0}), StoreError);
}

// #18: a column stored as a repeat of an earlier one reads as that one; a reference that points
// at itself or a later column (a damaged file) is refused, not followed.
TEST_F(ReviewTest, ARepeatedColumnReadsAsTheOneItRepeatsAndABadReferenceIsRefused) {
  testing::SyntheticTelemetry synth;
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 2000; ++i) samples.push_back(synth.sample(i));
  record(*store_, s3_, samples);
  store_.reset();
  const std::vector<std::string> names{"J2.cmd.a.exhaust", "J2.cmd.b.inlet"};
  int index = -1;
  {
    auto review = SessionReview::open(path_);
    const RawSeries raw = review->loadRaw(s3_, names);
    ASSERT_EQ(raw.channels.size(), 2U);
    ASSERT_EQ(raw.channels[1].words.size(), samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      ASSERT_TRUE(test::sameBits(raw.channels[1].value(i),
                                 samples[i].command.joints[0].bundle_b.inlet_opening));
    }
    index = raw.channels[1].channel.index;
  }
  {
    sqlite::Database db(path_.string(), SQLITE_OPEN_READWRITE);
    std::vector<std::uint8_t> itself;
    appendSameColumn(itself, index);
    sqlite::Statement st(db,
                         "UPDATE chunk_column SET data = ?1 WHERE session_id = ?2 AND "
                         "channel_index = ?3");
    st.bindBlob(1, itself).bind(2, s3_).bind(3, static_cast<std::int64_t>(index));
    st.run();
  }
  auto review = SessionReview::open(path_);
  try {
    (void)review->loadRaw(s3_, names);
    ADD_FAILURE() << "a column that repeats itself was read";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt) << e.what();
    EXPECT_NE(std::string(e.what()).find("not an earlier one"), std::string::npos) << e.what();
  }
}

// #18: a forged sample_count (a damaged or hostile file) is refused before anything is allocated
// for it; 2^40 samples would be terabytes, and the OOM kill would take the control loop along.
TEST_F(ReviewTest, AForgedSampleCountIsRefusedBeforeAnyAllocation) {
  testing::SyntheticTelemetry synth;
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 300; ++i) samples.push_back(synth.sample(i));
  record(*store_, s3_, samples);
  SessionEvent fault{0, 1, EventKind::kFault, 7, "velocity limit", Actor::kSupervisor, ""};
  (void)store_->logFault(s3_, fault, std::span(samples).first(100));
  store_.reset();
  {
    sqlite::Database db(path_.string(), SQLITE_OPEN_READWRITE);
    db.exec("UPDATE sample_chunk SET sample_count = 1099511627776");
    db.exec("UPDATE black_box SET sample_count = 1099511627776");
  }
  auto review = SessionReview::open(path_);
  const auto expect_refused = [](const auto& f, const char* what) {
    try {
      f();
      ADD_FAILURE() << what << ": a forged count was accepted";
    } catch (const StoreError& e) {
      EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt) << what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("says it holds 1099511627776 samples"),
                std::string::npos)
          << what << ": " << e.what();
    }
  };
  const std::vector<std::string> q{"J2.q"};
  expect_refused([&] { (void)review->loadRaw(s3_, q); }, "loadRaw");
  expect_refused([&] { (void)review->loadSamples(s3_); }, "loadSamples");
  expect_refused(
      [&] {
        (void)review->loadDecimated(s3_, q, {0, 1'000'000'000}, 10);
      },
      "loadDecimated");
  expect_refused([&] { (void)review->blackBoxes(s3_); }, "blackBoxes");
}

TEST_F(ReviewTest, AWriterRefusesABlackBoxOrChunkLongerThanAReaderAccepts) {  // #18
  std::vector<TelemetrySample> box(kMaxStoredSamples + 1);
  SessionEvent fault{0, 1, EventKind::kFault, 7, "velocity limit", Actor::kSupervisor, ""};
  try {
    (void)store_->logFault(s3_, fault, box);
    ADD_FAILURE() << "a black box of " << box.size() << " samples was written";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kInvalidArgument) << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 65536"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      ChunkBuffer(makeSessionChannels(std::vector<std::string>{"J2"}), kMaxStoredSamples + 1),
      StoreError);
}

// #18: loop_time stored with another dtype is no time axis; loadSamples used to search past the
// end of its channel list for it. Every read that needs the axis refuses the session instead.
TEST_F(ReviewTest, ALoopTimeOfAnotherDtypeIsRefused) {
  testing::SyntheticTelemetry synth;
  std::vector<TelemetrySample> samples;
  for (std::uint64_t i = 0; i < 300; ++i) samples.push_back(synth.sample(i));
  record(*store_, s3_, samples);
  store_.reset();
  {
    sqlite::Database db(path_.string(), SQLITE_OPEN_READWRITE);
    db.exec("UPDATE session_channel SET dtype = 'f8' WHERE name = 'loop_time'");
  }
  auto review = SessionReview::open(path_);
  const auto expect_refused = [](const auto& f, const char* what) {
    try {
      f();
      ADD_FAILURE() << what << ": read with a loop_time of dtype f8";
    } catch (const StoreError& e) {
      EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt) << what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("'loop_time' channel has dtype f8, not i8"),
                std::string::npos)
          << what << ": " << e.what();
    }
  };
  const std::vector<std::string> q{"J2.q"};
  expect_refused([&] { (void)review->loadSamples(s3_); }, "loadSamples");
  expect_refused([&] { (void)review->loadRaw(s3_, q); }, "loadRaw");
  expect_refused(
      [&] {
        (void)review->loadDecimated(s3_, q, {0, 1'000'000'000}, 10);
      },
      "loadDecimated");
}

}  // namespace
}  // namespace hybridarm::core
