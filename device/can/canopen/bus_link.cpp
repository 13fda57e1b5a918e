#include "device/can/canopen/bus_link.h"

namespace hybridarm::device::can {

bool BusLink::waitFor(std::int64_t timeout_ns, const std::function<bool(const CanFrame&)>& match,
                      CanFrame& out) {
  constexpr std::int64_t kStepNs = 1'000'000;
  io_error_ = false;
  const std::int64_t deadline = clock_.nowNs() + timeout_ns;
  for (;;) {
    if (peer_ != nullptr) peer_->service();
    const std::int64_t left = deadline - clock_.nowNs();
    const std::int64_t wait =
        clock_.simulated() ? 0 : (left < kStepNs ? (left > 0 ? left : 0) : kStepNs);
    CanFrame f;
    const CanReceiveResult r = channel_.receive(f, std::chrono::nanoseconds(wait));
    if (r == CanReceiveResult::kFrame) {
      if (tap_) tap_(f);
      if (match(f)) {
        out = f;
        return true;
      }
      if (observer_) observer_(f);
      continue;
    }
    if (r == CanReceiveResult::kError) {
      io_error_ = true;
      return false;
    }
    if (clock_.nowNs() >= deadline) return false;
    if (clock_.simulated()) clock_.advance(kStepNs);
  }
}

}  // namespace hybridarm::device::can
