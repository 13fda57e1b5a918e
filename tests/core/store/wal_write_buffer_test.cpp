#include "core/store/wal_write_buffer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/store/sqlite_db.h"
#include "core/store/store_error.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

// Bytes that differ with row and version, so a frame left out or written twice shows.
std::vector<std::uint8_t> payload(std::int64_t row, std::int64_t version, std::size_t size) {
  std::vector<std::uint8_t> out(size);
  std::uint64_t x = static_cast<std::uint64_t>(row * 1000 + version) * 0x9E3779B97F4A7C15ULL + 1;
  for (auto& b : out) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    b = static_cast<std::uint8_t>(x);
  }
  return out;
}

// The table every test writes: put() fills it, rowIntact() checks it.
constexpr const char* kCreateTable =
    "CREATE TABLE t (id INTEGER PRIMARY KEY, version INTEGER, data BLOB)";

// A connection as the store's writer opens it (through the buffer, WAL, synchronous = FULL),
// with table t created.
sqlite::Database openWriter(const std::filesystem::path& path) {
  sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      walWriteBufferVfs());
  db.exec("PRAGMA journal_mode = WAL");
  db.exec("PRAGMA synchronous = FULL");
  db.exec(kCreateTable);
  return db;
}

void put(sqlite::Database& db, std::int64_t row, std::int64_t version, std::size_t size) {
  sqlite::Statement st(db, "INSERT OR REPLACE INTO t (id, version, data) VALUES (?1, ?2, ?3)");
  const auto bytes = payload(row, version, size);
  st.bind(1, row).bind(2, version).bindBlob(3, bytes).run();
}

