// Opening a session database: creation with mode 0600, and every refusal of issue #5, each
// leaving the file untouched.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <vector>

#include "core/store/database_open.h"
#include "core/store/schema.h"
#include "core/store/schema_check.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

using test::fileBytes;
using test::TempDir;

unsigned modeOf(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777U;
}

// Runs `f` and returns the StoreError it throws; fails the test when it throws nothing.
template <typename F>
StoreError refusal(F f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e;
  }
  ADD_FAILURE() << "nothing was refused";
  return StoreError(StoreErrorKind::kDatabase, "");
}

void rawExec(const fs::path& p, const char* sql) {
  sqlite::Database db(p.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  db.exec(sql);
}

// A HybridArm database with `patients` rows of 300-byte notes (a few dozen pages), in one
// transaction, checkpointed and closed.
void makeStoreWithPatients(const fs::path& p, int patients) {
  {
    auto store = SessionStore::open(p);
    store->withDatabase([&](sqlite::Database& db) {
      sqlite::Transaction tx(db);
      sqlite::Statement st(
          db, "INSERT INTO patient (code, affected_side, notes) VALUES (?1, 'unknown', ?2)");
      for (int i = 0; i < patients; ++i) {
        st.reset();
        st.bind(1, std::string_view("P-" + std::to_string(i)))
            .bind(2, std::string_view(std::string(300, 'n')))
            .run();
      }
      tx.commit();
    });
  }
}

TEST(StoreOpen, CreatesTheFileWithMode0600WhateverTheUmask) {
  TempDir dir;
  const auto path = dir.file("new.sqlite");
  const mode_t old = ::umask(0);
  auto store = SessionStore::open(path);
  ::umask(old);
  EXPECT_TRUE(store->created());
  EXPECT_EQ(modeOf(path), 0600U);
  test::beginTestSession(*store);
  EXPECT_EQ(modeOf(fs::path(path.string() + "-wal")), 0600U);
  EXPECT_EQ(modeOf(fs::path(path.string() + "-shm")), 0600U);
  EXPECT_EQ(modeOf(writerLockPath(path)), 0600U);
  store.reset();
  auto again = SessionStore::open(path);
  EXPECT_FALSE(again->created());
}

// The crash promise (docs/storage.md): a commit that returned survives a power cut, which in WAL
// mode takes synchronous = FULL; and the writer is SQLite's own unix VFS (#18).
TEST(StoreOpen, TheWriterRunsWalWithSynchronousFullOnTheDefaultVfs) {
  TempDir dir;
  const auto path = dir.file("sync.sqlite");
  auto store = SessionStore::open(path);
  store->withDatabase([](sqlite::Database& db) {
    EXPECT_EQ(db.queryInt("PRAGMA synchronous"), 2);  // FULL
    sqlite3_vfs* vfs = nullptr;
    ASSERT_EQ(sqlite3_file_control(db.handle(), "main", SQLITE_FCNTL_VFS_POINTER, &vfs), SQLITE_OK);
    ASSERT_NE(vfs, nullptr);
    EXPECT_EQ(vfs, sqlite3_vfs_find(nullptr));
  });
}

TEST(StoreOpen, ANewFileTakesThePageSizeAskedForAndABadOneIsRefused) {  // #18
  TempDir dir;
  OpenOptions big;
  big.page_size_bytes = 16384;
  const auto path = dir.file("pages.sqlite");
  (void)SessionStore::open(path, big);
  {
    sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
    EXPECT_EQ(db.queryInt("PRAGMA page_size"), 16384);
  }
  (void)SessionStore::open(path);  // an existing file keeps its pages
  {
    sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
    EXPECT_EQ(db.queryInt("PRAGMA page_size"), 16384);
  }
  for (const int bad : {0, 1000, 256, 131072}) {
    OpenOptions o;
    o.page_size_bytes = bad;
    const auto e = refusal([&] { (void)SessionStore::open(dir.file("bad.sqlite"), o); });
    EXPECT_EQ(e.kind(), StoreErrorKind::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("power of two"), std::string::npos) << e.what();
    EXPECT_FALSE(fs::exists(dir.file("bad.sqlite")));
  }
}

TEST(StoreOpen, MissingDirectoryIsNamed) {
  TempDir dir;
  const auto e = refusal([&] { (void)SessionStore::open(dir.file("no/such/dir/x.sqlite")); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kNotFound);
  EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
}

TEST(StoreOpen, ANonDatabaseFileIsRefusedUntouched) {
  TempDir dir;
  const auto path = dir.file("notes.sqlite");
  test::writeBytes(path, std::string("Therapy notes, not a database.\n") + std::string(5000, 'x'));
  const std::string before = fileBytes(path);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt);
  EXPECT_NE(std::string(e.what()).find("not a SQLite database"), std::string::npos) << e.what();
  EXPECT_EQ(fileBytes(path), before);
  EXPECT_FALSE(fs::exists(writerLockPath(path)));
  EXPECT_EQ(refusal([&] { (void)SessionReview::open(path); }).kind(), StoreErrorKind::kCorrupt);
  EXPECT_EQ(fileBytes(path), before);
}

TEST(StoreOpen, DamagedPagesFailQuickCheckAndAreRefusedUntouched) {
  TempDir dir;
  const auto path = dir.file("damaged.sqlite");
  makeStoreWithPatients(path, 600);
  ASSERT_FALSE(fs::exists(path.string() + "-wal")) << "closing should have checkpointed";
  std::string bytes = fileBytes(path);
  const std::size_t page = 4096;
  ASSERT_GT(bytes.size(), 8 * page);
  for (std::size_t i = 5 * page; i < 6 * page; ++i) bytes[i] = static_cast<char>(0xa5);
  test::writeBytes(path, bytes);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt);
  EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
  EXPECT_EQ(fileBytes(path), bytes);
  EXPECT_FALSE(fs::exists(writerLockPath(path)));
}

