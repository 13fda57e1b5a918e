#pragma once
/// Files of patient data: exports created with mode 0600 whatever the umask.
/// Thread: any. Throws StoreError (kIo) when a file cannot be created.

#include <filesystem>

namespace hybridarm::core {

/// Creates `path` (or truncates it) for writing, with mode 0600 when it is new.
void createPrivateFile(const std::filesystem::path& path);

}  // namespace hybridarm::core
