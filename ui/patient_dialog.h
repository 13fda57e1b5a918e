#pragma once
/// Creating a patient: a pseudonymous code (what exports and the review show), an optional name,
/// birth year and affected side. The store checks the code (unique, 1-64 characters); its refusal
/// is shown in the dialog, which then stays open. GUI thread only.

#include <QDialog>

#include <cstdint>
#include <optional>

#include "core/store/store_types.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace hybridarm::ui {

class SessionDatabase;

class PatientDialog : public QDialog {
  Q_OBJECT

 public:
  explicit PatientDialog(SessionDatabase& database, QWidget* parent = nullptr);

  /// The patient created by the accepted dialog.
  [[nodiscard]] std::optional<std::int64_t> createdId() const noexcept { return created_; }
  [[nodiscard]] core::PatientInfo info() const;
  [[nodiscard]] QLineEdit* codeEdit() const noexcept { return code_; }
  [[nodiscard]] QLineEdit* nameEdit() const noexcept { return name_; }

  void accept() override;

 private:
  SessionDatabase& database_;
  QLineEdit* code_;
  QLineEdit* name_;
  QSpinBox* birth_year_;
  QComboBox* side_;
  QLabel* error_;
  std::optional<std::int64_t> created_;
};

}  // namespace hybridarm::ui
