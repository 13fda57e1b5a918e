#pragma once
/// Records a bus's frames to a candump log file (candump_log.h) without ever blocking or
/// allocating in the thread that reports them: record() copies the frame into a lock-free SPSC
/// ring (core/rt/spsc_ring.h, the same ring the control loop's telemetry uses); the recorder's own
/// writer thread drains the ring every `drain_period` and writes the lines. A full ring drops the
/// frame and counts it (dropped()); it never waits.
/// Thread: exactly one producer thread calls record(); construction, stop() and the destructor from
/// the owning thread; the counters from any thread.
/// Real-time safety: record() is noexcept, allocation-free, lock-free, and makes at most one vDSO
/// clock read (for frames without a timestamp).
/// The constructor throws std::runtime_error naming the file when it cannot be created, and
/// std::invalid_argument for a bad interface name or ring capacity (a power of two).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/rt/spsc_ring.h"
#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can {

struct CandumpRecorderOptions {
  std::size_t ring_capacity = 8192;  ///< frames; at 10 frames per 1 kHz cycle: 0.8 s of traffic
  std::chrono::milliseconds drain_period{20};
};

class CandumpRecorder {
 public:
  CandumpRecorder(const std::string& path, std::string interface,
                  CandumpRecorderOptions options = {});
  CandumpRecorder(const CandumpRecorder&) = delete;
  CandumpRecorder& operator=(const CandumpRecorder&) = delete;
  ~CandumpRecorder();

  /// Producer. Queues `frame` with its timestamp_ns (ns since the epoch); a frame without one
  /// (timestamp_ns == 0, e.g. one just sent) is stamped with CLOCK_REALTIME now. False when the
  /// ring is full (the frame is dropped and counted) or the recorder is stopped.
  bool record(const CanFrame& frame) noexcept;

  /// Writes what is queued, closes the file and joins the writer. Idempotent. Call it once the
  /// producer has stopped calling record() (a frame racing with stop() may be dropped).
  void stop();

  [[nodiscard]] std::uint64_t written() const noexcept {
    return written_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  /// Frames the format cannot express (dlc > 8, bad id), skipped by the writer.
  [[nodiscard]] std::uint64_t unwritable() const noexcept {
    return unwritable_.load(std::memory_order_relaxed);
  }
  /// The first write error (empty when none); read after stop().
  [[nodiscard]] const std::string& writeError() const noexcept { return write_error_; }

 private:
  void run();
  void drain();

  std::string path_;
  std::string interface_;
  CandumpRecorderOptions options_;
  core::SpscRing<CanFrame> ring_;
  std::FILE* file_ = nullptr;
  // Only stop() and the writer touch these: the producer never locks or notifies.
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> unwritable_{0};
  std::string write_error_;
  std::thread writer_;
};

}  // namespace hybridarm::device::can
