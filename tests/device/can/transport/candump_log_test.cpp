#include "device/can/transport/candump_log.h"

#include <gtest/gtest.h>

#include <vector>

namespace hybridarm::device::can {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::vector<std::uint8_t> bytes,
               std::int64_t t_ns, int dlc = -1) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.dlc = static_cast<std::uint8_t>(dlc >= 0 ? dlc : static_cast<int>(bytes.size()));
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  f.timestamp_ns = t_ns;
  return f;
}

TEST(CandumpLog, WritesCandumpsFormat) {
  EXPECT_EQ(formatCandumpLine(frame(0x123, 0, {0xDE, 0xAD, 0xBE, 0xEF}, 1'700'000'000'123'456'000),
                              "can0"),
            "(1700000000.123456) can0 123#DEADBEEF");
  EXPECT_EQ(formatCandumpLine(frame(0x80, 0, {}, 5'000'001'999), "vcan0"),
            "(0000000005.000001) vcan0 080#");  // seconds %010lu, micros truncated
  EXPECT_EQ(formatCandumpLine(frame(0x701, CanFrame::kRemote, {}, 0, 1), "can0"),
            "(0000000000.000000) can0 701#R1");
  EXPECT_EQ(formatCandumpLine(frame(0x701, CanFrame::kRemote, {}, 0), "can0"),
            "(0000000000.000000) can0 701#R");
  EXPECT_EQ(formatCandumpLine(frame(0x18FF50E5, CanFrame::kExtended, {1}, 0), "can1"),
            "(0000000000.000000) can1 18FF50E5#01");
  // Error frame: CAN_ERR_FLAG (0x20000000) | CAN_ERR_BUSOFF (0x40), as candump prints it.
  EXPECT_EQ(formatCandumpLine(frame(0x40, CanFrame::kError, {0, 0, 0, 0, 0, 0, 0, 0}, 0), "can0"),
            "(0000000000.000000) can0 20000040#0000000000000000");
}

TEST(CandumpLog, RefusesWhatTheFormatCannotHold) {
  EXPECT_THROW((void)formatCandumpLine(frame(0x800, 0, {}, 0), "can0"), std::invalid_argument);
  EXPECT_THROW((void)formatCandumpLine(frame(0x100, 0, {}, 0, 9), "can0"), std::invalid_argument);
  EXPECT_THROW((void)formatCandumpLine(frame(0x100, 0, {}, 0), "has space"), std::invalid_argument);
  EXPECT_THROW((void)formatCandumpLine(frame(0x100, 0, {}, 0), ""), std::invalid_argument);
  EXPECT_THROW((void)formatCandumpLine(frame(0x100, 0, {}, -1), "can0"), std::invalid_argument);
  std::array<char, kCandumpLineMax> buf{};
  EXPECT_EQ(formatCandumpLine(frame(0x800, 0, {}, 0), "can0", buf), 0U);
}

TEST(CandumpLog, WriteThenParseIsIdentity) {
  std::vector<CanFrame> frames;
  std::int64_t t = 1'765'000'000'000'000'000;
  for (int dlc = 0; dlc <= 8; ++dlc) {
    std::vector<std::uint8_t> bytes;
    for (int i = 0; i < dlc; ++i) bytes.push_back(static_cast<std::uint8_t>(0x11 * i + dlc));
    frames.push_back(frame(0x180 + static_cast<std::uint32_t>(dlc), 0, bytes, t += 1000));
    frames.push_back(
        frame(0x1ABCDEF0 + static_cast<std::uint32_t>(dlc), CanFrame::kExtended, bytes, t += 1000));
    frames.push_back(frame(0x700, CanFrame::kRemote, {}, t += 1000, dlc));
  }
  frames.push_back(frame(0x1FFFFFFF, CanFrame::kExtended | CanFrame::kRemote, {}, t += 1000, 0));
  frames.push_back(frame(0x004 | 0x040, CanFrame::kError, {0, 0x20, 0, 0, 0, 0, 0, 0}, t += 1000));
  std::string log;
  for (const CanFrame& f : frames) log += formatCandumpLine(f, "vcan0") + "\n";
  CandumpLogResult parsed = parseCandumpLog(log);
  ASSERT_TRUE(parsed.ok()) << parsed.error;
  ASSERT_EQ(parsed.records.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const CanFrame& a = frames[i];
    const CanFrame& b = parsed.records[i].frame;
    EXPECT_EQ(b.id, a.id) << i;
    EXPECT_EQ(b.flags, a.flags) << i;
    EXPECT_EQ(b.dlc, a.dlc) << i;
    EXPECT_EQ(b.data, a.data) << i;
    EXPECT_EQ(b.timestamp_ns, a.timestamp_ns) << i;
    EXPECT_EQ(parsed.records[i].interface, "vcan0");
  }
}

TEST(CandumpLog, AcceptsLowercaseAndCrLf) {
  CandumpLogResult r = parseCandumpLog("(1.000000) can0 1ab#deadbeef\r\n\n(2.5e0000) x 1#\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.substr(0, 7), "line 3:");
  CandumpLogResult ok = parseCandumpLog("(1.000000) can0 1ab#deadbeef\r\n\n");
  ASSERT_TRUE(ok.ok()) << ok.error;
  ASSERT_EQ(ok.records.size(), 1U);
  EXPECT_EQ(ok.records[0].frame.id, 0x1ABU);
  EXPECT_EQ(ok.records[0].frame.data[3], 0xEF);
}

TEST(CandumpLog, EachMalformedLineSaysWhatIsWrong) {
  struct Case {
    const char* line;
    const char* error;
  };
  const Case cases[] = {
      {"1700000000.123456 can0 123#00", "expected '(' and the time at the start"},
      {"(1700000000.123456 can0 123#00", "the time has no closing ')'"},
      {"(1700000000) can0 123#00", "is not <seconds>.<6 digits>"},
      {"(1700000000.1234) can0 123#00", "must have exactly 6 decimals"},
      {"(17000x0000.123456) can0 123#00", "is not a number"},
      {"(99999999999999999999.000000) can0 123#00", "is out of range"},
      {"(1.000000)can0 123#00", "expected one space after the time"},
      {"(1.000000)  can0 123#00", "expected one space after the time"},
      {"(1.000000) can0", "expected '<interface> <id>#<data>'"},
      {"(1.000000) a-very-long-interface 123#00", "is not 1 to 15 characters"},
      {"(1.000000) can0 123#00 R", "unexpected blank or extra field"},
      {"(1.000000) can0 12300", "has no '#'"},
      {"(1.000000) can0 123##100", "CAN FD frames ('##') are not supported"},
      {"(1.000000) can0 1234#00", "must have 3 hex digits (11-bit) or 8 (29-bit)"},
      {"(1.000000) can0 12G#00", "is not hexadecimal"},
      {"(1.000000) can0 800#00", "exceeds 7FF"},
      {"(1.000000) can0 40000000#00", "exceeds 1FFFFFFF"},
      {"(1.000000) can0 A0000040#00", "also has the extended or remote flag"},
      {"(1.000000) can0 20000040#R", "an error frame cannot be a remote frame"},
      {"(1.000000) can0 123#R9", "a remote frame is 'R' with an optional length digit 0..8"},
      {"(1.000000) can0 123#ABC", "odd number of hex digits"},
      {"(1.000000) can0 123#000102030405060708", "longer than 8 bytes"},
      {"(1.000000) can0 123#0Z", "is not hexadecimal"},
      {"(1.000000) can0 123#00.11", "odd number of hex digits"},
  };
  for (const Case& c : cases) {
    const std::string log = std::string("(1.000000) can0 123#00\n") + c.line + "\n";
    CandumpLogResult r = parseCandumpLog(log);
    EXPECT_EQ(r.error.rfind("line 2: ", 0), 0U) << c.line << " -> " << r.error;
    EXPECT_NE(r.error.find(c.error), std::string::npos) << c.line << " -> " << r.error;
    EXPECT_TRUE(r.records.empty());
  }
}

TEST(CandumpLog, ReplayFeedsTheFramesInOrder) {
  const char* log =
      "(1.000001) can0 080#\n"
      "(1.000002) can0 181#0102\n"
      "(1.000003) can1 701#05\n";
  std::vector<std::uint32_t> ids;
  std::vector<std::string> interfaces;
  EXPECT_EQ(replayCandumpLog(log,
                             [&](const CandumpRecord& r) {
                               ids.push_back(r.frame.id);
                               interfaces.push_back(r.interface);
                             }),
            "");
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x80, 0x181, 0x701}));
  EXPECT_EQ(interfaces, (std::vector<std::string>{"can0", "can0", "can1"}));

  ids.clear();
  EXPECT_EQ(replayCandumpLog("(1.000001) can0 080#\nbad\n",
                             [&](const CandumpRecord& r) { ids.push_back(r.frame.id); }),
            "line 2: expected '(' and the time at the start");
  EXPECT_TRUE(ids.empty());  // nothing is fed from a broken log
}

}  // namespace
}  // namespace hybridarm::device::can
