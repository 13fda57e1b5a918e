#pragma once
/// Every threshold of a SafetyLimits as JSON: the record of the limits a session ran with
/// ("range": {"soft_min_rad": ...}, "velocity": {...}, ...; field names as in safety_limits.h,
/// units in the names) and its reading back. Thread: any (values only).

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

#include "core/safety/safety_limits.h"

namespace hybridarm::core {

[[nodiscard]] nlohmann::json safetyLimitsJson(const SafetyLimits& limits);
/// The compact text of safetyLimitsJson().
[[nodiscard]] std::string safetyLimitsJsonText(const SafetyLimits& limits);
/// Reads what safetyLimitsJson() wrote. Throws std::invalid_argument naming what is missing or
/// malformed; does not validate() the values.
[[nodiscard]] SafetyLimits safetyLimitsFromJson(std::string_view text);

}  // namespace hybridarm::core
