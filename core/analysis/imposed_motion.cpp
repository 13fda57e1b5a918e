#include "core/analysis/imposed_motion.h"

#include <cmath>

namespace hybridarm::core {

double HarmonicSweep::omega(double t_s) const {
  return omega_start_rad_s +
         (omega_end_rad_s - omega_start_rad_s) * (t_s - t_start_s) / (t_end_s - t_start_s);
}

JointKinematics HarmonicSweep::at(double t_s) const {
  const double w = omega(t_s);
  JointKinematics k;
  k.q_rad = qm_rad * std::sin(w * t_s) + q0_rad;  // (6)
  k.qd_rad_s = qm_rad * w * std::cos(w * t_s);    // (7)
  k.qdd_rad_s2 = -w * w * (k.q_rad - q0_rad);     // (8)
  return k;
}

}  // namespace hybridarm::core
