#pragma once
/// RAII wrappers of the sqlite3 C API used by the store: Database owns a connection, Statement a
/// prepared statement, Transaction a BEGIN .. COMMIT that rolls back unless committed. Values
/// reach SQL only through bind(); exec() is for the store's own constant SQL.
/// Thread: one thread at a time per Database and its statements (the SessionStore's mutex, or a
/// single owner). Throws StoreError carrying SQLite's message, its extended result code and the
/// OS error text; destructors never throw.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/store/store_error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace hybridarm::core::sqlite {

class Statement;

/// Maps an extended SQLite result code to the store's error kinds.
[[nodiscard]] StoreErrorKind errorKindOf(int extended_code) noexcept;

class Database {
 public:
  Database() = default;
  /// sqlite3_open_v2(path, flags | SQLITE_OPEN_EXRESCODE). Throws StoreError.
  /// `vfs`: the name of a registered SQLite VFS, or null for the default one.
  Database(const std::string& path, int flags, const char* vfs = nullptr);
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  [[nodiscard]] sqlite3* handle() const noexcept { return db_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] bool isOpen() const noexcept { return db_ != nullptr; }

  /// Runs constant SQL without parameters (schema, PRAGMAs, BEGIN/COMMIT).
  void exec(const char* sql);
  /// The statement for `sql`, prepared once per connection, reset and with its bindings cleared.
  Statement& cached(std::string_view sql);
  /// The rowid of the last INSERT on this connection.
  [[nodiscard]] std::int64_t lastInsertRowid() const noexcept;
  /// A single integer from a constant query (a PRAGMA or SELECT count(*)).
  std::int64_t queryInt(const char* sql);

  /// Throws the StoreError for result code `rc`, prefixed with `what`.
  [[noreturn]] void fail(int rc, std::string_view what) const;

  void close() noexcept;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
  std::unordered_map<std::string, std::unique_ptr<Statement>> cache_;
};

class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bindBlob(int index, std::span<const std::uint8_t> bytes);
  Statement& bindNull(int index);
  Statement& bind(int index, const std::optional<std::int64_t>& value);
  Statement& bind(int index, const std::optional<double>& value);
  /// NULL for an empty string: optional free text (names, notes) stays NULL when not given.
  Statement& bindTextOrNull(int index, std::string_view text);

  /// Advances; true when a row is available, false when done. Throws StoreError.
  bool step();
  /// Steps to the end, for statements that return no rows.
  void run();
  /// Resets the statement and clears its bindings.
  void reset() noexcept;

  [[nodiscard]] bool isNull(int column) const noexcept;
  [[nodiscard]] std::int64_t columnInt(int column) const noexcept;
  [[nodiscard]] double columnDouble(int column) const noexcept;
  [[nodiscard]] std::string columnText(int column) const;
  [[nodiscard]] std::optional<std::int64_t> columnOptionalInt(int column) const noexcept;
  [[nodiscard]] std::optional<double> columnOptionalDouble(int column) const noexcept;
  /// Valid until the next step(), reset() or column call on this statement.
  [[nodiscard]] std::span<const std::uint8_t> columnBlob(int column) const noexcept;

 private:
  sqlite3* db_ = nullptr;  // the connection's handle survives a move of its Database
  sqlite3_stmt* stmt_ = nullptr;
};

/// BEGIN IMMEDIATE (or DEFERRED) in the constructor, ROLLBACK in the destructor unless commit().
class Transaction {
 public:
  enum class Kind { kDeferred, kImmediate };
  explicit Transaction(Database& db, Kind kind = Kind::kImmediate);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace hybridarm::core::sqlite
