#pragma once
/// The codes a safety supervisor reports in every telemetry sample (ControllerOutputs): its state
/// and its latched fault. Defined at the loop's layer so that the sample carries them typed; what
/// they mean, their names and their texts are the supervisor's (core/safety/fault_code.h,
/// supervisor_status.h, docs/safety.md). A handler without a supervisor reports kDisabled and
/// kNone. Plain enums; real-time safe, no throw.

#include <cstddef>
#include <cstdint>

namespace hybridarm::core {

/// The typed faults of the safety supervisor: each latches the Fault state until an explicit reset
/// (docs/safety.md gives the detection, the time, the reaction and what "cleared" means for each).
/// The enumerators are in priority order: when several conditions hold in the same cycle, the
/// lowest value is the one latched and reported.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kEmergencyStop,      ///< the e-stop flag read first in the cycle
  kDriveFault,         ///< the motor drive reports DriveState::kFault (detail: its error code)
  kDriveNotFollowing,  ///< drive torque above the peak limit, or enabled although disabled
  kDeviceLink,         ///< Plant::read() or write() returned ExchangeStatus::kFault
  kDeviceWatchdog,     ///< missed or late exchanges, N in a row
  kCycleTiming,        ///< overruns in a row, one long gap, or a deadline that did not advance
  kSensorInvalid,      ///< NaN/inf in the frame, or the supervised joint missing from it
  kSensorOutOfRange,   ///< a reading outside what the sensor and the mechanics allow
  kSensorJump,         ///< a change between two frames faster than physically possible
  kSensorStale,        ///< the frame's sequence did not advance on successful reads
  kSensorFrozen,       ///< angle and both pressures bit-identical while the motor is commanded
  kOverPressure,       ///< a measured bundle pressure above its maximum plus the fault margin
  kJointHardLimit,     ///< the joint beyond a hard limit while the device drives it
  kJointOverspeed,     ///< the supervisor's velocity estimate above the fault threshold
  kControllerOutput,   ///< the controller's command non-finite or with an invalid mode
  kPneumaticHold,  ///< a bundle's valves keep working while the joint is still (detail: 1 a, 2 b)
  // Added in #16, after the others so that recorded codes keep their meaning.
  kInteractionTorque,     ///< the patient pushed against the device beyond its reflex's stop
  kOperatorLease,         ///< the operator's screen stopped taking telemetry while the device drove
  kPositionDisagreement,  ///< the joint encoder and the drive's motor position (0x6064) disagree
};

inline constexpr std::size_t kFaultCodeCount = 20;

/// The bit of `code` in a condition mask (SupervisorStatus::conditions); 0 for kNone.
[[nodiscard]] constexpr std::uint32_t faultBit(FaultCode code) noexcept {
  return code == FaultCode::kNone ? 0U : (1U << static_cast<unsigned>(code));
}

enum class SupervisorState : std::uint8_t {
  kDisabled,  ///< drive off; after the hold time the bundles vent slowly
  kReady,     ///< armed: drive off, valves closed (pressures held); may start
  kRunning,   ///< the controller drives; the supervisor limits its command
  kStopping,  ///< motor torque ramps to zero, valves closed; then Ready
  kFault,     ///< latched safe state until an accepted reset
};

}  // namespace hybridarm::core
