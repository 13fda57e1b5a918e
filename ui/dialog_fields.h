#pragma once
/// The number fields of the small settings dialogs (simulated arm, safety limits, calibration):
/// a spin box with its range, precision and unit, and a value that counts only where it differs
/// from a default at the field's precision. GUI thread only.

#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QString>
#include <QVBoxLayout>

#include <cmath>
#include <optional>

namespace hybridarm::ui {

[[nodiscard]] inline QDoubleSpinBox* numberField(double lo, double hi, int decimals, double step,
                                                 const QString& suffix) {
  auto* box = new QDoubleSpinBox;
  box->setRange(lo, hi);
  box->setDecimals(decimals);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  return box;
}

/// The field's value, or nullopt where it equals `default_value` at the field's precision.
[[nodiscard]] inline std::optional<double> differingFrom(const QDoubleSpinBox* box,
                                                         double default_value) {
  const double unit = std::pow(10.0, -box->decimals());
  if (std::abs(box->value() - default_value) < 0.5 * unit) return std::nullopt;
  return box->value();
}

/// The dialogs' layout: the explanation, the fields, and OK, Cancel and a button that puts the
/// fields back to their defaults (`reset`, labelled `reset_label`).
template <typename Reset>
void layOutSettingsDialog(QDialog& dialog, const QString& intro_text, QFormLayout* form,
                          const QString& reset_label, Reset reset) {
  auto* intro = new QLabel(intro_text);
  intro->setWordWrap(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  QPushButton* reset_button = buttons->addButton(reset_label, QDialogButtonBox::ResetRole);
  QObject::connect(reset_button, &QPushButton::clicked, &dialog, reset);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  auto* layout = new QVBoxLayout(&dialog);
  layout->addWidget(intro);
  layout->addLayout(form);
  layout->addWidget(buttons);
}

}  // namespace hybridarm::ui
