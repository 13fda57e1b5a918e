// apply(), request() and BlackBox::record() allocate nothing: this binary replaces the global
// operator new with a counting one (tests/support/allocation_counter), armed only around the
// calls under test. A positive control
// proves the counter sees an allocation. The run visits every state and several faults.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "core/safety/black_box.h"
#include "tests/core/safety/synthetic_cycle.h"
#include "tests/support/allocation_counter.h"

namespace hybridarm::core {
namespace {

using testing::motorFrame;
using testing::passiveFrame;

class Armed {
 public:
  Armed() { hybridarm::test::countThisThread(true); }
  ~Armed() { hybridarm::test::countThisThread(false); }
  Armed(const Armed&) = delete;
  Armed& operator=(const Armed&) = delete;
};

TEST(SupervisorAlloc, PositiveControlCountsAnAllocation) {
  const std::uint64_t before = hybridarm::test::countedAllocations();
  {
    Armed armed;
    auto* p = new std::vector<int>(100);
    delete p;
  }
  EXPECT_GE(hybridarm::test::countedAllocations() - before, 1U);
}

TEST(SupervisorAlloc, ApplyAndRequestAllocateNothingInAnyState) {
  testing::SyntheticBench b;
  BlackBox box(testing::kPeriodS, 0.2, 0.05);
  TelemetrySample sample;
  const CommandFrame motor = motorFrame(0.5);
  const CommandFrame passive = passiveFrame();
  const std::uint64_t before = hybridarm::test::countedAllocations();
  auto cycle = [&](const CommandFrame& c) {
    Armed armed;
    const CommandFrame out = b.step(c);
    sample.command = out;
    box.record(sample, b.status());
  };
  auto ask = [&](SupervisorRequest r) {
    Armed armed;
    b.supervisor.request(r);
  };
  for (int i = 0; i < 20; ++i) cycle(passive);
  ask(SupervisorRequest::kArm);
  cycle(passive);
  ask(SupervisorRequest::kStart);
  cycle(passive);
  for (int i = 0; i < 2500; ++i) cycle(motor);  // through the thermal foldback
  b.frame.joints[0].q_rad = b.supervisor.limits().range.soft_max_rad + 0.01;
  for (int i = 0; i < 50; ++i) cycle(motor);  // wall
  ask(SupervisorRequest::kStop);
  for (int i = 0; i < 300; ++i) cycle(motor);  // Stopping -> Ready
  ask(SupervisorRequest::kStart);
  cycle(passive);
  b.frame.joints[0].motor_velocity_rad_s =
      40.0;  // moving: the fault brakes on the drive's velocity
  b.frame.joints[0].pa_kpa = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 100; ++i) cycle(motor);  // fault, brake
  b.frame.joints[0].motor_velocity_rad_s = 0.0;
  for (int i = 0; i < 400; ++i) cycle(motor);  // ramp, hold, black box frozen
  b.frame.joints[0].pa_kpa = 50.0;
  cycle(passive);
  ask(SupervisorRequest::kReset);
  for (int i = 0; i < 10; ++i) cycle(passive);
  b.emergency_stop = true;
  for (int i = 0; i < 10; ++i) cycle(passive);
  EXPECT_EQ(hybridarm::test::countedAllocations() - before, 0U);
  EXPECT_EQ(b.status().counters.faults, 2U);  // the NaN, then the e-stop
  EXPECT_EQ(b.state(), SupervisorState::kFault);
  EXPECT_TRUE(box.frozen());
}

}  // namespace
}  // namespace hybridarm::core
