#pragma once
/// The controller's settings as the UI starts them: each mode's defaults, and the mode's title.
/// (Their record form, flat named JSON values and diffs, is core's: controller_config_json.h.)
/// Thread: any (values only); modeTitle() needs a QCoreApplication for translations.

#include <QString>

#include "core/control/controller_config.h"

namespace hybridarm::ui {

/// The settings each mode starts with in the UI: q0 235 deg, amplitude 30 deg; robot in charge
/// Kd 300, Bd 10, 0.25 Hz x 10; assist / resist Kd 20, Bd 1, 0.2 Hz x 10; patient in charge Kd 0.
[[nodiscard]] core::ControllerConfig defaultConfigFor(core::ControlMode mode);

/// The mode as the therapist reads it ("Patient in charge"), translated.
[[nodiscard]] QString modeTitle(core::ControlMode mode);

}  // namespace hybridarm::ui
