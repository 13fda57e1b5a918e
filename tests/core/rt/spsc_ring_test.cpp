#include "core/rt/spsc_ring.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hybridarm::core {
namespace {

TEST(SpscRingTest, RejectsCapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(3), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1000), std::invalid_argument);
  EXPECT_EQ(SpscRing<int>(1).capacity(), 1U);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024U);
}

TEST(SpscRingTest, NextPowerOfTwoRoundsUp) {
  EXPECT_EQ(nextPowerOfTwo(0), 1U);
  EXPECT_EQ(nextPowerOfTwo(1), 1U);
  EXPECT_EQ(nextPowerOfTwo(2000), 2048U);  // 2 s at 1 kHz
  EXPECT_EQ(nextPowerOfTwo(2048), 2048U);
}

TEST(SpscRingTest, FillsToCapacityThenDropsTheNewItemAndCountsIt) {
  SpscRing<int> ring(8);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_EQ(ring.sizeApprox(), 8U);
  EXPECT_FALSE(ring.push(100));
  EXPECT_FALSE(ring.push(101));
  EXPECT_EQ(ring.dropped(), 2U);
  EXPECT_EQ(ring.pushed(), 8U);
  // The oldest items survive: the drop is of the new item, never an overwrite.
  int value = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(ring.pop(value));
    EXPECT_EQ(value, i);
  }
  EXPECT_FALSE(ring.pop(value));
  EXPECT_EQ(value, 7);  // untouched by the failed pop
}

TEST(SpscRingTest, WrapsAroundKeepingOrder) {
  SpscRing<std::uint64_t> ring(4);
  std::uint64_t next_in = 0;
  std::uint64_t next_out = 0;
  // 3 in, 2 out per round: the indices cross the end of the slots many times.
  for (int round = 0; round < 50; ++round) {
    for (int i = 0; i < 3; ++i) {
      if (ring.push(next_in)) ++next_in;
    }
    for (int i = 0; i < 2; ++i) {
      std::uint64_t v = 0;
      ASSERT_TRUE(ring.pop(v));
      EXPECT_EQ(v, next_out++);
    }
  }
  std::uint64_t v = 0;
  while (ring.pop(v)) EXPECT_EQ(v, next_out++);
  EXPECT_EQ(next_out, next_in);
  EXPECT_EQ(next_in + ring.dropped(), 150U);
}

TEST(SpscRingTest, PopBatchTakesTheOldestInOrderUpToTheSpan) {
  SpscRing<int> ring(16);
  std::array<int, 5> out{};
  EXPECT_EQ(ring.popBatch(out), 0U);
  for (int i = 0; i < 12; ++i) ring.push(i);
  ASSERT_EQ(ring.popBatch(out), 5U);
  EXPECT_EQ(out, (std::array<int, 5>{0, 1, 2, 3, 4}));
  ASSERT_EQ(ring.popBatch(out), 5U);
  EXPECT_EQ(out, (std::array<int, 5>{5, 6, 7, 8, 9}));
  ASSERT_EQ(ring.popBatch(out), 2U);
  EXPECT_EQ(out[0], 10);
  EXPECT_EQ(out[1], 11);
  EXPECT_EQ(ring.popBatch(std::span<int>{}), 0U);
}

TEST(SpscRingTest, ConsumeHandsTheOldestInPlaceInOneOrTwoSpansAndFreesThem) {
  SpscRing<int> ring(8);
  std::vector<std::vector<int>> spans;
  const auto collect = [&](std::span<const int> s) { spans.emplace_back(s.begin(), s.end()); };
  EXPECT_EQ(ring.consume(4, collect), 0U);
  EXPECT_TRUE(spans.empty());  // nothing waiting: f is not called
  for (int i = 0; i < 6; ++i) ring.push(i);
  EXPECT_EQ(ring.consume(4, collect), 4U);  // slots 0..3
  ASSERT_EQ(spans.size(), 1U);
  EXPECT_EQ(spans[0], (std::vector<int>{0, 1, 2, 3}));
  for (int i = 6; i < 12; ++i) EXPECT_TRUE(ring.push(i));  // the freed slots take 8..11
  EXPECT_FALSE(ring.push(99));                             // full again
  spans.clear();
  EXPECT_EQ(ring.consume(100, collect), 8U);  // 4..7 at the end, 8..11 from the start
  ASSERT_EQ(spans.size(), 2U);
  EXPECT_EQ(spans[0], (std::vector<int>{4, 5, 6, 7}));
  EXPECT_EQ(spans[1], (std::vector<int>{8, 9, 10, 11}));
  EXPECT_EQ(ring.sizeApprox(), 0U);
}

TEST(SpscRingTest, ConsumeThatThrowsLeavesTheItemsInTheRing) {
  SpscRing<int> ring(4);
  ring.push(7);
  EXPECT_THROW(ring.consume(4, [](std::span<const int>) { throw std::runtime_error("x"); }),
               std::runtime_error);
  int out = 0;
  ASSERT_TRUE(ring.pop(out));
  EXPECT_EQ(out, 7);
}

// An item whose two halves must agree: a torn read (a slot read while being written) shows.
struct StressItem {
  std::uint64_t sequence = 0;
  std::uint64_t check = 0;
  std::array<std::uint64_t, 6> padding{};
};

TEST(SpscRingTest, TwoThreadStressDeliversEveryItemInOrderOrCountsItDropped) {
  constexpr std::uint64_t kItems = 200'000;
  constexpr std::uint64_t kCheckKey = 0x9E3779B97F4A7C15ULL;
  SpscRing<StressItem> ring(256);
  std::atomic<bool> producer_done{false};
  std::uint64_t producer_refused = 0;

  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i) {
      StressItem item;
      item.sequence = i;
      item.check = i ^ kCheckKey;
      item.padding.fill(i);
      if (!ring.push(item)) ++producer_refused;
    }
    producer_done.store(true, std::memory_order_release);
  });

  std::uint64_t received = 0;
  std::uint64_t torn = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t last = 0;
  std::array<StressItem, 32> batch{};
  for (;;) {
    // Read the flag before popping: once it is set and the ring is then empty, nothing follows.
    const bool done = producer_done.load(std::memory_order_acquire);
    const std::size_t n = ring.popBatch(batch);
    for (std::size_t i = 0; i < n; ++i) {
      const StressItem& item = batch[i];
      if (item.check != (item.sequence ^ kCheckKey) || item.padding[5] != item.sequence) ++torn;
      if (received > 0 && item.sequence <= last) ++out_of_order;
      last = item.sequence;
      ++received;
    }
    if (n == 0 && done) break;
    if (n == 0) std::this_thread::yield();
  }
  producer.join();

  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(out_of_order, 0U);
  EXPECT_EQ(ring.dropped(), producer_refused);
  EXPECT_EQ(received + ring.dropped(), kItems);
  EXPECT_GT(received, 0U);
}

}  // namespace
}  // namespace hybridarm::core
