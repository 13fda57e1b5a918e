#include "core/control/trajectory.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {
namespace {

TrajectorySample holdAt(double q) { return {q, 0.0, 0.0, true}; }

TrajectorySample harmonic(const TrajectorySpec& s, double t) {
  if (t >= s.duration_s) return holdAt(s.q0_rad + s.qm_rad * std::sin(s.omega_start_rad_s * s.duration_s));
  const double w = s.omega_start_rad_s;
  return {s.q0_rad + s.qm_rad * std::sin(w * t), s.qm_rad * w * std::cos(w * t),
          -s.qm_rad * w * w * std::sin(w * t), false};
}

TrajectorySample sweep(const TrajectorySpec& s, double t) {
  const double big_t = s.duration_s;
  const double slope = (s.omega_end_rad_s - s.omega_start_rad_s) / big_t;  // d(omega)/dt
  const double tc = std::min(t, big_t);
  const double phi = s.omega_start_rad_s * tc + 0.5 * slope * tc * tc;
  if (t >= big_t) return holdAt(s.q0_rad + s.qm_rad * std::sin(phi));
  const double w = s.omega_start_rad_s + slope * t;  // instantaneous frequency phi'
  return {s.q0_rad + s.qm_rad * std::sin(phi), s.qm_rad * w * std::cos(phi),
          s.qm_rad * (slope * std::cos(phi) - w * w * std::sin(phi)), false};
}

TrajectorySample minimumJerk(const TrajectorySpec& s, double t) {
  if (t >= s.duration_s) return holdAt(s.q_to_rad);
  const double big_t = s.duration_s;
  const double x = std::max(0.0, t) / big_t;
  const double dq = s.q_to_rad - s.q_from_rad;
  const double x2 = x * x;
  const double x3 = x2 * x;
  return {s.q_from_rad + dq * (10.0 * x3 - 15.0 * x3 * x + 6.0 * x3 * x2),
          dq * (30.0 * x2 - 60.0 * x3 + 30.0 * x3 * x) / big_t,
          dq * (60.0 * x - 180.0 * x2 + 120.0 * x3) / (big_t * big_t), false};
}

}  // namespace

TrajectorySample evaluateTrajectory(const TrajectorySpec& spec, double t_s) noexcept {
  switch (spec.kind) {
    case TrajectoryKind::kHold: return {spec.q_from_rad, 0.0, 0.0, false};
    case TrajectoryKind::kHarmonic: return harmonic(spec, std::max(0.0, t_s));
    case TrajectoryKind::kSweep: return sweep(spec, std::max(0.0, t_s));
    case TrajectoryKind::kMinimumJerk: return minimumJerk(spec, t_s);
  }
  return holdAt(spec.q_from_rad);
}

TrajectorySpec minimumJerkMove(double from_rad, double to_rad, double speed_rad_s, double min_duration_s) {
  TrajectorySpec s;
  s.kind = TrajectoryKind::kMinimumJerk;
  s.q_from_rad = from_rad;
  s.q_to_rad = to_rad;
  // The minimum-jerk profile peaks at 1.875 times its mean speed.
  s.duration_s = std::max(min_duration_s, 1.875 * std::abs(to_rad - from_rad) / speed_rad_s);
  return s;
}

}  // namespace hybridarm::core
