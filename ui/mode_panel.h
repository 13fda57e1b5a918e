#pragma once
/// The therapy mode: Patient in charge, Robot in charge or Assist / Resist, each with a one-line
/// explanation, and which mode is in force on the device. Selecting a mode shows its settings;
/// it takes effect with Apply. GUI thread only.

#include <QWidget>

#include <array>

#include "core/control/controller_config.h"

class QButtonGroup;
class QLabel;
class QRadioButton;

namespace hybridarm::ui {

class ModePanel : public QWidget {
  Q_OBJECT

 public:
  explicit ModePanel(QWidget* parent = nullptr);

  [[nodiscard]] core::ControlMode selected() const;
  void select(core::ControlMode mode);
  /// The mode the device runs (marked "in force").
  void setInForce(core::ControlMode mode);
  [[nodiscard]] QRadioButton* button(core::ControlMode mode) const;

  /// The one-line explanation of a mode, translated.
  [[nodiscard]] static QString explanation(core::ControlMode mode);

 signals:
  void modeSelected(hybridarm::core::ControlMode mode);

 private:
  QButtonGroup* group_;
  std::array<QRadioButton*, 3> buttons_{};
  std::array<QLabel*, 3> notes_{};
  core::ControlMode in_force_ = core::ControlMode::kPatientInCharge;
};

}  // namespace hybridarm::ui
