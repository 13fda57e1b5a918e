#pragma once
/// The controller's settings for the UI: the defaults of each mode, and as flat named values for
/// the session record: every field of a core::ControllerConfig under "controller.<path>" (SI units
/// as the struct holds them, enums by name), the whole as a JSON object, and the fields that differ
/// between two settings, each with its old and new value as JSON text (what
/// SessionStore::logParameterChange takes). Thread: any (values only). No throw beyond
/// std::bad_alloc.

#include <QString>

#include <string>
#include <utility>
#include <vector>

#include "core/control/controller_config.h"

namespace hybridarm::ui {

/// One named setting and its value as JSON text ("300", "\"robot\"", "true").
struct NamedValue {
  std::string name;
  std::string json;
};

/// Every setting of `config`, in a fixed order.
[[nodiscard]] std::vector<NamedValue> flattenConfig(const core::ControllerConfig& config);

/// {"controller.mode": "robot", ...} as compact JSON text.
[[nodiscard]] std::string configJson(const core::ControllerConfig& config);

struct ConfigChange {
  std::string name;
  std::string old_json;
  std::string new_json;
};

/// The settings whose value differs, in flattenConfig() order.
[[nodiscard]] std::vector<ConfigChange> diffConfigs(const core::ControllerConfig& before,
                                                    const core::ControllerConfig& after);

/// The settings each mode starts with in the UI: q0 235 deg, amplitude 30 deg; robot in charge
/// Kd 300, Bd 10, 0.25 Hz x 10; assist / resist Kd 20, Bd 1, 0.2 Hz x 10; patient in charge Kd 0.
[[nodiscard]] core::ControllerConfig defaultConfigFor(core::ControlMode mode);

/// The names the store records for a mode ("patient_in_charge", ...).
[[nodiscard]] std::string modeRecordName(core::ControlMode mode);

/// The mode as the therapist reads it ("Patient in charge"), translated.
[[nodiscard]] QString modeTitle(core::ControlMode mode);

}  // namespace hybridarm::ui
