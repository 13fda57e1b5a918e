#include "core/control/trajectory.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {
namespace {

TrajectorySample holdAt(double q) { return {q, 0.0, 0.0, true}; }

/// The fade-in envelope a(t) = qm smoothstep(t / T) and its first two derivatives.
struct Envelope {
  double a, da, dda;
};

Envelope envelope(const TrajectorySpec& s, double t) {
  if (s.fade_in_s <= 0.0 || t >= s.fade_in_s) return {s.qm_rad, 0.0, 0.0};
  const double big_t = s.fade_in_s;
  const double x = t / big_t;
  return {s.qm_rad * x * x * (3.0 - 2.0 * x), s.qm_rad * 6.0 * x * (1.0 - x) / big_t,
          s.qm_rad * 6.0 * (1.0 - 2.0 * x) / (big_t * big_t)};
}

/// q0 + a(t) sin(phi(t)) with phi' = w, phi'' = dw: product rule, exact.
TrajectorySample modulated(const TrajectorySpec& s, double t, double phi, double w, double dw) {
  const Envelope e = envelope(s, t);
  const double sn = std::sin(phi);
  const double cs = std::cos(phi);
  return {s.q0_rad + e.a * sn, e.da * sn + e.a * w * cs,
          e.dda * sn + 2.0 * e.da * w * cs + e.a * (dw * cs - w * w * sn), false};
}

TrajectorySample harmonic(const TrajectorySpec& s, double t) {
  const double w = s.omega_start_rad_s;
  if (t >= s.duration_s) return holdAt(s.q0_rad + envelope(s, s.duration_s).a * std::sin(w * s.duration_s));
  return modulated(s, t, w * t, w, 0.0);
}

TrajectorySample sweep(const TrajectorySpec& s, double t) {
  const double big_t = s.duration_s;
  const double slope = (s.omega_end_rad_s - s.omega_start_rad_s) / big_t;  // d(omega)/dt
  const double tc = std::min(t, big_t);
  const double phi = s.omega_start_rad_s * tc + 0.5 * slope * tc * tc;
  if (t >= big_t) return holdAt(s.q0_rad + envelope(s, big_t).a * std::sin(phi));
  const double w = s.omega_start_rad_s + slope * t;  // instantaneous frequency phi'
  return modulated(s, t, phi, w, slope);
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
