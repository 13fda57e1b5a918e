// Patient data is the owner's only (#18): new files 0600 and folders 0700 whatever the umask,
// and a warning for an existing database, folder or export that others may read.
#include "core/store/file_permissions.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "core/store/session_store.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

unsigned modeOf(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777U;
}

/// Runs `f` with umask 0, so that only our own modes narrow what is created.
template <typename F>
void withoutUmask(F&& f) {
  const mode_t old = ::umask(0);
  f();
  ::umask(old);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FilePermissions, ANewExportIs0600AndAWiderExistingOneIsNamedInAWarning) {
  TempDir dir;
  const auto file = dir.file("export.csv");
  std::string warning = "not called";
  withoutUmask([&] { warning = createPrivateFile(file); });
  EXPECT_EQ(modeOf(file), 0600U);
  EXPECT_EQ(warning, "");
  ASSERT_EQ(::chmod(file.c_str(), 0644), 0);
  warning = createPrivateFile(file);
  EXPECT_TRUE(contains(warning, file.string())) << warning;
  EXPECT_TRUE(contains(warning, "mode 0644")) << warning;
  EXPECT_TRUE(contains(warning, "every user")) << warning;
  EXPECT_TRUE(contains(warning, "chmod 600")) << warning;
  EXPECT_EQ(modeOf(file), 0644U) << "an existing file keeps the mode its owner gave it";
  ASSERT_EQ(::chmod(file.c_str(), 0640), 0);
  EXPECT_TRUE(contains(createPrivateFile(file), "the users of its group"));
}

TEST(FilePermissions, AFileThatCannotBeCreatedIsAClearError) {
  TempDir dir;
  try {
    (void)createPrivateFile(dir.file("missing") / "x.csv");
    ADD_FAILURE() << "created a file in a missing folder";
  } catch (const StoreError& e) {
    EXPECT_TRUE(contains(e.what(), "cannot create " + (dir.file("missing") / "x.csv").string()))
        << e.what();
  }
}

TEST(FilePermissions, NewFoldersAre0700AndExistingOnesAreLeftAlone) {
  TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0755), 0);
  const auto deep = dir.file("HybridArm") / "hybridarm";
  withoutUmask([&] { createPrivateDirectories(deep); });
  EXPECT_EQ(modeOf(dir.file("HybridArm")), 0700U);
  EXPECT_EQ(modeOf(deep), 0700U);
  EXPECT_EQ(modeOf(dir.path()), 0755U);
  createPrivateDirectories(deep);  // again: nothing to do, no error
  test::writeBytes(dir.file("plain"), "x");
  EXPECT_THROW(createPrivateDirectories(dir.file("plain")), StoreError);
}

TEST(FilePermissions, ADatabaseOthersMayReadAndItsOpenFolderAreWarnedAbout) {
  TempDir dir;
  const auto db = dir.file("clinic.sqlite");
  withoutUmask([&] { (void)SessionStore::open(db); });
  EXPECT_EQ(modeOf(db), 0600U);
  EXPECT_TRUE(databasePermissionWarnings(db).empty());  // mkdtemp's folder is 0700
  ASSERT_EQ(::chmod(db.c_str(), 0664), 0);
  ASSERT_EQ(::chmod(dir.path().c_str(), 0755), 0);
  const std::vector<std::string> warnings = databasePermissionWarnings(db);
  ASSERT_EQ(warnings.size(), 2U);
  EXPECT_TRUE(contains(warnings[0], db.string() + " holds patient data but has mode 0664"))
      << warnings[0];
  EXPECT_TRUE(contains(warnings[0], "read and change it")) << warnings[0];
  EXPECT_TRUE(contains(warnings[1], "the folder " + dir.path().string())) << warnings[1];
  EXPECT_TRUE(contains(warnings[1], "chmod 700")) << warnings[1];
  EXPECT_EQ(permissionWarning(dir.file("none")), "") << "a missing file has no mode to warn of";
}

}  // namespace
}  // namespace hybridarm::core
