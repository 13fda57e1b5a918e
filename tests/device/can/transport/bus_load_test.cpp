#include "device/can/transport/bus_load.h"

#include <gtest/gtest.h>

#include <vector>

namespace hybridarm::device::can {
namespace {

TEST(BusLoad, FrameBitsByHand) {
  // Standard, 8 bytes: stuffed region 34 + 64 = 98 bits, stuff floor(97/4) = 24, fixed tail 13:
  // 98 + 24 + 13 = 135 bits, the figure usually quoted for a worst-case 8-byte 11-bit frame.
  EXPECT_EQ(canFrameBits(8, false), 135U);
  // Nominal: 98 + 13 = 111 bits (the 44 + 64 + 3 of the frame layout).
  EXPECT_EQ(canFrameBits(8, false, false, BitStuffing::kNone), 111U);
  // Standard, 0 bytes (SYNC): 34 + floor(33/4) = 8 + 13 = 55 bits.
  EXPECT_EQ(canFrameBits(0, false), 55U);
  // Extended, 8 bytes: 54 + 64 = 118, stuff floor(117/4) = 29, + 13 = 160 bits.
  EXPECT_EQ(canFrameBits(8, true), 160U);
  EXPECT_EQ(canFrameBits(8, true, false, BitStuffing::kNone), 131U);
  // A remote frame has no data field whatever its DLC: same as dlc 0.
  EXPECT_EQ(canFrameBits(8, false, true), canFrameBits(0, false));
}

TEST(BusLoad, LoadOfAPeriodicSetByHand) {
  // 1 kHz cycle at 1 Mbit/s: SYNC (0 bytes), two RPDOs of 8 bytes, two TPDOs of 6 bytes, all
  // standard ids. Worst case per cycle: 55 + 2*135 + 2*(34+48=82, +20 stuff, +13 = 115) = 555 bits
  // → 555 bit/ms = 555 kbit/s = 55.5 % of 1 Mbit/s.
  const std::vector<PeriodicCanFrame> frames = {
      {"SYNC", 0, false, false, 1000.0},  {"RPDO1", 8, false, false, 1000.0},
      {"RPDO2", 8, false, false, 1000.0}, {"TPDO1", 6, false, false, 1000.0},
      {"TPDO2", 6, false, false, 1000.0},
  };
  EXPECT_EQ(canFrameBits(6, false), 115U);
  EXPECT_NEAR(busLoad(frames, 1'000'000.0), 0.555, 1e-12);
  // Heartbeats at 10 Hz from two nodes (1 byte: 34 + 8 = 42, stuff 10, + 13 = 65 bits each) add
  // 2 * 65 * 10 = 1300 bit/s = 0.13 %.
  std::vector<PeriodicCanFrame> more = frames;
  more.push_back({"HB drive", 1, false, false, 10.0});
  more.push_back({"HB pneumatic", 1, false, false, 10.0});
  EXPECT_NEAR(busLoad(more, 1'000'000.0), 0.5563, 1e-12);
  // The same set at 500 kbit/s is over the limit.
  EXPECT_GT(busLoad(frames, 500'000.0), kBusLoadLimit);
  EXPECT_NEAR(busLoad(frames, 500'000.0), 1.11, 1e-12);
}

TEST(BusLoad, DescribesTheLoadAndItsLargestContributors) {
  const std::vector<PeriodicCanFrame> frames = {{"SYNC", 0, false, false, 1000.0},
                                                {"RPDO1", 8, false, false, 1000.0}};
  EXPECT_EQ(describeBusLoad(frames, 1'000'000.0),
            "bus load 19.0 % of 1000 kbit/s (limit 80 %); RPDO1 13.5 %, SYNC 5.5 %");
}

TEST(BusLoad, BadInputsAreNamed) {
  std::vector<PeriodicCanFrame> bad = {{"TPDO9", 9, false, false, 10.0}};
  try {
    (void)busLoad(bad, 1e6);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 'TPDO9' has dlc 9"), std::string::npos);
  }
  bad = {{"X", 8, false, false, -1.0}};
  EXPECT_THROW((void)busLoad(bad, 1e6), std::invalid_argument);
  EXPECT_THROW((void)busLoad({}, 0.0), std::invalid_argument);
  EXPECT_EQ(busLoad({}, 1e6), 0.0);
}

}  // namespace
}  // namespace hybridarm::device::can
