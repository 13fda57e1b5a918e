#include "ui/patient_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpressionValidator>
#include <QSpinBox>
#include <QVBoxLayout>

#include "ui/session_database.h"

namespace hybridarm::ui {

PatientDialog::PatientDialog(SessionDatabase& database, QWidget* parent)
    : QDialog(parent),
      database_(database),
      code_(new QLineEdit(this)),
      name_(new QLineEdit(this)),
      birth_year_(new QSpinBox(this)),
      side_(new QComboBox(this)),
      error_(new QLabel(this)) {
  setWindowTitle(tr("New patient"));
  code_->setPlaceholderText(tr("e.g. P-0042"));
  code_->setMaxLength(64);
  code_->setValidator(
      new QRegularExpressionValidator(QRegularExpression(QStringLiteral("[^,\\s][^,]*")), code_));
  code_->setToolTip(tr("A pseudonymous code: it identifies the patient in reviews and exports"));
  name_->setPlaceholderText(tr("optional; never exported when pseudonymising"));
  birth_year_->setRange(1899, 2200);
  birth_year_->setSpecialValueText(tr("not given"));
  birth_year_->setValue(1899);
  side_->addItem(tr("Not given"), static_cast<int>(core::AffectedSide::kUnknown));
  side_->addItem(tr("Left"), static_cast<int>(core::AffectedSide::kLeft));
  side_->addItem(tr("Right"), static_cast<int>(core::AffectedSide::kRight));
  side_->addItem(tr("Both"), static_cast<int>(core::AffectedSide::kBoth));
  error_->setWordWrap(true);
  error_->setStyleSheet(QStringLiteral("color: #d1453b;"));
  error_->hide();

  auto* form = new QFormLayout;
  form->addRow(tr("Code"), code_);
  form->addRow(tr("Name"), name_);
  form->addRow(tr("Birth year"), birth_year_);
  form->addRow(tr("Affected side"), side_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Create"));
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(error_);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &PatientDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &PatientDialog::reject);
}

core::PatientInfo PatientDialog::info() const {
  core::PatientInfo p;
  p.code = code_->text().trimmed().toStdString();
  p.name = name_->text().trimmed().toStdString();
  if (birth_year_->value() != birth_year_->minimum()) p.birth_year = birth_year_->value();
  p.affected_side = static_cast<core::AffectedSide>(side_->currentData().toInt());
  return p;
}

void PatientDialog::accept() {
  QString why;
  const core::PatientInfo p = info();
  if (p.code.empty()) {
    why = tr("Enter a code for the patient.");
  } else if (auto id = database_.createPatient(p, &why)) {
    created_ = id;
    QDialog::accept();
    return;
  }
  error_->setText(why);
  error_->show();
}

}  // namespace hybridarm::ui
