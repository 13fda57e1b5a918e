#include "ui/field_row.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>

namespace hybridarm::ui {

FieldRow::FieldRow(double lo, double hi, int decimals, double step, const QString& unit,
                   QWidget* parent)
    : QWidget(parent),
      spin_(new QDoubleSpinBox(this)),
      hint_(new QLabel(this)),
      error_(new QLabel(this)),
      unit_(unit) {
  spin_->setDecimals(decimals);
  spin_->setSingleStep(step);
  spin_->setAccelerated(true);
  spin_->setSuffix(unit.isEmpty() ? QString() : QStringLiteral(" ") + unit);
  spin_->setMinimumWidth(130);
  spin_->setAlignment(Qt::AlignRight);
  hint_->setEnabled(false);  // the palette's quiet text colour
  error_->setWordWrap(true);
  error_->setObjectName(QStringLiteral("fieldError"));
  error_->setStyleSheet(QStringLiteral("QLabel#fieldError { color: #d1453b; }"));
  error_->hide();
  setRange(lo, hi);

  auto* row = new QHBoxLayout;
  row->setContentsMargins(0, 0, 0, 0);
  row->addWidget(spin_);
  row->addWidget(hint_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  layout->addLayout(row);
  layout->addWidget(error_);
  connect(spin_, &QDoubleSpinBox::valueChanged, this, &FieldRow::edited);
}

double FieldRow::value() const { return spin_->value(); }

void FieldRow::setValue(double v) {
  const QSignalBlocker block(spin_);
  spin_->setValue(v);
}

void FieldRow::setRange(double lo, double hi) {
  const QSignalBlocker block(spin_);
  spin_->setRange(lo, hi);
  setHint(tr("%1 – %2").arg(QLocale().toString(lo, 'f', spin_->decimals()),
                            QLocale().toString(hi, 'f', spin_->decimals())));
}

void FieldRow::setHint(const QString& hint) { hint_->setText(hint); }

void FieldRow::setError(const QString& error) {
  error_->setText(error);
  error_->setVisible(!error.isEmpty());
  spin_->setStyleSheet(
      error.isEmpty()
          ? QString()
          : QStringLiteral("QDoubleSpinBox { border: 2px solid #d1453b; border-radius: 3px; }"));
}

QString FieldRow::error() const { return error_->text(); }

bool FieldRow::hasError() const { return !error_->text().isEmpty(); }

}  // namespace hybridarm::ui
