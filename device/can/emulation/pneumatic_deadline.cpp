#include "device/can/emulation/pneumatic_deadline.h"

namespace hybridarm::device::can {

void PneumaticDeadline::restart() noexcept {
  armed_ = false;
  state_ = PneumaticWatchdog::kCommanded;
}

void PneumaticDeadline::onRpdo(std::int64_t now_ns) noexcept {
  last_rpdo_ns_ = now_ns;
  armed_ = true;
  state_ = PneumaticWatchdog::kCommanded;
}

void PneumaticDeadline::check(std::int64_t now_ns, std::uint32_t deadline_ms,
                              std::uint32_t hold_ms) noexcept {
  if (deadline_ms == 0 || !armed_) return;
  const std::int64_t silent_ns = now_ns - last_rpdo_ns_;
  const std::int64_t deadline_ns = static_cast<std::int64_t>(deadline_ms) * 1'000'000;
  if (state_ == PneumaticWatchdog::kCommanded && silent_ns > deadline_ns) {
    state_ = PneumaticWatchdog::kHolding;
    closed_ns_ = now_ns;
  }
  const std::int64_t hold_ns = static_cast<std::int64_t>(hold_ms) * 1'000'000;
  if (state_ == PneumaticWatchdog::kHolding && silent_ns > deadline_ns + hold_ns) {
    state_ = PneumaticWatchdog::kVenting;
    vent_ns_ = now_ns;
  }
}

PneumaticDeadline::Openings PneumaticDeadline::apply(const Openings& commanded,
                                                     std::int64_t vent_opening) const noexcept {
  switch (state_) {
    case PneumaticWatchdog::kCommanded:
      return commanded;
    case PneumaticWatchdog::kHolding:
      return {0, 0, 0, 0};
    case PneumaticWatchdog::kVenting:
      return {0, vent_opening, 0, vent_opening};
  }
  return {0, 0, 0, 0};
}

}  // namespace hybridarm::device::can
