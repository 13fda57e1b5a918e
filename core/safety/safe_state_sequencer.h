#pragma once
/// The safe state, as a sequence that does not drop or fling the patient's arm (docs/safety.md
/// "Safe state"): if the joint moves, a brake phase (the motor as a damper, at most brake_time_s,
/// until the joint has been nearly still for still_time_s), then a ramp of the motor torque to zero
/// at a fixed slew rate (peak to zero in ramp_time_s), then the drive disabled. A stop may skip the
/// brake (ramp at once) or cut the motor (disabled at once). Throughout, both bundles' valves are
/// closed (kValves, inlet 0, exhaust 0) so their air mass, and with it the arm's pneumatic balance,
/// is held. With the goal kVent, after hold_time_s with the motor off, both exhausts open to the
/// small vent opening so the arm settles slowly under gravity. Units N m, s. Real-time safe:
/// noexcept, allocation-free; one owner thread; no throw.

#include <cstdint>

#include "core/plant/plant.h"
#include "core/safety/safety_limits.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

/// Where the sequence ends.
enum class SafeStateGoal : std::uint8_t {
  kHold,  ///< valves closed for as long as the state lasts (Stopping, Ready)
  kVent,  ///< hold, then vent (Disabled, Fault)
};

/// How the motor is taken off.
enum class StopKind : std::uint8_t {
  kBrake,  ///< brake, then ramp, then disable
  kRamp,   ///< ramp from the last torque, then disable
  kCut,    ///< disable now
};

/// The brake's demand for one cycle, computed by the supervisor from a fresh velocity.
struct BrakeDemand {
  bool available = false;  ///< a fresh, trusted velocity exists this cycle
  bool stopped = false;    ///< |velocity| below stopped_velocity_rad_s
  double torque_nm = 0.0;  ///< the damper's motor torque, limited [N m]
};

class SafeStateSequencer {
 public:
  SafeStateSequencer(const SafeStateParams& params, double motor_peak_nm, double period_s) noexcept;

  /// Takes over from a driving command whose motor torque was `torque_nm` (0 if disabled). A
  /// sequence already past its ramp is not restarted; one braking or ramping goes on as it is.
  void engage(SafeStateGoal goal, double torque_nm, StopKind kind) noexcept;
  /// Changes where an engaged sequence ends. Leaving kVent for kHold closes the exhausts; going
  /// to kVent starts the hold time anew.
  void setGoal(SafeStateGoal goal) noexcept;
  /// Drops the motor torque to zero now.
  void cutMotor() noexcept;
  /// The controller drives again (Running): the sequence becomes inactive.
  void release() noexcept;

  /// This cycle's safe command for the joint; advances the sequence by one period. Returns true
  /// when the phase changed this cycle.
  bool step(JointCommand& out, const BrakeDemand& brake) noexcept;

  [[nodiscard]] SafeStatePhase phase() const noexcept { return phase_; }
  [[nodiscard]] SafeStateGoal goal() const noexcept { return goal_; }
  /// The drive is disabled.
  [[nodiscard]] bool motorOff() const noexcept {
    return phase_ == SafeStatePhase::kHold || phase_ == SafeStatePhase::kVent;
  }
  [[nodiscard]] double torqueNm() const noexcept { return torque_nm_; }
  /// Motor torque change per period while ramping [N m].
  [[nodiscard]] double slewPerPeriodNm() const noexcept { return slew_nm_; }
  [[nodiscard]] std::uint64_t holdCycles() const noexcept { return hold_cycles_; }
  [[nodiscard]] std::uint64_t brakeCycles() const noexcept { return brake_max_cycles_; }

 private:
  void stepBrake(const BrakeDemand& brake) noexcept;
  void stepRamp() noexcept;

  SafeStateParams params_;
  double slew_nm_;
  std::uint64_t hold_cycles_;
  std::uint64_t brake_max_cycles_;
  std::uint64_t still_needed_cycles_;
  SafeStatePhase phase_ = SafeStatePhase::kHold;
  SafeStateGoal goal_ = SafeStateGoal::kVent;
  double torque_nm_ = 0.0;
  std::uint64_t held_cycles_ = 0;
  std::uint64_t braked_cycles_ = 0;
  std::uint64_t still_cycles_ = 0;
};

}  // namespace hybridarm::core
