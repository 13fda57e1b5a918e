#include "device/can/transport/dbc.h"

#include <gtest/gtest.h>

namespace hybridarm::device::can {
namespace {

// A small network in the shape of the exoskeleton's: a drive PDO with signed and scaled signals,
// an extended-id pneumatic frame, a motorola signal, comments and value names over several lines.
constexpr const char* kDbc = R"(VERSION "test 1"

NS_ :
	NS_DESC_
	CM_
	BA_DEF_
	VAL_

BS_:

BU_: Master Drive Pneumatic

BO_ 385 DriveTpdo1: 8 Drive
 SG_ Statusword : 0|16@1+ (1,0) [0|65535] "" Master
 SG_ TorqueActual : 16|16@1- (0.001,0) [-32.768|32.767] "rated" Master
 SG_ PositionActual : 32|32@1- (1,0) [0|0] "inc" Master

BO_ 2147485233 PneumaticPressures: 6 Pneumatic
 SG_ PressureA : 0|12@1+ (0.25,-100) [-100|923.75] "kPa" Master
 SG_ PressureB : 12|12@1+ (0.25,-100) [-100|923.75] "kPa" Master
 SG_ ValveState : 24|2@1+ (1,0) [0|3] "" Master,Drive
 SG_ Temperature : 40|8@1- (0.5,20) [-44|50] "degC" Master

BO_ 1792 MotorolaTest: 2 Vector__XXX
 SG_ BigEndianWord : 7|16@0+ (1,0) [0|0] "" Vector__XXX

BA_DEF_ BO_ "GenMsgCycleTime" INT 0 10000;
BA_ "GenMsgCycleTime" BO_ 385 1;

CM_ BO_ 385 "Transmit PDO 1 of the drive";
CM_ SG_ 2147485233 PressureA "Bundle A
pressure, gauge";
VAL_ 2147485233 ValveState 0 "closed" 1 "inlet" 2 "exhaust" 3 "invalid" ;
)";

Dbc parsed() {
  DbcParseResult r = parseDbc(kDbc);
  EXPECT_TRUE(r) << r.error;
  return r ? *r.dbc : Dbc{};
}

CanFrame frame(std::uint32_t id, bool extended, std::vector<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.flags = extended ? CanFrame::kExtended : 0;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

TEST(Dbc, ParsesTheSubset) {
  const Dbc dbc = parsed();
  EXPECT_EQ(dbc.version, "test 1");
  EXPECT_EQ(dbc.nodes, (std::vector<std::string>{"Master", "Drive", "Pneumatic"}));
  ASSERT_EQ(dbc.messages.size(), 3U);
  const DbcMessage* tpdo = dbc.message(0x181, false);
  ASSERT_NE(tpdo, nullptr);
  EXPECT_EQ(tpdo->name, "DriveTpdo1");
  EXPECT_EQ(tpdo->comment, "Transmit PDO 1 of the drive");
  const DbcMessage* p = dbc.message("PneumaticPressures");
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(p->extended);
  EXPECT_EQ(p->id, 2147485233U - 2147483648U);  // 0x631
  EXPECT_EQ(p->signal("PressureA")->comment, "Bundle A\npressure, gauge");
  EXPECT_EQ(p->signal("ValveState")->receivers, (std::vector<std::string>{"Master", "Drive"}));
  EXPECT_EQ(p->signal("ValveState")->value_names.size(), 4U);
  EXPECT_EQ(dbc.message(0x631, false), nullptr);  // standard and extended ids are distinct
}

TEST(Dbc, DecodesSignedScaledAndOffsetSignals) {
  const Dbc dbc = parsed();
  // Statusword 0x0637, torque -250 = 0xFF06 → -0.250 rated, position -100000 = 0xFFFE7960.
  auto d = decodeFrame(dbc, frame(0x181, false, {0x37, 0x06, 0x06, 0xFF, 0x60, 0x79, 0xFE, 0xFF}));
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->error.empty()) << d->error;
  ASSERT_EQ(d->signals.size(), 3U);
  EXPECT_EQ(d->signals[0].raw, 0x0637U);
  EXPECT_DOUBLE_EQ(d->signals[0].physical, 0x0637);
  EXPECT_EQ(d->signals[1].value, -250);
  EXPECT_DOUBLE_EQ(d->signals[1].physical, -0.250);
  EXPECT_EQ(d->signals[1].unit, "rated");
  EXPECT_EQ(d->signals[2].value, -100000);
}

TEST(Dbc, DecodesTwelveBitFieldsAcrossBytesOfAnExtendedFrame) {
  const Dbc dbc = parsed();
  // PressureA raw 0x6A4 = 1700 → 1700 * 0.25 - 100 = 325 kPa; PressureB raw 0x190 = 400 → 0 kPa.
  // Bytes (intel): b0 = 0xA4, b1 = low nibble 0x6 | (0x190 & 0xF) << 4 = 0x06, b2 = 0x190 >> 4 =
  // 0x19. ValveState (bits 24-25) = 2 "exhaust"; Temperature (byte 5) = -8 → -8 * 0.5 + 20 = 16
  // degC.
  auto d = decodeFrame(dbc, frame(0x631, true, {0xA4, 0x06, 0x19, 0x02, 0x00, 0xF8}));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message->name, "PneumaticPressures");
  EXPECT_DOUBLE_EQ(d->signals[0].physical, 325.0);
  EXPECT_EQ(d->signals[0].unit, "kPa");
  EXPECT_DOUBLE_EQ(d->signals[1].physical, 0.0);
  EXPECT_EQ(d->signals[2].value, 2);
  EXPECT_EQ(d->signals[2].value_name, "exhaust");
  EXPECT_DOUBLE_EQ(d->signals[3].physical, 16.0);
  EXPECT_TRUE(d->signals[3].in_range);
}

