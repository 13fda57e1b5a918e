#pragma once
/// What the safety supervisor reports each cycle, for telemetry and the recorder: its state, the
/// latched fault, the conditions and limits of this cycle, its counters and this cycle's events.
/// Everything here is trivially copyable and fixed size; the name functions are real-time safe
/// and never throw.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "core/safety/fault_code.h"

namespace hybridarm::core {

enum class SupervisorRequest : std::uint8_t {
  kNone,
  kArm,     ///< Disabled -> Ready, when the sensors have been plausible
  kDisarm,  ///< Ready -> Disabled
  kStart,   ///< Ready -> Running, inside the hard limits and below the velocity limit
  kStop,    ///< Running -> Stopping (-> Ready when the motor is off)
  kReset,   ///< Fault -> Disabled, when every fault condition has cleared
};

/// Where the safe state's sequence stands (docs/safety.md "Safe state").
enum class SafeStatePhase : std::uint8_t {
  kInactive,  ///< Running: the controller's (limited) command goes out
  kBrake,     ///< drive enabled as a damper on the joint's motion, valves closed
  kRamp,      ///< drive enabled, torque ramping to zero, valves closed
  kHold,      ///< drive disabled, valves closed: the air mass and the arm's balance are held
  kVent,      ///< drive disabled, inlets closed, exhausts at the small vent opening
};

/// The limit actions, as bits of SupervisorStatus::active_limits. Non-latching: each acts while
/// its cause lasts and is reported in the cycle it acts.
enum class SafetyLimit : std::uint8_t {
  kSoftWallLower,      ///< the lower virtual wall pushed back / scaled the outward torque
  kSoftWallUpper,      ///< the upper virtual wall
  kWallPneumatic,      ///< in a wall zone, inflating the bundle that pulls outward was refused
  kVelocity,           ///< torque along the motion cut and a brake added
  kJointTorque,        ///< the drive's torque at the joint saturated
  kMotorPeak,          ///< the motor torque saturated at the peak limit
  kMotorThermal,       ///< I^2 t budget spent: the motor torque folded back to nominal
  kValveOpening,       ///< a valve opening clamped to [0, 1]
  kPressureSetpoint,   ///< a pressure set-point clamped to [0, max - relief hysteresis]
  kPressureReliefA,    ///< bundle a above its maximum: inlet closed, exhaust opened
  kPressureReliefB,    ///< bundle b above its maximum
  kUnsupervisedJoint,  ///< a command to a joint this supervisor does not watch was withheld
  kInteractionYield,   ///< the interaction-torque reflex: the device yielded to the patient (#16)
};

inline constexpr std::size_t kSafetyLimitCount = 13;

[[nodiscard]] constexpr std::uint32_t limitBit(SafetyLimit limit) noexcept {
  return 1U << static_cast<unsigned>(limit);
}

enum class SupervisorEventKind : std::uint8_t {
  kNone,
  kStateChanged,     ///< from -> to; `request` caused it, or kNone
  kFaultLatched,     ///< `fault` latched (`limits` holds all conditions of that cycle)
  kLimitEngaged,     ///< `limits`: the limit bits that became active this cycle
  kLimitReleased,    ///< `limits`: the limit bits that stopped acting this cycle
  kRequestRejected,  ///< `request` refused; `fault` is the condition that blocked it, if any
  kPhaseChanged,     ///< the safe-state sequence entered `detail` (a SafeStatePhase)
};

/// Why a request was refused (SupervisorEvent::detail of kRequestRejected).
enum class RejectReason : std::uint32_t {
  kNone,
  kWrongState,         ///< the request does not apply in the present state
  kConditionActive,    ///< a fault condition holds (SupervisorEvent::fault names it)
  kSensorsNotSettled,  ///< arm: fewer plausible frames in a row than required
  kOutsideHardLimits,  ///< start: the joint is beyond a hard limit
  kTooFast,            ///< start: the joint moves faster than the velocity limit
  kSupersededByStop,   ///< start: a stop was requested in the same cycle
};

struct SupervisorEvent {
  std::uint64_t sequence = 0;  ///< 1, 2, ... over the supervisor's life
  std::uint64_t cycle = 0;     ///< CycleInput::cycle of the cycle it happened in
  SupervisorEventKind kind = SupervisorEventKind::kNone;
  SupervisorState from = SupervisorState::kDisabled;
  SupervisorState to = SupervisorState::kDisabled;
  FaultCode fault = FaultCode::kNone;
  SupervisorRequest request = SupervisorRequest::kNone;
  std::uint32_t limits = 0;  ///< limit bits, or fault condition bits for kFaultLatched
  std::uint32_t detail = 0;  ///< kind-specific: drive error code, sensor channel, phase
};

/// Events kept per cycle; further ones are counted in dropped_events.
inline constexpr std::size_t kMaxEventsPerCycle = 4;

/// Totals since construction.
struct SupervisorCounters {
  std::uint64_t missed_exchanges = 0;   ///< reads or writes that returned kMissed
  std::uint64_t late_exchanges = 0;     ///< reads or writes that returned kLate
  std::uint64_t skipped_deadlines = 0;  ///< from the gaps between successive loop_time_ns
  std::uint64_t stale_frames = 0;       ///< successful reads whose sequence did not advance
  std::uint64_t dropped_events = 0;     ///< events beyond kMaxEventsPerCycle in a cycle
  std::uint64_t faults = 0;             ///< faults latched
};

struct SupervisorStatus {
  std::uint64_t cycle = 0;  ///< of the last apply()
  SupervisorState state = SupervisorState::kDisabled;
  SafeStatePhase phase = SafeStatePhase::kHold;
  FaultCode fault = FaultCode::kNone;    ///< latched; kNone unless state is kFault
  std::uint32_t fault_detail = 0;        ///< the latched fault's detail (drive error code...)
  std::uint32_t fault_conditions = 0;    ///< all conditions of the cycle the fault latched
  std::uint32_t conditions = 0;          ///< fault conditions true this cycle (faultBit)
  std::uint32_t active_limits = 0;       ///< limits that acted this cycle (limitBit)
  double velocity_estimate_rad_s = 0.0;  ///< the supervisor's own filtered difference
  double thermal_load = 0.0;             ///< I^2 t budget used, 0 .. >= 1
  std::uint64_t event_count = 0;         ///< events since construction (last sequence)
  std::uint32_t events_this_cycle = 0;   ///< valid entries of `events`
  std::array<SupervisorEvent, kMaxEventsPerCycle> events{};
  SupervisorCounters counters;
};

static_assert(std::is_trivially_copyable_v<SupervisorStatus>);

[[nodiscard]] std::string_view stateName(SupervisorState state) noexcept;
[[nodiscard]] std::string_view requestName(SupervisorRequest request) noexcept;
[[nodiscard]] std::string_view phaseName(SafeStatePhase phase) noexcept;
[[nodiscard]] std::string_view limitName(SafetyLimit limit) noexcept;

}  // namespace hybridarm::core
