#include "core/store/file_permissions.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/store/store_error.h"

namespace hybridarm::core {
namespace {

std::string octal(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

StoreErrorKind kindOf(int err) {
  return err == EACCES || err == EROFS || err == EPERM ? StoreErrorKind::kReadOnly
                                                       : StoreErrorKind::kIo;
}

}  // namespace

std::string createPrivateFile(const std::filesystem::path& path) {
  // open()'s mode is masked by the umask, which only removes bits: 0600 stays 0600 or narrower.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int err = errno;
    throw StoreError(kindOf(err), "cannot create " + path.string() + ": " + std::strerror(err));
  }
  ::close(fd);
  return permissionWarning(path);
}

void createPrivateDirectories(const std::filesystem::path& dir) {
  std::filesystem::path partial;
  for (const std::filesystem::path& part : dir) {
    partial /= part;
    if (::mkdir(partial.c_str(), 0700) == 0 || errno == EEXIST) continue;
    const int err = errno;
    throw StoreError(kindOf(err),
                     "cannot create the folder " + partial.string() + ": " + std::strerror(err));
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw StoreError(StoreErrorKind::kIo, "cannot create the folder " + dir.string() +
                                              ": a file of that name is in the way");
}

std::string permissionWarning(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  if ((st.st_mode & 0077) == 0) return "";
  const bool dir = S_ISDIR(st.st_mode);
  const char* who = (st.st_mode & 0007) != 0 ? "every user" : "the users of its group";
  const bool write = (st.st_mode & 0022) != 0;
  const char* what = dir ? (write ? "add, remove or replace its files" : "look into it")
                         : (write ? "read and change it" : "read it");
  return std::string("warning: ") + (dir ? "the folder " : "") + path.string() +
         " holds patient data but has mode " + octal(st.st_mode) + ": " + who +
         " on this computer may " + what + ". Restrict it with: chmod " + (dir ? "700" : "600") +
         " '" + path.string() + "'";
}

std::vector<std::string> databasePermissionWarnings(const std::filesystem::path& db_path) {
  std::vector<std::string> out;
  const auto parent =
      db_path.parent_path().empty() ? std::filesystem::path(".") : db_path.parent_path();
  for (const std::filesystem::path& p : {db_path, parent}) {
    std::string w = permissionWarning(p);
    if (!w.empty()) out.push_back(std::move(w));
  }
  return out;
}

}  // namespace hybridarm::core
