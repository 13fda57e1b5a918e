#pragma once
/// The permissions of patient data (#18): a database and its exports are the owner's only (files
/// 0600, their folders 0700). New files and folders are made so whatever the umask; an existing
/// one that others may read or write gets a warning in words a user can act on (the CLI prints
/// it on stderr, the GUI can show it). Nothing here changes the mode of an existing file.
/// Thread: any. createPrivateFile and createPrivateDirectories throw StoreError (kIo, kReadOnly);
/// the *Warning* functions do not throw beyond std::bad_alloc.

#include <filesystem>
#include <string>
#include <vector>

namespace hybridarm::core {

/// Creates `path` (or truncates it) for writing; a new file gets mode 0600. Returns
/// permissionWarning(path) for an existing file with a wider mode, "" otherwise.
[[nodiscard]] std::string createPrivateFile(const std::filesystem::path& path);

/// Creates `dir` and each missing parent with mode 0700 (existing ones are left as they are).
void createPrivateDirectories(const std::filesystem::path& dir);

/// "" when `path` is missing or only its owner may read, write or enter it; otherwise a warning
/// naming the path, its mode and the chmod that fixes it.
[[nodiscard]] std::string permissionWarning(const std::filesystem::path& path);

/// The warnings for a session database: the file and the folder it is in.
[[nodiscard]] std::vector<std::string> databasePermissionWarnings(
    const std::filesystem::path& db_path);

}  // namespace hybridarm::core
