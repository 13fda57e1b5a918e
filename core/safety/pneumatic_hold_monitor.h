#pragma once
/// Rule 16, a bundle that does not hold its pressure (a leak, or a valve that does not close):
/// while the joint stands still the bundles' volumes do not change, so once the low-frequency
/// allocation and the pressure loop have settled both valves of each bundle rest closed (the
/// loop's deadband) and the air in it stays. A leak makes the loop refill the bundle again and
/// again; a valve stuck open makes the loop work the other valve against it. Both show as valve
/// activity, the integral of inlet + exhaust opening over time, that does not die out while the
/// joint is still. Measured on the emulated CAN nodes, robot in charge holding the arm
/// (docs/safety.md rule 16): a healthy hold 0.0002 s per second, a leak of 1 % of the exhaust's
/// conductance 0.008 s/s, a valve stuck 20 % open 0.15 to 0.26 s/s.
/// Not covered: a moving joint (volumes change and the loop works anyway), the first settle_s of
/// stillness after a motion, a valve stuck closed during a hold (it holds, which is safe; it
/// shows as tracking error once the valve is needed).
/// Thread: the real-time thread; no allocation, no throw.

#include <cstdint>

#include "core/plant/plant.h"
#include "core/safety/safety_limits.h"

namespace hybridarm::core {

class PneumaticHoldMonitor {
 public:
  PneumaticHoldMonitor(const PneumaticHoldLimits& limits, double period_s) noexcept;

  /// One cycle: `driving` when the controller drives (and the frame is fresh), `qd_rad_s` the
  /// joint's velocity estimate, `command` the joint's command as it was sent last cycle. Judged
  /// only while driving and still (|qd| at most limits.still_velocity_rad_s) for longer than
  /// settle_s; otherwise it starts afresh. Returns 0, or the bundle (1 = a, 2 = b) whose activity
  /// stayed above the limit for `windows` windows in a row.
  std::uint32_t assess(bool driving, double qd_rad_s, const JointCommand& command) noexcept;
  void reset() noexcept;

 private:
  PneumaticHoldLimits limits_;
  double period_s_;
  std::uint32_t settle_cycles_;
  std::uint32_t window_cycles_;
  std::uint32_t still_cycles_ = 0;
  std::uint32_t cycles_ = 0;
  double activity_[2] = {0.0, 0.0};
  std::uint32_t over_[2] = {0, 0};
};

}  // namespace hybridarm::core
