// Start-up of the CAN plant against the emulated nodes over a socketpair (#7): the sequence that
// works, and each way it fails with its message.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "core/profile/device_profile.h"
#include "device/can/canopen/socketcan_plant.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace hybridarm::device::can {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TEST(CanStartup, ConfiguresBothNodesAndAnswersTheFirstSync) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  const std::vector<std::string> report = plant.start();
  const std::string text = joined(report);
  EXPECT_NE(text.find("drive (node 1): boot-up after reset node"), std::string::npos) << text;
  EXPECT_NE(text.find("pneumatic node (node 2): boot-up after reset node"), std::string::npos)
      << text;
  // 0x1008 is 16 characters: a segmented upload.
  EXPECT_NE(text.find("device name \"EPOS4 (emulated)\""), std::string::npos) << text;
  EXPECT_NE(text.find("CST mode"), std::string::npos) << text;
  EXPECT_NE(text.find("first SYNC answered: drive ready to switch on"), std::string::npos) << text;
  // What the master configured is in the emulated dictionaries.
  EmulatedNode& drive = plant.nodes().drive();
  EXPECT_EQ(drive.value(0x6060, 0x00), 10u);
  EXPECT_EQ(drive.value(0x60A9, 0x00), 0xFDB44700u);
  EXPECT_EQ(drive.value(0x1400, 0x05), 5u);
  EXPECT_EQ(drive.value(0x1017, 0x00), 10u);
  EXPECT_EQ(drive.value(0x1A00, 0x00), 3u);
  EXPECT_EQ(drive.value(0x1A00, 0x03), 0x606C0020u);  // velocity actual, 32 bits
  EXPECT_EQ(drive.value(0x1400, 0x01), 0x201u);       // RPDO1 enabled on 0x201
  ASSERT_EQ(drive.rpdos().size(), 1u);
  ASSERT_EQ(drive.tpdos().size(), 2u);
  EXPECT_EQ(plant.nodes().pneumatic().tpdos().size(), 2u);  // pressures and angle; e-stop (#16)
  EXPECT_EQ(drive.nmtState(), NmtState::kOperational);
  EXPECT_EQ(plant.nodes().driveState(), Cia402State::kReadyToSwitchOn);
  // #16: the drive's own limits, min(peak 0.868, gearhead 7 / (10 x 0.89) = 0.7865) N m =
  // 1812 thousandths of 0.434 N m, and the current in the same proportion.
  EXPECT_EQ(drive.value(0x6072, 0x00), 1812u);
  EXPECT_EQ(drive.value(0x6073, 0x00), 1812u);
  EXPECT_NE(text.find("max torque 0x6072 1812 per mille (0.786 N m)"), std::string::npos) << text;
  // #16: the pneumatic node's deadline of 3 periods, hold 2 s, vent at 2 %.
  EmulatedNode& pneu = plant.nodes().pneumatic();
  EXPECT_EQ(pneu.value(0x2200, 0x01), 3u);
  EXPECT_EQ(pneu.value(0x2200, 0x02), 2000u);
  EXPECT_EQ(pneu.value(0x2200, 0x03), 200u);
}

// #16: a profile that does not map 0x6064 leaves the encoder cross-check off (plant.h), and one
// without 0x2100:04 has no device e-stop: neither reads as a value that was never sent.
TEST(CanStartup, UnmappedMotorPositionAndSafetyInputsAreNotValid) {
  core::DeviceProfile profile = core::defaultProfile();
  auto& drive_tpdo2 = profile.can->drive.tpdos[1].entries;
  drive_tpdo2.erase(drive_tpdo2.begin());   // 0x6064 out, 0x603F stays
  profile.can->pneumatic.tpdos.pop_back();  // no safety inputs
  auto plant = makeEmulatedCanPlant(profile);
  plant->nodes().faults().estop_contact = true;
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  core::SensorFrame f;
  ASSERT_EQ(plant->write(cmd), core::ExchangeStatus::kOk);
  ASSERT_EQ(plant->read(f), core::ExchangeStatus::kOk);
  EXPECT_FALSE(f.joints[0].motor_position_valid);
  EXPECT_FALSE(f.emergency_stop_contact);
}

