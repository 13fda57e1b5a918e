#include "core/safety/interaction_monitor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hybridarm::core {

// The estimate of Qh carries the noise of the model's acceleration term (up to 4 N m with a
// relaxed arm in robot in charge); a first-order low-pass at 40 Hz brings it to 1.5 N m at a lag
// of 4 ms (docs/safety.md).
InteractionMonitor::InteractionMonitor(const InteractionLimits& limits, double period_s) noexcept
    : limits_(limits),
      alpha_(1.0 - std::exp(-2.0 * std::numbers::pi * limits.filter_hz * period_s)),
      persist_cycles_(static_cast<std::uint64_t>(std::llround(limits.persist_s / period_s))) {}

InteractionAssessment InteractionMonitor::assess(const InteractionSample& sample,
                                                 bool running) noexcept {
  InteractionAssessment a;
  if (!running) {
    yielding_ = false;
    above_cycles_ = 0;
  }
  if (!sample.valid || !std::isfinite(sample.qh_estimate_nm)) {
    settle_left_ = kSettleCycles;  // the filter holds; the next valid samples settle the observer
  } else if (settle_left_ > 0) {
    --settle_left_;
  } else {
    filtered_nm_ += alpha_ * (sample.qh_estimate_nm - filtered_nm_);
    if (running && !sample.wall_acting) judge(sample, a);
  }
  a.filtered_nm = filtered_nm_;
  return a;
}

void InteractionMonitor::judge(const InteractionSample& sample, InteractionAssessment& a) noexcept {
  const double qh = std::abs(filtered_nm_);
  const double push = std::isfinite(sample.push_nm) ? std::abs(sample.push_nm) : 0.0;
  if (yielding_ || sample.tracking) a.stop = qh > limits_.stop_nm;
  if (!yielding_) {
    if (sample.tracking && std::max(qh, push) > limits_.yield_nm) {
      yielding_ = true;
      a.yield_now = true;
      above_cycles_ = 0;
      yield_torque_nm_ = std::max(qh, push);
    }
    return;
  }
  above_cycles_ = qh > limits_.yield_nm ? above_cycles_ + 1 : 0;
  if (above_cycles_ > persist_cycles_) a.stop = true;
}

void InteractionMonitor::release() noexcept {
  yielding_ = false;
  above_cycles_ = 0;
}

}  // namespace hybridarm::core
