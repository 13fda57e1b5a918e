#pragma once
/// The device watchdog and the cycle timing, from what the loop tells the handler: this cycle's
/// read status and the previous cycle's write status (kFault: link fault at once; kMissed or
/// kLate: counted, N in a row or more than K in any sliding window: watchdog fault), and the
/// deadline the cycle was released for. CycleInput has no overrun flag, so overruns are read from
/// the gaps between successive loop_time_ns: the loop releases the cycle after an overrun at the
/// first deadline of its grid after the overrun's end, so a gap of k periods means k - 1 skipped
/// deadlines. N such cycles in a row, more than K in any sliding window, one gap with at least M
/// skipped deadlines, or a deadline that does not advance: fault. The windows catch what a run in
/// a row does not: a miss every other cycle (#16).
/// Units ns, s. Real-time safe: noexcept, allocation-free; one owner thread; no throw.

#include <array>
#include <cstdint>

#include "core/rt/cycle_handler.h"
#include "core/safety/safety_limits.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

/// How many of the last `window` cycles were marked, in a fixed ring of bits (window at most
/// kMaxWatchdogWindowCycles). Real-time safe.
class WindowCounter {
 public:
  explicit WindowCounter(std::uint32_t window) noexcept;
  /// Adds this cycle's mark; returns the marks in the window that ends with it.
  std::uint32_t push(bool marked) noexcept;

 private:
  std::array<std::uint64_t, kMaxWatchdogWindowCycles / 64> bits_{};
  std::uint32_t window_;
  std::uint32_t head_ = 0;
  std::uint32_t count_ = 0;
};

class ExchangeWatchdog {
 public:
  /// The windows are limits.window_s at `period_s`, at most kMaxWatchdogWindowCycles periods.
  ExchangeWatchdog(const WatchdogLimits& limits, double period_s) noexcept;

  /// The faultBit()s of this cycle's exchange and timing conditions; adds to `counters`.
  [[nodiscard]] std::uint32_t assess(const CycleInput& in, SupervisorCounters& counters) noexcept;

 private:
  [[nodiscard]] std::uint32_t assessTiming(std::int64_t loop_time_ns,
                                           SupervisorCounters& counters) noexcept;

  WatchdogLimits limits_;
  double period_ns_;
  WindowCounter bad_window_;
  WindowCounter overrun_window_;
  std::uint32_t bad_run_ = 0;
  std::uint32_t overrun_run_ = 0;
  bool has_previous_ = false;
  std::int64_t previous_loop_time_ns_ = 0;
};

/// The motor drive's own state: DriveState::kFault is a fault at once (with the drive's error
/// code); a drive that delivers more than the peak torque plus a margin, or reports itself enabled
/// although the supervisor disabled it, for N cycles in a row, is not following its commands.
/// Units N m. Real-time safe: noexcept, allocation-free; one owner thread; no throw.
class DriveMonitor {
 public:
  DriveMonitor(double peak_nm, double margin_nm, std::uint32_t cycles) noexcept;

  /// The faultBit()s for this frame; `detail` gets the drive's error code on kDriveFault.
  /// `sent_enable`: the enable the supervisor sent last cycle.
  [[nodiscard]] std::uint32_t assess(const JointSensors& sensors, bool sent_enable,
                                     std::uint32_t& detail) noexcept;

 private:
  double limit_nm_;
  std::uint32_t cycles_;
  std::uint32_t run_ = 0;
};

}  // namespace hybridarm::core