// #16: a node that acknowledges a safety setting but keeps another value is refused, by name.
TEST(CanStartup, ADriveThatDoesNotKeepItsTorqueLimitIsRefused) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  plant.nodes().drive().sdo_ignore_index = 0x6072;
  try {
    (void)plant.start();
    FAIL() << "started with the drive's default torque limit";
  } catch (const CanStartupError& e) {
    EXPECT_STREQ(e.what(),
                 "drive (node 1): max torque 0x6072:00 reads back 1000 per mille after 1812 per "
                 "mille was written; the node does not keep this limit, refusing to start "
                 "(docs/can-protocol.md)");
  }
}

TEST(CanStartup, ADriveThatDoesNotKeepItsCurrentLimitIsRefused) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  plant.nodes().drive().sdo_ignore_index = 0x6073;
  try {
    (void)plant.start();
    FAIL() << "started with the drive's default current limit";
  } catch (const CanStartupError& e) {
    EXPECT_NE(std::string(e.what()).find("max current 0x6073:00 reads back 1000 per mille"),
              std::string::npos)
        << e.what();
  }
}

TEST(CanStartup, APneumaticNodeWithoutTheDeadlineIsRefused) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  plant.nodes().pneumatic().sdo_ignore_index = 0x2200;
  try {
    (void)plant.start();
    FAIL() << "started without the pneumatic node's deadline";
  } catch (const CanStartupError& e) {
    EXPECT_STREQ(e.what(),
                 "pneumatic node (node 2): RPDO deadline 0x2200:01 reads back 0 ms after 3 ms was "
                 "written; the node does not keep this limit, refusing to start "
                 "(docs/can-protocol.md)");
  }
}

// #16: the emulated drive clamps what it delivers to 0x6072 whatever the target torque. The master
// is configured for a 0.5 N m drive (0x6072 = 1152), the simulated motor behind it could give
// 0.7865 N m: asked for 0.7 N m, the drive delivers 1152 x 0.434 mN m = 0.49997 N m.
TEST(CanStartup, TheDriveDeliversNoMoreThanItsTorqueLimit) {
  core::DeviceProfile narrow = core::defaultProfile();
  narrow.joints.front().params.drive_train.motor_peak_torque_nm = 0.5;
  EmulatedCanPlant plant(narrow, std::make_unique<SimulatedPlant>(core::defaultProfile()));
  (void)plant.start();
  EXPECT_EQ(plant.nodes().drive().value(0x6072, 0x00), 1152u);
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  cmd.joints[0].enable = true;
  core::SensorFrame f;
  for (int i = 0; i < 30; ++i) {  // enabled after 2 SYNCs, the 500 Hz lag settled after 28 more
    cmd.joints[0].motor_torque_nm = 0.7;
    ASSERT_EQ(plant.write(cmd), core::ExchangeStatus::kOk);
    ASSERT_EQ(plant.read(f), core::ExchangeStatus::kOk);
  }
  EXPECT_EQ(f.joints[0].drive_state, core::DriveState::kEnabled);
  EXPECT_NEAR(f.joints[0].motor_torque_actual_nm, 1152 * 0.434e-3, 0.002);
  cmd.joints[0].motor_torque_nm = -0.7;
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(plant.write(cmd), core::ExchangeStatus::kOk);
    ASSERT_EQ(plant.read(f), core::ExchangeStatus::kOk);
  }
  EXPECT_NEAR(f.joints[0].motor_torque_actual_nm, -1152 * 0.434e-3, 0.002);
}