// Row `id` of t, read through `db`, holds the bytes its id and version name.
::testing::AssertionResult rowIntact(sqlite::Database& db, std::int64_t id) {
  sqlite::Statement st(db, "SELECT version, data FROM t WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return ::testing::AssertionFailure() << "row " << id << " is missing";
  const auto blob = st.columnBlob(1);
  const auto want = payload(id, st.columnInt(0), blob.size());
  if (!std::equal(blob.begin(), blob.end(), want.begin()))
    return ::testing::AssertionFailure() << "row " << id << " holds other bytes";
  return ::testing::AssertionSuccess();
}

// Rows 0 .. rows - 1 are intact and there are no others.
void expectRowsIntact(sqlite::Database& db, std::int64_t rows) {
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM t"), rows);
  for (std::int64_t id = 0; id < rows; ++id) ASSERT_TRUE(rowIntact(db, id));
}

std::string integrityCheck(sqlite::Database& db) {
  sqlite::Statement st(db, "PRAGMA integrity_check");
  return st.step() ? st.columnText(0) : "no answer";
}

TEST(WalWriteBuffer, GathersTheFramesOfACommitIntoFewWrites) {
  test::TempDir dir;
  auto db = openWriter(dir.file("a.sqlite"));
  const WalWriteBufferStats before = walWriteBufferStats();
  {
    sqlite::Transaction tx(db);
    for (std::int64_t i = 0; i < 40; ++i) put(db, i, 0, 20'000);  // about 200 pages
    tx.commit();
  }
  const WalWriteBufferStats after = walWriteBufferStats();
  const std::uint64_t writes = after.writes - before.writes;
  const std::uint64_t flushes = after.flushes - before.flushes;
  EXPECT_GE(writes, 400U);  // SQLite: a frame header and a page per frame
  EXPECT_LE(flushes, writes / 20) << writes << " writes";
  EXPECT_GT(flushes, 0U);
  expectRowsIntact(db, 40);
}

// The commit's sync writes the buffer out before SQLite publishes the frames: a reader on the
// default VFS sees every commit as soon as it returns, small or larger than the buffer.
TEST(WalWriteBuffer, EveryCommitIsInTheFileWhenItReturns) {
  test::TempDir dir;
  const auto path = dir.file("b.sqlite");
  auto writer = openWriter(path);
  writer.exec("PRAGMA wal_autocheckpoint = 0");
  sqlite::Database reader(path.string(), SQLITE_OPEN_READONLY);
  for (std::int64_t i = 0; i < 60; ++i) {
    // 100 B .. 300 KB: within one flush, and across several full buffers.
    put(writer, i, 1, static_cast<std::size_t>(100 + (i % 7) * 50'000));
    ASSERT_EQ(reader.queryInt("SELECT count(*) FROM t"), i + 1);
    ASSERT_TRUE(rowIntact(reader, i));
  }
  sqlite::Database fresh(path.string(), SQLITE_OPEN_READONLY);
  expectRowsIntact(fresh, 60);
}

// A transaction larger than the page cache spills frames early, rewrites some in place and
// reads them back: each of those breaks the run and writes out what came before.
TEST(WalWriteBuffer, ATransactionLargerThanTheCacheKeepsItsPages) {
  test::TempDir dir;
  const auto path = dir.file("c.sqlite");
  auto db = openWriter(path);
  db.exec("PRAGMA cache_size = 16");
  {
    sqlite::Transaction tx(db);
    for (std::int64_t v = 0; v < 3; ++v) {
      for (std::int64_t i = 0; i < 300; ++i) {
        put(db, i, v, 500 + static_cast<std::size_t>(i % 9) * 700);
        // A row some 20 pages back was spilled a moment ago: it is read from the WAL.
        if (v == 0 && i >= 30) {
          ASSERT_TRUE(rowIntact(db, i - 20));
        }
      }
    }
    tx.commit();
  }
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM t WHERE version = 2"), 300);
  EXPECT_EQ(integrityCheck(db), "ok");
  expectRowsIntact(db, 300);
  sqlite::Database reader(path.string(), SQLITE_OPEN_READONLY);
  expectRowsIntact(reader, 300);
}

// The commit whose buffered frames cannot be written fails as it would without the buffer;
// what was committed before stays, and the next commit succeeds once there is room again.
TEST(WalWriteBuffer, AWriteThatFailsFailsTheTransactionAndLosesNothingCommitted) {
  test::TempDir dir;
  const auto path = dir.file("d.sqlite");
  auto db = openWriter(path);
  db.exec("PRAGMA wal_autocheckpoint = 0");
  put(db, 1, 0, 10'000);
  const auto wal_bytes = std::filesystem::file_size(path.string() + "-wal");

  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto saved_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit cap = saved;
  cap.rlim_cur = static_cast<rlim_t>(wal_bytes + 30'000);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &cap), 0);
  StoreErrorKind kind = StoreErrorKind::kInvalidArgument;
  bool failed = false;
  try {
    sqlite::Transaction tx(db);
    put(db, 2, 0, 200'000);  // some 50 frames beyond the cap
    tx.commit();
  } catch (const StoreError& e) {
    failed = true;
    kind = e.kind();
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &saved), 0);
  std::signal(SIGXFSZ, saved_handler);
  ASSERT_TRUE(failed) << "the transaction went past the file size limit and did not fail";
  EXPECT_TRUE(kind == StoreErrorKind::kDiskFull || kind == StoreErrorKind::kIo)
      << storeErrorKindName(kind);

  EXPECT_EQ(db.queryInt("SELECT count(*) FROM t"), 1);
  put(db, 3, 0, 200'000);
  sqlite::Database reader(path.string(), SQLITE_OPEN_READONLY);
  EXPECT_EQ(reader.queryInt("SELECT count(*) FROM t"), 2);
  EXPECT_TRUE(rowIntact(reader, 1));
  EXPECT_TRUE(rowIntact(reader, 3));
  EXPECT_FALSE(rowIntact(reader, 2));
  EXPECT_EQ(integrityCheck(reader), "ok");
}

// Files that are not WALs (here a rollback journal and the database itself) are the default
// VFS's own: nothing of theirs goes through the buffer.
TEST(WalWriteBuffer, LeavesEveryOtherFileToTheDefaultVfs) {
  test::TempDir dir;
  const auto path = dir.file("e.sqlite");
  const WalWriteBufferStats before = walWriteBufferStats();
  {
    sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                        walWriteBufferVfs());
    db.exec("PRAGMA journal_mode = DELETE");
    db.exec(kCreateTable);
    sqlite::Transaction tx(db);
    for (std::int64_t i = 0; i < 20; ++i) put(db, i, 0, 9'000);
    tx.commit();
  }
  EXPECT_EQ(walWriteBufferStats().writes, before.writes);
  sqlite::Database reader(path.string(), SQLITE_OPEN_READONLY);
  expectRowsIntact(reader, 20);
}

}  // namespace
}  // namespace hybridarm::core
