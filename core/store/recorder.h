#pragma once
/// The session recorder: a thread of its own drains the control loop's recorder ring
/// (SpscRing<TelemetrySample>, the loop's TelemetryChannel::kRecorder) in batches, packs the
/// samples into column chunks and commits them in one transaction at least every
/// commit_interval (250 ms), so a crash or power cut loses at most that window. The open chunk's
/// new samples are committed as a provisional piece; the full chunk (kDefaultChunkSamples
/// cycles) replaces its pieces, so each sample is encoded twice at most. Besides its own thread
/// it runs an encode helper (ChunkEncoder), a commit writer (one transaction at a time, while the
/// recorder thread goes on draining the ring) and a WAL checkpointer (WalCheckpointer).
/// It never blocks the control loop: the ring is the only thing they share, and a full ring
/// drops the loop's newest sample and counts it. Such drops, a full disk or a database that
/// stops accepting writes mark the session incomplete, with the reason, in the database (as soon
/// as it accepts a write again) and in status(); the recorder then keeps draining the ring,
/// retries every retry_interval and resumes recording (after a gap) when a write succeeds.
/// A gap in the cycle numbers starts a new chunk, so each chunk holds consecutive cycles.
/// Start the recorder before the loop's session starts: it records every sample it pops. The
/// store and the ring must outlive the recorder.
/// Thread: the owner thread calls start/stop; status() from any thread. The ring's consumer side
/// belongs to the recorder thread between start() and stop(). Throws: start() StoreError
/// (kConflict if the session has ended or has a recorder, kNotFound) or std::system_error;
/// stop() and the destructor never throw (failures go to status().last_error).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/rt/spsc_ring.h"
#include "core/rt/telemetry_sample.h"
#include "core/store/sample_chunk.h"
#include "core/store/session_store.h"

namespace hybridarm::core {

struct RecorderOptions {
  std::chrono::milliseconds commit_interval{250};
  std::size_t chunk_samples = kDefaultChunkSamples;
  /// Samples taken from the ring at a time (in place, into the chunk's columns).
  std::size_t batch_samples = 256;
  /// Sleep when the ring is drained and fewer than batch_samples / 8 had come since the last
  /// look. The loop's ring holds 2 s; a wake-up costs a context switch, which at 1 kHz is most
  /// of the recorder's CPU time.
  std::chrono::milliseconds idle_wait{25};
  std::chrono::milliseconds retry_interval{1000};  ///< after a failed write
  /// Threads that encode a full chunk's columns, the recorder's own included; 0: two on a
  /// machine with two cores or more, else one.
  std::size_t encode_threads = 0;
};

enum class RecorderState : std::uint8_t {
  kIdle,  ///< not started
  kRecording,
  kFailed,  ///< writes fail: draining and discarding the ring, retrying
  kStopped,
};

/// A snapshot of the recorder for the UI and the CLI.
struct RecorderStatus {
  RecorderState state = RecorderState::kIdle;
  std::uint64_t samples_received = 0;  ///< popped from the ring
  std::uint64_t samples_written = 0;   ///< committed to the database
  std::uint64_t samples_dropped = 0;   ///< refused by the full ring since start()
  std::uint64_t samples_lost = 0;      ///< popped but not written (write failure)
  std::uint64_t commits = 0;
  std::uint64_t commits_failed = 0;  ///< commits the writer thread could not write
  bool incomplete = false;
  std::string incomplete_reason;
  std::string last_error;  ///< the last failure: what failed, the StoreError text, a diagnosis
  /// CPU time of the recorder thread, its encode helpers and its WAL checkpointer so far
  std::int64_t cpu_time_ns = 0;
};

class WalCheckpointer;

class Recorder {
 public:
  Recorder(SessionStore& store, std::int64_t session_id, SpscRing<TelemetrySample>& ring,
           RecorderOptions options = {});
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  ~Recorder();

  void start();
  /// Drains the ring up to the moment it is found empty, commits, joins. Idempotent.
  void stop() noexcept;

  [[nodiscard]] RecorderStatus status() const;
  [[nodiscard]] std::int64_t sessionId() const noexcept { return session_id_; }

 private:
  struct Worker;

  void startCheckpointer();
  void stopCheckpointer() noexcept;
  void publishCpuTime(std::int64_t worker_ns) noexcept;
  void threadMain() noexcept;
  void setIncomplete(const std::string& reason);
  void setError(const std::string& error);

  SessionStore& store_;
  const std::int64_t session_id_;
  SpscRing<TelemetrySample>& ring_;
  const RecorderOptions options_;

  std::unique_ptr<Worker> worker_;  // the recorder thread's, between start() and stop()
  // Checkpoints the WAL beside the recorder; null where it could not open the database (the
  // connection's own auto-checkpoint then stays on). Set before the thread starts, reset after.
  std::unique_ptr<WalCheckpointer> checkpointer_;
  std::atomic<std::int64_t> worker_cpu_ns_{0};  // the recorder thread's and its encode helpers'
  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
  std::mutex wake_mutex_;  // recorder thread and owner only; the loop never sees it
  std::condition_variable wake_;

  std::atomic<RecorderState> state_{RecorderState::kIdle};
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> commits_{0};
  std::atomic<std::uint64_t> commits_failed_{0};
  std::atomic<bool> incomplete_{false};
  std::atomic<std::int64_t> cpu_time_ns_{0};
  mutable std::mutex text_mutex_;  // guards the two strings; status readers and the recorder
  std::string incomplete_reason_;
  std::string last_error_;
};

}  // namespace hybridarm::core