TEST(CanStartup, EnablesTheDriveOnlyWhenTheCommandSaysSoAndStepByStep) {
  const core::DeviceProfile profile = core::defaultProfile();
  auto plant = makeEmulatedCanPlant(profile);
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  cmd.joints[0].enable = true;
  cmd.joints[0].motor_torque_nm = 0.2;
  core::SensorFrame f;
  // ready to switch on -> switched on -> operation enabled: one transition per SYNC; the torque is
  // applied only once the statusword says operation enabled.
  std::vector<core::DriveState> states;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(plant->write(cmd), core::ExchangeStatus::kOk);
    ASSERT_EQ(plant->read(f), core::ExchangeStatus::kOk);
    states.push_back(f.joints[0].drive_state);
  }
  EXPECT_EQ(states[0], core::DriveState::kDisabled);  // switched on
  EXPECT_EQ(states[1], core::DriveState::kEnabled);
  EXPECT_EQ(plant->nodes().driveState(), Cia402State::kOperationEnabled);
  // 0.2 N m = 461 thousandths of 0.434 N m; back: 461 * 0.434e-3 = 0.200074 N m, the drive's 500 Hz
  // lag has settled after 2 ms to within 1 - exp(-2 pi 500 * 0.002) of it.
  EXPECT_NEAR(f.joints[0].motor_torque_actual_nm, 0.2, 0.0015);
  // #16: 0x6064 at the motor axis, through the 20:1 drive train: the motor's 16384 increments per
  // turn (0.38 mrad) against 20 x the joint encoder's 2^17 (20 x 0.048 mrad), origin q = 0.
  EXPECT_TRUE(f.joints[0].motor_position_valid);
  EXPECT_NEAR(f.joints[0].motor_position_rad, 20.0 * f.joints[0].q_rad, 1e-3);
  EXPECT_GT(f.joints[0].motor_position_rad, 80.0);  // q near 235 deg: 82 rad at the motor
  EXPECT_FALSE(f.emergency_stop_contact);
  cmd.joints[0].enable = false;
  ASSERT_EQ(plant->write(cmd), core::ExchangeStatus::kOk);
  ASSERT_EQ(plant->read(f), core::ExchangeStatus::kOk);
  EXPECT_EQ(f.joints[0].drive_state, core::DriveState::kDisabled);
  EXPECT_EQ(plant->nodes().driveState(), Cia402State::kReadyToSwitchOn);
}

TEST(CanStartup, AnAbsentDriveIsNamedWithTheBootTimeout) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  plant.nodes().faults().drive_silent = true;
  try {
    (void)plant.start();
    FAIL() << "start() succeeded without a drive";
  } catch (const CanStartupError& e) {
    EXPECT_STREQ(e.what(),
                 "drive (node 1) absent: no boot-up message within 3000 ms after NMT reset node "
                 "(check power, wiring, "
                 "node ID and bit rate)");
  }
  // On the simulation clock the wait is 3000 ms of plant time, 1 ms per empty poll.
  EXPECT_GE(plant.clock().nowNs(), 3'000'000'000);
  EXPECT_LT(plant.clock().nowNs(), 3'010'000'000);
}

TEST(CanStartup, AnSdoAbortIsReportedWithItsCia301Text) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  plant.nodes().drive().sdo_abort_index = 0x6060;
  try {
    (void)plant.start();
    FAIL() << "start() succeeded although the drive refused 0x6060";
  } catch (const CanStartupError& e) {
    EXPECT_STREQ(e.what(),
                 "drive (node 1): setting modes of operation 0x6060 to 10 (cyclic synchronous "
                 "torque) failed: SDO abort "
                 "0x06090030 (invalid value for parameter (download only))");
  }
}

TEST(CanStartup, AnSdoServerThatDoesNotAnswerTimesOut) {
  const core::DeviceProfile profile = core::defaultProfile();
  EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
  plant.nodes().pneumatic().sdo_silent = true;
  try {
    (void)plant.start();
    FAIL() << "start() succeeded without SDO answers";
  } catch (const CanStartupError& e) {
    EXPECT_STREQ(e.what(),
                 "pneumatic node (node 2): reading the device name 0x1008 failed: SDO timeout: no "
                 "response from the node");
  }
}

TEST(CanStartup, AProfileWithoutACanSectionIsRefusedBeforeAnythingIsSent) {
  core::DeviceProfile profile = core::defaultProfile();
  profile.can.reset();
  try {
    EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
    FAIL() << "constructed without a can section";
  } catch (const core::ProfileError& e) {
    EXPECT_EQ(e.field(), "can");
  }
}

