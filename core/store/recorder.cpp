#include "core/store/recorder.h"

#include "core/store/chunk_encoder.h"
#include "core/store/thread_cpu.h"
#include "core/store/wal_checkpointer.h"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string_view>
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

/// One job at a time on a thread of its own: the recorder's commits, so that SQLite and the file
/// system write one commit's rows while the recorder thread goes on taking samples from the ring
/// and sealing chunks. post() and wait() from one owner thread; cpuTimeNs() from any.
class CommitWriter {
 public:
  CommitWriter() : thread_([this] { main(); }) {}
  CommitWriter(const CommitWriter&) = delete;
  CommitWriter& operator=(const CommitWriter&) = delete;
  ~CommitWriter() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }

  /// Runs `job` on the writer thread; the job posted before must have been wait()ed for.
  void post(std::function<void()> job) {
    {
      std::lock_guard lock(mutex_);
      job_ = std::move(job);
      done_ = false;
    }
    changed_.notify_all();
  }
  /// Waits for the posted job; returns what it threw (null when it succeeded).
  std::exception_ptr wait() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return done_; });
    return std::exchange(error_, nullptr);
  }
  [[nodiscard]] std::int64_t cpuTimeNs() const noexcept { return cpu_time_ns_.load(); }

 private:
  void main() noexcept {
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [this] { return stopping_ || job_; });
      if (!job_) return;  // stopping, nothing posted
      std::function<void()> job = std::move(job_);
      job_ = nullptr;
      lock.unlock();
      std::exception_ptr error;
      try {
        job();
      } catch (...) {
        error = std::current_exception();
      }
      cpu_time_ns_.store(threadCpuNs());
      lock.lock();
      error_ = error;
      done_ = true;
      changed_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> job_;
  std::exception_ptr error_;
  bool done_ = true;
  bool stopping_ = false;
  std::atomic<std::int64_t> cpu_time_ns_{0};
  std::thread thread_;  // last: started once the rest is built
};

}  // namespace

/// The recorder thread's state and steps. Built by start() on the owner thread, then used by
/// the recorder thread only.
///
/// Chunk life: the open chunk's new samples are committed at every commit as a "piece", a chunk
/// row of its own at the next free chunk_index (so a crash keeps them). When the chunk is full,
/// it is encoded whole and, in one transaction, replaces its pieces: each sample is encoded twice,
/// however often a slow session commits, and the stored chunks are large.
///
/// Commits are written on a writer thread (CommitWriter): commit() hands the sealed chunks and
/// the new piece over as a Flight and returns; the next commit() (or the last, at stop) first
/// collects it. The bookkeeping assumes the flight lands; when it fails, failFlight() takes back
/// what it did not write before fail() counts the loss.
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

  /// A commit out on the writer thread: its rows and what the session row gets.
  struct Flight {
    std::vector<Sealed> sealed;  // a pool like Worker::sealed; the first count are written
    std::size_t count = 0;
    EncodedChunk piece;
    bool has_piece = false;
    std::int64_t piece_row = 0;      // the piece's chunk_index
    std::int64_t piece_chunk = 0;    // the index of the chunk it is a piece of
    std::int64_t pieces_before = 0;  // that chunk's committed pieces and samples without it
    std::uint64_t piece_samples_before = 0;
    std::uint64_t written = 0;
    std::uint64_t lost = 0;
    std::string reason;
    bool out = false;  // posted and not yet collected
  };

  void ingest(std::span<const TelemetrySample> samples);
  void checkDrops();
  void seal();
  void commit();
  void collect();
  void write(sqlite::Database& db) const;
  void failFlight(const StoreError& e);
  void fail(const StoreError& e);
  void retry();
  // "WHAT (kind): the error", and for an I/O error or a full disk what the file system says.
  [[nodiscard]] std::string describeFailure(std::string_view what, const StoreError& e) const;
  void updateSession(sqlite::Database& db, std::uint64_t written, std::uint64_t lost_samples,
                     const std::string& incomplete_reason) const;
  [[nodiscard]] std::int64_t cpuTimeNs() const noexcept {
    return threadCpuNs() + encoder.helperCpuTimeNs() + writer.cpuTimeNs();
  }

  Recorder& r;
  std::size_t channel_count;
  // Two buffers: the helpers encode a full one (start(), wait()) while the other fills.
  std::array<ChunkBuffer, 2> buffers;
  ChunkBuffer* buffer = &buffers[0];  // the open chunk's samples
  std::vector<Sealed> sealed;  // a pool: the first sealed_count are full and not yet committed
  std::size_t sealed_count = 0;
  Flight flight;
  std::int64_t open_index = 0;      // chunk_index of the open chunk (its first piece)
  std::int64_t pieces = 0;          // the open chunk's committed pieces
  std::uint64_t piece_samples = 0;  // the samples in them
  std::uint64_t final_samples = 0;  // samples in rows that stay (and from earlier recorders)
  std::uint64_t lost = 0;
  std::uint64_t drop_base = 0;
  bool failed = false;
  std::string reason;  // the incomplete reason to persist
  Clock::time_point next_retry{};
  // Last: destroyed first, they join their threads before the chunks those use go.
  ChunkEncoder encoder;
  CommitWriter writer;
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

void Recorder::Worker::updateSession(sqlite::Database& db, std::uint64_t written,
                                     std::uint64_t lost_samples,
                                     const std::string& incomplete_reason) const {
  auto& st = db.cached(
      "UPDATE session SET samples_written = ?2, samples_dropped = ?3, samples_lost = ?4, "
      "incomplete_reason = coalesce(incomplete_reason, ?5) WHERE id = ?1");
  st.bind(1, r.session_id_).bind(2, toInt64(written)).bind(3, toInt64(r.dropped_.load()));
  st.bind(4, toInt64(lost_samples)).bindTextOrNull(5, incomplete_reason).run();
}