TEST(Dbc, DecodesMotorola) {
  const Dbc dbc = parsed();
  // Start bit 7 (MSB of byte 0), 16 bits big-endian: bytes 12 34 → 0x1234.
  auto d = decodeFrame(dbc, frame(0x700, false, {0x12, 0x34}));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->signals[0].raw, 0x1234U);
}

TEST(Dbc, ShortFramesRemoteFramesAndUnknownIds) {
  const Dbc dbc = parsed();
  auto shortf = decodeFrame(dbc, frame(0x181, false, {1, 2}));
  ASSERT_TRUE(shortf);
  EXPECT_TRUE(shortf->signals.empty());
  EXPECT_EQ(shortf->error, "the frame has 2 bytes, message DriveTpdo1 has 8");
  CanFrame rtr = frame(0x181, false, {});
  rtr.flags = CanFrame::kRemote;
  auto r = decodeFrame(dbc, rtr);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->signals.empty());
  EXPECT_FALSE(decodeFrame(dbc, frame(0x182, false, {})));
}

TEST(Dbc, EachErrorNamesItsLine) {
  struct Case {
    std::string text;
    std::string error;
  };
  const std::string head = "VERSION \"\"\nBU_: A B\n";  // lines 1-2
  const Case cases[] = {
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n SG_ S : 8|8@1+ (1,0) [0|1] "
              "\"\" B\n",
       "line 5: signal S is defined twice in message M"},
      {head + "BO_ 100 M: 2 A\n SG_ S : 8|16@1+ (1,0) [0|1] \"\" B\n",
       "line 4: signal S (start 8, 16 bits, intel) does not fit in message M's 2 bytes"},
      {head + "BO_ 100 M: 9 A\n",
       "line 3: BO_ M: length 9 is more than 8 bytes (CAN FD is not supported)"},
      {head + "BO_ 2048 M: 8 A\n",
       "line 3: BO_ M: identifier 2048 does not fit 11 bits (a 29-bit identifier needs bit 31 set: "
       "id + 2147483648)"},
      {head + "BO_ 100 M: 8 A\nBO_ 100 N: 8 A\n",
       "line 4: BO_ N: identifier 100 is already used by M"},
      {head + "BO_ 100 M: 8 C\n", "line 3: BO_ M: transmitter 'C' is not a node of BU_"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" C\n",
       "line 4: signal S: receiver 'C' is not a node of BU_"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@2+ (1,0) [0|1] \"\" B\n",
       "line 4: signal S: the byte order after '@' must be 1 (intel) or 0 (motorola)"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1* (1,0) [0|1] \"\" B\n",
       "line 4: signal S: the byte order must be followed by '+' (unsigned) or '-' (signed)"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (x,0) [0|1] \"\" B\n",
       "line 4: signal S: the factor is not a number"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (0,0) [0|1] \"\" B\n",
       "line 4: signal S: the factor is zero"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [2|1] \"\" B\n",
       "line 4: signal S: the minimum is greater than the maximum"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|0@1+ (1,0) [0|1] \"\" B\n",
       "line 4: signal S: length 0 is not 1..64 bits"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] B\n",
       "line 4: signal S needs a quoted unit (\"\" for none)"},
      {head + "BO_ 100 M: 8 A\n SG_ S M : 0|8@1+ (1,0) [0|1] \"\" B\n",
       "line 4: signal S: multiplexed signals are not supported"},
      {head + " SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n",
       "line 3: SG_ outside a message (it must follow BO_)"},
      {head + "BO_ 100 M: 8 A\nCM_ SG_ 100 T \"x\";\n",
       "line 4: CM_ SG_ refers to signal 'T', which message M does not have"},
      {head + "CM_ BO_ 7 \"x\";\n", "line 3: CM_ BO_ refers to message 7, which no BO_ defines"},
      {head + "BO_ 100 M: 8 A\nCM_ BO_ 100 \"never\nclosed;\n",
       "line 4: CM_ is not terminated by ';' (unclosed string)"},
      {head + "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\nVAL_ 100 S 0 \"a\" 1 ;\n",
       "line 5: VAL_ S: value 1 needs a quoted name"},
      {head + "FOO_ 1 2 3\n", "line 3: unknown keyword 'FOO_'"},
      {head + "SIG_VALTYPE_ 100 S : 1;\n",
       "line 3: float signals (SIG_VALTYPE_) are not supported"},
      {head + "BO_ M: 8 A\n", "line 3: BO_ needs a message identifier (a decimal number)"},
      {head + "BO_ 100 M 8 A\n", "line 3: BO_ M needs ':' after its name"},
      {head + "BO_ 100 M: 8 A extra\n", "line 3: unexpected 'extra' after BO_ M"},
  };
  for (const Case& c : cases) {
    DbcParseResult r = parseDbc(c.text);
    EXPECT_FALSE(r) << c.text;
    EXPECT_EQ(r.error, c.error) << c.text;
  }
}