TEST(CanStartup, ABusAbove80PercentIsRefused) {
  core::DeviceProfile profile = core::defaultProfile();
  profile.can->bitrate_bit_s = 500000;  // 1 kHz of these PDOs need 61.6 % of 1 Mbit/s
  try {
    (void)makeCanBusConfig(profile, 1e-3);
    FAIL() << "accepted at 500 kbit/s";
  } catch (const core::ProfileError& e) {
    EXPECT_EQ(e.field(), "can.bitrate_bit_s");
    EXPECT_NE(std::string(e.what()).find("500000 bit/s is too slow"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hybridarm::device::can

namespace hybridarm::device::can {
namespace {

// The two physical faults the supervisor does not detect yet (docs/safety.md "Not covered"): the
// emulation injects them where the air is, behind the node, so a future rule can be tested on them.
// Joint clamped at 235 deg (constant volume), valves commanded closed, bundle b at 300 kPa.
double pressureChangeOverOneSecond(const std::function<void(EmulationFaults&)>& inject) {
  const core::DeviceProfile profile = core::defaultProfile();
  auto sim = std::make_unique<SimulatedPlant>(profile);
  sim->setJointState(0, {4.101523742186674, 0.0, 100.0, 300.0});
  sim->setJointLocked(0, true);
  auto plant = makeEmulatedCanPlant(profile, std::move(sim));
  inject(plant->nodes().faults());
  core::CommandFrame cmd;  // drive off, every valve closed
  cmd.joint_count = 1;
  core::SensorFrame f;
  (void)plant->read(f);
  const double p0 = f.joints[0].pb_kpa;
  for (int i = 0; i < 1000; ++i) {
    (void)plant->write(cmd);
    EXPECT_EQ(plant->read(f), core::ExchangeStatus::kOk);
  }
  return f.joints[0].pb_kpa - p0;
}

TEST(CanPneumaticFaults, WithoutAFaultClosedValvesHoldThePressure) {
  // Sensor noise 0.3 kPa (sigma) and 0.25 kPa steps: a held pressure moves by no more than that.
  EXPECT_LT(std::abs(pressureChangeOverOneSecond([](EmulationFaults&) {})), 1.5);
}

TEST(CanPneumaticFaults, ALeakLowersAPressureTheCommandHolds) {
  // 1 % of the exhaust's conductance open all the time.
  const double dp = pressureChangeOverOneSecond([](EmulationFaults& f) { f.leak_b = 100; });
  EXPECT_LT(dp, -5.0);
}

TEST(CanPneumaticFaults, AStuckInletRaisesAPressureTheCommandHolds) {
  const double dp = pressureChangeOverOneSecond([](EmulationFaults& f) {
    f.stuck_valve = 2;  // inlet b
    f.stuck_opening = 2000;
  });
  EXPECT_GT(dp, 20.0);
}

}  // namespace
}  // namespace hybridarm::device::can

namespace hybridarm::device::can {
namespace {

TEST(SocketCanPlant, OpeningTheProfilesInterfaceHereSaysWhyItCannot) {
  // This machine's kernel has no AF_CAN (#7: that message must be the one a user sees here); on a
  // machine with SocketCAN but no can0, the transport's "does not exist" message.
  try {
    (void)SocketCanPlant::open(core::defaultProfile(), 1e-3);
    FAIL() << "opened can0";
  } catch (const CanStartupError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'can0'"), std::string::npos) << what;
    EXPECT_TRUE(what.find("no SocketCAN support") != std::string::npos ||
                what.find("does not exist") != std::string::npos)
        << what;
  }
}

TEST(SocketCanPlant, TheMasterReceivesOnlyItsNodesFrames) {
  const auto f = masterReceiveFilters(makeCanBusConfig(core::defaultProfile(), 1e-3));
  std::vector<std::uint32_t> ids;
  for (const auto& x : f) ids.push_back(x.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x701, 0x081, 0x581, 0x181, 0x281, 0x702, 0x082, 0x582,
                                             0x182, 0x282}));
}

}  // namespace
}  // namespace hybridarm::device::can
