#pragma once
/// A fixed-bin histogram of durations: wake-up latency and cycle compute time of the real-time
/// loop. 1 µs bins from 0 to 10 ms plus an overflow bin; exact min, max and mean beside them.
/// Percentiles are the lower edge of the bin that holds them, clamped to [min, max] (so a
/// percentile in the overflow bin reads as the max); resolution 1 µs. Values below zero (a wake
/// before the deadline, which an absolute sleep never gives) count in the first bin.
/// Units: ns. Thread: one writer thread calls record(); summary() from any thread at any time
/// (every field is a relaxed atomic: a summary taken while recording is a near-consistent
/// snapshot). reset() only while nobody records. record() is real-time safe: no allocation, no
/// lock, no syscall. The constructor allocates the bins once and may throw std::bad_alloc.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hybridarm::core {

/// Figures of one histogram [ns]. All zero while count == 0.
struct LatencySummary {
  std::uint64_t count = 0;
  std::int64_t min_ns = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t p999_ns = 0;  ///< 99.9th percentile
  std::int64_t max_ns = 0;
  double mean_ns = 0.0;
  std::uint64_t overflow_count = 0;  ///< values >= kLatencyHistogramRangeNs
};

inline constexpr std::int64_t kLatencyBinWidthNs = 1'000;
inline constexpr std::int64_t kLatencyHistogramRangeNs = 10'000'000;
inline constexpr std::size_t kLatencyBinCount =
    static_cast<std::size_t>(kLatencyHistogramRangeNs / kLatencyBinWidthNs);

class LatencyStats {
 public:
  LatencyStats();
  LatencyStats(const LatencyStats&) = delete;
  LatencyStats& operator=(const LatencyStats&) = delete;

  void record(std::int64_t value_ns) noexcept;
  [[nodiscard]] LatencySummary summary() const noexcept;
  /// The value at quantile q in [0, 1] under the rule above [ns]; 0 while empty.
  [[nodiscard]] std::int64_t percentileNs(double q) const noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept;
  void reset() noexcept;

 private:
  std::vector<std::atomic<std::uint64_t>> bins_;  // kLatencyBinCount + 1 (overflow)
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> min_ns_{0};
  std::atomic<std::int64_t> max_ns_{0};
  std::atomic<double> sum_ns_{0.0};
};

}  // namespace hybridarm::core
