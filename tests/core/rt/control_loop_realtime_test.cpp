// The loop on its own thread at 1 kHz on CLOCK_MONOTONIC. These tests assert behaviour and
// bookkeeping, never wall-clock latency: this machine is a VM with millisecond spikes.
#include "core/rt/control_loop.h"

#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "core/rt/passive_handler.h"
#include "tests/core/rt/loop_test_plant.h"

namespace hybridarm::core {
namespace {

using std::chrono_literals::operator""s;
using test::LoopTestPlant;
using test::waitUntil;

constexpr std::int64_t kPeriodNs = 1'000'000;

/// Records the first cycle that sees the e-stop and, at one chosen cycle, keeps the CPU busy
/// for a set time so that the cycle overruns.
class TimingHandler final : public CycleHandler {
 public:
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

  TimingHandler(std::uint64_t busy_cycle, std::chrono::nanoseconds busy_for)
      : busy_cycle_(busy_cycle), busy_for_(busy_for) {}

  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& outputs) noexcept override {
    static_cast<void>(out);
    static_cast<void>(outputs);
    if (in.emergency_stop && first_estop_cycle_.load() == kNone) first_estop_cycle_.store(in.cycle);
    if (in.cycle == busy_cycle_) {
      const auto until = std::chrono::steady_clock::now() + busy_for_;
      while (std::chrono::steady_clock::now() < until) {
      }
    }
  }
  void onStop() noexcept override { stops_.fetch_add(1); }

  std::atomic<std::uint64_t> first_estop_cycle_{kNone};
  std::atomic<int> stops_{0};

 private:
  std::uint64_t busy_cycle_;
  std::chrono::nanoseconds busy_for_;
};

std::vector<TelemetrySample> drainAll(SpscRing<TelemetrySample>& ring) {
  std::vector<TelemetrySample> all;
  TelemetrySample s;
  while (ring.pop(s)) all.push_back(s);
  return all;
}

void expectConsistent(const GrantReport& report) {
  if (!report.requested) {
    EXPECT_FALSE(report.granted);
    EXPECT_EQ(report.error_number, 0);
    EXPECT_NE(report.message.find("not requested"), std::string::npos) << report.message;
  } else if (report.granted) {
    EXPECT_EQ(report.error_number, 0);
    EXPECT_NE(report.message.find("granted"), std::string::npos) << report.message;
  } else {
    EXPECT_NE(report.error_number, 0);
    EXPECT_NE(report.message.find("refused"), std::string::npos) << report.message;
  }
}

TEST(ControlLoopRealtimeTest, StartsRunsAndStopsWithinABoundedWait) {
  LoopTestPlant plant;
  PassiveHandler handler;
  ControlLoop loop(plant, handler);  // defaults: realtime, SCHED_FIFO 40, mlockall
  loop.start();
  EXPECT_THROW(loop.start(), std::logic_error);
  const LoopStatus started = loop.status();
  EXPECT_TRUE(started.running);
  EXPECT_EQ(started.clock, ClockMode::kRealtime);
  EXPECT_EQ(started.rt_priority, 40);
  EXPECT_TRUE(started.rt_priority_report.requested);
  EXPECT_TRUE(started.memory_lock_report.requested);
  EXPECT_EQ(started.rt_priority_granted, started.rt_priority_report.granted);
  EXPECT_EQ(started.memory_locked, started.memory_lock_report.granted);
  expectConsistent(started.rt_priority_report);
  expectConsistent(started.memory_lock_report);
  expectConsistent(started.affinity_report);

  ASSERT_TRUE(waitUntil([&] { return loop.cycles() >= 50; }, 10s));
  loop.stop();
  const LoopStatus stopped = loop.status();
  EXPECT_FALSE(stopped.running);
  EXPECT_FALSE(stopped.finished);  // stopped, not run to a limit
  EXPECT_EQ(plant.writes(), stopped.cycles);
  EXPECT_EQ(plant.reads(), stopped.cycles);
  EXPECT_EQ(plant.orderViolations(), 0U);
  EXPECT_EQ(stopped.wake_latency.count, stopped.cycles);
  EXPECT_GE(stopped.wake_latency.min_ns, 0);  // an absolute sleep never returns early
  loop.stop();                                // idempotent
}

TEST(ControlLoopRealtimeTest, RunsExactlyMaxCyclesThenFinishes) {
  LoopTestPlant plant;
  PassiveHandler handler;
  ControlLoopOptions options;
  options.max_cycles = 20;
  ControlLoop loop(plant, handler, options);
  loop.start();
  ASSERT_TRUE(waitUntil([&] { return loop.finished(); }, 10s));
  EXPECT_FALSE(loop.running());
  loop.stop();
  EXPECT_EQ(plant.writes(), 20U);
  const std::vector<TelemetrySample> samples = drainAll(loop.telemetry(TelemetryChannel::kUi));
  ASSERT_EQ(samples.size(), 20U);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(samples[k].cycle, k);
    EXPECT_GE(samples[k].wake_latency_ns, 0);
  }
  // The same loop object runs a second session afterwards.
  loop.start();
  ASSERT_TRUE(waitUntil([&] { return loop.finished(); }, 10s));
  loop.stop();
  EXPECT_EQ(plant.writes(), 40U);
}

