#pragma once
/// The paper's figures as an interactive view: pick a figure, change n or the pressures, and the
/// curves and the claim check update. GUI thread only.

#include <QWidget>

#include "core/analysis/reproduction.h"
#include "core/profile/device_profile.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QCustomPlot;

namespace hybridarm::ui {

class PaperFiguresPanel : public QWidget {
  Q_OBJECT

 public:
  PaperFiguresPanel(core::JointProfile joint, double gravity_m_s2, QWidget* parent = nullptr);

  /// The reproduction currently shown (after the last parameter change).
  [[nodiscard]] const core::Reproduction& reproduction() const { return reproduction_; }
  void selectFigure(const QString& id);

 private:
  void recompute();
  void showSelected();

  core::JointProfile joint_;
  double gravity_m_s2_;
  core::Reproduction reproduction_;
  QComboBox* figure_box_;
  QDoubleSpinBox* gear_ratio_;
  QDoubleSpinBox* patient_pa_;
  QDoubleSpinBox* patient_pb_;
  QDoubleSpinBox* robot_pa_;
  QDoubleSpinBox* robot_pb_;
  QCustomPlot* plot_;
  QLabel* claims_;
};

}  // namespace hybridarm::ui
