#include "core/control/trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hybridarm::core {
namespace {

TrajectorySample holdAt(double q) { return {q, 0.0, 0.0, true}; }

/// An amplitude envelope and its first two time derivatives.
struct Envelope {
  double a, da, dda;
};

/// s(x) = 10x^3 - 15x^4 + 6x^5 and its first two derivatives in x: from 0 at x = 0 to 1 at x = 1,
/// both derivatives zero at both ends (the minimum-jerk profile).
Envelope smootherStep(double x) {
  const double x2 = x * x;
  return {x2 * x * (10.0 - 15.0 * x + 6.0 * x2), 30.0 * x2 * (1.0 - x) * (1.0 - x),
          60.0 * x * (1.0 - x) * (1.0 - 2.0 * x)};
}

/// The fade-in envelope a(t) = qm s(t / T): it joins the plain motion with a' = a'' = 0.
Envelope envelope(const TrajectorySpec& s, double t) {
  if (s.fade_in_s <= 0.0 || t >= s.fade_in_s) return {s.qm_rad, 0.0, 0.0};
  const double big_t = s.fade_in_s;
  const Envelope e = smootherStep(t / big_t);
  return {s.qm_rad * e.a, s.qm_rad * e.da / big_t, s.qm_rad * e.dda / (big_t * big_t)};
}

/// The fade-out envelope after the motion's end, tau = t - duration in [0, fade_out_s):
/// a = a_end (1 - s(tau / T)), a_end the amplitude at the end (qm once faded in). It leaves the
/// plain motion with a' = a'' = 0 and reaches 0 the same way, at whatever phase the motion ends.
Envelope fadeOut(const TrajectorySpec& s, double tau) {
  const double a_end = envelope(s, s.duration_s).a;
  const double big_t = s.fade_out_s;
  const Envelope e = smootherStep(tau / big_t);
  return {a_end * (1.0 - e.a), -a_end * e.da / big_t, -a_end * e.dda / (big_t * big_t)};
}

/// q0 + a sin(phi) with phi' = w, phi'' = dw and the envelope e: product rule, exact.
TrajectorySample modulated(const TrajectorySpec& s, const Envelope& e, double phi, double w,
                           double dw) {
  const double sn = std::sin(phi);
  const double cs = std::cos(phi);
  return {s.q0_rad + e.a * sn, e.da * sn + e.a * w * cs,
          e.dda * sn + 2.0 * e.da * w * cs + e.a * (dw * cs - w * w * sn), false};
}

TrajectorySample modulated(const TrajectorySpec& s, double t, double phi, double w, double dw) {
  return modulated(s, envelope(s, t), phi, w, dw);
}

/// Past the motion's end (t >= duration): the fade-out at the final frequency w_end from the
/// phase phi_end, then the final position at rest (q0 once faded out).
TrajectorySample ending(const TrajectorySpec& s, double t, double phi_end, double w_end) {
  if (s.fade_out_s <= 0.0)
    return holdAt(s.q0_rad + envelope(s, s.duration_s).a * std::sin(phi_end));
  const double tau = t - s.duration_s;
  if (tau >= s.fade_out_s) return holdAt(s.q0_rad);
  return modulated(s, fadeOut(s, tau), phi_end + w_end * tau, w_end, 0.0);
}

TrajectorySample harmonic(const TrajectorySpec& s, double t) {
  const double w = s.omega_start_rad_s;
  if (t >= s.duration_s) return ending(s, t, w * s.duration_s, w);
  return modulated(s, t, w * t, w, 0.0);
}

TrajectorySample sweep(const TrajectorySpec& s, double t) {
  const double big_t = s.duration_s;
  const double slope = (s.omega_end_rad_s - s.omega_start_rad_s) / big_t;  // d(omega)/dt
  const double tc = std::min(t, big_t);
  const double phi = s.omega_start_rad_s * tc + 0.5 * slope * tc * tc;
  if (t >= big_t) return ending(s, t, phi, s.omega_end_rad_s);
  const double w = s.omega_start_rad_s + slope * t;  // instantaneous frequency phi'
  return modulated(s, t, phi, w, slope);
}

TrajectorySample minimumJerk(const TrajectorySpec& s, double t) {
  if (t >= s.duration_s) return holdAt(s.q_to_rad);
  const double big_t = s.duration_s;
  const double dq = s.q_to_rad - s.q_from_rad;
  const Envelope e = smootherStep(std::max(0.0, t) / big_t);
  return {s.q_from_rad + dq * e.a, dq * e.da / big_t, dq * e.dda / (big_t * big_t), false};
}

}  // namespace

TrajectorySample evaluateTrajectory(const TrajectorySpec& spec, double t_s) noexcept {
  switch (spec.kind) {
    case TrajectoryKind::kHold:
      return {spec.q_from_rad, 0.0, 0.0, false};
    case TrajectoryKind::kHarmonic:
      return harmonic(spec, std::max(0.0, t_s));
    case TrajectoryKind::kSweep:
      return sweep(spec, std::max(0.0, t_s));
    case TrajectoryKind::kMinimumJerk:
      return minimumJerk(spec, t_s);
  }
  return holdAt(spec.q_from_rad);
}

void fadeOverOnePeriod(TrajectorySpec& spec) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double w_end =
      spec.kind == TrajectoryKind::kSweep ? spec.omega_end_rad_s : spec.omega_start_rad_s;
  spec.fade_in_s = spec.omega_start_rad_s > 0.0 ? kTwoPi / spec.omega_start_rad_s : 0.0;
  spec.fade_out_s = w_end > 0.0 ? kTwoPi / w_end : 0.0;
}

double trajectoryEndS(const TrajectorySpec& spec) noexcept {
  switch (spec.kind) {
    case TrajectoryKind::kHold:
      return 0.0;
    case TrajectoryKind::kHarmonic:
    case TrajectoryKind::kSweep:
      return spec.duration_s + std::max(spec.fade_out_s, 0.0);
    case TrajectoryKind::kMinimumJerk:
      return spec.duration_s;
  }
  return 0.0;
}

TrajectorySpec minimumJerkMove(double from_rad, double to_rad, double speed_rad_s,
                               double min_duration_s) {
  TrajectorySpec s;
  s.kind = TrajectoryKind::kMinimumJerk;
  s.q_from_rad = from_rad;
  s.q_to_rad = to_rad;
  // The minimum-jerk profile peaks at 1.875 times its mean speed.
  s.duration_s = std::max(min_duration_s, 1.875 * std::abs(to_rad - from_rad) / speed_rad_s);
  return s;
}

}  // namespace hybridarm::core
