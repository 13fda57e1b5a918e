#pragma once
/// Encodes the columns of a chunk (sample_chunk.h) on several threads: `threads - 1` helpers of
/// its own and the caller's, each column taken by whichever thread is free next. An 8192-cycle
/// chunk of a simulated session costs about 4.5 ms of codec on one core; the recorder's sustained
/// insert (docs/performance.md) needs that time off its own thread: it start()s a full chunk on
/// the helpers, goes on filling the next one, and wait()s (taking what columns are left) before
/// it writes the chunk or starts another.
/// Threads: one owner thread calls start(), wait() and encode(); the helpers live as long as the
/// object. helperCpuTimeNs() from any thread. Not for the real-time path. Throws
/// std::system_error when a helper cannot be started; wait() and encode() rethrow on the owner
/// what a column's encoding threw (StoreError, std::bad_alloc).

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/store/sample_chunk.h"

namespace hybridarm::core {

class ChunkEncoder {
 public:
  /// Chunks shorter than this are encoded on the caller's thread alone: waking a helper costs
  /// more than it saves (a 1 kHz session's 250 ms commit pieces).
  static constexpr std::size_t kMinParallelSamples = 1024;

  /// `threads` >= 1 in all, the caller's included (0 counts as 1).
  explicit ChunkEncoder(std::size_t threads = 1);
  ChunkEncoder(const ChunkEncoder&) = delete;
  ChunkEncoder& operator=(const ChunkEncoder&) = delete;
  ~ChunkEncoder();

  /// Encodes samples [from, to) of `buffer` (from < to <= size()) into `out`, reusing out's
  /// buffers; waits first for a started chunk.
  void encode(const ChunkBuffer& buffer, std::size_t from, std::size_t to, EncodedChunk& out);
  void encode(const ChunkBuffer& buffer, EncodedChunk& out) {
    encode(buffer, 0, buffer.size(), out);
  }
  /// Starts encoding all of a non-empty `buffer` into `out` on the helpers and returns (with no
  /// helpers, encodes it here). Both must stay untouched until wait(). Waits first for a chunk
  /// started before.
  void start(const ChunkBuffer& buffer, EncodedChunk& out);
  /// Takes the started chunk's columns that no helper has begun, then waits for the helpers.
  /// Returns at once when nothing is started.
  void wait();

  [[nodiscard]] std::size_t threads() const noexcept { return 1 + helpers_.size(); }
  /// CPU time the helper threads spent so far [ns] (the caller's thread counts its own).
  [[nodiscard]] std::int64_t helperCpuTimeNs() const noexcept;

 private:
  struct Helper;
  /// Sets up the job; with `parallel` the helpers are woken for it.
  void post(const ChunkBuffer& buffer, std::size_t from, std::size_t to, EncodedChunk& out,
            bool parallel);
  /// Takes columns of the current job until none is left; returns what one of them threw.
  std::exception_ptr work(ColumnEncoder& encoder) noexcept;
  void helperMain(Helper& helper) noexcept;

  ColumnEncoder encoder_;  // the caller's
  std::vector<std::unique_ptr<Helper>> helpers_;
  std::vector<double> grid_steps_;  // by channel: its last column's grid step (codec hint)

  // The current job; written by the owner under mutex_ before the generation changes.
  const ChunkBuffer* buffer_ = nullptr;
  EncodedChunk* out_ = nullptr;
  std::size_t from_ = 0;
  std::size_t to_ = 0;
  std::atomic<std::size_t> next_column_{0};

  std::mutex mutex_;
  std::condition_variable job_ready_;
  std::condition_variable job_done_;
  std::uint64_t generation_ = 0;
  std::size_t busy_helpers_ = 0;
  bool started_ = false;  // the owner's: a job is out on the helpers
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace hybridarm::core