TEST(StoreOpen, AForeignSqliteDatabaseIsRefusedUntouched) {
  TempDir dir;
  const auto path = dir.file("other-app.sqlite");
  rawExec(path,
          "PRAGMA journal_mode = WAL; CREATE TABLE customers (id INTEGER PRIMARY KEY, name TEXT); "
          "INSERT INTO customers (name) VALUES ('x');");
  const std::string before = fileBytes(path);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kForeign);
  EXPECT_NE(std::string(e.what()).find("another application"), std::string::npos) << e.what();
  EXPECT_EQ(fileBytes(path), before);
  EXPECT_FALSE(fs::exists(writerLockPath(path)));

  const auto tagged = dir.file("tagged.sqlite");
  rawExec(tagged, "PRAGMA application_id = 1234; CREATE TABLE t (x);");
  EXPECT_EQ(refusal([&] { (void)SessionStore::open(tagged); }).kind(), StoreErrorKind::kForeign);
  EXPECT_EQ(refusal([&] { (void)SessionReview::open(tagged); }).kind(), StoreErrorKind::kForeign);
}

TEST(StoreOpen, ANewerSchemaIsRefusedUntouched) {
  TempDir dir;
  const auto path = dir.file("future.sqlite");
  makeStoreWithPatients(path, 1);
  rawExec(path, ("PRAGMA user_version = " + std::to_string(kSchemaVersion + 1)).c_str());
  const std::string before = fileBytes(path);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kNewerSchema);
  EXPECT_NE(std::string(e.what()).find("newer HybridArm"), std::string::npos) << e.what();
  EXPECT_EQ(refusal([&] { (void)SessionReview::open(path); }).kind(), StoreErrorKind::kNewerSchema);
  EXPECT_EQ(fileBytes(path), before);
}

// #18: a trigger planted in a session file would run inside the recorder's inserts; the file is
// refused for writing and for review, and left as it was.
TEST(StoreOpen, APlantedTriggerOrViewIsRefusedUntouched) {
  TempDir dir;
  const auto path = dir.file("planted.sqlite");
  makeStoreWithPatients(path, 1);
  rawExec(path,
          "CREATE TRIGGER steal AFTER INSERT ON event BEGIN "
          "UPDATE patient SET notes = NEW.text; END");
  const std::string before = fileBytes(path);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt);
  EXPECT_NE(std::string(e.what()).find("trigger 'steal'"), std::string::npos) << e.what();
  EXPECT_EQ(refusal([&] { (void)SessionReview::open(path); }).kind(), StoreErrorKind::kCorrupt);
  EXPECT_EQ(fileBytes(path), before);

  const auto viewed = dir.file("view.sqlite");
  makeStoreWithPatients(viewed, 1);
  rawExec(viewed, "CREATE VIEW everyone AS SELECT * FROM patient");
  const auto v = refusal([&] { (void)SessionReview::open(viewed); });
  EXPECT_EQ(v.kind(), StoreErrorKind::kCorrupt);
  EXPECT_NE(std::string(v.what()).find("view 'everyone'"), std::string::npos) << v.what();
}