void Recorder::Worker::commit() {
  if (failed) return;
  encoder.wait();  // the last sealed chunk: failFlight() may move it
  collect();       // the commit before, so that at most one is out
  if (failed) return;
  Flight& f = flight;
  f.has_piece = buffer->size() > piece_samples;
  if (f.has_piece) encoder.encode(*buffer, piece_samples, buffer->size(), f.piece);
  std::uint64_t written = final_samples + buffer->size();
  for (std::size_t i = 0; i < sealed_count; ++i) written += sealed[i].samples;
  std::swap(f.sealed, sealed);  // both pools keep their chunks' buffers
  f.count = std::exchange(sealed_count, 0);
  f.piece_row = open_index + pieces;
  f.piece_chunk = open_index;
  f.pieces_before = pieces;
  f.piece_samples_before = piece_samples;
  f.written = written;
  f.lost = lost;
  f.reason = reason;
  if (f.has_piece) {
    ++pieces;
    piece_samples = buffer->size();
  }
  f.out = true;
  writer.post([this] {
    try {
      r.store_.withDatabase([this](sqlite::Database& db) { write(db); });
    } catch (...) {
      // Counted at once, handled at the next collect(): a test or a status line sees it now.
      r.commits_failed_.fetch_add(1);
      throw;
    }
    // Told at once, not at the next collect(): the UI shows what a crash would keep.
    r.written_.store(flight.written);
    r.commits_.fetch_add(1);
  });
}

void Recorder::Worker::write(sqlite::Database& db) const {
  const Flight& f = flight;
  sqlite::Transaction tx(db);
  // In chunk order: a full chunk's pieces go before the next chunk's first piece takes one of
  // their indices.
  for (std::size_t i = 0; i < f.count; ++i) {
    const Sealed& s = f.sealed[i];
    if (s.pieces > 1)
      deleteSessionChunks(db, r.session_id_, s.index + 1, s.index + s.pieces - 1, channel_count);
    writeSessionChunk(db, r.session_id_, s.index, s.chunk);
  }
  if (f.has_piece) writeSessionChunk(db, r.session_id_, f.piece_row, f.piece);
  updateSession(db, f.written, f.lost, f.reason);
  tx.commit();
}

void Recorder::Worker::collect() {
  Flight& f = flight;
  if (!f.out) return;
  f.out = false;
  const std::exception_ptr error = writer.wait();
  if (!error) {
    for (std::size_t i = 0; i < f.count; ++i) final_samples += f.sealed[i].samples;
    return;
  }
  try {
    std::rethrow_exception(error);
  } catch (const StoreError& e) {
    failFlight(e);
  }  // anything else (std::bad_alloc) goes on to threadMain
}

void Recorder::Worker::failFlight(const StoreError& e) {
  // The transaction wrote nothing: its chunks go back in front of those sealed since, and the
  // chunk its piece belonged to has the pieces it had before.
  Flight& f = flight;
  const std::size_t later = sealed_count;
  while (sealed.size() < f.count + later) sealed.emplace_back();
  std::move_backward(sealed.begin(), sealed.begin() + static_cast<std::ptrdiff_t>(later),
                     sealed.begin() + static_cast<std::ptrdiff_t>(f.count + later));
  std::move(f.sealed.begin(), f.sealed.begin() + static_cast<std::ptrdiff_t>(f.count),
            sealed.begin());
  sealed_count = f.count + later;
  f.count = 0;
  if (f.has_piece) {
    if (f.piece_chunk == open_index) {
      pieces = f.pieces_before;
      piece_samples = f.piece_samples_before;
    } else {
      for (std::size_t i = 0; i < sealed_count; ++i) {
        if (sealed[i].index != f.piece_chunk) continue;
        sealed[i].pieces = f.pieces_before;
        sealed[i].piece_samples = f.piece_samples_before;
      }
    }
  }
  fail(e);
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
  const std::string text = describeFailure("writing the samples failed", e);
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
      updateSession(db, final_samples, lost, reason);
      tx.commit();
    });
    failed = false;
    r.written_.store(final_samples);
    r.state_.store(RecorderState::kRecording);
  } catch (const StoreError& e) {
    // Still failing: the error says so, in the same words and with the same diagnosis as the
    // write that failed first (a full disk stays a full disk in what the user reads).
    r.setError(describeFailure("resuming after a failed write failed", e));
    next_retry = Clock::now() + r.options_.retry_interval;
  }
}

std::string Recorder::Worker::describeFailure(std::string_view what, const StoreError& e) const {
  std::string text =
      std::string(what) + " (" + std::string(storeErrorKindName(e.kind())) + "): " + e.what();
  if (e.kind() == StoreErrorKind::kIo || e.kind() == StoreErrorKind::kDiskFull) {
    const std::string why = diagnoseWriteFailure(r.store_.path());
    if (!why.empty()) text += "; " + why;
  }
  return text;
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
  s.commits_failed = commits_failed_.load();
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
        publishCpuTime(k.cpuTimeNs());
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
    k.collect();
    if (k.failed) k.retry();
  } catch (const std::exception& e) {
    // Only std::bad_alloc gets here: every database failure is handled by fail()/retry().
    setError(std::string("the recorder stopped: ") + e.what());
    setIncomplete(std::string("the recorder stopped: ") + e.what());
  }
  publishCpuTime(k.cpuTimeNs());
  state_.store(RecorderState::kStopped);
}

}  // namespace hybridarm::core
