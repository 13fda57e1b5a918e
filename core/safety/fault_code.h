#pragma once
/// The supervisor's faults (FaultCode, core/rt/supervisor_codes.h): their condition bits, names
/// and the clinician's texts. Pure functions; real-time safe, no throw.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/rt/supervisor_codes.h"

namespace hybridarm::core {

/// The highest-priority fault in a condition mask, kNone for an empty mask.
[[nodiscard]] FaultCode firstFault(std::uint32_t conditions) noexcept;

/// A short technical name, snake_case, stable for logs and the recorder ("emergency_stop").
[[nodiscard]] std::string_view technicalName(FaultCode code) noexcept;

/// What happened and what to do, in words a clinician understands; one or two sentences.
[[nodiscard]] std::string_view clinicianMessage(FaultCode code) noexcept;

/// True for the faults whose reaction cuts the motor at once (drive disabled in the cycle that
/// detects them) instead of braking and ramping: a drive that cannot be trusted to obey. The
/// e-stop's reaction is configured (SafeStateParams::emergency_stop).
[[nodiscard]] bool cutsMotorAtOnce(FaultCode code) noexcept;

}  // namespace hybridarm::core
