#pragma once
/// Review → Report…: where to write a session's report (PDF) and whether it carries the
/// patient's name (#17). Pseudonymised by default; the name can be chosen only where one is
/// recorded. The path gets ".pdf" when it has no suffix; problem() says why OK is refused (no
/// file, a folder that does not exist). GUI thread only.

#include <QDialog>
#include <QString>

#include <cstdint>

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace hybridarm::ui {

class ReportDialog : public QDialog {
  Q_OBJECT

 public:
  /// `folder`: where the file is proposed ("session-<id>-report.pdf").
  ReportDialog(std::int64_t session_id, bool name_recorded, const QString& folder,
               QWidget* parent = nullptr);

  /// The file to write, ".pdf" added where the name has no suffix.
  [[nodiscard]] QString path() const;
  [[nodiscard]] bool withName() const;
  /// Why the choice cannot be accepted, "" when it can.
  [[nodiscard]] QString problem() const;

  [[nodiscard]] QLineEdit* pathEdit() const noexcept { return path_; }
  [[nodiscard]] QCheckBox* withNameBox() const noexcept { return with_name_; }
  [[nodiscard]] QPushButton* okButton() const noexcept { return ok_; }

 private:
  void browse();
  void update();

  QLineEdit* path_;
  QCheckBox* with_name_;
  QLabel* problem_;
  QPushButton* ok_;
};

}  // namespace hybridarm::ui
