#pragma once
/// Loads the device profile named by a --profile option, or the built-in default. Shared by the
/// GUI and the CLI. Throws core::ProfileError with a message naming the file and the field.

#include <QString>

#include "core/profile/device_profile.h"

namespace hybridarm::app {

struct LoadedProfile {
  core::DeviceProfile profile;
  QString source;    ///< the file path, or "built-in paper-j2"
  std::string json;  ///< the profile's text as loaded (what a recorded session keeps)
};

LoadedProfile loadProfileOption(const QString& path_or_empty);

/// Exit codes shared by the executables.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

}  // namespace hybridarm::app
