#include "core/rt/control_loop.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/rt/passive_handler.h"
#include "tests/core/rt/loop_test_plant.h"

namespace hybridarm::core {
namespace {

using std::chrono_literals::operator""s;
using test::LoopTestPlant;
using test::waitUntil;

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 kHz

/// Commands torque 0.001 x (cycle mod 100) N m plus an offset set through the command queue
/// (code kSetOffset, values[0]), drives enabled; under e-stop it leaves the loop's passive frame.
class RecordingHandler final : public CycleHandler {
 public:
  static constexpr std::uint32_t kSetOffset = 1;
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

  static double torqueFor(std::uint64_t cycle, double offset_nm) {
    return offset_nm + 0.001 * static_cast<double>(cycle % 100);
  }

  void onStart(const LoopStartInfo& info) noexcept override {
    starts_.fetch_add(1);
    info_ = info;
  }
  void onCommand(const LoopCommand& command) noexcept override {
    commands_.fetch_add(1);
    if (command.code == kSetOffset) offset_nm_ = command.values[0];
  }
  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& outputs) noexcept override {
    if (in.emergency_stop && first_estop_cycle_.load() == kNone) first_estop_cycle_.store(in.cycle);
    last_estop_ = in.emergency_stop;
    last_cycle_ = in.cycle;
    last_loop_time_ns_ = in.loop_time_ns;
    cycles_.fetch_add(1);
    if (in.emergency_stop) return;
    for (std::size_t j = 0; j < out.joint_count; ++j) {
      out.joints[j].enable = true;
      out.joints[j].motor_torque_nm = torqueFor(in.cycle, offset_nm_);
      outputs.joints[j].qm_nm = out.joints[j].motor_torque_nm;
      outputs.joints[j].target_q_rad = 0.5;
    }
    outputs.supervisor_state = core::SupervisorState::kStopping;
  }
  void onStop() noexcept override { stops_.fetch_add(1); }

  std::atomic<int> starts_{0};
  std::atomic<int> stops_{0};
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> commands_{0};
  std::atomic<std::uint64_t> first_estop_cycle_{kNone};
  LoopStartInfo info_;
  double offset_nm_ = 0.0;
  bool last_estop_ = false;
  std::uint64_t last_cycle_ = 0;
  std::int64_t last_loop_time_ns_ = 0;
};

std::vector<TelemetrySample> drainAll(SpscRing<TelemetrySample>& ring) {
  std::vector<TelemetrySample> all;
  TelemetrySample s;
  while (ring.pop(s)) all.push_back(s);
  return all;
}

ControlLoopOptions simOptions() {
  ControlLoopOptions options;
  options.clock = ClockMode::kSimulated;
  return options;
}

TEST(ControlLoopSimTest, RunsExactlyNExchangesAlternatingReadAndWrite) {
  LoopTestPlant plant(2);
  RecordingHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  loop.runCycles(100);
  loop.runCycles(23);
  EXPECT_EQ(plant.reads(), 123U);
  EXPECT_EQ(plant.writes(), 123U);
  EXPECT_EQ(plant.orderViolations(), 0U);
  EXPECT_EQ(loop.cycles(), 123U);
  EXPECT_EQ(handler.cycles_.load(), 123U);
  EXPECT_EQ(handler.starts_.load(), 1);  // one session across both calls
  EXPECT_EQ(handler.stops_.load(), 0);
  EXPECT_TRUE(handler.info_.simulated_clock);
  EXPECT_DOUBLE_EQ(handler.info_.period_s, 1e-3);
  EXPECT_EQ(handler.info_.joint_count, 2U);
  loop.stop();
  EXPECT_EQ(handler.stops_.load(), 1);
  // The simulated clock advanced one period per cycle: cycle 122 was released at 122 ms.
  EXPECT_EQ(handler.last_loop_time_ns_, 122 * kPeriodNs);
}

TEST(ControlLoopSimTest, RunForConvertsSecondsToCyclesOnTheSimulatedClock) {
  LoopTestPlant plant;
  RecordingHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  loop.runFor(0.25);  // 0.25 s x 1000 Hz
  EXPECT_EQ(plant.writes(), 250U);
  EXPECT_THROW(loop.runFor(-1.0), std::invalid_argument);
}

TEST(ControlLoopSimTest, CommandsFromTheHandlerReachThePlant) {
  LoopTestPlant plant(2);
  RecordingHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  loop.runCycles(42);
  const CommandFrame& last = plant.lastCommand();
  EXPECT_EQ(last.sequence, 41U);
  EXPECT_EQ(last.joint_count, 2U);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_TRUE(last.joints[j].enable);
    EXPECT_DOUBLE_EQ(last.joints[j].motor_torque_nm, RecordingHandler::torqueFor(41, 0.0));
  }
  // The plant integrated every command: q = 0.01 x sum over cycles 0..41 of 0.001 k
  // = 0.01 x 0.001 x (41 x 42 / 2) = 8.61e-3 rad.
  EXPECT_NEAR(plant.angleRad(0), 8.61e-3, 1e-12);
}

