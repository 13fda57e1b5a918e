#include "core/safety/supervisor_status.h"

#include <array>

namespace hybridarm::core {
namespace {

template <std::size_t N>
std::string_view pick(const std::array<std::string_view, N>& names, std::size_t i) noexcept {
  return i < N ? names[i] : std::string_view("unknown");
}

}  // namespace

std::string_view stateName(SupervisorState state) noexcept {
  static constexpr std::array<std::string_view, 5> kNames{"disabled", "ready", "running",
                                                          "stopping", "fault"};
  return pick(kNames, static_cast<std::size_t>(state));
}

std::string_view requestName(SupervisorRequest request) noexcept {
  static constexpr std::array<std::string_view, 6> kNames{"none",  "arm",  "disarm",
                                                          "start", "stop", "reset"};
  return pick(kNames, static_cast<std::size_t>(request));
}

std::string_view phaseName(SafeStatePhase phase) noexcept {
  static constexpr std::array<std::string_view, 5> kNames{"inactive", "brake", "ramp", "hold",
                                                          "vent"};
  return pick(kNames, static_cast<std::size_t>(phase));
}

std::string_view limitName(SafetyLimit limit) noexcept {
  static constexpr std::array<std::string_view, kSafetyLimitCount> kNames{
      "soft_wall_lower",   "soft_wall_upper",   "wall_pneumatic",    "velocity",
      "joint_torque",      "motor_peak",        "motor_thermal",     "valve_opening",
      "pressure_setpoint", "pressure_relief_a", "pressure_relief_b", "unsupervised_joint",
      "interaction_yield"};
  return pick(kNames, static_cast<std::size_t>(limit));
}

}  // namespace hybridarm::core
