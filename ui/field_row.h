#pragma once
/// One numeric setting as a form row: a range-limited spin box with its unit, the allowed range
/// beside it, and under it the reason the controller refuses the value (hidden when none).
/// GUI thread only.

#include <QWidget>

class QDoubleSpinBox;
class QLabel;

namespace hybridarm::ui {

class FieldRow : public QWidget {
  Q_OBJECT

 public:
  FieldRow(double lo, double hi, int decimals, double step, const QString& unit,
           QWidget* parent = nullptr);

  [[nodiscard]] QDoubleSpinBox* spin() const noexcept { return spin_; }
  [[nodiscard]] double value() const;
  void setValue(double v);
  /// The spin box's limits and the hint beside it; `hint_hi` narrower than hi shows the range that
  /// applies now (e.g. Kd in patient in charge).
  void setRange(double lo, double hi);
  void setHint(const QString& hint);
  /// Shows the refusal under the field ("" hides it).
  void setError(const QString& error);
  [[nodiscard]] QString error() const;
  [[nodiscard]] bool hasError() const;

 signals:
  void edited();

 private:
  QDoubleSpinBox* spin_;
  QLabel* hint_;
  QLabel* error_;
  QString unit_;
};

}  // namespace hybridarm::ui
