// Benchmarks of the session store (issue #5): sustained insert of whole control cycles through
// the Recorder (column chunks, the layout the store uses) against one row per sample (the
// layout it does not use), database size per hour at 1 kHz, and the decimated load of one
// channel of a one-hour session for a plot. Data: testing::SyntheticTelemetry, the simulated J2
// exoskeleton's sample shape (see its header). Files go to $TMPDIR (default /tmp).
#include <benchmark/benchmark.h>
#include <sqlite3.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "core/store/channels.h"
#include "core/store/chunk_encoder.h"
#include "core/store/recorder.h"
#include "core/store/sample_chunk.h"
#include "core/store/sample_codec.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "core/store/testing/synthetic_telemetry.h"

namespace {

using namespace hybridarm::core;
namespace fs = std::filesystem;

constexpr std::uint64_t kSamplesPerHour = 3'600'000;  // 1 kHz
constexpr std::size_t kPoolSize = 1 << 16;

fs::path scratch(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  return fs::path(tmp != nullptr ? tmp : "/tmp") / name;
}

void removeDatabase(const fs::path& p) {
  for (const char* suffix : {"", "-wal", "-shm", "-writer.lock"}) fs::remove(p.string() + suffix);
}

std::uintmax_t databaseBytes(const fs::path& p) {
  std::uintmax_t total = 0;
  for (const char* suffix : {"", "-wal"}) {
    std::error_code ec;
    const auto size = fs::file_size(p.string() + suffix, ec);
    if (!ec) total += size;
  }
  return total;
}

std::int64_t beginSession(SessionStore& store) {
  SessionInfo info;
  info.patient_id = store.createPatient({"P-BENCH", "", std::nullopt, AffectedSide::kUnknown, ""});
  info.therapist = "bench";
  info.device_kind = "sim";
  info.device_name = "synthetic";
  info.profile_name = "paper-j2";
  info.mode = "patient_in_charge";
  info.joint_names = {"J2"};
  return store.beginSession(info);
}

// Consecutive samples from a pool of precomputed ones (the generator's sin/log would otherwise
// cost the producer more than the recorder costs); cycle and clocks continue past the pool.
struct SamplePool {
  explicit SamplePool(bool truth) {
    testing::SyntheticOptions o;
    o.truth = truth;
    const testing::SyntheticTelemetry synth(o);
    for (std::size_t i = 0; i < kPoolSize; ++i) pool.push_back(synth.sample(i));
  }
  TelemetrySample at(std::uint64_t i) const {
    TelemetrySample s = pool[i % kPoolSize];
    const auto t = static_cast<std::int64_t>(i) * 1'000'000;
    s.cycle = s.sensors.sequence = s.command.sequence = i;
    s.loop_time_ns = s.plant_time_ns = s.sensors.timestamp_ns = t;
    return s;
  }
  std::vector<TelemetrySample> pool;
};

// Pushes `n` samples through the real Recorder as fast as it drains them (never dropping);
// returns the CPU time of the recorder's threads (its own, encode helper, commit writer,
// checkpointer) [ns].
std::int64_t recordSamples(SessionStore& store, std::int64_t id, const SamplePool& pool,
                           std::uint64_t first, std::uint64_t n) {
  SpscRing<TelemetrySample> ring(1 << 11);
  RecorderOptions options;
  options.idle_wait = std::chrono::milliseconds(1);
  Recorder recorder(store, id, ring, options);
  recorder.start();
  for (std::uint64_t i = first; i < first + n; ++i) {
    // A full ring: the producer sleeps until half of it is free, as the headless loop waits for
    // room for its next batch (a spin would take the core that the recorder's encode helper
    // needs).
    if (ring.sizeApprox() >= ring.capacity()) {
      while (ring.sizeApprox() > ring.capacity() / 2)
        std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    ring.push(pool.at(i));
  }
  recorder.stop();
  if (recorder.status().samples_written < n) throw std::runtime_error("the recorder lost samples");
  return recorder.status().cpu_time_ns;
}

// Arguments: truth channels (1) or a device session (0); the new file's page size [B] (#18).
void BM_RecorderInsert(benchmark::State& state) {
  const bool truth = state.range(0) != 0;
  OpenOptions options;
  options.page_size_bytes = static_cast<int>(state.range(1));
  const SamplePool pool(truth);
  const auto path = scratch("hybridarm-bench-insert.sqlite");
  constexpr std::uint64_t kSamples = 3'000'000;
  std::uint64_t total = 0;
  std::uintmax_t bytes = 0;
  std::int64_t recorder_cpu_ns = 0;
  for (auto _ : state) {
    state.PauseTiming();
    removeDatabase(path);
    auto store = SessionStore::open(path, options);
    const std::int64_t id = beginSession(*store);
    const std::uintmax_t empty = databaseBytes(path);
    state.ResumeTiming();
    recorder_cpu_ns += recordSamples(*store, id, pool, 0, kSamples);
    state.PauseTiming();
    store.reset();  // checkpoints the WAL into the file
    bytes += databaseBytes(path) - empty;
    total += kSamples;
    state.ResumeTiming();
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
  state.counters["bytes/sample"] = static_cast<double>(bytes) / static_cast<double>(total);
  state.counters["MB/h@1kHz"] =
      static_cast<double>(bytes) / static_cast<double>(total) * kSamplesPerHour / 1e6;
  state.counters["channels"] =
      static_cast<double>(makeSessionChannels(std::vector<std::string>{"J2"}).size());
  // What one core of recorder does, whatever else the machine runs meanwhile.
  state.counters["samples/recorder-cpu-s"] =
      static_cast<double>(total) / (static_cast<double>(recorder_cpu_ns) * 1e-9);
  removeDatabase(path);
}
BENCHMARK(BM_RecorderInsert)
    ->Args({1, 4096})
    ->Args({0, 4096})
    ->Args({1, 8192})
    ->Args({1, 16384})
    ->Args({1, 65536})
    ->Args({0, 65536})
    ->ArgNames({"truth", "page"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// The codec alone: one full chunk (kDefaultChunkSamples cycles) of every J2 channel, encoded (on
// one thread, or on two as the recorder does on this machine) and decoded.
void BM_EncodeChunk(benchmark::State& state) {
  const SamplePool pool(state.range(0) != 0);
  ChunkBuffer buffer(makeSessionChannels(std::vector<std::string>{"J2"}), kDefaultChunkSamples);
  for (std::uint64_t i = 0; i < kDefaultChunkSamples; ++i) buffer.append(pool.at(i + 10'000));
  ChunkEncoder encoder(static_cast<std::size_t>(state.range(1)));
  EncodedChunk chunk;
  for (auto _ : state) {
    encoder.encode(buffer, chunk);
    benchmark::DoNotOptimize(chunk);
  }
  std::size_t bytes = 0;
  for (const auto& c : chunk.columns) bytes += c.data.size();
  state.counters["samples/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kDefaultChunkSamples), benchmark::Counter::kIsRate);
  state.counters["bytes/sample"] = static_cast<double>(bytes) / kDefaultChunkSamples;
}
BENCHMARK(BM_EncodeChunk)
    ->Args({1, 1})
    ->Args({0, 1})
    ->Args({1, 2})
    ->ArgNames({"truth", "threads"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The zstd level of the byte planes (#18): one full chunk on one thread, as BM_EncodeChunk, with
// a ColumnEncoder of the given level; the store writes kZstdLevel.
void BM_EncodeChunkZstdLevel(benchmark::State& state) {
  const SamplePool pool(state.range(0) != 0);
  ChunkBuffer buffer(makeSessionChannels(std::vector<std::string>{"J2"}), kDefaultChunkSamples);
  for (std::uint64_t i = 0; i < kDefaultChunkSamples; ++i) buffer.append(pool.at(i + 10'000));
  ColumnEncoder encoder(static_cast<int>(state.range(1)));
  EncodedChunk chunk;
  std::vector<double> grid_steps;
  for (auto _ : state) {
    beginEncodedChunk(buffer, 0, buffer.size(), chunk);
    grid_steps.resize(chunk.columns.size(), 0.0);
    for (std::size_t c = 0; c < chunk.columns.size(); ++c)
      encodeChunkColumn(buffer, c, 0, buffer.size(), encoder, chunk.columns[c], &grid_steps[c]);
    benchmark::DoNotOptimize(chunk);
  }
  std::size_t bytes = 0;
  for (const auto& c : chunk.columns) bytes += c.data.size();
  state.counters["samples/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kDefaultChunkSamples), benchmark::Counter::kIsRate);
  state.counters["bytes/sample"] = static_cast<double>(bytes) / kDefaultChunkSamples;
}
BENCHMARK(BM_EncodeChunkZstdLevel)
    ->ArgsProduct({{1, 0}, {-5, -3, -1, 1, 2, 3}})
    ->ArgNames({"truth", "level"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

void BM_DecodeChunk(benchmark::State& state) {
  const SamplePool pool(true);
  ChunkBuffer buffer(makeSessionChannels(std::vector<std::string>{"J2"}), kDefaultChunkSamples);
  for (std::uint64_t i = 0; i < kDefaultChunkSamples; ++i) buffer.append(pool.at(i + 10'000));
  ChunkEncoder encoder;
  EncodedChunk chunk;
  encoder.encode(buffer, chunk);
  ColumnDecoder decoder;
  std::vector<std::uint64_t> words;
  for (auto _ : state) {
    for (const auto& c : chunk.columns) {
      // A repeated column is read as the one it repeats (channel index = position here).
      const int same = sameColumnAs(c.data);
      const auto& blob = same < 0 ? c.data : chunk.columns[static_cast<std::size_t>(same)].data;
      decoder.decode(blob, kDefaultChunkSamples, words);
    }
    benchmark::DoNotOptimize(words);
  }
  state.counters["samples/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kDefaultChunkSamples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeChunk)->Unit(benchmark::kMicrosecond);

// The alternative layout: one row per sample, one SQL column per channel (REAL for f8, INTEGER
// otherwise), a prepared INSERT with every value bound, 250 000 rows per transaction, same page
// size, WAL and synchronous=FULL as the store.
void BM_RowPerSampleInsert(benchmark::State& state) {
  const SamplePool pool(true);
  const auto channels = makeSessionChannels(std::vector<std::string>{"J2"});
  const auto path = scratch("hybridarm-bench-rows.sqlite");
  constexpr std::uint64_t kSamples = 600'000;
  std::string create = "CREATE TABLE sample (session_id INTEGER NOT NULL";
  std::string insert = "INSERT INTO sample VALUES (?1";
  for (std::size_t c = 0; c < channels.size(); ++c) {
    create +=
        ", c" + std::to_string(c) + (channels[c].type == ChannelType::kF64 ? " REAL" : " INTEGER");
    insert += ", ?" + std::to_string(c + 2);
  }
  create += ", PRIMARY KEY (session_id, c0)) WITHOUT ROWID";
  insert += ")";
  std::uint64_t total = 0;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    removeDatabase(path);
    {
      sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
      db.exec("PRAGMA page_size = 16384; PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL");
      db.exec(create.c_str());
      sqlite::Statement st(db, insert);
      state.ResumeTiming();
      for (std::uint64_t begin = 0; begin < kSamples; begin += 250'000) {
        sqlite::Transaction tx(db);
        for (std::uint64_t i = begin; i < std::min(kSamples, begin + 250'000); ++i) {
          const TelemetrySample s = pool.at(i);
          st.reset();
          st.bind(1, std::int64_t{1});
          for (std::size_t c = 0; c < channels.size(); ++c) {
            const std::uint64_t w = readWord(s, channels[c].field);
            if (channels[c].type == ChannelType::kF64) {
              st.bind(static_cast<int>(c + 2), std::bit_cast<double>(w));
            } else {
              st.bind(static_cast<int>(c + 2), static_cast<std::int64_t>(w));
            }
          }
          st.run();
        }
        tx.commit();
      }
      state.PauseTiming();
    }
    bytes += databaseBytes(path);
    total += kSamples;
    state.ResumeTiming();
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
  state.counters["bytes/sample"] = static_cast<double>(bytes) / static_cast<double>(total);
  state.counters["MB/h@1kHz"] =
      static_cast<double>(bytes) / static_cast<double>(total) * kSamplesPerHour / 1e6;
  removeDatabase(path);
}
BENCHMARK(BM_RowPerSampleInsert)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

// A one-hour 1 kHz session (J2, simulated: truth valid), recorded once per run of the binary.
struct HourSession {
  HourSession() {
    removeDatabase(path);
    auto store = SessionStore::open(path);
    id = beginSession(*store);
    const SamplePool pool(true);
    recordSamples(*store, id, pool, 0, kSamplesPerHour);
    store->endSession(id, EndReason::kCompleted, 1);
    store.reset();
    bytes = databaseBytes(path);
  }
  ~HourSession() { removeDatabase(path); }
  fs::path path = scratch("hybridarm-bench-hour.sqlite");
  std::int64_t id = 0;
  std::uintmax_t bytes = 0;
};

HourSession& hour() {
  static HourSession session;
  return session;
}

void BM_LoadDecimatedOneHour(benchmark::State& state) {
  HourSession& h = hour();
  auto review = SessionReview::open(h.path);
  const std::vector<std::string> names{state.range(0) == 0 ? "J2.q" : "J2.Qe"};
  const auto buckets = static_cast<std::size_t>(state.range(1));
  for (auto _ : state) {
    auto d = review->loadDecimated(h.id, names, {}, buckets);
    benchmark::DoNotOptimize(d);
  }
  state.counters["file MB/h"] = static_cast<double>(h.bytes) / 1e6;
}
BENCHMARK(BM_LoadDecimatedOneHour)
    ->ArgsProduct({{0, 1}, {2000, 200}})
    ->ArgNames({"qe", "buckets"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_LoadRawOneHourOneChannel(benchmark::State& state) {
  HourSession& h = hour();
  auto review = SessionReview::open(h.path);
  const std::vector<std::string> names{"J2.Qe"};
  for (auto _ : state) {
    auto r = review->loadRaw(h.id, names);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LoadRawOneHourOneChannel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenWithQuickCheckOneHour(benchmark::State& state) {
  HourSession& h = hour();
  for (auto _ : state) {
    auto review = SessionReview::open(h.path);
    benchmark::DoNotOptimize(review);
  }
}
BENCHMARK(BM_OpenWithQuickCheckOneHour)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
