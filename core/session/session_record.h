#pragma once
/// What a session's record says about it, assembled in one place for the GUI and the CLI: the
/// parameters as asked and as resolved (controller, device, simulated patient, safety rule and
/// overrides, clock), the limits in force and the SHA-256 of the profile's text. nlohmann::json
/// throughout. Thread: any (values only). No throw beyond std::bad_alloc.

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

#include "core/session/device_safety_rules.h"
#include "core/session/plant_factory.h"
#include "core/session/session_request.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

class TherapySession;

/// SHA-256 of `text` as 64 lower-case hex digits (libmd).
[[nodiscard]] std::string profileSha256(std::string_view text);

/// {"controller": {...} | null, "device": plant.parameters(), "safety": {"rule", "reason",
/// "overrides"}, "run": {"clock", "duration_s", "drive_at_start", "control_period_s"},
/// "profile": {"name", "source", "sha256"}}.
[[nodiscard]] nlohmann::json sessionParametersJson(const SessionRequest& request,
                                                   const SessionPlant& plant,
                                                   const DeviceSafetyRule& rule,
                                                   std::string_view profile_sha256);

/// The session's row: who, when (now), the device, the profile with its hash, the parameters,
/// the limits in force, the mode and the recorded joints.
[[nodiscard]] SessionInfo sessionInfoFor(const SessionRequest& request, const SessionPlant& plant,
                                         const TherapySession& session);

}  // namespace hybridarm::core
