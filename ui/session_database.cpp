#include "ui/session_database.h"

#include <QDir>

#include "core/store/file_permissions.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "core/store/store_error.h"

namespace hybridarm::ui {

SessionDatabase::SessionDatabase(std::filesystem::path path, QObject* parent)
    : QObject(parent), path_(std::move(path)) {
  try {
    // Patient data: a folder made here is the user's only, 0700 (#18).
    if (path_.has_parent_path()) core::createPrivateDirectories(path_.parent_path());
    store_ = core::SessionStore::open(path_);
    recovered_ = store_->recoverCrashedSessions();
    core::OpenOptions read;
    read.quick_check = false;  // the writer has just checked the file
    review_ = core::SessionReview::open(path_, read);
    for (const std::string& w : core::databasePermissionWarnings(path_))
      permission_warnings_.append(QString::fromStdString(w));
  } catch (const std::exception& e) {
    review_.reset();
    store_.reset();
    error_ = QString::fromStdString(e.what());
  }
}

SessionDatabase::~SessionDatabase() = default;

QString SessionDatabase::displayPath() const {
  return QDir::toNativeSeparators(QString::fromStdString(path_.string()));
}

std::vector<core::Patient> SessionDatabase::patients() {
  if (!review_) return {};
  try {
    return review_->patients();
  } catch (const std::exception&) {
    return {};
  }
}

std::optional<std::int64_t> SessionDatabase::createPatient(const core::PatientInfo& info,
                                                           QString* error) {
  if (!store_) {
    if (error != nullptr) *error = error_;
    return std::nullopt;
  }
  try {
    const std::int64_t id = store_->createPatient(info);
    Q_EMIT changed();
    return id;
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    return std::nullopt;
  }
}

}  // namespace hybridarm::ui
