// The SDO client against the emulated node's SDO server over a socketpair (#7): expedited and
// segmented transfers in both directions, aborts with their codes, the toggle bit.
#include <gtest/gtest.h>

#include <string>

#include "device/can/canopen/sdo_client.h"
#include "device/can/emulation/emulated_node.h"
#include "device/can/transport/socketcan_channel.h"

namespace hybridarm::device::can {
namespace {

/// The node on the far end of a socketpair, serviced in the client's thread.
class NodePeer final : public BusPeer {
 public:
  NodePeer(CanChannel& ch, BusClock& clock)
      : channel_(ch), node(5, NodeRole::kDrive, "EPOS4 (emulated)", ch, clock) {}
  void service() noexcept override {
    CanFrame f;
    while (channel_.receive(f, std::chrono::nanoseconds(0)) == CanReceiveResult::kFrame) {
      ++frames;
      if (f.id == kSdoRxBase + 5) node.handleSdo(f);
      if (const auto n = decodeNmt(f)) node.handleNmt(*n);
    }
  }
  CanChannel& channel_;
  EmulatedNode node;
  int frames = 0;
};

struct Rig {
  ManualBusClock clock;
  SocketCanPair pair = SocketCanChannel::socketPair("master", "node");
  NodePeer peer{pair.b, clock};
  BusLink link{pair.a, clock, &peer};
  SdoClient sdo{link, 5, 100'000'000};
};

TEST(SdoTransfer, ExpeditedWriteAndReadBack) {
  Rig r;
  ASSERT_TRUE(r.sdo.writeU16(0x1017, 0x00, 250).ok());
  std::uint32_t v = 0;
  ASSERT_TRUE(r.sdo.readU32(0x1017, 0x00, v).ok());
  EXPECT_EQ(v, 250u);
  EXPECT_EQ(r.peer.frames, 2);  // one request per expedited transfer
}

TEST(SdoTransfer, SegmentedUploadOfTheDeviceName) {
  Rig r;
  std::vector<std::uint8_t> name;
  ASSERT_TRUE(r.sdo.upload(0x1008, 0x00, name).ok());
  EXPECT_EQ(std::string(name.begin(), name.end()), "EPOS4 (emulated)");
  // 16 bytes: initiate + 3 segments of 7, 7, 2 bytes.
  EXPECT_EQ(r.peer.frames, 4);
}

TEST(SdoTransfer, SegmentedDownloadOfTwentyBytes) {
  Rig r;
  const std::string text = "hybridarm J2 node 5 !";  // 21 bytes: 3 segments
  ASSERT_EQ(text.size(), 21u);
  const auto* p = reinterpret_cast<const std::uint8_t*>(text.data());
  ASSERT_TRUE(r.sdo.download(0x2F00, 0x00, {p, text.size()}).ok());
  std::vector<std::uint8_t> back;
  ASSERT_TRUE(r.sdo.upload(0x2F00, 0x00, back).ok());
  EXPECT_EQ(std::string(back.begin(), back.end()), text);
}

TEST(SdoTransfer, AbortsCarryTheServersCode) {
  Rig r;
  SdoResult res = r.sdo.writeU32(0x1000, 0x00, 1);  // device type is read-only
  EXPECT_EQ(res.status, SdoStatus::kAbort);
  EXPECT_EQ(res.abort_code, 0x06010002u);
  EXPECT_EQ(res.message(), "SDO abort 0x06010002 (attempt to write a read-only object)");
  std::uint32_t v = 0;
  res = r.sdo.readU32(0x5555, 0x00, v);
  EXPECT_EQ(res.abort_code, 0x06020000u);
  res = r.sdo.writeU8(0x1017, 0x00, 1);  // 0x1017 is UNSIGNED16: one byte is the wrong length
  EXPECT_EQ(res.abort_code, 0x06070010u);
  // A mapping entry for an object the drive cannot map (0x2000:01 is the pneumatic node's).
  ASSERT_TRUE(r.sdo.writeU8(0x1600, 0x00, 0).ok());
  res = r.sdo.writeU32(0x1600, 0x01, 0x20000110);
  EXPECT_EQ(res.abort_code, 0x06040041u);
}

TEST(SdoTransfer, ATimeoutSendsAnAbortAndSaysSo) {
  Rig r;
  r.peer.node.sdo_silent = true;
  std::uint32_t v = 0;
  const std::int64_t t0 = r.clock.nowNs();
  const SdoResult res = r.sdo.readU32(0x1017, 0x00, v);
  EXPECT_EQ(res.status, SdoStatus::kTimeout);
  EXPECT_EQ(res.abort_code, kSdoAbortTimeout);
  EXPECT_EQ(res.message(), "SDO timeout: no response from the node");
  // 100 ms on the simulation clock, in 1 ms steps.
  EXPECT_GE(r.clock.nowNs() - t0, 100'000'000);
  EXPECT_LE(r.clock.nowNs() - t0, 101'000'000);
}

}  // namespace
}  // namespace hybridarm::device::can
