#pragma once
/// The device watchdog and the cycle timing, from what the loop tells the handler: this cycle's
/// read status and the previous cycle's write status (kFault: link fault at once; kMissed or
/// kLate: counted, N in a row: watchdog fault), and the deadline the cycle was released for.
/// CycleInput has no overrun flag, so overruns are read from the gaps between successive
/// loop_time_ns: the loop releases the cycle after an overrun at the first deadline of its grid
/// after the overrun's end, so a gap of k periods means k - 1 skipped deadlines. N such cycles in
/// a row, one gap with at least M skipped deadlines, or a deadline that does not advance: fault.
/// Units ns, s. Real-time safe: noexcept, allocation-free; one owner thread; no throw.

#include <cstdint>

#include "core/rt/cycle_handler.h"
#include "core/safety/safety_limits.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

class ExchangeWatchdog {
 public:
  ExchangeWatchdog(const WatchdogLimits& limits, double period_s) noexcept;

  /// The faultBit()s of this cycle's exchange and timing conditions; adds to `counters`.
  [[nodiscard]] std::uint32_t assess(const CycleInput& in, SupervisorCounters& counters) noexcept;

 private:
  [[nodiscard]] std::uint32_t assessTiming(std::int64_t loop_time_ns,
                                           SupervisorCounters& counters) noexcept;

  WatchdogLimits limits_;
  double period_ns_;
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
