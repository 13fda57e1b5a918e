// The CAN plant's real-time path allocates nothing (#7, docs/realtime.md): write() (RPDOs, SYNC,
// the synchronously serviced emulated nodes with their physics) and read() (TPDOs, heartbeats,
// EMCY) are counted with a replaced global operator new in a binary of their own.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/profile/device_profile.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

// GCC pairs the replaced operator new with free() only after inlining gtest's factories and then
// warns of a mismatch; both sides are ours and use malloc/free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hybridarm::device::can {
namespace {

TEST(CanRealTime, ReadAndWriteAllocateNothingWhileDrivingAndOnFaults) {
  const core::DeviceProfile profile = core::defaultProfile();
  auto plant = makeEmulatedCanPlant(profile);
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  core::SensorFrame f;
  g_allocations = 0;
  g_armed = true;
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
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The session went where the faults sent it (so the armed code did run those paths).
  EXPECT_GE(plant->master().counters().unexpected_frames, 150u);
  EXPECT_GE(plant->master().counters().emcy_frames, 2u);
}

TEST(CanRealTime, TheCounterSeesAnAllocation) {
  g_allocations = 0;
  g_armed = true;
  auto* p = new int(3);
  g_armed = false;
  delete p;
  EXPECT_EQ(g_allocations.load(), 1);
}

}  // namespace
}  // namespace hybridarm::device::can
