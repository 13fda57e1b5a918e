#include "core/store/database_open.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/store/schema.h"
#include "core/store/schema_check.h"
#include "core/version.h"

namespace hybridarm::core {
namespace {

std::string errnoText(int err) { return std::strerror(err); }

[[noreturn]] void refuse(StoreErrorKind kind, const std::filesystem::path& path,
                         const std::string& why) {
  throw StoreError(kind, "refusing " + path.string() + ": " + why);
}

// Creates the file itself so that it never exists with a wider mode than 0600, whatever the umask.
bool createEmptyFile(const std::filesystem::path& path) {
  const auto parent = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec)) {
    throw StoreError(StoreErrorKind::kNotFound, "cannot create " + path.string() +
                                                    ": the directory " + parent.string() +
                                                    " does not exist");
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    if (errno == EEXIST) return false;  // created by someone else meanwhile: validate it as found
    const int err = errno;
    const auto kind = (err == EACCES || err == EROFS || err == EPERM) ? StoreErrorKind::kReadOnly
                                                                      : StoreErrorKind::kIo;
    throw StoreError(kind, "cannot create " + path.string() + ": " + errnoText(err));
  }
  const int chmod_rc = ::fchmod(fd, 0600);
  const int chmod_err = errno;
  ::close(fd);
  if (chmod_rc != 0)
    throw StoreError(StoreErrorKind::kIo,
                     "cannot set mode 0600 on " + path.string() + ": " + errnoText(chmod_err));
  return true;
}

void checkWritable(const std::filesystem::path& path) {
  if (::access(path.c_str(), R_OK) != 0) {
    refuse(StoreErrorKind::kReadOnly, path, "it cannot be read (" + errnoText(errno) + ")");
  }
  if (::access(path.c_str(), W_OK) != 0) {
    refuse(StoreErrorKind::kReadOnly, path,
           "the file is read-only (" + errnoText(errno) + "); recording needs write access");
  }
  const auto parent = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  if (::access(parent.c_str(), W_OK) != 0) {
    refuse(StoreErrorKind::kReadOnly, path,
           "its directory is read-only (" + errnoText(errno) +
               "); SQLite keeps its -wal and -shm files there");
  }
}

enum class Content { kEmpty, kOurs };

std::string hex32(std::int64_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", static_cast<unsigned>(static_cast<std::uint32_t>(v)));
  return buf;
}

// #18: HybridArm's schema has no trigger and no view. One planted in the file would run inside
// the writer's own inserts, or answer the review's queries.
void refusePlantedCode(sqlite::Database& db, const std::filesystem::path& path) {
  sqlite::Statement planted(db,
                            "SELECT type, name FROM sqlite_schema "
                            "WHERE type IN ('trigger', 'view') ORDER BY type, name LIMIT 1");
  if (planted.step()) {
    refuse(StoreErrorKind::kCorrupt, path,
           "it holds a " + planted.columnText(0) + " '" + planted.columnText(1) +
               "' that HybridArm never creates; it is not opened, so that the " +
               planted.columnText(0) + " cannot run");
  }
}

// Reads only; nothing here writes to the file.
Content validate(sqlite::Database& db, const std::filesystem::path& path,
                 const OpenOptions& options) {
  std::int64_t pages = 0;
  try {
    pages = db.queryInt("PRAGMA page_count");
  } catch (const StoreError& e) {
    if (e.kind() == StoreErrorKind::kCorrupt) {
      refuse(
          StoreErrorKind::kCorrupt, path,
          "it is not a SQLite database, or its header is damaged (" + std::string(e.what()) + ")");
    }
    if (e.kind() == StoreErrorKind::kLocked) {
      refuse(StoreErrorKind::kLocked, path,
             "another program holds a lock on it (" + std::string(e.what()) + ")");
    }
    throw;
  }
  if (pages == 0) return Content::kEmpty;
  const std::int64_t app_id = db.queryInt("PRAGMA application_id");
  const std::int64_t version = db.queryInt("PRAGMA user_version");
  if (app_id != kApplicationId) {
    const std::int64_t tables =
        db.queryInt("SELECT count(*) FROM sqlite_schema WHERE type = 'table'");
    refuse(StoreErrorKind::kForeign, path,
           "it is a SQLite database of another application (application_id " + hex32(app_id) +
               ", " + std::to_string(tables) + " tables), not a HybridArm session database (" +
               hex32(kApplicationId) + ")");
  }
  if (version > kSchemaVersion) {
    refuse(StoreErrorKind::kNewerSchema, path,
           "its schema version is " + std::to_string(version) +
               ", written by a newer HybridArm; this is " + std::string(kSoftwareVersion) +
               ", which reads up to version " + std::to_string(kSchemaVersion) +
               ". Update HybridArm to open it");
  }
  refusePlantedCode(db, path);
  requireExpectedSchema(db, path, static_cast<std::int32_t>(version));
  if (options.quick_check) {
    sqlite::Statement check(db, "PRAGMA quick_check(5)");
    std::string report;
    try {
      while (check.step()) {
        if (!report.empty()) report += "; ";
        report += check.columnText(0);
      }
    } catch (const StoreError& e) {
      refuse(StoreErrorKind::kCorrupt, path, std::string("it is damaged: ") + e.what());
    }
    if (report != "ok")
      refuse(StoreErrorKind::kCorrupt, path, "it is damaged: quick_check reports " + report);
  }
  return Content::kOurs;
}

