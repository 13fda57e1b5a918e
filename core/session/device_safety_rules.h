#pragma once
/// The safety limits a session runs with, and the one named rule by which they may differ between
/// devices: the profile's defaults (defaultSafetyLimits()), then the device's rule (the table in
/// device_safety_rules.cpp, documented in docs/safety.md "Limits of a session"), then the
/// session's own overrides, validated against the joint. The GUI and the CLI both get their limits
/// here and the record keeps the rule's name and the result. Thread: any (values only).

#include <cstdint>
#include <string_view>

#include "core/safety/safety_limits.h"
#include "core/session/session_request.h"

namespace hybridarm::core {

/// What a device changes in the default limits, as data.
struct DeviceSafetyRule {
  std::string_view name;    ///< stable, recorded: "simulated-joint-timing", "device-defaults"
  std::string_view reason;  ///< why, in one sentence
  /// The cycle-timing watchdog's counts are raised to at least these (0: the default stands).
  std::uint32_t min_overrun_cycles = 0;
  std::uint32_t min_skipped_deadlines = 0;
  /// ... and the overruns allowed in one sliding window to at least this (0: the profile's).
  std::uint32_t min_overruns_in_window = 0;
};

/// The rule for a device kind.
[[nodiscard]] const DeviceSafetyRule& safetyRuleFor(DeviceKind kind) noexcept;

/// The limits of a session on `device` for the profile's driven joint: the profile's defaults and
/// safety section, the device's rule, the overrides. An override beyond the profile's ceiling
/// (velocity_limit_max_deg_s, interaction_yield_nm) or not valid for the joint throws
/// std::invalid_argument naming the field, its value and what is allowed.
[[nodiscard]] SafetyLimits sessionSafetyLimits(const DeviceProfile& profile, DeviceKind device,
                                               const SafetyOverrides& overrides);

}  // namespace hybridarm::core
