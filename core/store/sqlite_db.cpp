#include "core/store/sqlite_db.h"

#include <sqlite3.h>

#include <cstring>
#include <limits>

namespace hybridarm::core {

std::string_view storeErrorKindName(StoreErrorKind kind) noexcept {
  switch (kind) {
    case StoreErrorKind::kNotFound:
      return "not found";
    case StoreErrorKind::kInvalidArgument:
      return "invalid argument";
    case StoreErrorKind::kConflict:
      return "conflict";
    case StoreErrorKind::kCorrupt:
      return "corrupt";
    case StoreErrorKind::kForeign:
      return "foreign database";
    case StoreErrorKind::kNewerSchema:
      return "newer schema";
    case StoreErrorKind::kOlderSchema:
      return "older schema";
    case StoreErrorKind::kReadOnly:
      return "read-only";
    case StoreErrorKind::kLocked:
      return "locked";
    case StoreErrorKind::kDiskFull:
      return "disk full";
    case StoreErrorKind::kIo:
      return "I/O error";
    case StoreErrorKind::kDatabase:
      return "database error";
  }
  return "database error";
}

namespace sqlite {
namespace {

// The extended codes a user can act on; SQLite's own text is the same for all I/O errors.
const char* extendedCodeText(int rc) {
  switch (rc) {
    case SQLITE_IOERR_WRITE:
      return "a write to the file failed";
    case SQLITE_IOERR_FSYNC:
      return "the data could not be flushed to the disk";
    case SQLITE_IOERR_TRUNCATE:
      return "the file could not be truncated";
    case SQLITE_IOERR_SHORT_READ:
      return "the file is shorter than it should be";
    case SQLITE_IOERR_READ:
      return "a read from the file failed";
    case SQLITE_IOERR_SHMSIZE:
      return "the -shm file could not be grown";
    case SQLITE_IOERR_SHMOPEN:
      return "the -shm file could not be opened";
    case SQLITE_READONLY_DBMOVED:
      return "the file was moved or deleted while open";
    case SQLITE_FULL:
      return "no space left for the database";
    default:
      return nullptr;
  }
}

std::string describeError(sqlite3* db, int rc, std::string_view what) {
  std::string text(what);
  text += ": ";
  text += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  text += " (";
  const char* detail = extendedCodeText(rc);
  text += detail != nullptr ? detail : sqlite3_errstr(rc);
  // The OS's own words matter for a full disk or a file size limit (EFBIG) the user must fix.
  const int sys = db != nullptr ? sqlite3_system_errno(db) : 0;
  if (sys != 0 && (rc & 0xff) != SQLITE_CONSTRAINT) {
    text += "; ";
    text += std::strerror(sys);
  }
  text += ")";
  return text;
}

[[noreturn]] void throwError(sqlite3* db, int rc, std::string_view what) {
  throw StoreError(errorKindOf(rc), describeError(db, rc, what));
}

int toInt(std::size_t n, sqlite3* db) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throwError(db, SQLITE_TOOBIG, "bind");
  return static_cast<int>(n);
}

}  // namespace

StoreErrorKind errorKindOf(int extended_code) noexcept {
  switch (extended_code & 0xff) {
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return StoreErrorKind::kCorrupt;
    case SQLITE_FULL:
      return StoreErrorKind::kDiskFull;
    case SQLITE_READONLY:
      return StoreErrorKind::kReadOnly;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return StoreErrorKind::kLocked;
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
      return StoreErrorKind::kIo;
    case SQLITE_CONSTRAINT:
      return StoreErrorKind::kConflict;
    case SQLITE_PERM:
    case SQLITE_AUTH:
      return StoreErrorKind::kReadOnly;
    default:
      return StoreErrorKind::kDatabase;
  }
}

namespace {

// SQLite 3.40 (Debian 12) does not mark its json_valid() innocuous, so with trusted_schema = OFF
// the CHECKs of our own schema (session.profile_json, parameter_change values) could not call
// it. This json_valid() is SQLite's own, evaluated on a private in-memory connection outside any
// schema, registered as innocuous (it reads its argument, nothing else) in the connection's place.
struct JsonValid {
  sqlite3* memory = nullptr;
  sqlite3_stmt* statement = nullptr;
};

void destroyJsonValid(void* p) noexcept {
  auto* j = static_cast<JsonValid*>(p);
  sqlite3_finalize(j->statement);
  sqlite3_close_v2(j->memory);
  delete j;
}

// Runs under the calling connection's mutex, so one call at a time per JsonValid.
void jsonValid(sqlite3_context* ctx, int /*argc*/, sqlite3_value** argv) noexcept {
  auto* j = static_cast<JsonValid*>(sqlite3_user_data(ctx));
  if (j->statement == nullptr) {
    if (j->memory == nullptr &&
        sqlite3_open_v2(":memory:", &j->memory, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
      sqlite3_result_error(ctx, "json_valid: no in-memory connection", -1);
      return;
    }
    if (sqlite3_prepare_v2(j->memory, "SELECT json_valid(?1)", -1, &j->statement, nullptr) !=
        SQLITE_OK) {
      sqlite3_result_error(ctx, sqlite3_errmsg(j->memory), -1);
      return;
    }
  }
  sqlite3_bind_value(j->statement, 1, argv[0]);
  if (sqlite3_step(j->statement) == SQLITE_ROW) {
    sqlite3_result_value(ctx, sqlite3_column_value(j->statement, 0));
  } else {
    sqlite3_result_error(ctx, sqlite3_errmsg(j->memory), -1);
  }
  sqlite3_reset(j->statement);
  sqlite3_clear_bindings(j->statement);
}

bool registerInnocuousJsonValid(sqlite3* db) {
  auto* j = new JsonValid;
  // On failure sqlite3_create_function_v2 calls the destructor itself.
  return sqlite3_create_function_v2(db, "json_valid", 1,
                                    SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS, j,
                                    jsonValid, nullptr, nullptr, destroyJsonValid) == SQLITE_OK;
}

}  // namespace

Database::Database(const std::string& path, int flags, const char* vfs) : path_(path) {
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_EXRESCODE, vfs);
  if (rc != SQLITE_OK) {
    const std::string message = describeError(db_, rc, "cannot open " + path);
    close();
    throw StoreError(errorKindOf(rc), message);
  }
  // #18: a file is data, never code. trusted_schema = OFF: its schema (a planted trigger or
  // view) may call no function with side effects; DEFENSIVE: no SQL may write the schema itself
  // (writable_schema) or otherwise damage the file on purpose.
  int applied = -1;
  if (sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, &applied) != SQLITE_OK || applied != 1 ||
      sqlite3_db_config(db_, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, &applied) != SQLITE_OK ||
      applied != 0 || !registerInnocuousJsonValid(db_)) {
    close();
    throw StoreError(StoreErrorKind::kDatabase,
                     "cannot open " + path + ": SQLite refuses its defensive settings");
  }
}