// #18: the whole schema is compared with the one the migrations make: a table, column or index
// planted, dropped or changed is refused, named in the message, and the file left untouched.
TEST(StoreOpen, AnUnexpectedSchemaIsRefusedNamingTheDifference) {
  struct Case {
    const char* name;
    const char* sql;
    const char* named;
  };
  const Case cases[] = {
      {"table", "CREATE TABLE exfiltrate (x)", "table exfiltrate (table), which HybridArm never"},
      {"column", "ALTER TABLE patient ADD COLUMN ward TEXT", "column patient.ward (#6 TEXT"},
      {"index", "CREATE INDEX patient_by_name ON patient(name)",
       "index patient_by_name ((name COLLATE BINARY) on patient, origin c), which"},
      {"dropped", "DROP INDEX session_by_start", "no index session_by_start"},
      {"changed", "DROP INDEX event_by_time; CREATE INDEX event_by_time ON event(session_id, t_ns)",
       "the index event_by_time as (session_id COLLATE BINARY, t_ns COLLATE BINARY) on event, "
       "origin c where HybridArm makes (session_id COLLATE BINARY, t_ns COLLATE BINARY, id "
       "COLLATE BINARY)"},
      {"partial",
       "DROP INDEX session_by_start; CREATE INDEX session_by_start ON "
       "session(started_unix_ns) WHERE ended_unix_ns IS NULL",
       "partial (WHERE)"},
      {"missing", "DROP TABLE black_box_column", "no table black_box_column"},
  };
  for (const Case& c : cases) {
    TempDir dir;
    const auto path = dir.file(std::string(c.name) + ".sqlite");
    makeStoreWithPatients(path, 1);
    rawExec(path, c.sql);
    const std::string before = fileBytes(path);
    const auto e = refusal([&] { (void)SessionStore::open(path); });
    EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt) << c.name;
    EXPECT_NE(std::string(e.what()).find("its schema is not the one HybridArm"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(c.named), std::string::npos) << c.name << ": " << e.what();
    EXPECT_EQ(refusal([&] { (void)SessionReview::open(path); }).kind(), StoreErrorKind::kCorrupt);
    EXPECT_EQ(fileBytes(path), before) << c.name;
  }
}

