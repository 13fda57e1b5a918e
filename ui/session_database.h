#pragma once
/// The session database as the application holds it: the writer (core::SessionStore, which
/// records) and a read-only review connection for the GUI thread (core::SessionReview), opened
/// together at start-up. When the file cannot be opened the object still exists, unavailable,
/// with the store's sentence saying why; the UI shows it and refuses to start sessions.
/// Thread: GUI thread; reviewPath() lets worker threads open their own read-only connection.
/// The accessors return nullptr while unavailable. Methods that write or read rethrow nothing:
/// failures come back as the store's sentence.

#include <QObject>
#include <QString>
#include <QStringList>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "core/store/store_types.h"

namespace hybridarm::core {
class SessionReview;
class SessionStore;
}  // namespace hybridarm::core

namespace hybridarm::ui {

class SessionDatabase : public QObject {
  Q_OBJECT

 public:
  /// Opens (creating if needed) the database at `path` and closes sessions a crash left open.
  explicit SessionDatabase(std::filesystem::path path, QObject* parent = nullptr);
  ~SessionDatabase() override;

  [[nodiscard]] bool available() const noexcept { return store_ != nullptr && review_ != nullptr; }
  /// Why the database is unavailable ("" when it is available).
  [[nodiscard]] const QString& error() const noexcept { return error_; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] QString displayPath() const;
  /// The database or its folder may be read by other users: one warning each, naming the path,
  /// its mode and the chmod that fixes it (core/store/file_permissions.h; #18). Empty otherwise.
  [[nodiscard]] const QStringList& permissionWarnings() const noexcept {
    return permission_warnings_;
  }
  /// Sessions closed as crashed when the database was opened.
  [[nodiscard]] const std::vector<std::int64_t>& recovered() const noexcept { return recovered_; }

  [[nodiscard]] core::SessionStore* store() noexcept { return store_.get(); }
  [[nodiscard]] core::SessionReview* review() noexcept { return review_.get(); }

  [[nodiscard]] std::vector<core::Patient> patients();
  /// Creates a patient; the id, or the store's reason in *error.
  std::optional<std::int64_t> createPatient(const core::PatientInfo& info, QString* error);

  /// Tells the views that sessions or patients changed (a session began or ended).
  void notifyChanged() { Q_EMIT changed(); }

 signals:
  void changed();

 private:
  std::filesystem::path path_;
  std::unique_ptr<core::SessionStore> store_;
  std::unique_ptr<core::SessionReview> review_;
  std::vector<std::int64_t> recovered_;
  QString error_;
  QStringList permission_warnings_;
};

}  // namespace hybridarm::ui
