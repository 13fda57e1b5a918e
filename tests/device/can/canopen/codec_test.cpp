// CANopen codecs, PDO layouts, the CiA 402 state machine and the bus configuration (#7): frames
// checked byte by byte against CiA 301 / CiA 402, values by hand.
#include <gtest/gtest.h>

#include "core/profile/device_profile.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/can_scaling.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/canopen/cia402.h"
#include "device/can/canopen/pdo_map.h"

namespace hybridarm::device::can {
namespace {

TEST(Nmt, StartNode2IsTwoBytesOnId0) {
  const CanFrame f = encodeNmt(NmtCommand::kStart, 2);
  EXPECT_EQ(f.id, 0x000u);
  ASSERT_EQ(f.dlc, 2);
  EXPECT_EQ(f.data[0], 0x01);
  EXPECT_EQ(f.data[1], 0x02);
  const auto r = decodeNmt(encodeNmt(NmtCommand::kResetCommunication, 0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->command, NmtCommand::kResetCommunication);
  EXPECT_EQ(r->node_id, 0);
  CanFrame bad = f;
  bad.data[0] = 0x03;  // no such command specifier
  EXPECT_FALSE(decodeNmt(bad));
  bad = f;
  bad.dlc = 1;
  EXPECT_FALSE(decodeNmt(bad));
  bad = f;
  bad.data[1] = 128;  // node IDs end at 127
  EXPECT_FALSE(decodeNmt(bad));
}

TEST(Heartbeat, StateByteAndNodeFromTheId) {
  const CanFrame f = encodeHeartbeat(1, NmtState::kOperational);
  EXPECT_EQ(f.id, 0x701u);
  EXPECT_EQ(f.dlc, 1);
  EXPECT_EQ(f.data[0], 0x05);
  const auto hb = decodeHeartbeat(f);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->node_id, 1);
  EXPECT_EQ(hb->state, NmtState::kOperational);
  CanFrame boot = encodeHeartbeat(2, NmtState::kBootUp);
  EXPECT_EQ(decodeHeartbeat(boot)->state, NmtState::kBootUp);
  boot.data[0] = 0x06;  // not a state of CiA 301 Table 57
  EXPECT_FALSE(decodeHeartbeat(boot));
  boot.id = 0x700;  // node 0 does not exist
  boot.data[0] = 0x05;
  EXPECT_FALSE(decodeHeartbeat(boot));
}

TEST(Sync, WithAndWithoutCounter) {
  EXPECT_EQ(encodeSync(0x80, 0).dlc, 0);
  const CanFrame c = encodeSync(0x80, 7);
  EXPECT_EQ(c.dlc, 1);
  EXPECT_EQ(c.data[0], 7);
  EXPECT_TRUE(isSync(c, 0x80));
  EXPECT_FALSE(isSync(c, 0x81));
}

TEST(Emcy, OvercurrentFromTheDrive) {
  Emcy e;
  e.node_id = 1;
  e.error_code = 0x2310;
  e.error_register = 0x03;
  const CanFrame f = encodeEmcy(e);
  EXPECT_EQ(f.id, 0x081u);
  ASSERT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[0], 0x10);  // little-endian error code
  EXPECT_EQ(f.data[1], 0x23);
  EXPECT_EQ(f.data[2], 0x03);
  const auto d = decodeEmcy(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->error_code, 0x2310);
  EXPECT_EQ(emcyText(0x2310), "overcurrent: the motor current exceeded the drive's limit");
  EXPECT_EQ(emcyText(0x8250),
            "RPDO timeout: the drive received no command in time (its own watchdog)");
  EXPECT_EQ(emcyText(0x3299), "voltage error");  // class from the high byte
  EXPECT_EQ(errorRegisterText(0x03), "current error");
  CanFrame sync = f;
  sync.id = 0x080;  // SYNC, not EMCY
  EXPECT_FALSE(decodeEmcy(sync));
}

TEST(Sdo, ExpeditedDownloadOfFourBytes) {
  SdoMessage m;
  m.command = SdoCommand::kInitiateDownload;
  m.index = 0x60A9;
  m.subindex = 0;
  m.expedited = true;
  m.size_indicated = true;
  m.length = 4;
  m.data = {0x00, 0x47, 0xB4, 0xFD};
  const CanFrame f = encodeSdoRequest(1, m);
  EXPECT_EQ(f.id, 0x601u);
  // 0x23: ccs 1, n 0, e 1, s 1 (CiA 301 7.2.4.3.3).
  const std::array<std::uint8_t, 8> want{0x23, 0xA9, 0x60, 0x00, 0x00, 0x47, 0xB4, 0xFD};
  EXPECT_EQ(f.data, want);
  const auto d = decodeSdoRequest(f);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->expedited);
  EXPECT_EQ(d->length, 4);
  EXPECT_EQ(d->index, 0x60A9);
}

