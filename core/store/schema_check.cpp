#include "core/store/schema_check.h"

#include <sqlite3.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "core/store/schema.h"
#include "core/version.h"

namespace hybridarm::core {
namespace {

/// Each schema object by a key ("table event", "column event.t_ns", "index event_by_time") with
/// a description that differs whenever what the object does differs.
using SchemaMap = std::map<std::string, std::string>;

std::string textOrNull(const sqlite::Statement& st, int column) {
  return st.isNull(column) ? "NULL" : st.columnText(column);
}

std::vector<std::string> tableNames(sqlite::Database& db) {
  // sqlite_stat1/4 are SQLite's own (ANALYZE, PRAGMA optimize): planner statistics, no code.
  sqlite::Statement st(db,
                       "SELECT name FROM sqlite_schema WHERE type = 'table' "
                       "AND name NOT LIKE 'sqlite\\_stat%' ESCAPE '\\' ORDER BY name");
  std::vector<std::string> names;
  while (st.step()) names.push_back(st.columnText(0));
  return names;
}

void describeColumns(sqlite::Database& db, const std::string& table, SchemaMap& out) {
  sqlite::Statement st(db,
                       "SELECT cid, name, type, \"notnull\", dflt_value, pk, hidden "
                       "FROM pragma_table_xinfo(?1) ORDER BY cid");
  st.bind(1, std::string_view(table));
  while (st.step()) {
    out["column " + table + "." + st.columnText(1)] =
        "#" + st.columnText(0) + " " + st.columnText(2) +
        (st.columnInt(3) != 0 ? " NOT NULL" : "") + ", default " + textOrNull(st, 4) +
        ", primary key part " + st.columnText(5) +
        (st.columnInt(6) != 0 ? ", hidden or generated " + st.columnText(6) : "");
  }
}

std::string indexColumns(sqlite::Database& db, const std::string& index) {
  sqlite::Statement st(db,
                       "SELECT cid, name, \"desc\", coll FROM pragma_index_xinfo(?1) "
                       "WHERE key = 1 ORDER BY seqno");
  st.bind(1, std::string_view(index));
  std::string out;
  while (st.step()) {
    if (!out.empty()) out += ", ";
    // cid -2: an expression, which an index of ours never has.
    out += st.columnInt(0) == -2 ? std::string("<expression>") : textOrNull(st, 1);
    out += (st.columnInt(2) != 0 ? " DESC" : "") + std::string(" COLLATE ") + textOrNull(st, 3);
  }
  return out;
}

void describeIndexes(sqlite::Database& db, const std::string& table, SchemaMap& out) {
  sqlite::Statement st(db,
                       "SELECT name, \"unique\", origin, partial FROM pragma_index_list(?1) "
                       "ORDER BY name");
  st.bind(1, std::string_view(table));
  std::vector<std::pair<std::string, std::string>> found;
  while (st.step()) {
    found.emplace_back(st.columnText(0), " on " + table + (st.columnInt(1) != 0 ? ", unique" : "") +
                                             ", origin " + st.columnText(2) +
                                             (st.columnInt(3) != 0 ? ", partial (WHERE)" : ""));
  }
  for (const auto& [name, what] : found)
    out["index " + name] = "(" + indexColumns(db, name) + ")" + what;
}

void describeForeignKeys(sqlite::Database& db, const std::string& table, SchemaMap& out) {
  sqlite::Statement st(db,
                       "SELECT \"table\", \"from\", \"to\", on_update, on_delete "
                       "FROM pragma_foreign_key_list(?1) ORDER BY id, seq");
  st.bind(1, std::string_view(table));
  std::string keys;
  while (st.step()) {
    keys += (keys.empty() ? "" : "; ") + st.columnText(1) + " -> " + st.columnText(0) + "(" +
            textOrNull(st, 2) + ") on update " + st.columnText(3) + ", on delete " +
            st.columnText(4);
  }
  if (!keys.empty()) out["foreign keys of " + table] = keys;
}

std::string tableKind(sqlite::Database& db, const std::string& table) {
  sqlite::Statement st(db, "SELECT type, wr, strict FROM pragma_table_list WHERE name = ?1");
  st.bind(1, std::string_view(table));
  if (!st.step()) return "?";
  return st.columnText(0) + (st.columnInt(1) != 0 ? ", WITHOUT ROWID" : "") +
         (st.columnInt(2) != 0 ? ", STRICT" : "");
}

SchemaMap describe(sqlite::Database& db) {
  SchemaMap out;
  for (const std::string& table : tableNames(db)) {
    out["table " + table] = tableKind(db, table);
    describeColumns(db, table, out);
    describeIndexes(db, table, out);
    describeForeignKeys(db, table, out);
  }
  return out;
}

SchemaMap buildExpectedSchema(std::int32_t version) {
  sqlite::Database db(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  std::vector<Migration> steps;
  for (const Migration& m : schemaMigrations()) {
    if (m.version <= version) steps.push_back(m);
  }
  applyMigrations(db, steps);
  return describe(db);
}

// Built once per process (C++ makes the static's initialisation thread-safe): the migrations are
// constants, and building takes most of a schema check's time.
const SchemaMap& expectedSchema(std::int32_t version) {
  static const std::vector<SchemaMap> by_version = [] {
    std::vector<SchemaMap> all;
    for (std::int32_t v = 0; v <= kSchemaVersion; ++v) all.push_back(buildExpectedSchema(v));
    return all;
  }();
  if (version < 0 || version > kSchemaVersion) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "no schema version " + std::to_string(version) + " to compare with");
  }
  return by_version[static_cast<std::size_t>(version)];
}

// A table's own difference says more than each of its columns': tables first, then indexes.
int rank(const std::string& key) {
  if (key.rfind("table ", 0) == 0) return 0;
  if (key.rfind("index ", 0) == 0) return 1;
  return key.rfind("column ", 0) == 0 ? 3 : 2;
}

/// Differences of one sort, ranked as above.
class Differences {
 public:
  void add(const std::string& key, std::string text) { items_.emplace_back(rank(key), text); }
  void appendTo(std::vector<std::string>& out) {
    std::stable_sort(items_.begin(), items_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& item : items_) out.push_back(std::move(item.second));
  }

