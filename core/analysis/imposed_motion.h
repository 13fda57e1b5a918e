#pragma once
/// The imposed harmonic motion of the paper's section 4, equations (6)-(8), with the frequency
/// rising uniformly over the run. Units: rad, rad/s, rad/s^2, s. Pure, no throw.

#include "core/model/joint_model.h"

namespace hybridarm::core {

struct HarmonicSweep {
  double q0_rad = 0.0;     ///< q0, centre of the motion
  double qm_rad = 0.0;     ///< qm, amplitude
  double t_start_s = 1.0;  ///< the paper: t = [1 .. 6] s
  double t_end_s = 6.0;
  double omega_start_rad_s = 1.0;  ///< the paper: omega = [1 .. 6] rad/s
  double omega_end_rad_s = 6.0;

  /// Uniform frequency variation: omega(t) = w0 + (w1 - w0)(t - t0)/(t1 - t0); the paper's
  /// defaults give omega(t) = t.
  [[nodiscard]] double omega(double t_s) const;

  /// (6) q = qm sin(wt) + q0, (7) q' = qm w cos(wt), (8) q'' = -w^2 (q - q0), exactly as printed.
  /// With w rising over time, (7) and (8) are not the exact time derivatives of (6): PAPER.md fixes
  /// the printed form (docs/model.md quantifies the difference).
  [[nodiscard]] JointKinematics at(double t_s) const;

  /// The bundles' mounting used by the paper's simulations: q_max = q0 + qm, q_min = q0 - qm.
  [[nodiscard]] BundleMounting paperMounting() const { return {q0_rad - qm_rad, q0_rad + qm_rad}; }
};

}  // namespace hybridarm::core
