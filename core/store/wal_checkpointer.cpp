#include "core/store/wal_checkpointer.h"

#include <sqlite3.h>

#include "core/store/sqlite_db.h"
#include "core/store/store_error.h"
#include "core/store/thread_cpu.h"

namespace hybridarm::core {

struct WalCheckpointer::Connection {
  sqlite::Database db;
};

WalCheckpointer::WalCheckpointer(std::filesystem::path path, std::chrono::milliseconds interval)
    : path_(std::move(path)), interval_(interval) {}

WalCheckpointer::~WalCheckpointer() { stop(); }

void WalCheckpointer::start() {
  if (thread_.joinable()) return;
  auto connection = std::make_unique<Connection>();
  connection->db = sqlite::Database(path_.string(), SQLITE_OPEN_READWRITE);
  // The copy into the file is synced as the writer's commits are (synchronous = FULL).
  connection->db.exec("PRAGMA synchronous = FULL");
  sqlite3_busy_timeout(connection->db.handle(), 0);
  // A connection learns that the file is in WAL mode, and opens the WAL, at its first read;
  // until then a checkpoint does nothing and reports no log (-1).
  (void)connection->db.queryInt("SELECT count(*) FROM sqlite_schema");
  stopping_ = false;
  db_ = std::move(connection);
  try {
    thread_ = std::thread([this] { threadMain(); });
  } catch (...) {
    db_.reset();
    throw;
  }
}

void WalCheckpointer::stop() noexcept {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  db_.reset();
}

std::string WalCheckpointer::lastError() const {
  std::lock_guard lock(error_mutex_);
  return last_error_;
}

void WalCheckpointer::checkpoint() noexcept {
  int log_frames = 0;
  int copied_frames = 0;
  const int rc = sqlite3_wal_checkpoint_v2(db_->db.handle(), nullptr, SQLITE_CHECKPOINT_PASSIVE,
                                           &log_frames, &copied_frames);
  // SQLITE_BUSY: another checkpoint (the writer's retry after a write failure) holds the lock.
  if (rc != SQLITE_OK && rc != SQLITE_BUSY) {
    std::lock_guard lock(error_mutex_);
    last_error_ = std::string("WAL checkpoint failed: ") + sqlite3_errmsg(db_->db.handle());
    return;
  }
  if (rc == SQLITE_OK && log_frames >= 0) checkpoints_.fetch_add(1);
}

void WalCheckpointer::threadMain() noexcept {
  // The checkpoint that follows the stop request is the last one: it runs after the writer's
  // last commit, also when the request came while an earlier checkpoint was copying (that one
  // may have begun before the last commits: the old loop then ended without a final copy).
  std::unique_lock lock(mutex_);
  bool last = false;
  while (!last) {
    wake_.wait_for(lock, interval_, [this] { return stopping_; });
    last = stopping_;
    lock.unlock();
    checkpoint();
    cpu_time_ns_.store(threadCpuNs());
    lock.lock();
  }
}

}  // namespace hybridarm::core
