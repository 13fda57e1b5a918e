#include "core/safety/pneumatic_hold_monitor.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {
namespace {

/// Opening time of a bundle's valves this cycle; a pressure set-point node regulates itself and
/// is not judged here.
double activity(const BundleCommand& b, double period_s) noexcept {
  if (b.mode != BundleCommandMode::kValves) return 0.0;
  const double in = std::isfinite(b.inlet_opening) ? std::clamp(b.inlet_opening, 0.0, 1.0) : 0.0;
  const double ex =
      std::isfinite(b.exhaust_opening) ? std::clamp(b.exhaust_opening, 0.0, 1.0) : 0.0;
  return (in + ex) * period_s;
}

std::uint32_t cyclesOf(double seconds, double period_s) noexcept {
  return static_cast<std::uint32_t>(std::max(1.0, std::round(seconds / period_s)));
}

}  // namespace

PneumaticHoldMonitor::PneumaticHoldMonitor(const PneumaticHoldLimits& limits,
                                           double period_s) noexcept
    : limits_(limits),
      period_s_(period_s),
      settle_cycles_(cyclesOf(limits.settle_s, period_s)),
      window_cycles_(cyclesOf(limits.window_s, period_s)) {}

void PneumaticHoldMonitor::reset() noexcept {
  still_cycles_ = 0;
  cycles_ = 0;
  activity_[0] = activity_[1] = 0.0;
  over_[0] = over_[1] = 0;
}

std::uint32_t PneumaticHoldMonitor::assess(bool driving, double qd_rad_s,
                                           const JointCommand& command) noexcept {
  // Only a still joint under control says anything: any motion, or a stop, starts afresh.
  if (!driving || !std::isfinite(qd_rad_s) || std::abs(qd_rad_s) > limits_.still_velocity_rad_s) {
    reset();
    return 0;
  }
  // After a motion the low-frequency allocation keeps moving the set-points for a while.
  if (still_cycles_ < settle_cycles_) {
    ++still_cycles_;
    return 0;
  }
  activity_[0] += activity(command.bundle_a, period_s_);
  activity_[1] += activity(command.bundle_b, period_s_);
  if (++cycles_ < window_cycles_) return 0;
  std::uint32_t failed = 0;
  for (int i = 0; i < 2; ++i) {
    // A set-point change while still (the therapist's new co-contraction) moves the valves for
    // a fraction of one window; only activity that persists for `windows` windows is a fault.
    over_[i] = activity_[i] > limits_.max_valve_activity_s ? over_[i] + 1 : 0;
    activity_[i] = 0.0;
    if (failed == 0 && over_[i] >= limits_.windows) failed = static_cast<std::uint32_t>(i + 1);
  }
  cycles_ = 0;
  return failed;
}

}  // namespace hybridarm::core
