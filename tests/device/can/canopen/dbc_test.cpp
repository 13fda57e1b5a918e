// resources/can/hybridarm.dbc describes the frames the master and the nodes put on the bus (#7):
// every PDO of the default profile with its COB-ID and DLC, and the physical values a standard
// DBC tool computes from them equal the SI values the CAN plant uses.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/profile/device_profile.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/can_scaling.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/transport/dbc.h"

namespace hybridarm::device::can {
namespace {

Dbc loadDbc() {
  std::ifstream in(std::string(HYBRIDARM_SOURCE_DIR) + "/resources/can/hybridarm.dbc");
  std::stringstream s;
  s << in.rdbuf();
  DbcParseResult r = parseDbc(s.str());
  EXPECT_TRUE(r) << r.error;
  return r ? *r.dbc : Dbc{};
}

double physical(const Dbc& dbc, const CanFrame& f, std::string_view signal) {
  const auto d = decodeFrame(dbc, f);
  EXPECT_TRUE(d.has_value()) << "no message for 0x" << std::hex << f.id;
  if (!d) return 0.0;
  EXPECT_EQ(d->error, "");
  for (const auto& s : d->signals) {
    if (s.name == signal) return s.physical;
  }
  ADD_FAILURE() << "no signal " << signal;
  return 0.0;
}

TEST(Dbc, EveryPdoOfTheDefaultProfileIsInTheDbcWithItsLength) {
  const Dbc dbc = loadDbc();
  const CanBusConfig c = makeCanBusConfig(core::defaultProfile(), 1e-3);
  int n = 0;
  for (const auto* node : {&c.drive, &c.pneumatic}) {
    for (const auto* list : {&node->rpdos, &node->tpdos}) {
      for (const auto& l : *list) {
        const DbcMessage* m = dbc.message(l.cob_id, false);
        ASSERT_NE(m, nullptr) << "0x" << std::hex << l.cob_id;
        EXPECT_EQ(m->dlc, l.dlc) << m->name;
        ++n;
      }
    }
    for (const std::uint32_t id : {kEmcyBase + node->node_id, kHeartbeatBase + node->node_id,
                                   kSdoRxBase + node->node_id, kSdoTxBase + node->node_id}) {
      EXPECT_NE(dbc.message(id, false), nullptr) << "0x" << std::hex << id;
    }
  }
  EXPECT_EQ(n, 6);
  EXPECT_EQ(dbc.message(0x080, false)->dlc, 0);  // SYNC without counter
  EXPECT_EQ(dbc.message(0x000, false)->dlc, 2);  // NMT
}

TEST(Dbc, PhysicalValuesAreTheSiValuesOfThePlant) {
  const Dbc dbc = loadDbc();
  const CanBusConfig c = makeCanBusConfig(core::defaultProfile(), 1e-3);
  RawSignals v{};
  v[static_cast<std::size_t>(Signal::kTargetTorque)] = torqueToPerMille(0.2, 0.434);  // 461
  v[static_cast<std::size_t>(Signal::kVelocityActual)] =
      velocityToRaw(104.71975511965977);  // 1000 rpm
  v[static_cast<std::size_t>(Signal::kPressureA)] = pressureToRaw(600.25);
  v[static_cast<std::size_t>(Signal::kJointAngle)] = angleToCounts(4.101523742186674);  // 235 deg
  v[static_cast<std::size_t>(Signal::kInletB)] = openingToRaw(0.375);
  // #16: 0x6064 at the motor axis, 3 turns and a quarter = 53248 increments = 20.420352 rad.
  v[static_cast<std::size_t>(Signal::kPositionActual)] =
      motorAngleToIncrements(6.5 * 3.14159265358979);
  EXPECT_NEAR(physical(dbc, encodePdo(c.drive.rpdos[0], v), "Drive_TargetTorque"), 0.2,
              0.000434 / 2);
  EXPECT_NEAR(physical(dbc, encodePdo(c.drive.tpdos[0], v), "Drive_VelocityActual"), 1000.0, 1e-9);
  EXPECT_NEAR(physical(dbc, encodePdo(c.pneumatic.tpdos[0], v), "Pressure_A"), 600.25, 1e-9);
  EXPECT_NEAR(physical(dbc, encodePdo(c.pneumatic.tpdos[0], v), "Joint_Angle"), 235.0,
              360.0 / 131072);
  EXPECT_NEAR(physical(dbc, encodePdo(c.pneumatic.rpdos[0], v), "Valve_InletB"), 0.375, 1e-12);
  EXPECT_EQ(v[static_cast<std::size_t>(Signal::kPositionActual)], 53248);
  EXPECT_NEAR(physical(dbc, encodePdo(c.drive.tpdos[1], v), "Drive_PositionActual"),
              6.5 * 3.14159265358979, 2 * 3.14159265358979 / 16384 / 2);
  v[static_cast<std::size_t>(Signal::kSafetyInputs)] = kSafetyInputEmergencyStop;  // #16
  EXPECT_EQ(physical(dbc, encodePdo(c.pneumatic.tpdos[1], v), "EStop_Open"), 1.0);
  const auto hb = decodeFrame(dbc, encodeHeartbeat(1, NmtState::kOperational));
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->signals.at(0).value_name, "operational");
}

}  // namespace
}  // namespace hybridarm::device::can

