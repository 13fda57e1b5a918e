#pragma once
/// The database schema: its identity (PRAGMA application_id), its version (PRAGMA user_version)
/// and the forward migrations that bring any older version to the current one. Tables and the
/// sample layout are documented in docs/storage.md.
/// Thread: the caller's; the caller owns the connection and the transaction. Throws StoreError.

#include <cstdint>
#include <span>

#include "core/store/sqlite_db.h"

namespace hybridarm::core {

/// "HyAr": marks a SQLite file as a HybridArm session database.
inline constexpr std::int32_t kApplicationId = 0x48794172;
/// The schema version this build writes and reads.
inline constexpr std::int32_t kSchemaVersion = 3;

/// One forward step: the SQL that takes a database from version - 1 to `version`.
struct Migration {
  std::int32_t version;
  const char* sql;
};

/// The store's migrations, in order; the last one's version is kSchemaVersion.
[[nodiscard]] std::span<const Migration> schemaMigrations() noexcept;

/// Runs, inside the caller's open write transaction, every migration above the database's
/// user_version in order, sets user_version after each and application_id once. A failing step
/// throws and the caller's rollback leaves the database as it was.
void applyMigrations(sqlite::Database& db, std::span<const Migration> migrations);

}  // namespace hybridarm::core
