#pragma once
/// Every threshold the safety supervisor enforces, grouped by rule. defaultSafetyLimits() derives
/// them from the joint's profile; docs/safety.md gives each default and where it comes from.
/// Units in the names (rad, rad/s, N m at the motor axis unless a name says joint, kPa gauge,
/// s, Hz); counts are control cycles. Plain data; not used on the real-time path except through
/// SafetySupervisor, which copies it at construction.

#include <cstdint>

#include "core/profile/device_profile.h"

namespace hybridarm::core {

/// Joint soft limits (a virtual wall) and hard limits (a fault while driving).
struct RangeLimits {
  double soft_min_rad = 0.0;  ///< below it the lower wall pushes back into the range
  double soft_max_rad = 0.0;  ///< above it the upper wall pushes back
  double hard_min_rad = 0.0;  ///< below it, while driving: FaultCode::kJointHardLimit
  double hard_max_rad = 0.0;  ///< above it, while driving: FaultCode::kJointHardLimit
  /// The wall's stiffness beyond its onset [joint N m per rad of penetration]: wallSpringTorque().
  double wall_stiffness_nm_per_rad = 0.0;
  double wall_damping_nms_per_rad = 0.0;  ///< joint torque per rad/s, only while moving outward
  /// Depth over which the wall's stiffness rises from zero to wall_stiffness [rad]; 0: a linear
  /// spring from the wall's start. Less than either wall zone (soft to hard limit).
  double wall_onset_rad = 0.0;
};

/// The wall's spring at penetration depth x >= 0 [rad] (docs/safety.md, "Limits"): with onset
/// d > 0, K x^2 / (2 d) up to d, where its stiffness has risen linearly from 0 to K, then
/// K (x - d / 2); with d = 0, K x. Joint N m, not yet limited to the joint torque limit; 0 for
/// x <= 0. Real-time safe.
[[nodiscard]] double wallSpringTorque(const RangeLimits& range, double depth_rad) noexcept;

/// The stiffness K that makes a wall with this onset store, up to the end of a zone `zone_rad`
/// deep and capped at `max_torque_nm`, the same energy as the linear spring that reaches
/// max_torque_nm at the zone's end (max_torque_nm zone_rad / 2) [N m/rad]. onset 0: max / zone.
/// Requires 0 <= onset <= 3/4 zone (beyond it the cap is reached inside the onset).
[[nodiscard]] double equalEnergyWallStiffness(double max_torque_nm, double zone_rad,
                                              double onset_rad) noexcept;

/// The joint-velocity limit on the supervisor's own estimate.
struct VelocityLimits {
  double limit_rad_s = 0.0;                ///< above it: torque along the motion cut, a brake added
  double fault_rad_s = 0.0;                ///< above it, while driving: FaultCode::kJointOverspeed
  double brake_damping_nms_per_rad = 0.0;  ///< joint brake torque per rad/s above limit_rad_s
  double filter_cutoff_hz = 0.0;           ///< first-order low-pass on the angle difference
};

/// Motor and joint torque limits.
struct TorqueLimits {
  double motor_nominal_nm = 0.0;          ///< continuous (thermal) limit at the motor axis
  double motor_peak_nm = 0.0;             ///< instantaneous saturation at the motor axis
  double motor_peak_duration_s = 0.0;     ///< I^2 t budget: time at peak from a cold motor
  double thermal_release_fraction = 0.0;  ///< foldback ends below this fraction of the budget
  double joint_torque_nm = 0.0;           ///< the electric drive's torque at the joint
  double drive_follow_margin_nm = 0.0;    ///< measured above peak + margin: not following
  std::uint32_t drive_follow_cycles = 0;  ///< ... for this many cycles in a row: fault
};

/// The muscles' pressure limits.
struct PressureLimits {
  double max_a_kpa = 0.0;  ///< bundle a: relief above; set-points clamped to max - hysteresis
  double max_b_kpa = 0.0;  ///< bundle b
  double relief_hysteresis_kpa = 0.0;   ///< relief ends below max - hysteresis
  double fault_margin_kpa = 0.0;        ///< above max + margin: FaultCode::kOverPressure
  double relief_exhaust_opening = 0.0;  ///< exhaust opening while relieving, (0, 1]
};

/// Sensor plausibility.
struct PlausibilityLimits {
  double angle_margin_rad = 0.0;  ///< beyond the mechanical range by more: out of range
  double pressure_min_kpa =
      0.0;  ///< below it: out of range (more vacuum than a closed muscle makes)
  double pressure_max_kpa = 0.0;           ///< above it: out of range
  double max_angle_rate_rad_s = 0.0;       ///< a larger change per frame is a jump
  double max_pressure_rate_kpa_s = 0.0;    ///< a larger change per frame is a jump
  std::uint32_t frozen_cycles = 0;         ///< identical angle and pressures this long: frozen
  double frozen_torque_nm = 0.0;           ///< ... while the sent motor torque is at least this
  std::uint32_t stale_cycles = 0;          ///< successful reads in a row without a new sequence
  std::uint32_t arm_plausible_frames = 0;  ///< plausible frames in a row needed to arm
  /// The joint encoder against the drive's motor position through the gear ratio (#16): their
  /// disagreement beyond this, or the encoder standing still while the motor turns this far, a
  /// fault [rad at the joint].
  double position_disagreement_rad = 0.0;
};

/// Rule 16: a bundle that does not hold its pressure (pneumatic_hold_monitor.h). In-class defaults
/// are the documented ones (docs/safety.md "Limits").
struct PneumaticHoldLimits {
  double still_velocity_rad_s = 0.02;  ///< |qd| at most this (1.1 deg/s): the joint stands still
  double settle_s = 3.0;               ///< still this long before the rule judges
  double window_s = 1.0;               ///< activity is summed over windows this long
  double max_valve_activity_s = 0.003;  ///< Σ (inlet + exhaust opening) × dt per window, per bundle
  std::uint32_t windows = 3;            ///< windows in a row above it: FaultCode::kPneumaticHold
};

/// The device watchdog and the cycle timing.
struct WatchdogLimits {
  std::uint32_t max_bad_exchanges = 0;      ///< missed or late reads/writes in a row
  std::uint32_t max_overrun_cycles = 0;     ///< cycles in a row that follow skipped deadlines
  std::uint32_t max_skipped_deadlines = 0;  ///< deadlines skipped in a single gap
  /// Sliding windows (#16): at most this many bad exchanges, and overruns, in any window of
  /// window_s, whether in a row or not (at most kMaxWatchdogWindowCycles periods long).
  double window_s = 0.0;
  std::uint32_t max_bad_in_window = 0;
  std::uint32_t max_overruns_in_window = 0;
  /// The operator interface's lease [s]: no telemetry taken this long while driving, a fault;
  /// 0: no lease (the simulation clock, whose time is nobody's).
  double operator_lease_s = 0.0;
};

/// The longest sliding window the watchdog keeps, in control periods.
inline constexpr std::uint32_t kMaxWatchdogWindowCycles = 16384;

/// The interaction-torque reflex (docs/safety.md "The interaction-torque reflex"), on the
/// controller's estimate of Qh filtered at filter_hz and on the torque it commands toward the
/// target, while the device tracks a target [N m at the joint, s, Hz].
struct InteractionLimits {
  double yield_nm = 0.0;   ///< above it the device yields: stiffness to zero, transparent
  double stop_nm = 0.0;    ///< above it: a safe stop (FaultCode::kInteractionTorque)
  double persist_s = 0.0;  ///< still above yield_nm this long after yielding: a safe stop
  double filter_hz = 0.0;  ///< first-order low-pass on the estimate
};

/// How the e-stop stops the motor (docs/safety.md "The e-stop").
enum class EmergencyStopReaction : std::uint8_t {
  kBrakeThenRamp,  ///< brake to standstill (at most brake_time_s), ramp, disable: a controlled stop
  kCutMotor,       ///< drive disabled in the cycle that reads the flag: an uncontrolled stop
};

/// The safe state's sequence (docs/safety.md "Safe state").
struct SafeStateParams {
  double brake_time_s = 0.0;  ///< longest brake phase; 0: no braking, ramp at once
  double brake_damping_nms_per_rad =
      0.0;  ///< joint brake torque per rad/s, saturated at the joint limit
  double stopped_velocity_rad_s = 0.0;  ///< below it for still_time_s the brake phase ends
  double still_time_s = 0.0;            ///< how long the joint must stay below it
  double ramp_time_s = 0.0;             ///< motor torque from peak to zero; then drive disabled
  double hold_time_s = 0.0;             ///< valves closed, pressures held, before venting
  double vent_exhaust_opening = 0.0;    ///< both exhausts while venting, (0, 1]
  EmergencyStopReaction emergency_stop = EmergencyStopReaction::kBrakeThenRamp;
};

struct SafetyLimits {
  RangeLimits range;
  VelocityLimits velocity;
  TorqueLimits torque;
  PressureLimits pressure;
  PlausibilityLimits plausibility;
  WatchdogLimits watchdog;
  SafeStateParams safe_state;
  PneumaticHoldLimits pneumatic_hold;
  InteractionLimits interaction;
};

/// The defaults for `joint`, each derived as docs/safety.md documents, the profile's safety
/// section's thresholds (`safety`) taken as they are; the velocity limit at most the section's
/// velocity_limit_max (#16). No throw for a profile that parseProfile()
/// accepted.
[[nodiscard]] SafetyLimits defaultSafetyLimits(const JointProfile& joint,
                                               const ProfileSafety& safety = {});

/// Checks every field on its own and against the others (soft inside hard, limit below fault,
/// nominal at most peak). Throws std::invalid_argument whose what() names the field as
/// "SafetyLimits.<group>.<field>", its value and what is allowed.
void validate(const SafetyLimits& limits);

/// validate() plus the checks against the device: the hard limits inside the mechanical range,
/// torques and pressures at most the profile's ratings. Throws std::invalid_argument as validate().
void validateForJoint(const SafetyLimits& limits, const JointProfile& joint);

}  // namespace hybridarm::core
