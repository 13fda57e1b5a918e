#include "app/common/profile_option.h"

namespace hybridarm::app {

LoadedProfile loadProfileOption(const QString& path_or_empty) {
  if (path_or_empty.isEmpty()) return {core::defaultProfile(), QStringLiteral("built-in paper-j2")};
  return {core::loadProfileFile(path_or_empty.toStdString()), path_or_empty};
}

}  // namespace hybridarm::app
