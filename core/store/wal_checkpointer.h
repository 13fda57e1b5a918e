#pragma once
/// Copies a WAL database's log into the database file from a thread and a connection of its own
/// (SQLITE_CHECKPOINT_PASSIVE: it never blocks the writer, nor waits for it). SQLite's automatic
/// checkpoint runs inside the writer's commit: at the recorder's full rate that is two thirds of
/// its system calls (a read of each WAL frame and its write into the file), and it stalls the
/// recorder thread while the encode helper waits. The writer turns its auto-checkpoint off while
/// a checkpointer runs (the Recorder does).
/// Threads: start() and stop() from the owner; status from any thread. Not for the real-time
/// path. start() throws StoreError when the database cannot be opened; a failed checkpoint is
/// kept as lastError() and retried at the next interval (the data stays in the WAL meanwhile).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace hybridarm::core {

class WalCheckpointer {
 public:
  explicit WalCheckpointer(std::filesystem::path path,
                           std::chrono::milliseconds interval = std::chrono::milliseconds(100));
  WalCheckpointer(const WalCheckpointer&) = delete;
  WalCheckpointer& operator=(const WalCheckpointer&) = delete;
  ~WalCheckpointer();

  void start();
  /// A last checkpoint, then joins. Idempotent.
  void stop() noexcept;

  [[nodiscard]] std::uint64_t checkpoints() const noexcept { return checkpoints_.load(); }
  /// CPU time of the checkpoint thread so far [ns].
  [[nodiscard]] std::int64_t cpuTimeNs() const noexcept { return cpu_time_ns_.load(); }
  [[nodiscard]] std::string lastError() const;

 private:
  void threadMain() noexcept;
  void checkpoint() noexcept;

  std::filesystem::path path_;
  std::chrono::milliseconds interval_;
  struct Connection;
  std::unique_ptr<Connection> db_;  // the thread's while it runs
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::atomic<std::uint64_t> checkpoints_{0};
  std::atomic<std::int64_t> cpu_time_ns_{0};
  mutable std::mutex error_mutex_;
  std::string last_error_;
};

}  // namespace hybridarm::core