 private:
  std::vector<std::pair<int, std::string>> items_;
};

std::string firstOf(const std::vector<std::string>& differences) {
  constexpr std::size_t kNamed = 3;
  std::string out;
  for (std::size_t i = 0; i < differences.size() && i < kNamed; ++i)
    out += (out.empty() ? "" : "; ") + differences[i];
  if (differences.size() > kNamed)
    out += "; and " + std::to_string(differences.size() - kNamed) + " more differences";
  return out;
}

}  // namespace

std::string schemaDifference(sqlite::Database& db, std::int32_t version) {
  const SchemaMap& expected = expectedSchema(version);
  const SchemaMap actual = describe(db);
  // What HybridArm never makes first: a planted object is the likeliest reason, and it would
  // also shift the positions of the columns after it.
  Differences extra;
  Differences missing;
  Differences changed;
  for (const auto& [key, what] : actual) {
    const auto it = expected.find(key);
    if (it == expected.end())
      extra.add(key, key + " (" + what + "), which HybridArm never creates");
    else if (it->second != what)
      changed.add(key, "the " + key + " as " + what + " where HybridArm makes " + it->second);
  }
  for (const auto& [key, what] : expected) {
    if (actual.count(key) == 0) missing.add(key, "no " + key + " (" + what + ")");
  }
  std::vector<std::string> all;
  extra.appendTo(all);
  missing.appendTo(all);
  changed.appendTo(all);
  return firstOf(all);
}

// An index or column planted (or dropped) would change what the review's queries answer, or
// what the writer's inserts do.
void requireExpectedSchema(sqlite::Database& db, const std::filesystem::path& path,
                           std::int32_t version) {
  if (version < 0) {
    throw StoreError(StoreErrorKind::kCorrupt,
                     "refusing " + path.string() + ": its schema version " +
                         std::to_string(version) + " is none HybridArm ever wrote");
  }
  std::string difference;
  try {
    difference = schemaDifference(db, version);
  } catch (const StoreError& e) {
    if (e.kind() == StoreErrorKind::kLocked) throw;
    throw StoreError(
        StoreErrorKind::kCorrupt,
        "refusing " + path.string() + ": its schema cannot be read (" + e.what() + ")");
  }
  if (!difference.empty()) {
    throw StoreError(StoreErrorKind::kCorrupt,
                     "refusing " + path.string() + ": its schema is not the one HybridArm " +
                         std::string(kSoftwareVersion) + " makes for version " +
                         std::to_string(version) + ": it has " + difference);
  }
}

}  // namespace hybridarm::core
