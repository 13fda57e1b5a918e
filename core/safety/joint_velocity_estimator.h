#pragma once
/// The supervisor's own joint-velocity estimate, independent of the controller's estimator
/// (defence in depth): the difference of successive joint-angle readings over the periods
/// between their frames, through a first-order low-pass. Units rad, rad/s, Hz, s.
/// Real-time safe: update() and reset() are noexcept and allocation-free; one owner thread. The
/// constructor throws std::invalid_argument for a cutoff not in (0, Nyquist) or a bad period.

#include <cstdint>

namespace hybridarm::core {

class JointVelocityEstimator {
 public:
  JointVelocityEstimator(double cutoff_hz, double period_s);

  /// Forgets the history; the next update() only takes its angle as the reference.
  void reset() noexcept;
  /// A new reading `periods` (>= 1) control periods after the previous one.
  void update(double q_rad, std::uint64_t periods) noexcept;
  /// Takes `q_rad` as the reference without a velocity sample (after an implausible reading).
  void rebase(double q_rad) noexcept;

  [[nodiscard]] double velocityRadS() const noexcept { return velocity_rad_s_; }
  /// At least one difference has been filtered since reset().
  [[nodiscard]] bool valid() const noexcept { return valid_; }

 private:
  double period_s_;
  double decay_per_period_;  // exp(-2 pi fc T): the filter's pole for one period
  double last_q_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
  bool has_reference_ = false;
  bool valid_ = false;
};

}  // namespace hybridarm::core
