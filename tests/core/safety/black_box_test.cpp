// The black box: a ring of the last cycles that freezes after a fault latches plus the post-trigger
// time, hands its content over once, and records afresh after release().
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "core/safety/black_box.h"

namespace hybridarm::core {
namespace {

constexpr double kT = 1.0e-3;

TelemetrySample sampleAt(std::uint64_t cycle) {
  TelemetrySample s;
  s.cycle = cycle;
  s.loop_time_ns = static_cast<std::int64_t>(cycle) * 1'000'000;
  return s;
}

SupervisorStatus statusAt(std::uint64_t cycle, bool fault_latched) {
  SupervisorStatus s;
  s.cycle = cycle;
  if (fault_latched) {
    s.state = SupervisorState::kFault;
    s.fault = FaultCode::kSensorJump;
    s.events_this_cycle = 1;
    s.events[0].kind = SupervisorEventKind::kFaultLatched;
  }
  return s;
}

TEST(BlackBox, HoldsTwoSecondsBeforeAndHalfASecondAfterTheFault) {
  BlackBox box(kT);
  EXPECT_EQ(box.capacity(), 2500U);
  RecordProperty("record_bytes", std::to_string(sizeof(BlackBoxRecord)));
  EXPECT_EQ(box.postTriggerCycles(), 500U);
  const std::uint64_t fault_cycle = 5000;
  std::uint64_t c = 0;
  for (; c < fault_cycle; ++c) box.record(sampleAt(c), statusAt(c, false));
  EXPECT_FALSE(box.frozen());
  box.record(sampleAt(c), statusAt(c, true));
  ++c;
  for (; !box.frozen() && c < fault_cycle + 1000; ++c) box.record(sampleAt(c), statusAt(c, false));
  ASSERT_TRUE(box.frozen());
  EXPECT_EQ(c, fault_cycle + 501);  // the fault's cycle plus 500 after it
  // Frozen: nothing is overwritten.
  for (int i = 0; i < 100; ++i) box.record(sampleAt(99999), statusAt(99999, true));
  EXPECT_EQ(box.dropped(), 100U);
  std::vector<BlackBoxRecord> out;
  BlackBoxTrigger trig;
  ASSERT_TRUE(box.copyOut(out, &trig));
  ASSERT_EQ(out.size(), 2500U);
  EXPECT_EQ(trig.cycle, fault_cycle);
  EXPECT_EQ(trig.fault, FaultCode::kSensorJump);
  // Oldest first and contiguous: 2000 cycles before the fault's, the fault's, 500 after.
  EXPECT_EQ(out.front().telemetry.cycle, fault_cycle - 1999);
  EXPECT_EQ(out.back().telemetry.cycle, fault_cycle + 500);
  for (std::size_t i = 1; i < out.size(); ++i)
    ASSERT_EQ(out[i].telemetry.cycle, out[i - 1].telemetry.cycle + 1);
  EXPECT_EQ(out[1999].supervisor.fault, FaultCode::kSensorJump);
}

TEST(BlackBox, ReleaseStartsAfreshAndASecondFaultFreezesAgain) {
  BlackBox box(kT, 0.01, 0.005);  // 10 + 5 cycles
  std::vector<BlackBoxRecord> out;
  EXPECT_FALSE(box.copyOut(out));
  for (std::uint64_t c = 0; c < 30; ++c) box.record(sampleAt(c), statusAt(c, c == 20));
  ASSERT_TRUE(box.frozen());
  box.release();
  EXPECT_FALSE(box.frozen());
  box.trigger(FaultCode::kEmergencyStop, 100);  // as a handler does before recording cycle 100
  for (std::uint64_t c = 100; c < 105; ++c) box.record(sampleAt(c), statusAt(c, c == 100));
  EXPECT_FALSE(box.frozen());
  box.record(sampleAt(105), statusAt(105, false));
  ASSERT_TRUE(box.frozen());
  BlackBoxTrigger trig;
  ASSERT_TRUE(box.copyOut(out, &trig));
  ASSERT_EQ(out.size(), 6U);  // only what came after the release
  EXPECT_EQ(out.front().telemetry.cycle, 100U);
  EXPECT_EQ(trig.fault, FaultCode::kEmergencyStop);
}

TEST(BlackBox, RejectsBadDurations) {
  EXPECT_THROW(BlackBox(0.0), std::invalid_argument);
  EXPECT_THROW(BlackBox(kT, 0.0), std::invalid_argument);
  EXPECT_THROW(BlackBox(kT, 2.0, -1.0), std::invalid_argument);
}

TEST(BlackBox, HandsOverToAConsumerThread) {
  // A producer records as the loop would; the consumer waits (with a deadline, no sleep) for
  // the freeze, copies, checks and releases, twice.
  BlackBox box(kT, 0.05, 0.01);
  std::atomic<bool> done{false};
  std::thread producer([&] {
    std::uint64_t c = 0;
    while (!done.load(std::memory_order_acquire) && c < 50'000'000) {
      box.record(sampleAt(c), statusAt(c, c % 1000 == 999));
      ++c;
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int handovers = 0;
  std::vector<BlackBoxRecord> out;
  while (handovers < 2 && std::chrono::steady_clock::now() < deadline) {
    if (!box.frozen()) {
      std::this_thread::yield();
      continue;
    }
    BlackBoxTrigger trig;
    ASSERT_TRUE(box.copyOut(out, &trig));
    ASSERT_FALSE(out.empty());
    for (std::size_t i = 1; i < out.size(); ++i)
      ASSERT_EQ(out[i].telemetry.cycle, out[i - 1].telemetry.cycle + 1);
    EXPECT_EQ(out.back().telemetry.cycle, trig.cycle + 10);
    box.release();
    ++handovers;
  }
  done.store(true, std::memory_order_release);
  producer.join();
  EXPECT_EQ(handovers, 2);
}

}  // namespace
}  // namespace hybridarm::core
