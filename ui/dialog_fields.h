#pragma once
/// The number fields of the small settings dialogs (simulated arm, safety limits, calibration):
/// a spin box with its range, precision and unit, and a value that counts only where it differs
/// from a default at the field's precision. GUI thread only.

#include <QDoubleSpinBox>
#include <QString>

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

}  // namespace hybridarm::ui
