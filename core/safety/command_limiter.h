#pragma once
/// The supervisor's edits of the controller's joint command while Running, and the pressure
/// relief that applies in every state. Motor torque, in this order: the virtual walls (outward
/// torque scaled down across the wall, a spring with a soft onset and a damper pushing back), the
/// velocity limit (torque along the motion cut, a brake added), the joint torque limit, the motor
/// peak and the thermal foldback. Bundles: openings clamped to [0, 1], set-points to
/// [0, max - relief hysteresis], and in a wall zone the bundle that pulls outward may not be
/// inflated. Joint torques become motor torques through the paper's (16) Qm = Qe C / n, with C
/// chosen by the power-flow direction (core/model/drive_train.h). Units: rad, rad/s, N m at the
/// motor axis unless a name says joint, kPa gauge. Real-time safe: noexcept, allocation-free; one
/// owner thread; no throw.

#include <array>
#include <cstdint>

#include "core/model/drive_train.h"
#include "core/plant/plant.h"
#include "core/safety/safety_limits.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

/// What the limiter needs of the joint this cycle: the last plausible readings, the supervisor's
/// velocity estimate [rad, rad/s, kPa].
struct JointSnapshot {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
};

/// The controller's command is finite and its bundle modes are known. A false makes a fault.
[[nodiscard]] bool commandWellFormed(const JointCommand& cmd) noexcept;

class CommandLimiter {
 public:
  CommandLimiter(const SafetyLimits& limits, const DriveTrainParams& drive) noexcept;

  /// Running begins at angle q. A joint that starts inside a wall zone is not pushed out of it:
  /// that wall stands at the start angle and ratchets back to the soft limit as the joint leaves.
  void beginRunning(double q_rad) noexcept;

  /// Edits a well-formed Running command in place. `motor_limit_nm` is the thermal budget's
  /// present limit (peak, or nominal while folded back). Returns the limitBit()s that acted.
  std::uint32_t limit(const JointSnapshot& s, double motor_limit_nm, JointCommand& cmd) noexcept;

  /// Every state: a bundle whose measured pressure is above its maximum gets its inlet closed and
  /// its exhaust opened until it is below max - hysteresis. Non-finite readings are ignored (the
  /// sensor fault acts). Returns the limitBit()s that acted.
  std::uint32_t relieve(double pa_kpa, double pb_kpa, JointCommand& cmd) noexcept;

  /// The safe state's brake: a joint damper -damping qd, saturated at the joint torque limit,
  /// as a motor torque through (16) and the motor limits [N m].
  [[nodiscard]] double brakeTorque(double qd_rad_s, double damping_nms_per_rad,
                                   double motor_limit_nm) const noexcept;

  /// The motor torque that puts `joint_torque_nm` on the joint moving at qd, by (16).
  [[nodiscard]] double motorTorqueFor(double joint_torque_nm, double qd_rad_s) const noexcept;

 private:
  [[nodiscard]] std::uint32_t limitWalls(const JointSnapshot& s, double& tau_nm) noexcept;
  [[nodiscard]] std::uint32_t limitVelocity(const JointSnapshot& s, double& tau_nm) const noexcept;
  [[nodiscard]] std::uint32_t limitTorque(const JointSnapshot& s, double motor_limit_nm,
                                          double& tau_nm) const noexcept;
  [[nodiscard]] std::uint32_t limitBundles(const JointSnapshot& s,
                                           JointCommand& cmd) const noexcept;

  RangeLimits range_;
  VelocityLimits velocity_;
  TorqueLimits torque_;
  PressureLimits pressure_;
  double gear_ratio_;
  double efficiency_;
  double wall_lo_rad_;  // where the lower wall's spring starts: soft_min, or the start angle
  double wall_hi_rad_;
  std::array<bool, 2> relieving_{false, false};
};

}  // namespace hybridarm::core
