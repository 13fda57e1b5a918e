#pragma once
/// The safety limits a therapist sets for the next session (core::SafetyOverrides, #16): the
/// supervisor's joint-velocity limit and the interaction reflex's yield threshold for this
/// patient. The fields cannot go beyond the profile's ceilings (velocity_limit_max_deg_s,
/// interaction_yield_nm); the core refuses beyond them too (core::sessionSafetyLimits). A field
/// left at the profile's default is not set. Degrees at this edge only. GUI thread only.

#include <QDialog>

#include "core/profile/device_profile.h"
#include "core/session/session_request.h"

class QDoubleSpinBox;

namespace hybridarm::ui {

class SessionLimitsDialog : public QDialog {
  Q_OBJECT

 public:
  SessionLimitsDialog(const core::DeviceProfile& profile, const core::SafetyOverrides& current,
                      QWidget* parent = nullptr);

  /// What the fields say: only the values that differ from the profile's defaults are set.
  [[nodiscard]] core::SafetyOverrides overrides() const;

  [[nodiscard]] QDoubleSpinBox* velocityBox() const noexcept { return velocity_deg_s_; }
  [[nodiscard]] QDoubleSpinBox* interactionBox() const noexcept { return yield_nm_; }

  /// One line for the therapist: the limits the next session runs with.
  [[nodiscard]] static QString describe(const core::DeviceProfile& profile,
                                        const core::SafetyOverrides& overrides);

 private:
  void resetToProfile();

  double default_velocity_deg_s_ = 0.0;
  double default_yield_nm_ = 0.0;
  QDoubleSpinBox* velocity_deg_s_;
  QDoubleSpinBox* yield_nm_;
};

}  // namespace hybridarm::ui