TEST(Sdo, ExpeditedOneByteHasN3) {
  SdoMessage m;
  m.command = SdoCommand::kInitiateDownload;
  m.index = 0x6060;
  m.expedited = true;
  m.size_indicated = true;
  m.length = 1;
  m.data[0] = 10;
  const CanFrame f = encodeSdoRequest(1, m);
  EXPECT_EQ(f.data[0], 0x2F);  // n = 3 unused bytes
  EXPECT_EQ(decodeSdoRequest(f)->length, 1);
}

TEST(Sdo, SegmentsAndAbortRoundTrip) {
  SdoMessage seg;
  seg.command = SdoCommand::kUploadSegment;
  seg.toggle = true;
  seg.last = true;
  seg.length = 2;
  seg.data[0] = 'd';
  seg.data[1] = ')';
  const CanFrame f = encodeSdoResponse(1, seg);
  EXPECT_EQ(f.id, 0x581u);
  EXPECT_EQ(f.data[0], 0x1B);  // scs 0, t 1, n 5, c 1
  const auto d = decodeSdoResponse(f);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->toggle);
  EXPECT_TRUE(d->last);
  EXPECT_EQ(d->length, 2);
  SdoMessage a;
  a.command = SdoCommand::kAbort;
  a.index = 0x6060;
  a.abort_code = kSdoAbortValueRange;
  const CanFrame af = encodeSdoResponse(1, a);
  EXPECT_EQ(af.data[0], 0x80);
  EXPECT_EQ(af.data[4], 0x30);
  EXPECT_EQ(af.data[7], 0x06);
  EXPECT_EQ(decodeSdoResponse(af)->abort_code, 0x06090030u);
  EXPECT_EQ(sdoAbortText(0x06090030), "invalid value for parameter (download only)");
  EXPECT_EQ(sdoAbortText(0x12345678), "unknown abort code");
  CanFrame shortf = af;
  shortf.dlc = 7;
  EXPECT_FALSE(decodeSdoResponse(shortf));
  CanFrame bad = af;
  bad.data[0] = 0xE0;  // command specifier 7
  EXPECT_FALSE(decodeSdoResponse(bad));
}

core::PdoProfile pdo(std::uint32_t cob, std::vector<core::PdoEntry> e) {
  return {cob, std::move(e)};
}

TEST(Pdo, DriveTpdo1PacksStatuswordTorqueVelocityLittleEndian) {
  const PdoLayout l = makeLayout(pdo(0x181, {{0x6041, 0, 16}, {0x6077, 0, 16}, {0x606C, 0, 32}}),
                                 NodeRole::kDrive, PdoDirection::kTpdo, "t");
  EXPECT_EQ(l.dlc, 8);
  RawSignals v{};
  v[static_cast<std::size_t>(Signal::kStatusword)] = 0x0237;
  v[static_cast<std::size_t>(Signal::kTorqueActual)] = -461;  // -0.2 N m in thousandths of 0.434
  v[static_cast<std::size_t>(Signal::kVelocityActual)] = -1000000;
  const CanFrame f = encodePdo(l, v);
  const std::array<std::uint8_t, 8> want{0x37, 0x02, 0x33, 0xFE, 0xC0, 0xBD, 0xF0, 0xFF};
  EXPECT_EQ(f.data, want);
  RawSignals back{};
  ASSERT_TRUE(decodePdo(l, f, back));
  EXPECT_EQ(back[static_cast<std::size_t>(Signal::kTorqueActual)], -461);
  EXPECT_EQ(back[static_cast<std::size_t>(Signal::kVelocityActual)], -1000000);
  CanFrame shortf = f;
  shortf.dlc = 6;
  EXPECT_FALSE(decodePdo(l, shortf, back));
}