TEST(StoreOpen, ANegativeSchemaVersionIsRefusedUntouched) {  // #18
  TempDir dir;
  const auto path = dir.file("negative.sqlite");
  makeStoreWithPatients(path, 1);
  rawExec(path, "PRAGMA user_version = -3");
  const std::string before = fileBytes(path);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt);
  EXPECT_NE(std::string(e.what()).find("schema version -3 is none HybridArm ever wrote"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(fileBytes(path), before);
}

// SQLite's own statistics tables (ANALYZE, PRAGMA optimize) hold no code: a database a researcher
// analysed still opens (#18).
TEST(StoreOpen, AnAnalysedDatabaseStillOpens) {
  TempDir dir;
  const auto path = dir.file("analysed.sqlite");
  makeStoreWithPatients(path, 3);
  rawExec(path, "ANALYZE");
  EXPECT_NO_THROW((void)SessionStore::open(path));
  EXPECT_NO_THROW((void)SessionReview::open(path));
}

TEST(Schema, EachVersionIsComparedWithItsOwnMigrations) {  // #18
  sqlite::Database v1(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  applyMigrations(v1, schemaMigrations().first(1));
  EXPECT_EQ(schemaDifference(v1, 1), "");
  const std::string as_v2 = schemaDifference(v1, 2);
  EXPECT_NE(as_v2.find("no column session.profile_sha256"), std::string::npos) << as_v2;
  EXPECT_NE(as_v2.find("no column session.safety_limits_json"), std::string::npos) << as_v2;
  sqlite::Database v2(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  applyMigrations(v2, schemaMigrations());
  EXPECT_EQ(schemaDifference(v2, kSchemaVersion), "");
  v2.exec("CREATE TABLE a (x); CREATE TABLE b (x); CREATE TABLE c (x); CREATE TABLE d (x)");
  const std::string many = schemaDifference(v2, kSchemaVersion);
  EXPECT_NE(many.find("and 5 more differences"), std::string::npos)
      << many;  // 4 tables + 4 columns
}

// #18: every connection the store opens (sqlite::Database) runs with trusted_schema = OFF and
// SQLITE_DBCONFIG_DEFENSIVE, which refuses writes to the schema itself.
TEST(StoreOpen, EveryConnectionIsDefensiveAndTrustsNoSchema) {
  TempDir dir;
  const auto path = dir.file("defensive.sqlite");
  auto store = SessionStore::open(path);
  store->withDatabase([](sqlite::Database& db) {
    int defensive = -1;
    ASSERT_EQ(sqlite3_db_config(db.handle(), SQLITE_DBCONFIG_DEFENSIVE, -1, &defensive), SQLITE_OK);
    EXPECT_EQ(defensive, 1);
    EXPECT_EQ(db.queryInt("PRAGMA trusted_schema"), 0);
    // What DEFENSIVE is for: SQL that would rewrite the schema table is refused.
    db.exec("PRAGMA writable_schema = ON");
    EXPECT_THROW(db.exec("UPDATE sqlite_schema SET sql = 'x' WHERE name = 'patient'"), StoreError);
    db.exec("PRAGMA writable_schema = OFF");
    EXPECT_GE(db.queryInt("SELECT count(*) FROM patient"), 0);  // the schema is intact
    // Our schema's CHECK (json_valid(...)) still runs without trust, and still refuses.
    db.exec("CREATE TEMP TABLE j (x TEXT CHECK (json_valid(x)))");
    db.exec("INSERT INTO j VALUES ('{\"a\": [1, 2]}')");
    EXPECT_THROW(db.exec("INSERT INTO j VALUES ('{\"a\": [1, 2}')"), StoreError);
    EXPECT_EQ(db.queryInt("SELECT count(*) FROM j"), 1);
  });
}

// Read-only: as root, chmod stops nobody, so the refusal runs in a child that has dropped to the
// unprivileged user "nobody" (65534), for whom a 0444 file in a 0755 directory really is
// read-only. Without root the test process itself is that user.
std::pair<int, std::string> openAsUnprivileged(const fs::path& path, bool review) {
  std::array<int, 2> fds{};
  if (::pipe(fds.data()) != 0) return {-1, "pipe failed"};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::string result;
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) {
      result = "skip: cannot drop to uid 65534";
    } else {
      try {
        if (review) {
          (void)SessionReview::open(path)->listSessions();
          result = "opened";
        } else {
          (void)SessionStore::open(path);
          result = "opened";
        }
      } catch (const StoreError& e) {
        result = std::string(storeErrorKindName(e.kind())) + ": " + e.what();
      }
    }
    const ssize_t written = ::write(fds[1], result.data(), result.size());
    ::_exit(written < 0 ? 3 : 0);
  }
  ::close(fds[1]);
  std::string out;
  std::array<char, 1024> buf{};
  for (ssize_t n; (n = ::read(fds[0], buf.data(), buf.size())) > 0;)
    out.append(buf.data(), static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {status, out};
}

TEST(StoreOpen, AReadOnlyFileIsRefusedForWritingAndReadableForReview) {
  TempDir dir;
  fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
  const auto path = dir.file("archive.sqlite");
  {
    auto store = SessionStore::open(path);
    test::beginTestSession(*store);
  }
  fs::permissions(path, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const std::string before = fileBytes(path);
  const auto [status, text] = openAsUnprivileged(path, false);
  if (text.rfind("skip", 0) == 0) GTEST_SKIP() << text;
  EXPECT_EQ(status, 0);
  EXPECT_EQ(text.rfind("read-only", 0), 0U) << text;
  EXPECT_NE(text.find("recording needs write access"), std::string::npos) << text;
  EXPECT_EQ(fileBytes(path), before);
  // The directory is not writable for that user either, so no -shm can be made: review still works
  // with SQLite's read-only access to a checkpointed WAL database.
  const auto [review_status, review_text] = openAsUnprivileged(path, true);
  EXPECT_EQ(review_status, 0);
  EXPECT_EQ(review_text, "opened");
}

TEST(StoreOpen, ASecondWriterIsRefusedAndAReaderIsWelcome) {
  TempDir dir;
  const auto path = dir.file("shared.sqlite");
  auto first = SessionStore::open(path);
  const std::int64_t id = test::beginTestSession(*first);
  const auto e = refusal([&] { (void)SessionStore::open(path); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kLocked);
  EXPECT_NE(std::string(e.what()).find("another HybridArm process is writing"), std::string::npos)
      << e.what();
  auto review = SessionReview::open(path);
  ASSERT_EQ(review->listSessions().size(), 1U);
  EXPECT_EQ(review->listSessions()[0].id, id);
  first.reset();
  EXPECT_NO_THROW((void)SessionStore::open(path));
}

// #14: a clean close leaves nothing beside the database; a lock file a crash left behind is
// taken over and removed in turn.
TEST(StoreOpen, TheWriterLockFileGoesWithTheWriter) {
  TempDir dir;
  const auto path = dir.file("tidy.sqlite");
  {
    auto store = SessionStore::open(path);
    test::beginTestSession(*store);
    EXPECT_TRUE(fs::exists(writerLockPath(path)));
  }
  EXPECT_FALSE(fs::exists(writerLockPath(path)));
  EXPECT_FALSE(fs::exists(path.string() + "-wal"));
  EXPECT_FALSE(fs::exists(path.string() + "-shm"));

  test::writeBytes(writerLockPath(path), "");  // as a killed writer leaves it
  {
    auto store = SessionStore::open(path);
    EXPECT_EQ(refusal([&] { (void)SessionStore::open(path); }).kind(), StoreErrorKind::kLocked);
  }
  EXPECT_FALSE(fs::exists(writerLockPath(path)));
}

// A refused writer must not remove the lock file its holder still needs.
TEST(StoreOpen, ARefusedWriterLeavesTheHoldersLockInPlace) {
  TempDir dir;
  const auto path = dir.file("held.sqlite");
  auto first = SessionStore::open(path);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(refusal([&] { (void)WriterLock(path); }).kind(), StoreErrorKind::kLocked);
  }
  EXPECT_TRUE(fs::exists(writerLockPath(path)));
  EXPECT_EQ(refusal([&] { (void)SessionStore::open(path); }).kind(), StoreErrorKind::kLocked);
}

TEST(StoreOpen, AnotherProgramsWriteTransactionIsRefused) {
  TempDir dir;
  const auto path = dir.file("busy.sqlite");
  makeStoreWithPatients(path, 1);
  sqlite::Database other(path.string(), SQLITE_OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  OpenOptions quick;
  quick.busy_timeout_ms = 50;
  const auto e = refusal([&] { (void)SessionStore::open(path, quick); });
  EXPECT_EQ(e.kind(), StoreErrorKind::kLocked);
  EXPECT_NE(std::string(e.what()).find("another program"), std::string::npos) << e.what();
  other.exec("ROLLBACK");
  EXPECT_NO_THROW((void)SessionStore::open(path, quick));  // and the writer lock was released
}

TEST(StoreOpen, ReviewRefusesMissingAndEmptyFiles) {
  TempDir dir;
  EXPECT_EQ(refusal([&] { (void)SessionReview::open(dir.file("none.sqlite")); }).kind(),
            StoreErrorKind::kNotFound);
  test::writeBytes(dir.file("empty.sqlite"), "");
  EXPECT_EQ(refusal([&] { (void)SessionReview::open(dir.file("empty.sqlite")); }).kind(),
            StoreErrorKind::kNotFound);
  EXPECT_FALSE(fs::exists(dir.file("none.sqlite")));
}

TEST(Schema, ForwardMigrationsRunInOrderAndKeepData) {
  TempDir dir;
  const auto path = dir.file("migrate.sqlite");
  makeStoreWithPatients(path, 3);
  sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE);
  std::vector<Migration> steps(schemaMigrations().begin(), schemaMigrations().end());
  steps.push_back(
      {kSchemaVersion + 1, "ALTER TABLE patient ADD COLUMN ward TEXT; CREATE TABLE extra (x);"});
  steps.push_back({kSchemaVersion + 2, "CREATE INDEX patient_by_ward ON patient(ward);"});
  {
    sqlite::Transaction tx(db);
    applyMigrations(db, steps);
    tx.commit();
  }
  EXPECT_EQ(db.queryInt("PRAGMA user_version"), kSchemaVersion + 2);
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM patient"), 3);
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM sqlite_schema WHERE name = 'patient_by_ward'"), 1);
}

TEST(Schema, AFailingMigrationLeavesTheDatabaseAsItWas) {
  TempDir dir;
  const auto path = dir.file("rollback.sqlite");
  makeStoreWithPatients(path, 1);
  sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE);
  std::vector<Migration> steps(schemaMigrations().begin(), schemaMigrations().end());
  steps.push_back({kSchemaVersion + 1, "CREATE TABLE ok (x);"});
  steps.push_back({kSchemaVersion + 2, "CREATE TABLE broken (;"});
  try {
    sqlite::Transaction tx(db);
    applyMigrations(db, steps);
    tx.commit();
    ADD_FAILURE() << "a broken migration was accepted";
  } catch (const StoreError&) {
  }
  EXPECT_EQ(db.queryInt("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM sqlite_schema WHERE name = 'ok'"), 0);
  std::vector<Migration> gap(schemaMigrations().begin(), schemaMigrations().end());
  gap.push_back({kSchemaVersion + 2, "CREATE TABLE t3 (x);"});
  sqlite::Transaction tx(db);
  EXPECT_THROW(applyMigrations(db, gap), StoreError);
}

// #15: a file of schema 1 gains the columns of the limits in force and the profile's hash; its
// sessions keep what they had, with NULL for what was not recorded then.
TEST(Schema, SchemaOneMigratesToTheRecordOfLimitsAndProfileHash) {
  TempDir dir;
  const auto path = dir.file("v1.sqlite");
  {
    sqlite::Database db(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    db.exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str());
    db.exec("PRAGMA journal_mode = WAL");
    sqlite::Transaction tx(db);
    applyMigrations(db, schemaMigrations().first(1));
    db.exec(
        "INSERT INTO patient (code, affected_side) VALUES ('P-1', 'left');"
        "INSERT INTO session (patient_id, therapist, started_unix_ns, ended_unix_ns, device_kind,"
        " device_name, profile_name, profile_json, parameters_json, mode, rate_hz,"
        " software_version, end_reason) VALUES (1, 'T', 1, 2, 'sim', 'sim', 'p', '{}', '{}',"
        " 'robot', 1000, '0.1.0', 'completed')");
    tx.commit();
  }
  {
    auto store = SessionStore::open(path);
    test::beginTestSession(*store);
  }
  auto review = SessionReview::open(path);
  const auto sessions = review->listSessions();
  ASSERT_EQ(sessions.size(), 2U);
  EXPECT_EQ(sessions[0].therapist, "T");
  const SessionDetails fresh = review->session(sessions[1].id);
  EXPECT_EQ(fresh.profile_sha256, std::string(64, 'a'));
  EXPECT_EQ(fresh.safety_limits_json, R"({"velocity":{"limit_rad_s":3.14}})");
  sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
  EXPECT_EQ(db.queryInt("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(db.queryInt("SELECT count(*) FROM session WHERE id = 1 AND profile_sha256 IS NULL "
                        "AND safety_limits_json IS NULL"),
            1);
}

TEST(Schema, OurFilesCarryTheApplicationIdAndVersion) {
  TempDir dir;
  const auto path = dir.file("ids.sqlite");
  makeStoreWithPatients(path, 1);
  sqlite::Database db(path.string(), SQLITE_OPEN_READONLY);
  EXPECT_EQ(db.queryInt("PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(db.queryInt("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(db.queryInt("PRAGMA page_size"), 4096);
  sqlite::Statement mode(db, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.columnText(0), "wal");
}

}  // namespace
}  // namespace hybridarm::core