void setBusyTimeout(sqlite::Database& db, int ms) {
  const int rc = sqlite3_busy_timeout(db.handle(), ms);
  if (rc != SQLITE_OK) db.fail(rc, "busy_timeout");
}

void setCheckpointOnClose(sqlite::Database& db, bool enabled) {
  int applied = 0;
  sqlite3_db_config(db.handle(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, enabled ? 0 : 1, &applied);
}

// "file:" URI of a path: '%', '?' and '#' are the characters SQLite's URI parser would misread.
std::string fileUri(const std::filesystem::path& path) {
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      uri += buf;
    } else {
      uri += c;
    }
  }
  return uri;
}

// A WAL database needs its -shm file even to be read. On read-only media (or a directory the user
// may not write) with no -wal and no -shm beside the file, no writer can be at work and every
// commit is in the file itself: SQLite may then read it as immutable.
// Where the file and its folder may be written, the reader's connection is opened read-write
// (and made query_only by openReader): SQLite removes the -wal and -shm only when the last
// connection to close can write, and a read-only one would leave the two it needed beside the
// database after every `sessions list` (#14). It checkpoints on close only once the file has been
// accepted, as the writer does, so that a refused file is left as it was.
sqlite::Database openReadOnlyConnection(const std::filesystem::path& path) {
  const auto parent = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  const bool sidecars = std::filesystem::exists(path.string() + "-wal", ec) ||
                        std::filesystem::exists(path.string() + "-shm", ec);
  const bool folder_writable = ::access(parent.c_str(), W_OK) == 0;
  if (!folder_writable && !sidecars) {
    return sqlite::Database(fileUri(path) + "?immutable=1",
                            SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_FULLMUTEX);
  }
  if (folder_writable && ::access(path.c_str(), W_OK) == 0) {
    sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX);
    setCheckpointOnClose(db, false);
    return db;
  }
  return sqlite::Database(path.string(), SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX);
}

sqlite::Database openReader(const std::filesystem::path& path, const OpenOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw StoreError(StoreErrorKind::kNotFound, "no session database at " + path.string());
  }
  sqlite::Database db = openReadOnlyConnection(path);
  setBusyTimeout(db, options.busy_timeout_ms);
  if (validate(db, path, options) == Content::kEmpty) {
    throw StoreError(StoreErrorKind::kNotFound,
                     path.string() + " is empty: no session has been recorded into it yet");
  }
  const std::int64_t version = db.queryInt("PRAGMA user_version");
  if (version < kSchemaVersion) {
    throw StoreError(
        StoreErrorKind::kOlderSchema,
        path.string() + " has schema version " + std::to_string(version) +
            "; open it once with write access so that HybridArm upgrades it to version " +
            std::to_string(kSchemaVersion));
  }
  db.exec("PRAGMA query_only = ON");
  if (sqlite3_db_readonly(db.handle(), "main") == 0) setCheckpointOnClose(db, true);
  return db;
}

// `page_size_bytes` > 0 for a new (empty) file, 0 to keep the file's own.
void configureWriter(sqlite::Database& db, const std::filesystem::path& path, int page_size_bytes) {
  db.exec("PRAGMA foreign_keys = ON");
  // The page size is the file's for good once a table exists; why 4 KiB: OpenOptions.
  if (page_size_bytes > 0)
    db.exec(("PRAGMA page_size = " + std::to_string(page_size_bytes)).c_str());
  try {
    sqlite::Statement wal(db, "PRAGMA journal_mode = WAL");
    if (!wal.step() || wal.columnText(0) != "wal") {
      refuse(StoreErrorKind::kDatabase, path, "it cannot be switched to WAL mode");
    }
  } catch (const StoreError& e) {
    if (e.kind() == StoreErrorKind::kLocked) {
      refuse(StoreErrorKind::kLocked, path,
             "another program holds a lock on it (" + std::string(e.what()) + ")");
    }
    throw;
  }
  // FULL: every commit syncs the WAL, so a power cut loses at most the last commit window
  // (docs/storage.md). NORMAL would sync only at checkpoints: a power cut could then take
  // commits that had returned, which the promise does not allow.
  db.exec("PRAGMA synchronous = FULL");
}

