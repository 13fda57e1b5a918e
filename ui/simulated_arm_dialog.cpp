#include "ui/simulated_arm_dialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/session/plant_truth.h"
#include "ui/dialog_fields.h"

namespace hybridarm::ui {
SimulatedArmDialog::SimulatedArmDialog(const core::JointProfile& joint,
                                       const core::PlantTruth& current, QWidget* parent)
    : QDialog(parent),
      profile_arm_(core::armOf(joint)),
      mass_kg_(numberField(0.1, 50.0, 3, 0.1, tr(" kg"))),
      com_m_(numberField(0.01, 1.0, 3, 0.01, tr(" m"))),
      friction_scale_(numberField(0.0, 10.0, 2, 0.1, tr(" ×"))) {
  setWindowTitle(tr("Simulated arm"));
  auto* form = new QFormLayout;
  form->addRow(tr("Mass of the arm"), mass_kg_);
  form->addRow(tr("Its centre of mass from the joint"), com_m_);
  form->addRow(tr("Joint friction, times the profile's"), friction_scale_);
  layOutSettingsDialog(
      *this,
      tr("The simulation carries this arm and this joint friction. The controller keeps the "
         "profile's numbers, as it would with a real patient whose arm it has not measured. "
         "Recorded with each session."),
      form, tr("The profile's arm"), [this] { resetToProfile(); });
  resetToProfile();
  if (current.arm_mass_kg) mass_kg_->setValue(*current.arm_mass_kg);
  if (current.arm_com_m) com_m_->setValue(*current.arm_com_m);
  if (current.friction_scale) friction_scale_->setValue(*current.friction_scale);
}

void SimulatedArmDialog::resetToProfile() {
  mass_kg_->setValue(profile_arm_.mass_kg);
  com_m_->setValue(profile_arm_.com_m.norm());
  friction_scale_->setValue(1.0);
}

core::PlantTruth SimulatedArmDialog::truth() const {
  core::PlantTruth t;
  t.arm_mass_kg = differingFrom(mass_kg_, profile_arm_.mass_kg);
  t.arm_com_m = differingFrom(com_m_, profile_arm_.com_m.norm());
  t.friction_scale = differingFrom(friction_scale_, 1.0);
  return t;
}

QString SimulatedArmDialog::describe(const core::JointProfile& joint,
                                     const core::PlantTruth& truth) {
  if (!truth.any()) return tr("The simulated arm is the profile's.");
  const core::LoadParams arm = core::armOf(joint);
  return tr("The simulated arm: %1 kg, its centre of mass %2 m out, joint friction ×%3; the "
            "controller keeps the profile's %4 kg and %5 m.")
      .arg(truth.arm_mass_kg.value_or(arm.mass_kg), 0, 'f', 2)
      .arg(truth.arm_com_m.value_or(arm.com_m.norm()), 0, 'f', 3)
      .arg(truth.friction_scale.value_or(1.0), 0, 'f', 2)
      .arg(arm.mass_kg, 0, 'f', 2)
      .arg(arm.com_m.norm(), 0, 'f', 3);
}

}  // namespace hybridarm::ui
