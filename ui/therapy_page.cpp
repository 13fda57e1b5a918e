#include "ui/therapy_page.h"

#include <QHBoxLayout>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>

#include <algorithm>

#include "core/model/units.h"
#include "ui/mode_panel.h"
#include "ui/parameters_panel.h"

namespace hybridarm::ui {

LivePlotLimits livePlotLimits(const core::JointProfile& joint) {
  const auto& dt = joint.params.drive_train;
  const auto& g = joint.params.geometry;
  const auto& pn = joint.params.pneumatics;
  LivePlotLimits l;
  l.motor_nominal_nm = dt.motor_nominal_torque_nm;
  l.motor_peak_nm = dt.motor_peak_torque_nm;
  l.angle_min_deg = core::radToDeg(g.range_min_rad);
  l.angle_max_deg = core::radToDeg(g.range_max_rad);
  l.pressure_max_kpa = std::max(pn.bundle_a.max_pressure_kpa, pn.bundle_b.max_pressure_kpa);
  return l;
}

TherapyPage::TherapyPage(const core::JointProfile& joint, double gravity_m_s2, QWidget* parent)
    : QWidget(parent) {
  auto* settings = new QWidget;
  auto* settings_layout = new QVBoxLayout(settings);
  mode_ = new ModePanel(settings);
  parameters_ = new ParametersPanel(joint, gravity_m_s2, settings);
  settings_layout->addWidget(mode_);
  settings_layout->addWidget(parameters_);
  settings_layout->addStretch();
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(settings);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(settings->sizeHint().width() + 24);

  live_ = new LivePlotPanel(livePlotLimits(joint), this);
  auto* split = new QSplitter(this);
  split->addWidget(scroll);
  split->addWidget(live_);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setChildrenCollapsible(false);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(split);
}

}  // namespace hybridarm::ui
