#include "core/rt/latency_stats.h"

#include <gtest/gtest.h>

namespace hybridarm::core {
namespace {

TEST(LatencyStatsTest, EmptySummaryIsAllZero) {
  const LatencyStats stats;
  const LatencySummary s = stats.summary();
  EXPECT_EQ(s.count, 0U);
  EXPECT_EQ(s.min_ns, 0);
  EXPECT_EQ(s.max_ns, 0);
  EXPECT_EQ(s.p99_ns, 0);
  EXPECT_EQ(stats.percentileNs(0.5), 0);
}

TEST(LatencyStatsTest, PercentilesOfOneToOneThousandMicroseconds) {
  LatencyStats stats;
  for (int us = 1; us <= 1000; ++us) stats.record(us * 1'000);
  const LatencySummary s = stats.summary();
  EXPECT_EQ(s.count, 1000U);
  EXPECT_EQ(s.min_ns, 1'000);
  EXPECT_EQ(s.max_ns, 1'000'000);
  // Nearest rank: p50 is the 500th value (ceil(0.5 x 1000)), 500 µs; p99 the 990th; p99.9 the
  // 999th. Each lies at the lower edge of its 1 µs bin, so the bins give them exactly.
  EXPECT_EQ(s.p50_ns, 500'000);
  EXPECT_EQ(s.p99_ns, 990'000);
  EXPECT_EQ(s.p999_ns, 999'000);
  // mean = (1 + 1000) / 2 µs = 500.5 µs
  EXPECT_DOUBLE_EQ(s.mean_ns, 500'500.0);
  EXPECT_EQ(s.overflow_count, 0U);
}

TEST(LatencyStatsTest, PercentileIsTheBinLowerEdgeClampedToMinAndMax) {
  LatencyStats stats;
  // 10 values 12300..12840 ns, all in the 12 µs bin [12000, 13000): every percentile reads the
  // bin's lower edge 12000, clamped up to the exact min 12300.
  for (int i = 0; i < 10; ++i) stats.record(12'300 + 60 * i);
  EXPECT_EQ(stats.summary().min_ns, 12'300);
  EXPECT_EQ(stats.summary().max_ns, 12'840);
  EXPECT_EQ(stats.percentileNs(0.5), 12'300);
  EXPECT_EQ(stats.percentileNs(1.0), 12'300);
}

TEST(LatencyStatsTest, OverflowBinReportsTheExactMax) {
  LatencyStats stats;
  for (int i = 0; i < 999; ++i) stats.record(5'000);
  stats.record(50'000'000);  // 50 ms, past the 10 ms histogram
  const LatencySummary s = stats.summary();
  EXPECT_EQ(s.overflow_count, 1U);
  EXPECT_EQ(s.p99_ns, 5'000);                      // rank 990 of 1000
  EXPECT_EQ(s.p999_ns, 5'000);                     // rank 999
  EXPECT_EQ(stats.percentileNs(1.0), 50'000'000);  // rank 1000: the overflow bin gives the max
  EXPECT_EQ(s.max_ns, 50'000'000);
}

TEST(LatencyStatsTest, NegativeValuesCountInTheFirstBinAndKeepTheirMin) {
  LatencyStats stats;
  stats.record(-3'000);
  stats.record(2'500);
  EXPECT_EQ(stats.summary().min_ns, -3'000);
  EXPECT_EQ(stats.percentileNs(0.5), 0);  // rank 1 is in bin 0, lower edge 0, within [min, max]
  EXPECT_EQ(stats.percentileNs(0.5), stats.summary().p50_ns);
}

TEST(LatencyStatsTest, ResetForgetsEverything) {
  LatencyStats stats;
  stats.record(7'000);
  stats.reset();
  EXPECT_EQ(stats.count(), 0U);
  stats.record(3'000);
  EXPECT_EQ(stats.summary().min_ns, 3'000);
  EXPECT_EQ(stats.summary().max_ns, 3'000);
}

}  // namespace
}  // namespace hybridarm::core
