#include "core/safety/exchange_watchdog.h"

#include <cmath>

namespace hybridarm::core {
namespace {

bool bad(ExchangeStatus s) { return s == ExchangeStatus::kMissed || s == ExchangeStatus::kLate; }

void count(ExchangeStatus s, SupervisorCounters& c) {
  if (s == ExchangeStatus::kMissed) ++c.missed_exchanges;
  if (s == ExchangeStatus::kLate) ++c.late_exchanges;
}

std::uint32_t windowCycles(double window_s, double period_s) noexcept {
  const double cycles = std::round(window_s / period_s);
  if (!(cycles >= 1.0)) return 1;
  return cycles >= kMaxWatchdogWindowCycles ? kMaxWatchdogWindowCycles
                                            : static_cast<std::uint32_t>(cycles);
}

}  // namespace

WindowCounter::WindowCounter(std::uint32_t window) noexcept
    : window_(window < 1
                  ? 1
                  : (window > kMaxWatchdogWindowCycles ? kMaxWatchdogWindowCycles : window)) {}

std::uint32_t WindowCounter::push(bool marked) noexcept {
  // head_ is the slot of the oldest mark in the window, which this cycle's mark replaces.
  std::uint64_t& word = bits_[head_ / 64];
  const std::uint64_t bit = std::uint64_t{1} << (head_ % 64);
  if ((word & bit) != 0) --count_;
  if (marked) {
    word |= bit;
    ++count_;
  } else {
    word &= ~bit;
  }
  head_ = head_ + 1 == window_ ? 0 : head_ + 1;
  return count_;
}

ExchangeWatchdog::ExchangeWatchdog(const WatchdogLimits& limits, double period_s) noexcept
    : limits_(limits),
      period_ns_(period_s * 1.0e9),
      bad_window_(windowCycles(limits.window_s, period_s)),
      overrun_window_(windowCycles(limits.window_s, period_s)) {}

std::uint32_t ExchangeWatchdog::assess(const CycleInput& in,
                                       SupervisorCounters& counters) noexcept {
  std::uint32_t conditions = 0;
  if (in.read_status == ExchangeStatus::kFault || in.last_write_status == ExchangeStatus::kFault) {
    conditions |= faultBit(FaultCode::kDeviceLink);
  }
  count(in.read_status, counters);
  count(in.last_write_status, counters);
  const bool bad_now = bad(in.read_status) || bad(in.last_write_status);
  if (bad_now) {
    if (++bad_run_ >= limits_.max_bad_exchanges) conditions |= faultBit(FaultCode::kDeviceWatchdog);
  } else {
    bad_run_ = 0;
  }
  if (bad_window_.push(bad_now) > limits_.max_bad_in_window) {
    conditions |= faultBit(FaultCode::kDeviceWatchdog);
  }
  return conditions | assessTiming(in.loop_time_ns, counters);
}

std::uint32_t ExchangeWatchdog::assessTiming(std::int64_t loop_time_ns,
                                             SupervisorCounters& counters) noexcept {
  const bool first = !has_previous_;
  const std::int64_t gap_ns = loop_time_ns - previous_loop_time_ns_;
  has_previous_ = true;
  previous_loop_time_ns_ = loop_time_ns;
  if (first) return 0;
  if (gap_ns <= 0) return faultBit(FaultCode::kCycleTiming);
  // The loop's deadlines lie on a grid of whole periods; rounding absorbs a period in ns that is
  // not an integer.
  const auto periods = std::llround(static_cast<double>(gap_ns) / period_ns_);
  const auto skipped = static_cast<std::uint64_t>(periods > 1 ? periods - 1 : 0);
  const bool too_many = overrun_window_.push(skipped > 0) > limits_.max_overruns_in_window;
  if (skipped == 0) {
    overrun_run_ = 0;
    return too_many ? faultBit(FaultCode::kCycleTiming) : 0U;
  }
  counters.skipped_deadlines += skipped;
  ++overrun_run_;
  const bool too_long = skipped >= limits_.max_skipped_deadlines;
  return (too_long || too_many || overrun_run_ >= limits_.max_overrun_cycles)
             ? faultBit(FaultCode::kCycleTiming)
             : 0U;
}

DriveMonitor::DriveMonitor(double peak_nm, double margin_nm, std::uint32_t cycles) noexcept
    : limit_nm_(peak_nm + margin_nm), cycles_(cycles) {}

std::uint32_t DriveMonitor::assess(const JointSensors& s, bool sent_enable,
                                   std::uint32_t& detail) noexcept {
  std::uint32_t conditions = 0;
  if (s.drive_state == DriveState::kFault) {
    conditions |= faultBit(FaultCode::kDriveFault);
    detail = s.drive_error_code;
  }
  const bool over =
      std::isfinite(s.motor_torque_actual_nm) && std::abs(s.motor_torque_actual_nm) > limit_nm_;
  const bool unbidden = s.drive_state == DriveState::kEnabled && !sent_enable;
  run_ = (over || unbidden) ? run_ + 1 : 0;
  if (run_ >= cycles_) conditions |= faultBit(FaultCode::kDriveNotFollowing);
  return conditions;
}

}  // namespace hybridarm::core
