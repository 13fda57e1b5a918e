#include "ui/report_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace hybridarm::ui {

ReportDialog::ReportDialog(std::int64_t session_id, bool name_recorded, const QString& folder,
                           QWidget* parent)
    : QDialog(parent),
      path_(new QLineEdit(this)),
      with_name_(new QCheckBox(tr("Print the patient's name"), this)),
      problem_(new QLabel(this)) {
  setWindowTitle(tr("Report of session %1").arg(session_id));
  path_->setText(QDir(folder).filePath(tr("session-%1-report.pdf").arg(session_id)));
  path_->setMinimumWidth(420);
  auto* browse = new QPushButton(tr("Browse…"), this);
  with_name_->setEnabled(name_recorded);
  with_name_->setToolTip(name_recorded ? tr("Without it the report carries the patient's code only")
                                       : tr("No name is recorded for this patient"));
  problem_->setStyleSheet(QStringLiteral("color: #d1453b;"));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  ok_->setText(tr("Write report"));
  auto* file_row = new QHBoxLayout;
  file_row->addWidget(path_, 1);
  file_row->addWidget(browse);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("PDF file"), this));
  layout->addLayout(file_row);
  layout->addWidget(with_name_);
  layout->addWidget(problem_);
  layout->addWidget(buttons);
  connect(browse, &QPushButton::clicked, this, &ReportDialog::browse);
  connect(path_, &QLineEdit::textChanged, this, &ReportDialog::update);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  update();
}

QString ReportDialog::path() const {
  QString p = path_->text().trimmed();
  if (!p.isEmpty() && QFileInfo(p).suffix().isEmpty()) p += QStringLiteral(".pdf");
  return p;
}

bool ReportDialog::withName() const { return with_name_->isEnabled() && with_name_->isChecked(); }

QString ReportDialog::problem() const {
  const QString p = path();
  if (p.isEmpty()) return tr("Name the PDF file.");
  if (!p.endsWith(QLatin1String(".pdf"), Qt::CaseInsensitive))
    return tr("The report is a PDF: the file ends in .pdf.");
  if (!QFileInfo(p).absoluteDir().exists())
    return tr("The folder %1 does not exist.").arg(QFileInfo(p).absolutePath());
  return {};
}

void ReportDialog::update() {
  const QString why = problem();
  problem_->setText(why);
  problem_->setVisible(!why.isEmpty());
  ok_->setEnabled(why.isEmpty());
}

void ReportDialog::browse() {
  const QString chosen =
      QFileDialog::getSaveFileName(this, tr("Save report"), path(), tr("PDF document (*.pdf)"));
  if (!chosen.isEmpty()) path_->setText(chosen);
}

}  // namespace hybridarm::ui
