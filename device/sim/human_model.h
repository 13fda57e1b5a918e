#pragma once
/// The patient's side of the interaction: no one, a relaxed (passive) arm, or an active patient
/// whose muscles track a target motion with a bounded PD law, an optional reaction delay and
/// weakness; and, for anyone in the device, a spasm: a muscle torque that rises within tens of
/// milliseconds at a given time and lasts a while. The torque is Qh of (14): applied by the
/// patient to the exoskeleton, positive towards increasing q. The named scenarios built from
/// these (cooperative, relaxed, resisting, spasm): docs/simulation.md "Simulated patients".
/// Units: rad, rad/s, N m, s. configure() and reset() allocate (not real-time); torque() and
/// record() are real-time safe, noexcept and allocation-free.

#include <cstddef>
#include <vector>

#include "core/analysis/imposed_motion.h"
#include "core/control/trajectory.h"

namespace hybridarm::device {

enum class HumanMode {
  kAbsent,         ///< nobody in the exoskeleton: Qh = 0
  kPassiveArm,     ///< relaxed arm: Qh = -b q' (its mass is in the exoskeleton_with_arm load)
  kActivePatient,  ///< muscles track the target: Qh = sat(Kp e + Kd e') - b q'
};

struct HumanParams {
  HumanMode mode = HumanMode::kAbsent;
  double passive_viscosity_nms_per_rad = 0.1;  ///< b, relaxed shoulder joint
  double stiffness_nm_per_rad = 300.0;         ///< Kp of the muscle torque
  double damping_nms_per_rad = 9.0;            ///< Kd of the muscle torque
  double max_torque_nm = 30.0;                 ///< saturation of the muscle torque
  double reaction_delay_s = 0.0;               ///< feedback delay, rounded to whole periods
  double weakness = 0.0;  ///< 0 full strength .. 1 none: the muscle torque times (1 - weakness)
  /// A spasm (any mode but kAbsent): spasm_torque_nm from spasm_start_s for spasm_duration_s,
  /// rising and falling with a smoothstep over spasm_rise_s. 0 N m: none.
  double spasm_torque_nm = 0.0;
  double spasm_start_s = 0.0;
  double spasm_duration_s = 0.0;
  double spasm_rise_s = 0.02;

  /// The spasm's torque at plant time t [N m]; 0 outside it.
  [[nodiscard]] double spasmTorqueNm(double t_s) const noexcept;
};

/// Target angle and rate of the active patient [rad, rad/s].
struct TargetPoint {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
};

enum class TargetKind {
  kHold,           ///< hold hold_angle_rad
  kHarmonicSweep,  ///< (6) of core::HarmonicSweep at plant time, with its exact derivative as rate
  kTrajectory,     ///< the controller's reference (core::TrajectorySpec), started at start_s
};

/// What the active patient tries to do; a value type so the real-time path never calls through a
/// type-erased function.
struct TargetMotion {
  TargetKind kind = TargetKind::kHold;
  double hold_angle_rad = 0.0;
  core::HarmonicSweep sweep;
  core::TrajectorySpec trajectory;
  double start_s = 0.0;  ///< kTrajectory: plant time of the trajectory's t = 0
  /// kTrajectory: the motion starts when the device does: start_s is set, by the plant, to the
  /// first period the motor drive is enabled plus lag_s (a patient who goes with the device, a
  /// reaction late). Until then the target is the trajectory's start at rest.
  bool start_with_device = false;
  double lag_s = 0.0;

  /// The target at plant time t. For the sweep, q is (6) as printed and q' its exact derivative
  /// qm cos(w t) (w + w' t), not (7): with w rising, (7) is not the rate of (6). A trajectory
  /// holds its starting point at rest before start_s.
  [[nodiscard]] TargetPoint at(double t_s) const noexcept;
};

class HumanModel {
 public:
  /// Sets the parameters; sizes the delay line for `period_s`. Throws std::invalid_argument for a
  /// negative or non-finite parameter (naming it) or a delay above 1 s.
  void configure(const HumanParams& params, double period_s);
  void setTarget(const TargetMotion& target) noexcept {
    target_ = target;
    if (target_.start_with_device) target_.start_s = kNotStarted;
  }
  /// The device drives from plant time t: a target that starts with the device starts now (plus
  /// its lag), once. Real-time safe.
  void deviceStarted(double t_s) noexcept {
    if (target_.start_with_device && target_.start_s == kNotStarted)
      target_.start_s = t_s + target_.lag_s;
  }
  /// Fills the delay line with a state at rest in q (call with the joint's initial state).
  void reset(double q_rad, double qd_rad_s) noexcept;
  /// Stores the state at the end of a control period for the delayed feedback.
  void record(double q_rad, double qd_rad_s) noexcept;

  /// Qh for the state (q, q') and the target point; with a delay, the feedback acts on the state
  /// `delay` periods ago while the passive viscosity acts on the present q'.
  [[nodiscard]] double torqueNm(double q_rad, double qd_rad_s,
                                const TargetPoint& target) const noexcept;

  [[nodiscard]] const HumanParams& params() const noexcept { return params_; }
  [[nodiscard]] const TargetMotion& target() const noexcept { return target_; }
  [[nodiscard]] std::size_t delayPeriods() const noexcept { return delay_periods_; }

 private:
  static constexpr double kNotStarted = 1.0e300;

  HumanParams params_;
  TargetMotion target_;
  std::size_t delay_periods_ = 0;
  std::vector<TargetPoint> history_;  // ring of (q, q') at period ends, delay_periods_ + 1 long
  std::size_t head_ = 0;              // index of the newest entry
};

}  // namespace hybridarm::device