TEST(ControlLoopRealtimeTest, EmergencyStopFromAnotherThreadReachesTheNextCycle) {
  LoopTestPlant plant;
  TimingHandler handler(TimingHandler::kNone, std::chrono::nanoseconds{0});
  ControlLoop loop(plant, handler);
  loop.start();
  ASSERT_TRUE(waitUntil([&] { return loop.cycles() >= 10; }, 10s));
  std::uint64_t completed_before = 0;
  std::thread operator_thread([&] {
    completed_before = loop.cycles();
    loop.requestEmergencyStop();
  });
  operator_thread.join();
  ASSERT_TRUE(
      waitUntil([&] { return handler.first_estop_cycle_.load() != TimingHandler::kNone; }, 10s));
  loop.stop();
  // Cycles 0..completed_before-1 had ended before the request; the one in progress may already
  // have read the flag, the one after it must have.
  EXPECT_GE(handler.first_estop_cycle_.load(), completed_before);
  EXPECT_LE(handler.first_estop_cycle_.load(), completed_before + 1);
}

TEST(ControlLoopRealtimeTest, OverrunSkipsToTheNextGridDeadlineWithoutABurst) {
  LoopTestPlant plant;
  // Cycle 5 computes for 3.5 periods: it ends past deadlines 6, 7 and 8 at the least.
  TimingHandler handler(5, std::chrono::microseconds{3500});
  ControlLoopOptions options;
  options.max_cycles = 30;
  ControlLoop loop(plant, handler, options);
  loop.start();
  ASSERT_TRUE(waitUntil([&] { return loop.finished(); }, 10s));
  loop.stop();
  const std::vector<TelemetrySample> samples = drainAll(loop.telemetry(TelemetryChannel::kUi));
  ASSERT_EQ(samples.size(), 30U);
  EXPECT_TRUE(samples[5].overrun);
  EXPECT_GE(samples[5].missed_deadlines, 3U);
  EXPECT_GE(samples[5].compute_ns, 3'500'000);
  std::uint64_t overruns = 0;
  std::uint64_t missed = 0;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    // Every release is on the grid, exactly the skipped deadlines after the previous one: the
    // cycle after an overrun is released once, at the first deadline after the overrun's end.
    EXPECT_EQ(samples[k + 1].loop_time_ns - samples[k].loop_time_ns,
              (1 + static_cast<std::int64_t>(samples[k].missed_deadlines)) * kPeriodNs)
        << "cycle " << k;
    EXPECT_EQ(samples[k].overrun, samples[k].missed_deadlines > 0);
    overruns += samples[k].overrun ? 1U : 0U;
    missed += samples[k].missed_deadlines;
  }
  overruns += samples.back().overrun ? 1U : 0U;
  missed += samples.back().missed_deadlines;
  const LoopStatus status = loop.status();
  EXPECT_EQ(status.overruns, overruns);
  EXPECT_EQ(status.missed_deadlines, missed);
}

