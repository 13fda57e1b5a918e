#include "core/store/wal_checkpointer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "core/store/sqlite_db.h"
#include "core/store/store_error.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

TEST(WalCheckpointer, CopiesTheWritersLogIntoTheFileBesideIt) {
  test::TempDir dir;
  const auto path = dir.file("wal.sqlite");
  sqlite::Database writer(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  writer.exec("PRAGMA journal_mode = WAL");
  writer.exec("PRAGMA wal_autocheckpoint = 0");  // as the Recorder sets it
  writer.exec("CREATE TABLE t (x BLOB)");
  const auto insert = [&] {
    for (int i = 0; i < 50; ++i) writer.exec("INSERT INTO t VALUES (zeroblob(20000))");
  };
  insert();
  // No checkpoint yet: the 1 MB of blobs is in the WAL, the file holds the schema only.
  EXPECT_LT(std::filesystem::file_size(path), 100'000U);

  WalCheckpointer checkpointer(path, std::chrono::milliseconds(5));
  checkpointer.start();
  ASSERT_TRUE(test::waitFor([&] {
    return checkpointer.checkpoints() >= 1 && std::filesystem::file_size(path) > 1'000'000U;
  }));
  insert();             // while it runs: the writer is never blocked
  checkpointer.stop();  // and a last checkpoint after the last commit
  EXPECT_GT(std::filesystem::file_size(path), 1'900'000U);  // 100 blobs of 20 000 B
  EXPECT_TRUE(checkpointer.lastError().empty()) << checkpointer.lastError();
  EXPECT_EQ(writer.queryInt("SELECT count(*) FROM t"), 100);
  EXPECT_GT(checkpointer.cpuTimeNs(), 0);
}

TEST(WalCheckpointer, AMissingDatabaseIsAClearError) {
  test::TempDir dir;
  WalCheckpointer checkpointer(dir.file("nothing-here.sqlite"));
  EXPECT_THROW(checkpointer.start(), StoreError);
  checkpointer.stop();  // nothing started: nothing to do
}

}  // namespace
}  // namespace hybridarm::core