TEST(Dbc, DecodesACandumpLogWithErrorFrames) {
  const std::string log =
      "(1700000000.000001) vcan0 181#3706000000000000\n"
      "(1700000000.000002) vcan0 00000631#A4061902 00F8\n";
  DecodedLog bad = decodeCandumpWithDbc(log, std::string_view(kDbc));
  EXPECT_EQ(bad.error, "candump log line 2: unexpected blank or extra field after the frame");

  const std::string good =
      "(1700000000.000001) vcan0 181#3706060060000000\n"
      "(1700000000.000002) vcan0 00000631#A4061902003E\n"
      "(1700000000.000003) vcan0 080#\n"
      "(1700000000.000004) vcan0 20000040#0000000000000000\n";
  DecodedLog d = decodeCandumpWithDbc(good, std::string_view(kDbc));
  ASSERT_TRUE(d.ok()) << d.error;
  ASSERT_EQ(d.records.size(), 4U);
  EXPECT_EQ(d.records[0].message_name, "DriveTpdo1");
  EXPECT_DOUBLE_EQ(d.records[0].signals[1].physical, 0.006);  // 0x0006 thousandths
  EXPECT_EQ(d.records[1].message_name, "PneumaticPressures");
  EXPECT_DOUBLE_EQ(d.records[1].signals[3].physical, 51.0);  // 0x3E = 62 → 31 + 20 degC
  EXPECT_FALSE(d.records[1].signals[3].in_range);            // above its maximum of 50
  EXPECT_EQ(d.records[2].message_name, "");                  // SYNC is not in this DBC
  EXPECT_EQ(d.records[3].message_name, "error frame");
  EXPECT_NE(d.records[3].note.find("bus-off"), std::string::npos);

  DecodedLog bad_dbc = decodeCandumpWithDbc(good, std::string_view("BO_ x"));
  EXPECT_EQ(bad_dbc.error.rfind("DBC line 1: ", 0), 0U) << bad_dbc.error;
}

}  // namespace
}  // namespace hybridarm::device::can
