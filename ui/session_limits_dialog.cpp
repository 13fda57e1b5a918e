#include "ui/session_limits_dialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/model/units.h"
#include "core/session/device_safety_rules.h"
#include "ui/dialog_fields.h"

namespace hybridarm::ui {
namespace {

// The lowest yield threshold a session may set (core::sessionSafetyLimits refuses below it).
constexpr double kMinYieldNm = 0.5;
constexpr double kMinVelocityDegS = 1.0;

core::SafetyLimits profileDefaults(const core::DeviceProfile& profile) {
  return core::sessionSafetyLimits(profile, core::DeviceKind::kSimulated, {});
}

}  // namespace

SessionLimitsDialog::SessionLimitsDialog(const core::DeviceProfile& profile,
                                         const core::SafetyOverrides& current, QWidget* parent)
    : QDialog(parent),
      velocity_deg_s_(numberField(kMinVelocityDegS,
                                  core::radToDeg(profile.safety.velocity_limit_max_rad_s), 1, 5.0,
                                  tr(" °/s"))),
      yield_nm_(
          numberField(kMinYieldNm, profile.safety.interaction_yield_nm, 2, 0.25, tr(" N·m"))) {
  const core::SafetyLimits defaults = profileDefaults(profile);
  default_velocity_deg_s_ = core::radToDeg(defaults.velocity.limit_rad_s);
  default_yield_nm_ = defaults.interaction.yield_nm;
  setWindowTitle(tr("Safety limits of the next session"));
  auto* form = new QFormLayout;
  form->addRow(tr("Joint-velocity limit"), velocity_deg_s_);
  form->addRow(tr("Interaction threshold"), yield_nm_);
  layOutSettingsDialog(
      *this,
      tr("Above the velocity limit the device brakes the joint, and at one and a half times it "
         "the supervisor stops the session. Above the interaction threshold the device gives way "
         "to the patient. Both may be lowered for this patient, never raised above the "
         "profile's. Recorded with the session."),
      form, tr("The profile's limits"), [this] { resetToProfile(); });
  resetToProfile();
  if (current.velocity_limit_rad_s)
    velocity_deg_s_->setValue(core::radToDeg(*current.velocity_limit_rad_s));
  if (current.interaction_yield_nm) yield_nm_->setValue(*current.interaction_yield_nm);
}

void SessionLimitsDialog::resetToProfile() {
  velocity_deg_s_->setValue(default_velocity_deg_s_);
  yield_nm_->setValue(default_yield_nm_);
}

core::SafetyOverrides SessionLimitsDialog::overrides() const {
  core::SafetyOverrides o;
  if (const auto v = differingFrom(velocity_deg_s_, default_velocity_deg_s_))
    o.velocity_limit_rad_s = core::degToRad(*v);
  o.interaction_yield_nm = differingFrom(yield_nm_, default_yield_nm_);
  return o;
}

QString SessionLimitsDialog::describe(const core::DeviceProfile& profile,
                                      const core::SafetyOverrides& overrides) {
  const core::SafetyLimits defaults = profileDefaults(profile);
  const double velocity =
      core::radToDeg(overrides.velocity_limit_rad_s.value_or(defaults.velocity.limit_rad_s));
  const double yield = overrides.interaction_yield_nm.value_or(defaults.interaction.yield_nm);
  const QLocale locale;
  return tr("Next session: joint-velocity limit %1 °/s%2, interaction threshold %3 N·m%4.")
      .arg(locale.toString(velocity, 'f', 1),
           overrides.velocity_limit_rad_s ? QString() : tr(" (the profile's)"),
           locale.toString(yield, 'f', 2),
           overrides.interaction_yield_nm ? QString() : tr(" (the profile's)"));
}

}  // namespace hybridarm::ui