void migrate(sqlite::Database& db, const std::filesystem::path& path) {
  try {
    sqlite::Transaction tx(db);
    if (db.queryInt("PRAGMA user_version") > kSchemaVersion) {
      refuse(StoreErrorKind::kNewerSchema, path, "a newer HybridArm upgraded it meanwhile");
    }
    applyMigrations(db, schemaMigrations());
    tx.commit();
  } catch (const StoreError& e) {
    if (e.kind() == StoreErrorKind::kLocked) {
      refuse(StoreErrorKind::kLocked, path,
             "another program is writing to it (" + std::string(e.what()) +
                 "); close it and try again");
    }
    throw;
  }
}

bool sameFile(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

}  // namespace

// The lock file is removed when the writer closes. Removal and locking race unless every locker
// checks, once it holds the flock, that its descriptor is still the file at the path: a writer
// that opened the file just before its holder removed it would otherwise lock a dead inode while
// a third one locks a new file. So: lock, compare (device, inode) with the path, retry if they
// differ. The holder removes the path while it still holds the lock.
WriterLock::WriterLock(const std::filesystem::path& db_path) : path_(writerLockPath(db_path)) {
  constexpr int kAttempts = 16;  // each retry means another writer closed in between: rare
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd < 0) {
      throw StoreError(StoreErrorKind::kIo,
                       "cannot open the writer lock " + path_.string() + ": " + errnoText(errno));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK) {
        refuse(StoreErrorKind::kLocked, db_path,
               "another HybridArm process is writing to it (it holds " + path_.string() +
                   "); only one recorder or administrator at a time");
      }
      throw StoreError(StoreErrorKind::kIo,
                       "cannot lock " + path_.string() + ": " + errnoText(err));
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && sameFile(held, named)) {
      fd_ = fd;
      return;
    }
    ::close(fd);  // the holder removed the file meanwhile: lock the one at the path now
  }
  throw StoreError(StoreErrorKind::kLocked,
                   "cannot take the writer lock " + path_.string() +
                       ": other writers keep opening and closing the database");
}

WriterLock::WriterLock(WriterLock&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

WriterLock& WriterLock::operator=(WriterLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

void WriterLock::release() noexcept {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still locked: see the constructor
  ::close(fd_);
  fd_ = -1;
}

WriterLock::~WriterLock() { release(); }

std::string diagnoseWriteFailure(const std::filesystem::path& path) {
  constexpr std::uintmax_t kLowSpaceBytes = 64ULL << 20U;
  constexpr std::uintmax_t kLimitMarginBytes = 1ULL << 20U;
  std::string out;
  const auto parent = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  struct statvfs fs {};
  if (::statvfs(parent.c_str(), &fs) == 0) {
    const std::uintmax_t free_bytes = static_cast<std::uintmax_t>(fs.f_bavail) * fs.f_frsize;
    if (free_bytes < kLowSpaceBytes) {
      out +=
          "the disk is full: " + std::to_string(free_bytes) + " bytes free on " + parent.string();
    }
  }
  rlimit limit{};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    std::error_code ec;
    for (const std::string& file : {path.string(), path.string() + "-wal"}) {
      const std::uintmax_t size = std::filesystem::file_size(file, ec);
      if (!ec && size + kLimitMarginBytes >= limit.rlim_cur) {
        if (!out.empty()) out += "; ";
        out += file + " has reached this process's file size limit of " +
               std::to_string(limit.rlim_cur) + " bytes (RLIMIT_FSIZE)";
        break;
      }
    }
  }
  return out;
}

std::filesystem::path writerLockPath(const std::filesystem::path& db_path) {
  return std::filesystem::path(db_path.string() + "-writer.lock");
}

OpenedDatabase openStoreDatabase(const std::filesystem::path& path, const OpenOptions& options) {
  OpenedDatabase out;
  if (options.mode == OpenMode::kReadOnly) {
    out.db = openReader(path, options);
    return out;
  }
  const int page = options.page_size_bytes;
  if (page < 512 || page > 65536 || (page & (page - 1)) != 0) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a page size of " + std::to_string(page) +
                         " bytes: SQLite takes a power of two from 512 to 65536");
  }
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (exists && !std::filesystem::is_regular_file(path, ec)) {
    refuse(StoreErrorKind::kInvalidArgument, path, "it is not a regular file");
  }
  if (!exists) out.created = createEmptyFile(path);
  checkWritable(path);

  sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX);
  // Until the file is accepted, closing must not checkpoint a WAL into it.
  setCheckpointOnClose(db, false);
  setBusyTimeout(db, options.busy_timeout_ms);
  if (sqlite3_db_readonly(db.handle(), "main") == 1) {
    refuse(StoreErrorKind::kReadOnly, path,
           "SQLite can only open it read-only; recording needs write access");
  }
  const Content content = validate(db, path, options);
  out.lock = WriterLock(path);
  setCheckpointOnClose(db, true);
  configureWriter(db, path, content == Content::kEmpty ? options.page_size_bytes : 0);
  migrate(db, path);
  out.db = std::move(db);
  return out;
}

}  // namespace hybridarm::core
