#include "core/rt/headless_run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "core/rt/passive_handler.h"
#include "tests/core/rt/loop_test_plant.h"

namespace hybridarm::core {
namespace {

using test::LoopTestPlant;

/// Enabled drives; torque +0.5 N m for the first 1000 cycles, then -1 N m: the test plant's
/// angle rises to 0.01 x 0.5 x 1000 = 5 rad, then falls 0.01 rad per cycle.
class RampHandler final : public CycleHandler {
 public:
  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& outputs) noexcept override {
    static_cast<void>(outputs);
    out.joints[0].enable = true;
    out.joints[0].motor_torque_nm = in.cycle < 1000 ? 0.5 : -1.0;
  }
};

TEST(HeadlessRunTest, SimulatedRunSumsUpEverySample) {
  LoopTestPlant plant(1, 1e-3, true);
  RampHandler handler;
  HeadlessRunOptions options;
  options.duration_s = 3.0;  // 3000 cycles: more than one ring's worth, drained in chunks
  const HeadlessRunSummary summary = runHeadless(plant, handler, options);
  EXPECT_FALSE(summary.realtime);
  EXPECT_FALSE(summary.cancelled);
  EXPECT_EQ(summary.loop.cycles, 3000U);
  EXPECT_DOUBLE_EQ(summary.loop_time_s, 3.0);
  EXPECT_EQ(summary.telemetry.samples, 3000U);
  EXPECT_EQ(summary.loop.telemetry_dropped[0], 0U);
  EXPECT_EQ(summary.loop.overruns, 0U);
  ASSERT_EQ(summary.telemetry.joint_count, 1U);
  const JointRunFigures& j = summary.telemetry.joints[0];
  EXPECT_DOUBLE_EQ(j.peak_abs_motor_torque_command_nm, 1.0);
  EXPECT_DOUBLE_EQ(j.peak_abs_motor_torque_actual_nm, 1.0);
  // Angles as read (before each write): the max is read at cycle 1000, after 1000 x 0.005 rad;
  // the min at cycle 0 (0 rad) or at cycle 2999 after 1999 falls of 0.01 rad: 5 - 19.99 rad.
  EXPECT_NEAR(j.q_max_rad, 5.0, 1e-9);
  EXPECT_NEAR(j.q_min_rad, 5.0 - 19.99, 1e-9);
  // The test plant's Qh is -2 q: its peak magnitude is at the min angle.
  EXPECT_TRUE(j.truth_seen);
  EXPECT_NEAR(j.peak_abs_qh_truth_nm, 2.0 * 14.99, 1e-8);
}

TEST(HeadlessRunTest, ASlowRecorderDropsUnlessTheSimulatedRunWaitsForIt) {
  // A consumer that takes 64 samples every 2 ms (32 000/s) on the recorder ring, far slower
  // than the simulated loop: without waiting the ring overflows, with waiting nothing is lost.
  const auto run = [](bool wait) {
    LoopTestPlant plant(1, 1e-3, true);
    RampHandler handler;
    HeadlessRunOptions options;
    options.duration_s = 20.0;
    options.wait_for_recorder = wait;
    std::atomic<bool> stop{false};
    std::atomic<std::uint64_t> taken{0};
    std::thread consumer;
    options.before_start = [&](ControlLoop& loop) {
      consumer = std::thread([&stop, &taken, &ring = loop.telemetry(TelemetryChannel::kRecorder)] {
        std::vector<TelemetrySample> batch(64);
        for (;;) {
          const std::size_t n = ring.popBatch(batch);
          taken += n;
          if (n == 0 && stop.load()) return;
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      });
    };
    options.after_stop = [&](ControlLoop&) {
      stop = true;
      consumer.join();
    };
    const HeadlessRunSummary summary = runHeadless(plant, handler, options);
    EXPECT_EQ(summary.loop.cycles, 20000U);
    return std::pair{summary.loop.telemetry_dropped[1], taken.load()};
  };
  const auto [dropped_waiting, taken_waiting] = run(true);
  EXPECT_EQ(dropped_waiting, 0U);
  EXPECT_EQ(taken_waiting, 20000U);
  const auto [dropped_racing, taken_racing] = run(false);
  EXPECT_GT(dropped_racing, 0U);
  EXPECT_EQ(taken_racing + dropped_racing, 20000U);
}

TEST(HeadlessRunTest, RealtimeRunConsumesTheRingWhileTheLoopRuns) {
  LoopTestPlant plant;
  PassiveHandler handler;
  HeadlessRunOptions options;
  options.duration_s = 0.05;
  options.realtime = true;
  const HeadlessRunSummary summary = runHeadless(plant, handler, options);
  EXPECT_TRUE(summary.realtime);
  EXPECT_EQ(summary.loop.cycles, 50U);
  EXPECT_EQ(summary.telemetry.samples + summary.loop.telemetry_dropped[0], 50U);
  EXPECT_EQ(summary.loop.wake_latency.count, 50U);
  EXPECT_EQ(summary.loop.clock, ClockMode::kRealtime);
  EXPECT_EQ(summary.telemetry.joints[0].peak_abs_motor_torque_command_nm, 0.0);
  EXPECT_FALSE(summary.telemetry.joints[0].truth_seen);
}

TEST(HeadlessRunTest, CancelEndsTheRunEarly) {
  LoopTestPlant plant;
  PassiveHandler handler;
  const std::atomic<bool> cancel{true};
  HeadlessRunOptions options;
  options.duration_s = 100.0;
  options.cancel = &cancel;
  const HeadlessRunSummary summary = runHeadless(plant, handler, options);
  EXPECT_TRUE(summary.cancelled);
  EXPECT_LT(summary.loop.cycles, 100'000U);
}

TEST(HeadlessRunTest, RejectsANegativeDuration) {
  LoopTestPlant plant;
  PassiveHandler handler;
  HeadlessRunOptions options;
  options.duration_s = -1.0;
  EXPECT_THROW(runHeadless(plant, handler, options), std::invalid_argument);
}

}  // namespace
}  // namespace hybridarm::core
