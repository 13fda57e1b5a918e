#include "ui/mode_panel.h"

#include <QButtonGroup>
#include <QGroupBox>
#include <QLabel>
#include <QRadioButton>
#include <QVBoxLayout>

#include "core/control/controller_config_json.h"
#include "ui/controller_defaults.h"

namespace hybridarm::ui {

QString ModePanel::explanation(core::ControlMode mode) {
  switch (mode) {
    case core::ControlMode::kPatientInCharge:
      return tr(
          "The patient leads; the exoskeleton carries its own weight and friction so it feels "
          "light.");
    case core::ControlMode::kRobotInCharge:
      return tr(
          "The exoskeleton moves the arm along the trajectory; the patient can stay relaxed.");
    case core::ControlMode::kAssistResist:
      return tr(
          "A spring pulls toward the trajectory while an adjustable load resists the patient's "
          "motion.");
  }
  return {};
}

ModePanel::ModePanel(QWidget* parent) : QWidget(parent), group_(new QButtonGroup(this)) {
  auto* box = new QGroupBox(tr("Mode"), this);
  auto* inner = new QVBoxLayout(box);
  for (int i = 0; i < 3; ++i) {
    const auto mode = static_cast<core::ControlMode>(i);
    auto* button = new QRadioButton(modeTitle(mode), box);
    QFont f = button->font();
    f.setBold(true);
    button->setFont(f);
    auto* note = new QLabel(explanation(mode), box);
    note->setWordWrap(true);
    note->setIndent(22);
    note->setEnabled(false);
    group_->addButton(button, i);
    inner->addWidget(button);
    inner->addWidget(note);
    buttons_[static_cast<std::size_t>(i)] = button;
    notes_[static_cast<std::size_t>(i)] = note;
  }
  buttons_[0]->setChecked(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(box);
  connect(group_, &QButtonGroup::idToggled, this, [this](int id, bool on) {
    if (on) Q_EMIT modeSelected(static_cast<core::ControlMode>(id));
  });
  setInForce(in_force_);
}

core::ControlMode ModePanel::selected() const {
  return static_cast<core::ControlMode>(std::max(0, group_->checkedId()));
}

void ModePanel::select(core::ControlMode mode) {
  buttons_[static_cast<std::size_t>(mode)]->setChecked(true);
}

QRadioButton* ModePanel::button(core::ControlMode mode) const {
  return buttons_[static_cast<std::size_t>(mode)];
}

void ModePanel::setInForce(core::ControlMode mode) {
  in_force_ = mode;
  for (int i = 0; i < 3; ++i) {
    const auto m = static_cast<core::ControlMode>(i);
    buttons_[static_cast<std::size_t>(i)]->setText(
        m == mode ? tr("%1  (in force)").arg(modeTitle(m)) : modeTitle(m));
  }
}

}  // namespace hybridarm::ui