TEST(ControlLoopSimTest, TelemetrySequenceIsCompleteOnBothChannels) {
  LoopTestPlant plant(1);
  RecordingHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  loop.runCycles(500);
  for (const TelemetryChannel channel : {TelemetryChannel::kUi, TelemetryChannel::kRecorder}) {
    const std::vector<TelemetrySample> samples = drainAll(loop.telemetry(channel));
    ASSERT_EQ(samples.size(), 500U);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const TelemetrySample& s = samples[k];
      ASSERT_EQ(s.cycle, k);
      EXPECT_EQ(s.loop_time_ns, static_cast<std::int64_t>(k) * kPeriodNs);
      EXPECT_EQ(s.plant_time_ns, static_cast<std::int64_t>(k) * kPeriodNs);  // k writes so far
      EXPECT_EQ(s.sensors.sequence, k);
      EXPECT_EQ(s.command.sequence, k);
      EXPECT_DOUBLE_EQ(s.command.joints[0].motor_torque_nm, RecordingHandler::torqueFor(k, 0.0));
      EXPECT_DOUBLE_EQ(s.outputs.joints[0].qm_nm, s.command.joints[0].motor_torque_nm);
      EXPECT_EQ(s.outputs.supervisor_state, core::SupervisorState::kStopping);
      EXPECT_EQ(s.wake_latency_ns, 0);
      EXPECT_FALSE(s.overrun);
      EXPECT_FALSE(s.emergency_stop);
    }
  }
  const LoopStatus status = loop.status();
  EXPECT_EQ(status.telemetry_dropped[0], 0U);
  EXPECT_EQ(status.telemetry_dropped[1], 0U);
  EXPECT_EQ(status.overruns, 0U);
  EXPECT_EQ(status.compute.count, 500U);
  EXPECT_EQ(status.wake_latency.count, 0U);  // no wake-ups on the simulated clock
}

TEST(ControlLoopSimTest, EachRingHoldsTwoSecondsAndCountsWhatItDrops) {
  LoopTestPlant plant;
  RecordingHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  SpscRing<TelemetrySample>& ui = loop.telemetry(TelemetryChannel::kUi);
  EXPECT_EQ(ui.capacity(), 2048U);  // 2 s x 1 kHz = 2000, rounded up to a power of two
  loop.runCycles(3000);             // nobody drains: 3000 - 2048 = 952 dropped per ring
  const LoopStatus status = loop.status();
  EXPECT_EQ(status.telemetry_dropped[0], 952U);
  EXPECT_EQ(status.telemetry_dropped[1], 952U);
  TelemetrySample first;
  ASSERT_TRUE(ui.pop(first));
  EXPECT_EQ(first.cycle, 0U);  // the newest were dropped, the oldest kept
}

TEST(ControlLoopSimTest, EmergencyStopIsSeenInTheVeryNextCycle) {
  LoopTestPlant plant;
  RecordingHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  loop.runCycles(10);
  EXPECT_FALSE(handler.last_estop_);
  loop.requestEmergencyStop();
  EXPECT_TRUE(loop.emergencyStopRequested());
  loop.runCycles(1);
  EXPECT_EQ(handler.first_estop_cycle_.load(), 10U);
  // The handler left the loop's passive frame in place: drives off.
  EXPECT_FALSE(plant.lastCommand().joints[0].enable);
  EXPECT_DOUBLE_EQ(plant.lastCommand().joints[0].motor_torque_nm, 0.0);
  loop.runCycles(2);
  EXPECT_TRUE(handler.last_estop_);  // latched until cleared
  loop.clearEmergencyStop();
  loop.runCycles(1);
  EXPECT_FALSE(handler.last_estop_);
  const std::vector<TelemetrySample> samples = drainAll(loop.telemetry(TelemetryChannel::kUi));
  ASSERT_EQ(samples.size(), 14U);
  for (const TelemetrySample& s : samples) {
    EXPECT_EQ(s.emergency_stop, s.cycle >= 10 && s.cycle <= 12) << "cycle " << s.cycle;
  }
}

