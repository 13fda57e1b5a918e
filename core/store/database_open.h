#pragma once
/// Opening a session database, with every refusal the issue asks for (#5). A missing file is
/// created with mode 0600 (patient data; SQLite gives its -wal and -shm files the same mode). An
/// existing file is refused, untouched, when it is damaged or not a SQLite file (kCorrupt), a
/// SQLite file of another application (kForeign, PRAGMA application_id), written by a newer
/// schema (kNewerSchema), not writable (kReadOnly), or in use by another writer (kLocked).
/// PRAGMA quick_check runs on every open. A writer holds an advisory flock on "<file>-writer.lock"
/// for its lifetime, so two HybridArm writers never share a file; readers take no lock and open
/// with SQLITE_OPEN_READONLY, so they work beside a recording writer (WAL) and on read-only media.
/// Thread: any; the result belongs to the caller. Throws StoreError.

#include <filesystem>
#include <string>

#include "core/store/sqlite_db.h"

namespace hybridarm::core {

enum class OpenMode {
  kReadWrite,  ///< record and administer: creates, migrates, takes the writer lock
  kReadOnly,   ///< review and export only
};

struct OpenOptions {
  OpenMode mode = OpenMode::kReadWrite;
  bool quick_check = true;     ///< PRAGMA quick_check before accepting the file
  int busy_timeout_ms = 2000;  ///< how long to wait for a lock held by another connection
  /// SQLite page size of a file the writer creates, a power of two in [512, 65536] (kReadWrite
  /// only; an existing file keeps its own). 4 KiB: each column blob's last overflow page is its
  /// own, so larger pages lose more per blob, and they were not faster (docs/performance.md).
  int page_size_bytes = 4096;
};

/// flock(LOCK_EX) on a sidecar file, released when the object dies. Empty when not held.
class WriterLock {
 public:
  WriterLock() = default;
  /// Locks writerLockPath(db_path), creating the file. Throws StoreError kLocked when another
  /// process (or another WriterLock in this one) holds it.
  explicit WriterLock(const std::filesystem::path& db_path);
  WriterLock(WriterLock&& other) noexcept;
  WriterLock& operator=(WriterLock&& other) noexcept;
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  /// Removes the lock file, then releases the lock: a clean close leaves nothing beside the
  /// database (#14). A crash leaves the file; the next writer locks and removes it.
  ~WriterLock();
  [[nodiscard]] bool held() const noexcept { return fd_ >= 0; }

 private:
  void release() noexcept;

  int fd_ = -1;
  std::filesystem::path path_;
};

/// "<db>-writer.lock".
[[nodiscard]] std::filesystem::path writerLockPath(const std::filesystem::path& db_path);

struct OpenedDatabase {
  sqlite::Database db;
  WriterLock lock;       ///< held for kReadWrite
  bool created = false;  ///< the file did not exist and was created now
};

/// Why writes to the database at `path` may fail, in words a user can act on: little free space
/// on its file system, or the process's file size limit (RLIMIT_FSIZE) reached by the file or its
/// -wal. Empty when neither applies. SQLite reports both as a bare I/O error.
[[nodiscard]] std::string diagnoseWriteFailure(const std::filesystem::path& path);

/// Opens (kReadWrite: creates and migrates) the database at `path` as described above.
OpenedDatabase openStoreDatabase(const std::filesystem::path& path, const OpenOptions& options);

}  // namespace hybridarm::core
