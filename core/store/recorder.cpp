#include "core/store/recorder.h"

#include "core/store/chunk_encoder.h"
#include "core/store/thread_cpu.h"
#include "core/store/wal_checkpointer.h"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <system_error>
#include <thread>
#include <utility>

namespace hybridarm::core {
namespace {

using Clock = std::chrono::steady_clock;  // commit cadence only: elapsed time, never a date

std::int64_t toInt64(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// Two threads where the machine has two cores: the control loop's core is busy at 1 kHz only
// for a fraction of each cycle, and a headless run waits for the recorder anyway.
std::size_t encodeThreads(std::size_t asked) {
  if (asked != 0) return asked;
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

}  // namespace

/// The recorder thread's state and steps. Built by start() on the owner thread, then used by
/// the recorder thread only.
///
/// Chunk life: the open chunk's new samples are committed at every commit as a "piece", a chunk
/// row of its own at the next free chunk_index (so a crash keeps them). When the chunk is full,
/// it is encoded whole and, in one transaction, replaces its pieces: each sample is encoded twice,
/// however often a slow session commits, and the stored chunks are large.
struct Recorder::Worker {
  struct Sealed {
    EncodedChunk chunk;
    std::int64_t index = 0;   // its chunk_index, where its first piece is
    std::int64_t pieces = 0;  // committed piece rows: index .. index + pieces - 1
    std::uint64_t samples = 0;
    std::uint64_t piece_samples = 0;  // of them, committed as pieces
  };

  Worker(Recorder& owner, std::vector<SessionChannel> channels)
      : r(owner),
        channel_count(channels.size()),
        buffers{ChunkBuffer(channels, owner.options_.chunk_samples),
                ChunkBuffer(channels, owner.options_.chunk_samples)},
        encoder(encodeThreads(owner.options_.encode_threads)) {}

  void ingest(std::span<const TelemetrySample> samples);
  void checkDrops();
  void seal();
  void commit();
  void fail(const StoreError& e);
  void retry();
  void updateSession(sqlite::Database& db, std::uint64_t written);

  Recorder& r;
  std::size_t channel_count;
  // Two buffers: the helpers encode a full one (start(), wait()) while the other fills.
  std::array<ChunkBuffer, 2> buffers;
  ChunkBuffer* buffer = &buffers[0];  // the open chunk's samples
  std::vector<Sealed> sealed;  // a pool: the first sealed_count are full and not yet committed
  std::size_t sealed_count = 0;
  EncodedChunk piece;
  std::int64_t open_index = 0;      // chunk_index of the open chunk (its first piece)
  std::int64_t pieces = 0;          // the open chunk's committed pieces
  std::uint64_t piece_samples = 0;  // the samples in them
  std::uint64_t final_samples = 0;  // samples in rows that stay (and from earlier recorders)
  std::uint64_t lost = 0;
  std::uint64_t drop_base = 0;
  bool failed = false;
  std::string reason;  // the incomplete reason to persist
  Clock::time_point next_retry{};
  // Last: destroyed first, it joins its helpers before the chunks they write into go.
  ChunkEncoder encoder;
};

void Recorder::Worker::ingest(std::span<const TelemetrySample> samples) {
  if (failed) {
    lost += samples.size();
    r.lost_.store(lost);
    return;
  }
  // Runs of consecutive cycles that fit the open chunk go in at once; a gap in the cycles (the
  // ring dropped samples) or a full chunk seals it.
  while (!samples.empty()) {
    if (!buffer->empty() && samples.front().cycle != buffer->lastCycle() + 1) seal();
    const std::size_t room = buffer->capacity() - buffer->size();
    std::size_t run = 1;
    while (run < samples.size() && run < room && samples[run].cycle == samples[run - 1].cycle + 1)
      ++run;
    buffer->append(samples.first(run));
    samples = samples.subspan(run);
    if (buffer->full()) seal();
  }
}

void Recorder::Worker::checkDrops() {
  const std::uint64_t drops = r.ring_.dropped() - drop_base;
  if (drops <= r.dropped_.load()) return;
  r.dropped_.store(drops);
  const std::string text = "the recorder fell behind: the telemetry ring dropped samples";
  if (reason.empty()) reason = text;
  r.setIncomplete(text);
}

void Recorder::Worker::seal() {
  if (buffer->empty()) return;
  // The chunk started before is done, so its buffer is free, and its slot in sealed is written.
  encoder.wait();
  if (sealed.size() <= sealed_count) sealed.emplace_back();
  Sealed& s = sealed[sealed_count++];
  encoder.start(*buffer, s.chunk);
  s.index = open_index;
  s.pieces = pieces;
  s.samples = buffer->size();
  s.piece_samples = piece_samples;
  buffer = buffer == &buffers[0] ? &buffers[1] : &buffers[0];
  buffer->clear();
  ++open_index;
  pieces = 0;
  piece_samples = 0;
}

void Recorder::Worker::updateSession(sqlite::Database& db, std::uint64_t written) {
  auto& st = db.cached(
      "UPDATE session SET samples_written = ?2, samples_dropped = ?3, samples_lost = ?4, "
      "incomplete_reason = coalesce(incomplete_reason, ?5) WHERE id = ?1");
  st.bind(1, r.session_id_).bind(2, toInt64(written)).bind(3, toInt64(r.dropped_.load()));
  st.bind(4, toInt64(lost)).bindTextOrNull(5, reason).run();
}

void Recorder::Worker::commit() {
  if (failed) return;
  encoder.wait();  // the last sealed chunk
  const bool new_piece = buffer->size() > piece_samples;
  if (new_piece) encoder.encode(*buffer, piece_samples, buffer->size(), piece);
  std::uint64_t written = final_samples + buffer->size();
  for (std::size_t i = 0; i < sealed_count; ++i) written += sealed[i].samples;
  try {
    r.store_.withDatabase([&](sqlite::Database& db) {
      sqlite::Transaction tx(db);
      // In chunk order: a full chunk's pieces go before the next chunk's first piece takes
      // one of their indices.
      for (std::size_t i = 0; i < sealed_count; ++i) {
        const Sealed& s = sealed[i];
        if (s.pieces > 1)
          deleteSessionChunks(db, r.session_id_, s.index + 1, s.index + s.pieces - 1,
                              channel_count);
        writeSessionChunk(db, r.session_id_, s.index, s.chunk);
      }
      if (new_piece) writeSessionChunk(db, r.session_id_, open_index + pieces, piece);
      updateSession(db, written);
      tx.commit();
    });
  } catch (const StoreError& e) {
    fail(e);
    return;
  }
  for (std::size_t i = 0; i < sealed_count; ++i) final_samples += sealed[i].samples;
  sealed_count = 0;
  if (new_piece) {
    ++pieces;
    piece_samples = buffer->size();
  }
  r.written_.store(written);
  r.commits_.fetch_add(1);
}

void Recorder::Worker::fail(const StoreError& e) {
  // What earlier commits wrote stays, as the pieces it was written in; the rest is lost, and new
  // chunks start above every index those pieces hold.
  std::int64_t next_free = open_index + pieces;
  for (std::size_t i = 0; i < sealed_count; ++i) {
    const Sealed& s = sealed[i];
    final_samples += s.piece_samples;
    lost += s.samples - s.piece_samples;
    next_free = std::max(next_free, s.index + s.pieces);
  }
  final_samples += piece_samples;
  lost += buffer->size() - piece_samples;
  r.lost_.store(lost);
  open_index = next_free;
  pieces = 0;
  piece_samples = 0;
  sealed_count = 0;
  buffer->clear();
  failed = true;
  std::string text =
      "writing the samples failed (" + std::string(storeErrorKindName(e.kind())) + "): " + e.what();
  if (e.kind() == StoreErrorKind::kIo || e.kind() == StoreErrorKind::kDiskFull) {
    const std::string why = diagnoseWriteFailure(r.store_.path());
    if (!why.empty()) text += "; " + why;
  }
  if (reason.empty()) reason = text;
  r.setError(text);
  r.setIncomplete(text);
  r.state_.store(RecorderState::kFailed);
  next_retry = Clock::now() + r.options_.retry_interval;
}

void Recorder::Worker::retry() {
  try {
    r.store_.withDatabase([&](sqlite::Database& db) {
      // Best effort: a truncated WAL may be all that a file size limit needs to take writes again.
      sqlite3_wal_checkpoint_v2(db.handle(), nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
      sqlite::Transaction tx(db);
      updateSession(db, final_samples);
      tx.commit();
    });
    failed = false;
    r.written_.store(final_samples);
    r.state_.store(RecorderState::kRecording);
  } catch (const StoreError& e) {
    r.setError(e.what());
    next_retry = Clock::now() + r.options_.retry_interval;
  }
}

Recorder::Recorder(SessionStore& store, std::int64_t session_id, SpscRing<TelemetrySample>& ring,
                   RecorderOptions options)
    : store_(store), session_id_(session_id), ring_(ring), options_(options) {}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  if (thread_.joinable()) return;
  std::vector<SessionChannel> channels = store_.sessionChannels(session_id_);
  for (const SessionChannel& c : channels) {
    if (!c.known) {
      throw StoreError(StoreErrorKind::kInvalidArgument,
                       "session " + std::to_string(session_id_) + " has channel '" + c.name +
                           "', which this build does not record: it was begun by another version");
    }
  }
  auto worker = std::make_unique<Worker>(*this, std::move(channels));
  store_.withDatabase([&](sqlite::Database& db) {
    auto& st = db.cached(
        "SELECT coalesce((SELECT max(chunk_index) + 1 FROM sample_chunk WHERE session_id = ?1), "
        "0), "
        "coalesce((SELECT sum(sample_count) FROM sample_chunk WHERE session_id = ?1), 0)");
    st.bind(1, session_id_);
    st.step();
    worker->open_index = st.columnInt(0);
    worker->final_samples = static_cast<std::uint64_t>(st.columnInt(1));
    st.reset();
  });
  store_.beginRecording(session_id_);
  startCheckpointer();
  worker->drop_base = ring_.dropped();
  written_.store(worker->final_samples);
  worker_ = std::move(worker);
  stop_requested_.store(false);
  state_.store(RecorderState::kRecording);
  try {
    thread_ = std::thread([this] { threadMain(); });
  } catch (...) {
    state_.store(RecorderState::kIdle);
    stopCheckpointer();
    store_.endRecording(session_id_);
    throw;
  }
}

void Recorder::startCheckpointer() {
  try {
    auto checkpointer = std::make_unique<WalCheckpointer>(store_.path());
    checkpointer->start();
    store_.withDatabase([](sqlite::Database& db) { db.exec("PRAGMA wal_autocheckpoint = 0"); });
    checkpointer_ = std::move(checkpointer);
  } catch (const StoreError&) {
    // The writer checkpoints in its commits, as SQLite does by default: slower, as safe.
  } catch (const std::system_error&) {
  }
}

void Recorder::stopCheckpointer() noexcept {
  if (!checkpointer_) return;
  checkpointer_->stop();  // a last checkpoint: the WAL is in the file
  const std::int64_t checkpoint_cpu = checkpointer_->cpuTimeNs();
  checkpointer_.reset();
  cpu_time_ns_.store(worker_cpu_ns_.load() + checkpoint_cpu);
  try {
    store_.withDatabase([](sqlite::Database& db) { db.exec("PRAGMA wal_autocheckpoint = 1000"); });
  } catch (const StoreError&) {
    // The connection's auto-checkpoint stays off until it is reopened; the WAL keeps the data.
  }
}

void Recorder::publishCpuTime(std::int64_t worker_ns) noexcept {
  worker_cpu_ns_.store(worker_ns);
  cpu_time_ns_.store(worker_ns + (checkpointer_ ? checkpointer_->cpuTimeNs() : 0));
}

void Recorder::stop() noexcept {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(wake_mutex_);
    stop_requested_.store(true);
  }
  wake_.notify_all();
  thread_.join();
  worker_.reset();
  stopCheckpointer();
  store_.endRecording(session_id_);
}

RecorderStatus Recorder::status() const {
  RecorderStatus s;
  s.state = state_.load();
  s.samples_received = received_.load();
  s.samples_written = written_.load();
  s.samples_dropped = dropped_.load();
  s.samples_lost = lost_.load();
  s.commits = commits_.load();
  s.incomplete = incomplete_.load();
  s.cpu_time_ns = cpu_time_ns_.load();
  std::lock_guard lock(text_mutex_);
  s.incomplete_reason = incomplete_reason_;
  s.last_error = last_error_;
  return s;
}

void Recorder::setIncomplete(const std::string& reason) {
  std::lock_guard lock(text_mutex_);
  if (incomplete_reason_.empty()) incomplete_reason_ = reason;
  incomplete_.store(true);
}

void Recorder::setError(const std::string& error) {
  std::lock_guard lock(text_mutex_);
  last_error_ = error;
}

void Recorder::threadMain() noexcept {
  Worker& k = *worker_;
  const std::size_t batch = options_.batch_samples == 0 ? 1 : options_.batch_samples;
  auto next_commit = Clock::now() + options_.commit_interval;
  // Naps of 200 us for up to eight near-empty looks after a busy one, then idle_wait.
  constexpr auto kBusyNap = std::chrono::microseconds(200);
  constexpr int kBusyLooks = 8;
  int busy_looks = 0;
  try {
    for (;;) {
      const bool stopping = stop_requested_.load();
      // In place: a sample is copied once, from its ring slot into the chunk's columns.
      const std::size_t n =
          ring_.consume(batch, [&k](std::span<const TelemetrySample> s) { k.ingest(s); });
      received_.fetch_add(n);
      k.checkDrops();
      const auto now = Clock::now();
      if (!k.failed && now >= next_commit) {
        k.commit();
        next_commit = now + options_.commit_interval;
        publishCpuTime(threadCpuNs() + k.encoder.helperCpuTimeNs());
      }
      if (k.failed && now >= k.next_retry) k.retry();
      // Fewer than a batch: the ring is drained. Asleep only when little came since the last
      // look (a 1 kHz loop's 25 ms): a faster producer (a headless run) would fill its ring
      // meanwhile and wait for the recorder. Right after busy looks, a short nap only: such a
      // producer was merely slow to get a core back.
      if (n < batch) {
        if (stopping) break;
        if (n < batch / 8) {
          const auto nap = busy_looks > 0 ? std::min<Clock::duration>(options_.idle_wait, kBusyNap)
                                          : Clock::duration(options_.idle_wait);
          busy_looks = busy_looks > 0 ? busy_looks - 1 : 0;
          std::unique_lock lock(wake_mutex_);
          wake_.wait_for(lock, nap, [this] { return stop_requested_.load(); });
        } else {
          busy_looks = kBusyLooks;
        }
      } else {
        busy_looks = kBusyLooks;
      }
    }
    k.seal();
    k.commit();
    if (k.failed) k.retry();
  } catch (const std::exception& e) {
    // Only std::bad_alloc gets here: every database failure is handled by fail()/retry().
    setError(std::string("the recorder stopped: ") + e.what());
    setIncomplete(std::string("the recorder stopped: ") + e.what());
  }
  publishCpuTime(threadCpuNs() + k.encoder.helperCpuTimeNs());
  state_.store(RecorderState::kStopped);
}

}  // namespace hybridarm::core
