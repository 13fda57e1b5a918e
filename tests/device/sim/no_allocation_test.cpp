// read() and write() allocate nothing (core/plant/plant.h): every global operator new of this
// binary is counted, and the count must not move across a busy stretch of exchanges.

#include <gtest/gtest.h>

#include "sim_test_support.h"
#include "tests/support/allocation_counter.h"

namespace hybridarm::device {
namespace {

TEST(RealTime, ReadAndWriteDoNotAllocate) {
  SimulatedPlant plant(test::paperProfile());
  HumanParams human = test::activePatient();
  human.reaction_delay_s = 0.1;
  plant.setHuman(0, human);
  plant.setTarget(0, test::paperPatientInChargeTarget());
  core::CommandFrame cmd = test::setpointCommand(100.0, 50.0);
  cmd.joints[0].enable = true;
  core::SensorFrame f;
  const std::uint64_t before = hybridarm::test::allocations();
  for (int k = 0; k < 3000; ++k) {
    cmd.joints[0].motor_torque_nm = k % 2 == 0 ? 0.2 : -0.2;
    cmd.joints[0].bundle_a.mode = k % 500 < 250 ? core::BundleCommandMode::kValves
                                                : core::BundleCommandMode::kPressureSetpoint;
    cmd.joints[0].bundle_a.inlet_opening = 0.5;
    plant.write(cmd);
    plant.read(f);
  }
  EXPECT_EQ(hybridarm::test::allocations() - before, 0U);
  EXPECT_GT(f.timestamp_ns, 0);
}

}  // namespace
}  // namespace hybridarm::device
