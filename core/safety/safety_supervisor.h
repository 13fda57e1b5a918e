#pragma once
/// The safety supervisor of one joint (issue 4, section 2): a state machine Disabled, Ready,
/// Running, Stopping, Fault (latched until an accepted reset) that runs every cycle after the
/// controller and before any command leaves, and has the last word on the command. In Running it
/// passes the controller's command through, limited (command_limiter.h); in every other state it
/// imposes the safe state (safe_state_sequencer.h). Every rule, its detection time, its reaction
/// and what "cleared" means for a reset: docs/safety.md.
///
/// Use, once per cycle on the real-time thread: request() from the handler's onCommand(); the
/// controller drives only if controllerMayDrive() (otherwise it stays passive and re-starts from
/// the measured state); then apply() edits the controller's CommandFrame in place; status() for
/// telemetry and the recorder. Requests take effect in the next apply(), in the order stop,
/// disarm, reset, arm, start.
/// Joints other than the supervised one are withheld: drive disabled, valves closed.
/// Units SI as core/plant/plant.h (motor torque at the motor axis), kPa gauge.
/// Thread: one thread (the loop's) calls request(), apply(), status(), controllerMayDrive().
/// Real-time safety: request(), apply() and the accessors are noexcept and allocate, lock, block
/// and log nothing. The constructor throws std::invalid_argument for limits that fail
/// validateForJoint(), a period not in (0, 0.1] s, a velocity filter cutoff at or above the
/// Nyquist frequency, or a joint index >= kMaxJoints.

#include <cstddef>
#include <cstdint>

#include "core/plant/plant.h"
#include "core/profile/device_profile.h"
#include "core/rt/cycle_handler.h"
#include "core/safety/command_limiter.h"
#include "core/safety/encoder_cross_check.h"
#include "core/safety/exchange_watchdog.h"
#include "core/safety/interaction_monitor.h"
#include "core/safety/motor_thermal_budget.h"
#include "core/safety/pneumatic_hold_monitor.h"
#include "core/safety/safe_state_sequencer.h"
#include "core/safety/safety_limits.h"
#include "core/safety/sensor_monitor.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

class SafetySupervisor {
 public:
  SafetySupervisor(const JointProfile& joint, const SafetyLimits& limits, double period_s,
                   std::size_t joint_index = 0);

  /// Queues a request for the next apply(). kStart while Running ends a yield (a resume).
  void request(SupervisorRequest r) noexcept;
  /// This cycle's interaction, from the controller, before apply(): its estimate of Qh, the
  /// torque it commands toward its target, and whether it tracks one (the reflex judges only
  /// then). Not called: nothing is judged.
  void observeInteraction(double qh_estimate_nm, double push_nm, bool tracking) noexcept;
  /// The operator's lease, before apply(): true when the operator's screen has not taken
  /// telemetry for longer than the lease. A fault while the device drives.
  void setOperatorLeaseExpired(bool expired) noexcept { lease_expired_ = expired; }
  /// Checks this cycle's sensors, exchanges, timing and the controller's command, then edits
  /// `cmd` in place.
  void apply(const CycleInput& in, CommandFrame& cmd) noexcept;

  /// True only in Running.
  [[nodiscard]] bool controllerMayDrive() const noexcept {
    return state_ == SupervisorState::kRunning;
  }
  [[nodiscard]] SupervisorState state() const noexcept { return state_; }
  /// As of the last apply(): enough plausible frames in a row to arm (an arm request is not
  /// refused for unsettled sensors).
  [[nodiscard]] bool sensorsSettled() const noexcept;
  /// The reflex has made the device yield (Running, transparent) until a resume.
  [[nodiscard]] bool yielding() const noexcept { return interaction_.yielding(); }
  /// As of the last apply().
  [[nodiscard]] const SupervisorStatus& status() const noexcept { return status_; }
  [[nodiscard]] const SafetyLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] std::size_t jointIndex() const noexcept { return joint_; }

 private:
  [[nodiscard]] std::uint32_t evaluate(const CycleInput& in, const CommandFrame& cmd) noexcept;
  [[nodiscard]] std::uint32_t assessInteraction(ExchangeStatus read_status) noexcept;
  void trip(std::uint32_t conditions) noexcept;
  void processRequests(std::uint32_t conditions) noexcept;
  void acceptReset(std::uint32_t blocking) noexcept;
  void acceptArm(std::uint32_t blocking) noexcept;
  void acceptStart(std::uint32_t conditions) noexcept;
  void command(CommandFrame& cmd) noexcept;
  [[nodiscard]] BrakeDemand brakeDemand() const noexcept;
  void finishCycle(const JointCommand& sent) noexcept;
  void changeState(SupervisorState to, SupervisorRequest cause) noexcept;
  void reject(SupervisorRequest r, RejectReason why, FaultCode fault = FaultCode::kNone) noexcept;
  void postEvent(SupervisorEvent e) noexcept;  // not emit(): a Qt macro in the UI that includes us
  [[nodiscard]] std::uint32_t detailFor(FaultCode code) const noexcept;

  SafetyLimits limits_;
  std::size_t joint_;
  SensorMonitor sensors_;
  ExchangeWatchdog exchange_;
  DriveMonitor drive_;
  MotorThermalBudget thermal_;
  CommandLimiter limiter_;
  double gear_ratio_;
  SafeStateSequencer safe_;

  SupervisorState state_ = SupervisorState::kDisabled;
  SupervisorStatus status_;
  std::uint8_t pending_ = 0;        // one bit per SupervisorRequest
  std::uint32_t drive_detail_ = 0;  // the drive's error code this cycle
  double raw_pa_kpa_ = 0.0;         // latest finite readings, for the relief
  double raw_pb_kpa_ = 0.0;
  double measured_torque_nm_ = 0.0;
  bool drive_velocity_fresh_ = false;  // the drive's velocity, at the joint, this cycle
  double drive_velocity_rad_s_ = 0.0;
  bool sent_enable_ = false;  // what went out last cycle
  double sent_torque_nm_ = 0.0;
  JointCommand sent_{};       // the joint's command as it went out last cycle (rule 16)
  bool sent_relief_ = false;  // ... while the supervisor relieved a bundle
  PneumaticHoldMonitor hold_;
  std::uint32_t hold_detail_ = 0;  // the bundle rule 16 found
  InteractionMonitor interaction_;
  EncoderCrossCheck encoders_;
  double observed_qh_nm_ = 0.0;  // observeInteraction(), for this cycle
  double observed_push_nm_ = 0.0;
  bool observed_tracking_ = false;
  bool observed_ = false;
  bool lease_expired_ = false;
};

}  // namespace hybridarm::core
