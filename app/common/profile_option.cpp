#include "app/common/profile_option.h"

#include <fstream>
#include <iterator>

namespace hybridarm::app {

LoadedProfile loadProfileOption(const QString& path_or_empty) {
  if (path_or_empty.isEmpty()) {
    return {core::defaultProfile(), QStringLiteral("built-in paper-j2"),
            std::string(core::defaultProfileText())};
  }
  LoadedProfile loaded{core::loadProfileFile(path_or_empty.toStdString()), path_or_empty, {}};
  // loadProfileFile() has read and validated the file; its text is kept as it was.
  std::ifstream in(path_or_empty.toStdString(), std::ios::binary);
  loaded.json.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return loaded;
}

}  // namespace hybridarm::app
