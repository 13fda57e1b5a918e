#pragma once
/// The whole schema of a session database compared with the one HybridArm's migrations make
/// (#18): tables (rowid or not), their columns (position, type, NOT NULL, default, key, hidden),
/// indexes (columns, order, collation, unique, partial, origin) and foreign keys. A table, column
/// or index HybridArm never creates, a missing one, or one changed is named in the result.
/// Triggers and views are refused before this (database_open.cpp).
/// Thread: the caller's connection. Throws StoreError when the schema cannot be read.

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/store/sqlite_db.h"

namespace hybridarm::core {

/// "" when the schema of `db` is exactly what schemaMigrations() make for `version` (1 up to
/// kSchemaVersion); otherwise the first three differences, e.g. "column patient.ward (#6 TEXT,
/// default NULL, primary key part 0), which HybridArm never creates".
[[nodiscard]] std::string schemaDifference(sqlite::Database& db, std::int32_t version);

/// Throws StoreError kCorrupt, "refusing <path>: its schema is not the one HybridArm makes for
/// version N: it has <difference>", when schemaDifference() names one or the schema cannot be
/// read; passes on kLocked.
void requireExpectedSchema(sqlite::Database& db, const std::filesystem::path& path,
                           std::int32_t version);

}  // namespace hybridarm::core
