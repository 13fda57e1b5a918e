#include "core/rt/latency_stats.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {

namespace {

constexpr std::size_t kOverflowBin = kLatencyBinCount;

// Single writer: a load and a store are enough, and avoid the locked instruction of fetch_add on
// the real-time path.
template <typename A, typename V>
void relaxedAdd(A& atomic, V delta) noexcept {
  atomic.store(atomic.load(std::memory_order_relaxed) + delta, std::memory_order_relaxed);
}

}  // namespace

LatencyStats::LatencyStats() : bins_(kLatencyBinCount + 1) { reset(); }

void LatencyStats::record(std::int64_t value_ns) noexcept {
  const std::size_t bin = value_ns <= 0 ? 0
                          : value_ns >= kLatencyHistogramRangeNs
                              ? kOverflowBin
                              : static_cast<std::size_t>(value_ns / kLatencyBinWidthNs);
  relaxedAdd(bins_[bin], std::uint64_t{1});
  const std::uint64_t n = count_.load(std::memory_order_relaxed);
  if (n == 0 || value_ns < min_ns_.load(std::memory_order_relaxed)) {
    min_ns_.store(value_ns, std::memory_order_relaxed);
  }
  if (n == 0 || value_ns > max_ns_.load(std::memory_order_relaxed)) {
    max_ns_.store(value_ns, std::memory_order_relaxed);
  }
  relaxedAdd(sum_ns_, static_cast<double>(value_ns));
  count_.store(n + 1, std::memory_order_relaxed);
}

std::uint64_t LatencyStats::count() const noexcept {
  return count_.load(std::memory_order_relaxed);
}

std::int64_t LatencyStats::percentileNs(double q) const noexcept {
  // Sum the bins rather than trusting count_: while recording, the two may differ by one value.
  std::uint64_t total = 0;
  for (std::size_t i = 0; i <= kOverflowBin; ++i) total += bins_[i].load(std::memory_order_relaxed);
  if (total == 0) return 0;
  // Nearest-rank definition: the smallest value with at least ceil(q n) values at or below it.
  const double clamped_q = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(clamped_q * static_cast<double>(total))));
  const std::int64_t lo = min_ns_.load(std::memory_order_relaxed);
  const std::int64_t hi = max_ns_.load(std::memory_order_relaxed);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kOverflowBin; ++i) {
    cumulative += bins_[i].load(std::memory_order_relaxed);
    if (cumulative >= rank) {
      return std::clamp(static_cast<std::int64_t>(i) * kLatencyBinWidthNs, lo, hi);
    }
  }
  return hi;
}

LatencySummary LatencyStats::summary() const noexcept {
  LatencySummary s;
  s.count = count_.load(std::memory_order_relaxed);
  if (s.count == 0) return s;
  s.min_ns = min_ns_.load(std::memory_order_relaxed);
  s.max_ns = max_ns_.load(std::memory_order_relaxed);
  s.mean_ns = sum_ns_.load(std::memory_order_relaxed) / static_cast<double>(s.count);
  s.p50_ns = percentileNs(0.50);
  s.p99_ns = percentileNs(0.99);
  s.p999_ns = percentileNs(0.999);
  s.overflow_count = bins_[kOverflowBin].load(std::memory_order_relaxed);
  return s;
}

void LatencyStats::reset() noexcept {
  for (std::size_t i = 0; i <= kOverflowBin; ++i) bins_[i].store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  min_ns_.store(0, std::memory_order_relaxed);
  max_ns_.store(0, std::memory_order_relaxed);
  sum_ns_.store(0.0, std::memory_order_relaxed);
}

}  // namespace hybridarm::core