// Drops CAP_SYS_NICE and CAP_IPC_LOCK from the calling thread's effective set. Capabilities are
// per thread on Linux and a new thread inherits its creator's, so the loop thread started from
// here is refused like an unprivileged process would be.
bool dropRealtimeCapabilities() {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  std::array<__user_cap_data_struct, _LINUX_CAPABILITY_U32S_3> data{};
  if (syscall(SYS_capget, &header, data.data()) != 0) return false;
  for (const unsigned cap : {unsigned{CAP_SYS_NICE}, unsigned{CAP_IPC_LOCK}}) {
    data[cap / 32].effective &= ~(1U << (cap % 32));
  }
  return syscall(SYS_capset, &header, data.data()) == 0;
}

TEST(ControlLoopRealtimeTest, StatusReportsRefusedPriorityAndMemoryLockAndRunsOn) {
  // Without the capabilities, zero soft limits make the kernel refuse both requests with EPERM.
  rlimit saved_rtprio{};
  rlimit saved_memlock{};
  ASSERT_EQ(getrlimit(RLIMIT_RTPRIO, &saved_rtprio), 0);
  ASSERT_EQ(getrlimit(RLIMIT_MEMLOCK, &saved_memlock), 0);
  rlimit zero_rtprio = saved_rtprio;
  rlimit zero_memlock = saved_memlock;
  zero_rtprio.rlim_cur = 0;
  zero_memlock.rlim_cur = 0;
  ASSERT_EQ(setrlimit(RLIMIT_RTPRIO, &zero_rtprio), 0);
  ASSERT_EQ(setrlimit(RLIMIT_MEMLOCK, &zero_memlock), 0);

  bool dropped = false;
  LoopStatus status;
  std::uint64_t writes = 0;
  std::thread unprivileged([&] {
    dropped = dropRealtimeCapabilities();
    if (!dropped) return;
    LoopTestPlant plant;
    PassiveHandler handler;
    ControlLoop loop(plant, handler);
    loop.start();
    status = loop.status();
    waitUntil([&] { return loop.cycles() >= 10; }, 10s);
    loop.stop();
    writes = plant.writes();
  });
  unprivileged.join();
  setrlimit(RLIMIT_RTPRIO, &saved_rtprio);
  setrlimit(RLIMIT_MEMLOCK, &saved_memlock);
  if (!dropped) GTEST_SKIP() << "capset not permitted here";

  EXPECT_TRUE(status.running);
  EXPECT_TRUE(status.rt_priority_report.requested);
  EXPECT_FALSE(status.rt_priority_granted);
  EXPECT_EQ(status.rt_priority_report.error_number, EPERM);
  EXPECT_NE(status.rt_priority_report.message.find("refused: Operation not permitted (EPERM)"),
            std::string::npos)
      << status.rt_priority_report.message;
  EXPECT_NE(status.rt_priority_report.message.find("normal priority"), std::string::npos);
  EXPECT_FALSE(status.memory_locked);
  expectConsistent(status.memory_lock_report);
  EXPECT_GE(writes, 10U);  // it ran on at normal priority
}

TEST(ControlLoopRealtimeTest, StatusSaysWhatWasNotRequested) {
  LoopTestPlant plant;
  PassiveHandler handler;
  ControlLoopOptions options;
  options.request_rt_priority = false;
  options.lock_memory = false;
  options.max_cycles = 3;
  ControlLoop loop(plant, handler, options);
  loop.start();
  const LoopStatus status = loop.status();
  ASSERT_TRUE(waitUntil([&] { return loop.finished(); }, 10s));
  loop.stop();
  EXPECT_FALSE(status.rt_priority_report.requested);
  EXPECT_FALSE(status.memory_lock_report.requested);
  EXPECT_EQ(status.rt_priority_report.message, "SCHED_FIFO not requested");
  EXPECT_EQ(status.memory_lock_report.message, "mlockall not requested");
  expectConsistent(status.rt_priority_report);
  expectConsistent(status.memory_lock_report);
}

}  // namespace
}  // namespace hybridarm::core
