#pragma once
/// The therapy tab: the mode and its settings on the left (scrollable), the live plots on the
/// right. Composition only. GUI thread only.

#include <QWidget>

#include "core/profile/device_profile.h"
#include "ui/live_plot_panel.h"

namespace hybridarm::ui {

class ModePanel;
class ParametersPanel;

class TherapyPage : public QWidget {
  Q_OBJECT

 public:
  TherapyPage(const core::JointProfile& joint, double gravity_m_s2, QWidget* parent = nullptr);

  [[nodiscard]] ModePanel* modePanel() const noexcept { return mode_; }
  [[nodiscard]] ParametersPanel* parametersPanel() const noexcept { return parameters_; }
  [[nodiscard]] LivePlotPanel* livePlot() const noexcept { return live_; }

 private:
  ModePanel* mode_;
  ParametersPanel* parameters_;
  LivePlotPanel* live_;
};

/// The live plots' limits for a joint: its motor's continuous and peak torque, its range and the
/// bundles' maximum pressure.
[[nodiscard]] LivePlotLimits livePlotLimits(const core::JointProfile& joint);

}  // namespace hybridarm::ui
