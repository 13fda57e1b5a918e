#pragma once
/// The patient's side of the interaction: no one, a relaxed (passive) arm, or an active patient
/// whose muscles track a target motion with a bounded PD law and an optional reaction delay. The
/// torque is Qh of (14): applied by the patient to the exoskeleton, positive towards increasing q.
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
  void setTarget(const TargetMotion& target) noexcept { target_ = target; }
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
  HumanParams params_;
  TargetMotion target_;
  std::size_t delay_periods_ = 0;
  std::vector<TargetPoint> history_;  // ring of (q, q') at period ends, delay_periods_ + 1 long
  std::size_t head_ = 0;              // index of the newest entry
};

}  // namespace hybridarm::device