TEST(Pdo, LayoutsRefuseObjectsOfTheWrongNodeDirectionOrLength) {
  EXPECT_THROW(
      (void)makeLayout(pdo(0x201, {{0x6041, 0, 16}}), NodeRole::kDrive, PdoDirection::kRpdo, "p"),
      core::ProfileError);  // statusword is the drive's output
  EXPECT_THROW(
      (void)makeLayout(pdo(0x201, {{0x2000, 1, 16}}), NodeRole::kDrive, PdoDirection::kRpdo, "p"),
      core::ProfileError);  // the pneumatic node's valve
  try {
    (void)makeLayout(pdo(0x201, {{0x6040, 0, 16}, {0x6071, 0, 32}}), NodeRole::kDrive,
                     PdoDirection::kRpdo, "can.drive.rpdos[0]");
    FAIL();
  } catch (const core::ProfileError& e) {
    EXPECT_EQ(e.field(), "can.drive.rpdos[0].objects[1]");
    EXPECT_STREQ(e.what(),
                 "can.drive.rpdos[0].objects[1]: object 0x6071:00 (target torque) has 16 bits, the "
                 "profile maps 32");
  }
}

TEST(Scaling, ValuesAtTheProtocolEdge) {
  EXPECT_EQ(torqueToPerMille(0.434, 0.434), 1000);
  EXPECT_EQ(torqueToPerMille(-0.787, 0.434), -1813);  // 0.787 / 0.434 = 1.8134
  EXPECT_EQ(torqueToPerMille(100.0, 0.434), 32767);   // saturated, never wrapped
  EXPECT_EQ(torqueToPerMille(std::nan(""), 0.434), 0);
  EXPECT_EQ(openingToRaw(0.5), 5000);
  EXPECT_EQ(openingToRaw(1.7), 10000);
  EXPECT_EQ(pressureToRaw(600.25), 12005);
  EXPECT_DOUBLE_EQ(rawToPressure(12005), 600.25);
  // 235 deg = 4.10152 rad = 85560.9 counts of 2^17 per turn.
  EXPECT_EQ(angleToCounts(4.101523742186674), 85561);
  EXPECT_NEAR(rawToVelocity(1000000), 1000.0 * 2.0 * 3.141592653589793 / 60.0, 1e-9);  // 1000 rpm
}

