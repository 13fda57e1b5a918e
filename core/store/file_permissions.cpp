#include "core/store/file_permissions.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/store/store_error.h"

namespace hybridarm::core {

void createPrivateFile(const std::filesystem::path& path) {
  // open()'s mode is masked by the umask, which only removes bits: 0600 stays 0600 or narrower.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw StoreError(StoreErrorKind::kIo,
                     "cannot create " + path.string() + ": " + std::strerror(errno));
  }
  ::close(fd);
}

}  // namespace hybridarm::core