Database::Database(Database&& other) noexcept
    : db_(other.db_), path_(std::move(other.path_)), cache_(std::move(other.cache_)) {
  other.db_ = nullptr;
}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    close();
    db_ = other.db_;
    path_ = std::move(other.path_);
    cache_ = std::move(other.cache_);
    other.db_ = nullptr;
  }
  return *this;
}

Database::~Database() { close(); }

void Database::close() noexcept {
  cache_.clear();  // statements are finalized before their connection
  if (db_ != nullptr) {
    sqlite3_close_v2(db_);
    db_ = nullptr;
  }
}

void Database::exec(const char* sql) {
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(rc, path_);
}

Statement& Database::cached(std::string_view sql) {
  auto it = cache_.find(std::string(sql));
  if (it == cache_.end())
    it = cache_.emplace(std::string(sql), std::make_unique<Statement>(*this, sql)).first;
  it->second->reset();
  return *it->second;
}

std::int64_t Database::queryInt(const char* sql) {
  Statement st(*this, sql);
  if (!st.step()) return 0;
  return st.columnInt(0);
}

std::int64_t Database::lastInsertRowid() const noexcept { return sqlite3_last_insert_rowid(db_); }

void Database::fail(int rc, std::string_view what) const { throwError(db_, rc, what); }

Statement::Statement(Database& db, std::string_view sql) : db_(db.handle()) {
  const int rc = sqlite3_prepare_v3(db_, sql.data(), toInt(sql.size(), db_),
                                    SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
  if (rc != SQLITE_OK) throwError(db_, rc, "cannot prepare a statement on " + db.path());
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) throwError(db_, rc, "bind");
  return *this;
}

Statement& Statement::bind(int index, double value) {
  const int rc = sqlite3_bind_double(stmt_, index, value);
  if (rc != SQLITE_OK) throwError(db_, rc, "bind");
  return *this;
}

Statement& Statement::bind(int index, std::string_view text) {
  const int rc =
      sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) throwError(db_, rc, "bind");
  return *this;
}

Statement& Statement::bindBlob(int index, std::span<const std::uint8_t> bytes) {
  // SQLITE_STATIC: the caller's buffer outlives the step(); a copy of every chunk would be waste.
  static constexpr std::uint8_t kEmpty = 0;
  const void* data = bytes.empty() ? &kEmpty : bytes.data();
  const int rc = sqlite3_bind_blob64(stmt_, index, data, bytes.size(), SQLITE_STATIC);
  if (rc != SQLITE_OK) throwError(db_, rc, "bind");
  return *this;
}

Statement& Statement::bindNull(int index) {
  const int rc = sqlite3_bind_null(stmt_, index);
  if (rc != SQLITE_OK) throwError(db_, rc, "bind");
  return *this;
}

Statement& Statement::bind(int index, const std::optional<std::int64_t>& value) {
  return value ? bind(index, *value) : bindNull(index);
}

Statement& Statement::bind(int index, const std::optional<double>& value) {
  return value ? bind(index, *value) : bindNull(index);
}

Statement& Statement::bindTextOrNull(int index, std::string_view text) {
  return text.empty() ? bindNull(index) : bind(index, text);
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const char* file = sqlite3_db_filename(db_, "main");
  throwError(db_, rc, std::string("database ") + (file != nullptr ? file : ""));
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() noexcept {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::isNull(int column) const noexcept {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::columnInt(int column) const noexcept {
  return sqlite3_column_int64(stmt_, column);
}

double Statement::columnDouble(int column) const noexcept {
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::columnText(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return {};
  return {reinterpret_cast<const char*>(text),
          static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))};
}

std::optional<std::int64_t> Statement::columnOptionalInt(int column) const noexcept {
  if (isNull(column)) return std::nullopt;
  return columnInt(column);
}

std::optional<double> Statement::columnOptionalDouble(int column) const noexcept {
  if (isNull(column)) return std::nullopt;
  return columnDouble(column);
}

std::span<const std::uint8_t> Statement::columnBlob(int column) const noexcept {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || size <= 0) return {};
  return {data, static_cast<std::size_t>(size)};
}

Transaction::Transaction(Database& db, Kind kind) : db_(db) {
  db_.exec(kind == Kind::kImmediate ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED");
}

Transaction::~Transaction() {
  if (open_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

}  // namespace sqlite
}  // namespace hybridarm::core