TEST(Cia402, StatuswordsOfTheStates) {
  EXPECT_EQ(stateFromStatusword(0x0250), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(stateFromStatusword(0x0231), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(stateFromStatusword(0x0233), Cia402State::kSwitchedOn);
  EXPECT_EQ(stateFromStatusword(0x0237), Cia402State::kOperationEnabled);
  EXPECT_EQ(stateFromStatusword(0x0217), Cia402State::kQuickStopActive);
  EXPECT_EQ(stateFromStatusword(0x0208), Cia402State::kFault);
  EXPECT_EQ(stateFromStatusword(0x021F), Cia402State::kFaultReactionActive);
  for (const auto s :
       {Cia402State::kSwitchOnDisabled, Cia402State::kReadyToSwitchOn, Cia402State::kSwitchedOn,
        Cia402State::kOperationEnabled, Cia402State::kQuickStopActive, Cia402State::kFault}) {
    EXPECT_EQ(stateFromStatusword(statuswordOf(s)), s) << cia402StateName(s);
  }
  EXPECT_EQ(driveStateOf(Cia402State::kSwitchedOn), core::DriveState::kDisabled);
  EXPECT_EQ(driveStateOf(Cia402State::kFaultReactionActive), core::DriveState::kFault);
}

TEST(Cia402, MasterAndDriveWalkToOperationEnabledAndBack) {
  Cia402Master m;
  Cia402Drive d;
  std::vector<std::uint16_t> cws;
  for (int i = 0; i < 4; ++i) {
    cws.push_back(m.controlword(true, d.state()));
    d.applyControlword(cws.back());
  }
  EXPECT_EQ(cws, (std::vector<std::uint16_t>{0x0006, 0x0007, 0x000F, 0x000F}));
  EXPECT_EQ(d.state(), Cia402State::kOperationEnabled);
  EXPECT_TRUE(Cia402Master::torqueAllowed(true, d.state()));
  d.applyControlword(m.controlword(false, d.state()));  // shutdown: power stage off (transition 8)
  EXPECT_EQ(d.state(), Cia402State::kReadyToSwitchOn);
  d.applyControlword(kCwQuickStop);  // from ready: quick stop goes to switch on disabled (7)
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
}

TEST(Cia402, AFaultIsResetOnlyByARisingEdgeAndOnlyWhenDisabled) {
  Cia402Master m;
  Cia402Drive d;
  d.fault();
  EXPECT_EQ(m.controlword(true, d.state()), kCwDisableVoltage);  // never reset while wanted enabled
  d.applyControlword(kCwDisableVoltage);
  EXPECT_EQ(d.state(), Cia402State::kFault);
  const std::uint16_t cw = m.controlword(false, d.state());
  EXPECT_EQ(cw, kCwFaultReset);
  d.applyControlword(cw);
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
  d.fault();
  d.applyControlword(kCwFaultReset);  // bit 7 still high from before: no edge
  EXPECT_EQ(d.state(), Cia402State::kFault);
}

TEST(CanBusConfig, TheDefaultProfileUses75PercentOfTheBus) {
  const CanBusConfig c = makeCanBusConfig(core::defaultProfile(), 1e-3);
  // Per ms, worst-case stuffing (bus_load.h: 34 + 8n stuffable bits, (g - 1) / 4 stuff bits, 13
  // fixed): SYNC 0 B 55 bits, drive RPDO1 4 B 95, pneumatic RPDO1 8 B 135, drive TPDO1 8 B 135,
  // drive TPDO2 6 B 115, pneumatic TPDO1 8 B 135, pneumatic TPDO2 1 B 65 (the e-stop contact,
  // #16) = 735 bits; two heartbeats of 1 B (65 bits) at 100 Hz = 13 bits per ms. 748 bits per
  // 1000 bits = 74.8 %, below the 80 % limit.
  EXPECT_NEAR(c.bus_load, 0.748, 1e-9);
  EXPECT_LE(c.bus_load, kMaxBusLoad);
  EXPECT_EQ(c.drive.node_id, 1);
  EXPECT_EQ(c.pneumatic.tpdos.front().dlc, 8);
  EXPECT_DOUBLE_EQ(c.rated_torque_nm, 0.434);
}

TEST(CanBusConfig, AMissingRequiredObjectIsNamed) {
  core::DeviceProfile p = core::defaultProfile();
  p.can->pneumatic.tpdos[0].entries.pop_back();  // no joint angle
  try {
    (void)makeCanBusConfig(p, 1e-3);
    FAIL();
  } catch (const core::ProfileError& e) {
    EXPECT_EQ(e.field(), "can.pneumatic_node");
    EXPECT_STREQ(
        e.what(),
        "can.pneumatic_node: object 0x2100:03 (joint angle) must be mapped into a TPDO, the CAN "
        "plant needs it every cycle");
  }
}

TEST(CanBusConfig, AResponseWaitAsLongAsThePeriodIsRefused) {
  core::DeviceProfile p = core::defaultProfile();
  p.can->response_wait_us = 1000;
  try {
    (void)makeCanBusConfig(p, 1e-3);
    FAIL();
  } catch (const core::ProfileError& e) {
    EXPECT_EQ(e.field(), "can.response_wait_us");
  }
}

}  // namespace
}  // namespace hybridarm::device::can
