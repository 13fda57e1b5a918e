#include "core/safety/exchange_watchdog.h"

#include <cmath>

namespace hybridarm::core {
namespace {

bool bad(ExchangeStatus s) { return s == ExchangeStatus::kMissed || s == ExchangeStatus::kLate; }

void count(ExchangeStatus s, SupervisorCounters& c) {
  if (s == ExchangeStatus::kMissed) ++c.missed_exchanges;
  if (s == ExchangeStatus::kLate) ++c.late_exchanges;
}

}  // namespace

ExchangeWatchdog::ExchangeWatchdog(const WatchdogLimits& limits, double period_s) noexcept
    : limits_(limits), period_ns_(period_s * 1.0e9) {}

std::uint32_t ExchangeWatchdog::assess(const CycleInput& in,
                                       SupervisorCounters& counters) noexcept {
  std::uint32_t conditions = 0;
  if (in.read_status == ExchangeStatus::kFault || in.last_write_status == ExchangeStatus::kFault) {
    conditions |= faultBit(FaultCode::kDeviceLink);
  }
  count(in.read_status, counters);
  count(in.last_write_status, counters);
  if (bad(in.read_status) || bad(in.last_write_status)) {
    if (++bad_run_ >= limits_.max_bad_exchanges) conditions |= faultBit(FaultCode::kDeviceWatchdog);
  } else {
    bad_run_ = 0;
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
  if (skipped == 0) {
    overrun_run_ = 0;
    return 0;
  }
  counters.skipped_deadlines += skipped;
  ++overrun_run_;
  const bool too_long = skipped >= limits_.max_skipped_deadlines;
  return (too_long || overrun_run_ >= limits_.max_overrun_cycles)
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
