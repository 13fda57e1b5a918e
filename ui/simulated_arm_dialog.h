#pragma once
/// The simulated patient's arm and the joint's friction as the simulation integrates them
/// (core::PlantTruth, #20): a therapist or an engineer tries the controller against an arm that is
/// not the profile's. The controller keeps the profile's numbers. Shown with the profile's arm
/// (core::armOf) as the starting values; a field left at the profile's value is not set in the
/// truth. GUI thread only.

#include <QDialog>

#include "core/profile/device_profile.h"
#include "core/session/session_request.h"

class QDoubleSpinBox;
class QLabel;

namespace hybridarm::ui {

class SimulatedArmDialog : public QDialog {
  Q_OBJECT

 public:
  SimulatedArmDialog(const core::JointProfile& joint, const core::PlantTruth& current,
                     QWidget* parent = nullptr);

  /// What the fields say: only the values that differ from the profile's are set.
  [[nodiscard]] core::PlantTruth truth() const;

  [[nodiscard]] QDoubleSpinBox* massBox() const noexcept { return mass_kg_; }
  [[nodiscard]] QDoubleSpinBox* comBox() const noexcept { return com_m_; }
  [[nodiscard]] QDoubleSpinBox* frictionBox() const noexcept { return friction_scale_; }

  /// One line for the therapist: the arm the simulation carries, or that it is the profile's.
  [[nodiscard]] static QString describe(const core::JointProfile& joint,
                                        const core::PlantTruth& truth);

 private:
  void resetToProfile();

  core::LoadParams profile_arm_;
  QDoubleSpinBox* mass_kg_;
  QDoubleSpinBox* com_m_;
  QDoubleSpinBox* friction_scale_;
};

}  // namespace hybridarm::ui
