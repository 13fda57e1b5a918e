// The CAN plant's real-time path allocates nothing (#7, docs/realtime.md): write() (RPDOs, SYNC,
// the synchronously serviced emulated nodes with their physics) and read() (TPDOs, heartbeats,
// EMCY) are counted with a replaced global operator new in a binary of their own.
#include <gtest/gtest.h>

#include "core/profile/device_profile.h"
#include "device/can/emulation/emulated_can_plant.h"
#include "tests/support/allocation_counter.h"

namespace hybridarm::device::can {
namespace {

TEST(CanRealTime, ReadAndWriteAllocateNothingWhileDrivingAndOnFaults) {
  const core::DeviceProfile profile = core::defaultProfile();
  auto plant = makeEmulatedCanPlant(profile);
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  core::SensorFrame f;
  // Every thread's allocations during the exchanges count, not only this thread's.
  const std::uint64_t before = hybridarm::test::allocations();
  for (int i = 0; i < 3000; ++i) {
    cmd.joints[0].enable = i > 10 && i < 2500;
    cmd.joints[0].motor_torque_nm = 0.05;
    cmd.joints[0].bundle_b.inlet_opening = i < 500 ? 0.2 : 0.0;
    if (i == 1000) plant->nodes().faults().unexpected_syncs = 50;
    if (i == 1500) plant->nodes().faults().late_syncs = 5;
    if (i == 2000) plant->nodes().faults().drive_fault_code = 0x2310;
    if (i == 2600) plant->nodes().faults().pneumatic_emcy_code = 0x5000;
    (void)plant->write(cmd);
    (void)plant->read(f);
  }
  const std::uint64_t during = hybridarm::test::allocations() - before;
  EXPECT_EQ(during, 0U);
  // The session went where the faults sent it (so the armed code did run those paths).
  EXPECT_GE(plant->master().counters().unexpected_frames, 150u);
  EXPECT_GE(plant->master().counters().emcy_frames, 2u);
}

TEST(CanRealTime, TheCounterSeesAnAllocation) {
  const std::uint64_t before = hybridarm::test::allocations();
  int* volatile p = new int(3);  // volatile: the compiler may not elide the new/delete pair
  const std::uint64_t during = hybridarm::test::allocations() - before;
  delete p;
  EXPECT_EQ(during, 1U);
}

}  // namespace
}  // namespace hybridarm::device::can
