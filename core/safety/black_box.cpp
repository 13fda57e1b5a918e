#include "core/safety/black_box.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridarm::core {
namespace {

std::size_t cycles(double seconds, double period_s, const char* what, bool allow_zero) {
  if (!std::isfinite(period_s) || period_s <= 0.0)
    throw std::invalid_argument("BlackBox: period_s must be > 0");
  if (!std::isfinite(seconds) || seconds < 0.0 || (!allow_zero && seconds == 0.0) ||
      seconds > 600.0) {
    throw std::invalid_argument(std::string("BlackBox: ") + what + " must be in " +
                                (allow_zero ? "[0, 600] s" : "(0, 600] s"));
  }
  return static_cast<std::size_t>(std::ceil(seconds / period_s - 1e-9));
}

bool faultLatched(const SupervisorStatus& s) {
  const std::size_t n = std::min<std::size_t>(s.events_this_cycle, s.events.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (s.events[i].kind == SupervisorEventKind::kFaultLatched) return true;
  }
  return false;
}

}  // namespace

BlackBox::BlackBox(double period_s, double pre_trigger_s, double post_trigger_s)
    : post_cycles_(cycles(post_trigger_s, period_s, "post_trigger_s", true)) {
  slots_.resize(cycles(pre_trigger_s, period_s, "pre_trigger_s", false) + post_cycles_);
}

void BlackBox::record(const TelemetrySample& sample, const SupervisorStatus& status) noexcept {
  const Phase phase = phase_.load(std::memory_order_acquire);
  if (phase == Phase::kFrozen) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  BlackBoxRecord& slot = slots_[static_cast<std::size_t>(head_ % slots_.size())];
  slot.telemetry = sample;
  slot.supervisor = status;
  ++head_;
  if (phase == Phase::kRecording) {
    if (!faultLatched(status)) return;
    // This sample is the trigger's; post_cycles_ more follow it.
    trigger_ = {status.cycle, status.fault};
    post_left_ = post_cycles_;
    phase_.store(post_left_ == 0 ? Phase::kFrozen : Phase::kTriggered, std::memory_order_release);
    return;
  }
  if (--post_left_ == 0) phase_.store(Phase::kFrozen, std::memory_order_release);
}

void BlackBox::trigger(FaultCode fault, std::uint64_t cycle) noexcept {
  if (phase_.load(std::memory_order_relaxed) != Phase::kRecording) return;
  // The next record() is the trigger's sample, then post_cycles_ more.
  trigger_ = {cycle, fault};
  post_left_ = post_cycles_ + 1;
  phase_.store(Phase::kTriggered, std::memory_order_release);
}

bool BlackBox::frozen() const noexcept {
  return phase_.load(std::memory_order_acquire) == Phase::kFrozen;
}

bool BlackBox::copyOut(std::vector<BlackBoxRecord>& out, BlackBoxTrigger* trigger) const {
  if (!frozen()) return false;
  const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(head_, slots_.size()));
  std::vector<BlackBoxRecord> copy;
  copy.reserve(n);
  for (std::uint64_t i = head_ - n; i < head_; ++i)
    copy.push_back(slots_[static_cast<std::size_t>(i % slots_.size())]);
  out = std::move(copy);
  if (trigger != nullptr) *trigger = trigger_;
  return true;
}

void BlackBox::release() noexcept {
  if (!frozen()) return;
  head_ = 0;
  post_left_ = 0;
  trigger_ = {};
  phase_.store(Phase::kRecording, std::memory_order_release);
}

}  // namespace hybridarm::core
