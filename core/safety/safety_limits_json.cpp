#include "core/safety/safety_limits_json.h"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace hybridarm::core {

// The field lists are the structs' own (safety_limits.h). A field added there and not here would
// be missing from the record: the size checks below fail first and point here.
static_assert(sizeof(RangeLimits) == 7 * sizeof(double));
static_assert(sizeof(VelocityLimits) == 4 * sizeof(double));
static_assert(sizeof(TorqueLimits) == 7 * sizeof(double));  // 6 doubles, 1 count, padding
static_assert(sizeof(PressureLimits) == 5 * sizeof(double));
static_assert(sizeof(PlausibilityLimits) == 9 * sizeof(double));   // 7 doubles, 3 counts, padding
static_assert(sizeof(PneumaticHoldLimits) == 5 * sizeof(double));  // 4 doubles, 1 count, padding
static_assert(sizeof(WatchdogLimits) == 5 * sizeof(double));       // 5 counts, 2 durations, padding
static_assert(sizeof(InteractionLimits) == 4 * sizeof(double));
static_assert(sizeof(SafeStateParams) == 8 * sizeof(double));  // 7 doubles, the reaction
NLOHMANN_JSON_SERIALIZE_ENUM(EmergencyStopReaction,
                             {{EmergencyStopReaction::kBrakeThenRamp, "brake_then_ramp"},
                              {EmergencyStopReaction::kCutMotor, "cut_motor"}})
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RangeLimits, soft_min_rad, soft_max_rad, hard_min_rad,
                                   hard_max_rad, wall_stiffness_nm_per_rad,
                                   wall_damping_nms_per_rad, wall_onset_rad)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(VelocityLimits, limit_rad_s, fault_rad_s,
                                   brake_damping_nms_per_rad, filter_cutoff_hz)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TorqueLimits, motor_nominal_nm, motor_peak_nm,
                                   motor_peak_duration_s, thermal_release_fraction, joint_torque_nm,
                                   drive_follow_margin_nm, drive_follow_cycles)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PressureLimits, max_a_kpa, max_b_kpa, relief_hysteresis_kpa,
                                   fault_margin_kpa, relief_exhaust_opening)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PlausibilityLimits, angle_margin_rad, pressure_min_kpa,
                                   pressure_max_kpa, max_angle_rate_rad_s, max_pressure_rate_kpa_s,
                                   frozen_cycles, frozen_torque_nm, stale_cycles,
                                   arm_plausible_frames, position_disagreement_rad)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PneumaticHoldLimits, still_velocity_rad_s, settle_s, window_s,
                                   max_valve_activity_s, windows)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(WatchdogLimits, max_bad_exchanges, max_overrun_cycles,
                                   max_skipped_deadlines, window_s, max_bad_in_window,
                                   max_overruns_in_window, operator_lease_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(InteractionLimits, yield_nm, stop_nm, persist_s, filter_hz)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SafeStateParams, brake_time_s, brake_damping_nms_per_rad,
                                   stopped_velocity_rad_s, still_time_s, ramp_time_s, hold_time_s,
                                   vent_exhaust_opening, emergency_stop)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SafetyLimits, range, velocity, torque, pressure, plausibility,
                                   watchdog, safe_state, pneumatic_hold, interaction)

nlohmann::json safetyLimitsJson(const SafetyLimits& limits) { return limits; }

std::string safetyLimitsJsonText(const SafetyLimits& limits) {
  return safetyLimitsJson(limits).dump();
}

SafetyLimits safetyLimitsFromJson(std::string_view text) {
  try {
    return nlohmann::json::parse(text).get<SafetyLimits>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("the recorded safety limits cannot be read: ") +
                                e.what());
  }
}

}  // namespace hybridarm::core
