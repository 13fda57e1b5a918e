#pragma once
/// The one error type of the session store. what() is a sentence a therapist or a researcher can
/// act on: it names the file, what was refused and why, and SQLite's and the OS's own words.
/// kind() lets callers branch (e.g. the recorder tells a full disk from a damaged file).
/// Thread: immutable after construction. No throw beyond std::bad_alloc.

#include <stdexcept>
#include <string>
#include <string_view>

namespace hybridarm::core {

enum class StoreErrorKind {
  kNotFound,         ///< no such database, patient, session or channel
  kInvalidArgument,  ///< a value the store does not accept (empty code, bad JSON, unknown name)
  kConflict,         ///< duplicate patient code, session already ended or being recorded
  kCorrupt,          ///< not a database, damaged pages, failed quick_check, undecodable chunk
  kForeign,          ///< a SQLite database of another application (application_id)
  kNewerSchema,      ///< written by a newer HybridArm: its schema version is above ours
  kOlderSchema,      ///< needs a migration, but was opened read-only
  kReadOnly,         ///< the file or its file system does not allow writing
  kLocked,           ///< another process writes to the database
  kDiskFull,         ///< no space left (or the file size limit reached)
  kIo,               ///< an I/O error from the OS
  kDatabase,         ///< any other SQLite failure
};

[[nodiscard]] std::string_view storeErrorKindName(StoreErrorKind kind) noexcept;

class StoreError : public std::runtime_error {
 public:
  StoreError(StoreErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  [[nodiscard]] StoreErrorKind kind() const noexcept { return kind_; }

 private:
  StoreErrorKind kind_;
};

}  // namespace hybridarm::core