TEST(ControlLoopSimTest, CommandsFromTheQueueAreAppliedAtMostNPerCycle) {
  LoopTestPlant plant;
  RecordingHandler handler;
  ControlLoopOptions options = simOptions();
  options.max_commands_per_cycle = 8;
  ControlLoop loop(plant, handler, options);
  LoopCommand set_offset;
  set_offset.code = RecordingHandler::kSetOffset;
  for (int i = 1; i <= 20; ++i) {
    set_offset.values[0] = 0.1 * i;
    ASSERT_TRUE(loop.postCommand(set_offset));
  }
  loop.runCycles(1);
  EXPECT_EQ(handler.commands_.load(), 8U);
  loop.runCycles(1);
  EXPECT_EQ(handler.commands_.load(), 16U);
  loop.runCycles(1);
  EXPECT_EQ(handler.commands_.load(), 20U);
  // The last command (offset 2.0 N m) was applied before cycle 2's onCycle.
  EXPECT_DOUBLE_EQ(plant.lastCommand().joints[0].motor_torque_nm,
                   RecordingHandler::torqueFor(2, 2.0));
}

TEST(ControlLoopSimTest, FullCommandQueueRefusesAndCounts) {
  LoopTestPlant plant;
  RecordingHandler handler;
  ControlLoopOptions options = simOptions();
  options.command_queue_capacity = 4;
  ControlLoop loop(plant, handler, options);
  int accepted = 0;
  for (int i = 0; i < 6; ++i) accepted += loop.postCommand(LoopCommand{}) ? 1 : 0;
  EXPECT_EQ(accepted, 4);
  EXPECT_EQ(loop.status().commands_dropped, 2U);
}

TEST(ControlLoopSimTest, PassiveHandlerDisablesDrivesAndClosesValves) {
  LoopTestPlant plant(2);
  PassiveHandler handler;
  ControlLoop loop(plant, handler, simOptions());
  loop.runCycles(5);
  loop.requestEmergencyStop();
  loop.runCycles(5);
  const CommandFrame& last = plant.lastCommand();
  EXPECT_EQ(last.joint_count, 2U);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_FALSE(last.joints[j].enable);
    EXPECT_EQ(last.joints[j].motor_torque_nm, 0.0);
    for (const BundleCommand& b : {last.joints[j].bundle_a, last.joints[j].bundle_b}) {
      EXPECT_EQ(b.mode, BundleCommandMode::kValves);
      EXPECT_EQ(b.inlet_opening, 0.0);
      EXPECT_EQ(b.exhaust_opening, 0.0);
    }
  }
  EXPECT_EQ(plant.angleRad(0), 0.0);  // never driven
}

TEST(ControlLoopSimTest, RejectsBadOptionsAndAMismatchedPlantPeriod) {
  LoopTestPlant plant;
  PassiveHandler handler;
  ControlLoopOptions options = simOptions();
  options.rt_priority = 50;  // reserved for the kernel's threaded interrupts
  EXPECT_THROW(ControlLoop(plant, handler, options), std::invalid_argument);
  options.rt_priority = 0;
  EXPECT_THROW(ControlLoop(plant, handler, options), std::invalid_argument);
  options = simOptions();
  options.rate_hz = 0.0;
  EXPECT_THROW(ControlLoop(plant, handler, options), std::invalid_argument);
  options.rate_hz = 500.0;  // the plant was configured for 1 ms
  EXPECT_THROW(ControlLoop(plant, handler, options), std::invalid_argument);
}

TEST(ControlLoopSimTest, SimulatedClockOnTheLoopThreadRunsToItsLimit) {
  LoopTestPlant plant;
  RecordingHandler handler;
  ControlLoopOptions options = simOptions();
  options.max_cycles = 5000;
  options.telemetry_buffer_s = 6.0;  // 8192 samples: the whole run
  ControlLoop loop(plant, handler, options);
  loop.start();
  EXPECT_THROW(loop.runCycles(1), std::logic_error);
  ASSERT_TRUE(waitUntil([&] { return loop.finished(); }, 30s));
  loop.stop();
  EXPECT_EQ(plant.writes(), 5000U);
  EXPECT_EQ(handler.stops_.load(), 1);
  const std::vector<TelemetrySample> samples = drainAll(loop.telemetry(TelemetryChannel::kUi));
  ASSERT_EQ(samples.size(), 5000U);
  EXPECT_EQ(samples.back().loop_time_ns, 4999 * kPeriodNs);
}

}  // namespace
}  // namespace hybridarm::core