#include <filesystem>

#include "device/can/emulation/emulated_can_plant.h"
#include "device/can/transport/candump_recorder.h"

namespace hybridarm::device::can {
namespace {

TEST(Dbc, ARecordedEmulatedSessionDecodesWithTheProjectsDbc) {
  const std::filesystem::path log =
      std::filesystem::path(HYBRIDARM_BINARY_DIR) / "can_session_test.log";
  const core::DeviceProfile profile = core::defaultProfile();
  std::uint64_t frames = 0;
  {
    CandumpRecorder recorder(log.string(), "can-emulated");
    EmulatedCanPlant plant(profile, std::make_unique<SimulatedPlant>(profile));
    plant.master().setRecorder(&recorder);
    (void)plant.start();
    core::CommandFrame cmd;
    cmd.joint_count = 1;
    cmd.joints[0].enable = true;
    cmd.joints[0].motor_torque_nm = 0.1;
    cmd.joints[0].bundle_b.inlet_opening = 0.25;
    core::SensorFrame f;
    for (int i = 0; i < 100; ++i) {
      (void)plant.write(cmd);
      (void)plant.read(f);
    }
    recorder.stop();
    EXPECT_EQ(recorder.dropped(), 0u);
    frames = recorder.written();
  }
  // 100 cycles of 3 frames out and 3 in, 10 heartbeats of each node, plus the start-up.
  EXPECT_GT(frames, 600u);
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::ifstream d(std::string(HYBRIDARM_SOURCE_DIR) + "/resources/can/hybridarm.dbc");
  std::stringstream dbc;
  dbc << d.rdbuf();
  const DecodedLog decoded = decodeCandumpWithDbc(text.str(), dbc.str());
  ASSERT_TRUE(decoded.ok()) << decoded.error;
  ASSERT_EQ(decoded.records.size(), frames);
  std::size_t unknown = 0;
  std::size_t inlet_quarter = 0;
  for (const auto& r : decoded.records) {
    if (r.message_name.empty()) ++unknown;
    EXPECT_EQ(r.note, "") << r.message_name;
    for (const auto& s : r.signals) {
      if (s.name == "Valve_InletB" && std::abs(s.physical - 0.25) < 1e-9) ++inlet_quarter;
    }
  }
  EXPECT_EQ(unknown, 0u);          // every frame on the bus is in the DBC
  EXPECT_EQ(inlet_quarter, 100u);  // and the valve command reads back as sent
}

}  // namespace
}  // namespace hybridarm::device::can
