// The cycle allocates nothing and takes no lock. This binary replaces the global operator new
// (tests/support/allocation_counter) and interposes pthread_mutex_lock/trylock with counting
// versions; counting is armed per
// thread, only while a loop runs its cycles on that thread, so gtest and the setup are free to
// allocate. A positive control proves that the detector sees an allocation and a lock.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <mutex>

#include "core/rt/control_loop.h"
#include "core/rt/passive_handler.h"
#include "tests/core/rt/loop_test_plant.h"
#include "tests/support/allocation_counter.h"

namespace {

std::atomic<std::uint64_t> g_mutex_locks{0};

using MutexFn = int (*)(pthread_mutex_t*);

MutexFn realMutexFn(const char* name) { return reinterpret_cast<MutexFn>(dlsym(RTLD_NEXT, name)); }

}  // namespace

// std::mutex, std::condition_variable's mutex and any pthread mutex in code compiled into or
// linked dynamically with this binary resolve to these. (glibc's own internal locks, as in
// malloc, do not; those would show as allocations above.)
extern "C" int pthread_mutex_lock(pthread_mutex_t* mutex) noexcept {
  static const MutexFn real = realMutexFn("pthread_mutex_lock");
  if (hybridarm::test::thisThreadCounted()) g_mutex_locks.fetch_add(1, std::memory_order_relaxed);
  return real(mutex);
}
extern "C" int pthread_mutex_trylock(pthread_mutex_t* mutex) noexcept {
  static const MutexFn real = realMutexFn("pthread_mutex_trylock");
  if (hybridarm::test::thisThreadCounted()) g_mutex_locks.fetch_add(1, std::memory_order_relaxed);
  return real(mutex);
}

namespace hybridarm::core {
namespace {

using std::chrono_literals::operator""s;
using test::LoopTestPlant;
using test::waitUntil;

struct Counts {
  std::uint64_t allocations = 0;
  std::uint64_t mutex_locks = 0;
};

Counts countsNow() { return {hybridarm::test::countedAllocations(), g_mutex_locks.load()}; }

/// The passive handler, plus arming the counters on the loop thread for the whole session: from
/// before the first cycle to after the last.
class ArmingHandler final : public CycleHandler {
 public:
  void onStart(const LoopStartInfo& info) noexcept override {
    passive_.onStart(info);
    hybridarm::test::countThisThread(true);
  }
  void onCommand(const LoopCommand& command) noexcept override { passive_.onCommand(command); }
  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& outputs) noexcept override {
    passive_.onCycle(in, out, outputs);
  }
  void onStop() noexcept override {
    hybridarm::test::countThisThread(false);
    passive_.onStop();
  }

 private:
  PassiveHandler passive_;
};

TEST(ControlLoopAllocationTest, TheDetectorSeesAnAllocationAndALock) {
  const Counts before = countsNow();
  hybridarm::test::countThisThread(true);
  int* volatile p = new int(3);  // volatile: the compiler may not elide the new/delete pair
  std::mutex m;
  m.lock();
  m.unlock();
  hybridarm::test::countThisThread(false);
  delete p;
  const Counts after = countsNow();
  EXPECT_EQ(after.allocations - before.allocations, 1U);
  EXPECT_EQ(after.mutex_locks - before.mutex_locks, 1U);
}

TEST(ControlLoopAllocationTest, SimulatedCyclesInTheCallerThreadAllocateAndLockNothing) {
  LoopTestPlant plant(4, 1e-3, true);
  PassiveHandler handler;
  ControlLoopOptions options;
  options.clock = ClockMode::kSimulated;
  ControlLoop loop(plant, handler, options);
  loop.runCycles(1);  // opens the session: onStart() may prepare what it likes
  for (int i = 0; i < 100; ++i) loop.postCommand(LoopCommand{});
  loop.requestEmergencyStop();

  const Counts before = countsNow();
  hybridarm::test::countThisThread(true);
  // 5000 cycles: the commands are consumed, the e-stop is read, and past 2048 samples both
  // telemetry rings are full, so the drop path runs too.
  loop.runCycles(5000);
  hybridarm::test::countThisThread(false);
  const Counts after = countsNow();

  EXPECT_EQ(after.allocations - before.allocations, 0U);
  EXPECT_EQ(after.mutex_locks - before.mutex_locks, 0U);
  EXPECT_EQ(plant.writes(), 5001U);
  EXPECT_GT(loop.status().telemetry_dropped[0], 0U);
}

TEST(ControlLoopAllocationTest, RealtimeCyclesOnTheLoopThreadAllocateAndLockNothing) {
  LoopTestPlant plant(4, 1e-3, true);
  ArmingHandler handler;
  ControlLoop loop(plant, handler);
  const Counts before = countsNow();
  loop.start();
  ASSERT_TRUE(waitUntil([&] { return loop.cycles() >= 200; }, 10s));
  loop.requestEmergencyStop();
  ASSERT_TRUE(waitUntil([&] { return loop.cycles() >= 250; }, 10s));
  loop.stop();
  const Counts after = countsNow();
  EXPECT_EQ(after.allocations - before.allocations, 0U);
  EXPECT_EQ(after.mutex_locks - before.mutex_locks, 0U);
}

}  // namespace
}  // namespace hybridarm::core
