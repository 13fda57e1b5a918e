#pragma once
/// Reference motions for the controller: hold, the paper's harmonic motion, its rising-frequency
/// sweep and point-to-point minimum-jerk moves. A value type evaluated at a time: real-time safe,
/// no allocation, no throw. Units: rad, rad/s, rad/s^2, s.

#include <cstdint>

namespace hybridarm::core {

enum class TrajectoryKind : std::uint8_t {
  kHold,         ///< q = q_from for ever
  kHarmonic,     ///< q = q0 + qm sin(w t), fixed w, for `duration_s` (+ `fade_out_s`)
  kSweep,        ///< q = q0 + qm sin(phi(t)), instantaneous frequency rising linearly w0 -> w1
  kMinimumJerk,  ///< q_from -> q_to over duration_s, 10 s^3 - 15 s^4 + 6 s^5
};

struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::kHold;
  double q0_rad = 0.0;             ///< centre (harmonic, sweep)
  double qm_rad = 0.0;             ///< amplitude (harmonic, sweep)
  double omega_start_rad_s = 1.0;  ///< sweep start; the harmonic's fixed frequency
  double omega_end_rad_s = 6.0;    ///< sweep end
  double duration_s = 5.0;         ///< harmonic/sweep length, min-jerk move time
  double q_from_rad = 0.0;         ///< hold position, min-jerk start
  double q_to_rad = 0.0;           ///< min-jerk end
  /// Harmonic/sweep: the amplitude rises from 0 to qm over this time with 10s^3 - 15s^4 + 6s^5,
  /// whose first two derivatives vanish at both ends, so the motion starts at rest instead of
  /// with q' = qm w0 and joins the plain motion with a continuous acceleration (0: no fade, as
  /// (6)).
  double fade_in_s = 0.0;
  /// Harmonic/sweep: after duration_s the motion goes on at its final frequency while the
  /// amplitude falls from qm to 0 over this time (1 - (10s^3 - 15s^4 + 6s^5), whose first two
  /// derivatives vanish at both ends), so it ends at q0 at rest with a continuous acceleration.
  /// 0: it stops dead where it is, a step of its velocity (up to qm w) to zero.
  double fade_out_s = 0.0;

  bool operator==(const TrajectorySpec&) const = default;
};

struct TrajectorySample {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double qdd_rad_s2 = 0.0;
  bool finished = false;  ///< past the end: the sample holds the final position at rest
};

/// Harmonic/sweep: fade in over one period of the start frequency and out over one period of the
/// final frequency, so that the motion starts and ends at q0 at rest (the UI's sessions). The
/// fade-out's own rate, at most 1.875 qm / T, stays below qm w_end at one period T = 2 pi / w_end.
void fadeOverOnePeriod(TrajectorySpec& spec) noexcept;

/// When a harmonic or sweep ends, fade-out included (the move time of a minimum-jerk move; 0 for
/// a hold).
[[nodiscard]] double trajectoryEndS(const TrajectorySpec& spec) noexcept;

/// The reference at time t since the trajectory started. The sweep's phase is the integral of the
/// instantaneous frequency, phi = w0 t + (w1 - w0) t^2 / (2 T), so its derivatives are exact; the
/// paper's (6) with w = t has instantaneous frequency 2t instead (docs/control.md).
TrajectorySample evaluateTrajectory(const TrajectorySpec& spec, double t_s) noexcept;

/// Minimum-jerk move from `from` to `to` at a peak speed of at most `speed_rad_s` (duration
/// 1.875 |to - from| / speed, at least min_duration_s).
TrajectorySpec minimumJerkMove(double from_rad, double to_rad, double speed_rad_s,
                               double min_duration_s);

}  // namespace hybridarm::core
