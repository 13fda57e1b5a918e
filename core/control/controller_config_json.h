#pragma once
/// The controller's settings as the session record keeps them: every field of a ControllerConfig
/// under "controller.<path>" (SI units as the struct holds them, enums by their record names), as
/// a flat JSON object, and the fields that differ between two settings with their old and new
/// values as JSON text (what SessionStore::logParameterChange takes). nlohmann::json throughout:
/// nothing is concatenated by hand. Thread: any (values only). No throw beyond std::bad_alloc.

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "core/control/controller_config.h"

namespace hybridarm::core {

/// One named setting and its value as compact JSON text ("300", "\"robot_in_charge\"", "true").
struct NamedValue {
  std::string name;
  std::string json;
};

/// Every setting of `config`, in a fixed order. A non-finite number is JSON null.
[[nodiscard]] std::vector<NamedValue> flattenConfig(const ControllerConfig& config);

/// {"controller.mode": "robot_in_charge", ...}: flattenConfig() as one object.
[[nodiscard]] nlohmann::json controllerConfigJson(const ControllerConfig& config);

struct ConfigChange {
  std::string name;
  std::string old_json;
  std::string new_json;
};

/// The settings whose value differs, in flattenConfig() order.
[[nodiscard]] std::vector<ConfigChange> diffConfigs(const ControllerConfig& before,
                                                    const ControllerConfig& after);

/// The names the store records: "patient_in_charge", "robot_in_charge", "assist_resist".
[[nodiscard]] std::string_view modeRecordName(ControlMode mode) noexcept;
/// "hold", "harmonic", "sweep", "minimum_jerk".
[[nodiscard]] std::string_view trajectoryRecordName(TrajectoryKind kind) noexcept;
/// "low_frequency", "gravity_balance", "fixed".
[[nodiscard]] std::string_view pneumaticRecordName(PneumaticMode mode) noexcept;

}  // namespace hybridarm::core
