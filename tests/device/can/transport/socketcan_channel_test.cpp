#include "device/can/transport/socketcan_channel.h"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <vector>

namespace hybridarm::device::can {
namespace {

using namespace std::chrono_literals;

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::vector<std::uint8_t> bytes,
               std::uint8_t dlc_override = 0xFF) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.dlc = dlc_override != 0xFF ? dlc_override : static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size() && i < 8; ++i) f.data[i] = bytes[i];
  return f;
}

void expectSameFrame(const CanFrame& sent, const CanFrame& got) {
  EXPECT_EQ(got.id, sent.id);
  EXPECT_EQ(got.flags, sent.flags);
  EXPECT_EQ(got.dlc, sent.dlc);
  if ((sent.flags & CanFrame::kRemote) == 0) {
    for (std::size_t i = 0; i < sent.dlc; ++i) EXPECT_EQ(got.data[i], sent.data[i]) << "byte " << i;
  }
  for (std::size_t i = got.dlc; i < 8; ++i) EXPECT_EQ(got.data[i], 0) << "padding byte " << i;
}

TEST(SocketCanChannel, EveryKindOfFrameCrossesTheSocketpairBitExact) {
  auto pair = SocketCanChannel::socketPair("master", "node");
  std::vector<CanFrame> frames;
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    std::vector<std::uint8_t> bytes;
    for (std::uint8_t i = 0; i < dlc; ++i) bytes.push_back(static_cast<std::uint8_t>(0xA0 + i * 7));
    frames.push_back(frame(0x181, 0, bytes));                              // standard, dlc 0..8
    frames.push_back(frame(0x1ABCDE0 + dlc, CanFrame::kExtended, bytes));  // extended
  }
  frames.push_back(frame(0x7FF, 0, {0xFF, 0x00, 0xFF}));             // highest 11-bit id
  frames.push_back(frame(0x1FFFFFFF, CanFrame::kExtended, {0x55}));  // highest 29-bit id
  frames.push_back(frame(0x701, CanFrame::kRemote, {}, 1));          // remote, dlc 1
  frames.push_back(frame(0x12345, CanFrame::kExtended | CanFrame::kRemote, {}, 8));
  frames.push_back(frame(CAN_ERR_BUSOFF | CAN_ERR_CRTL, CanFrame::kError,
                         {0, 0x20, 0, 0, 0, 0, 0, 0}));  // bus-off + error passive

  for (const CanFrame& f : frames) {
    ASSERT_EQ(pair.a.send(f), CanSendResult::kOk);
    CanFrame got;
    ASSERT_EQ(pair.b.receive(got, 1s), CanReceiveResult::kFrame);
    expectSameFrame(f, got);
    // And back the other way, through the other end's code.
    ASSERT_EQ(pair.b.send(got), CanSendResult::kOk);
    CanFrame back;
    ASSERT_EQ(pair.a.receive(back, 1s), CanReceiveResult::kFrame);
    expectSameFrame(f, back);
  }
  EXPECT_EQ(pair.a.counters().frames_sent, frames.size());
  EXPECT_EQ(pair.b.counters().frames_received, frames.size());
  EXPECT_EQ(pair.b.counters().error_frames, 1U);
  EXPECT_FALSE(pair.b.kernelTimestamped());
  EXPECT_EQ(pair.b.kernelStampedFrames(), 0U);
}

TEST(SocketCanChannel, TheBytesOnTheSocketAreTheKernelsStructCanFrame) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  SocketCanChannel ours = SocketCanChannel::fromSocket(fds[0], "ours");
  ASSERT_EQ(ours.send(frame(0x1234567, CanFrame::kExtended, {1, 2, 3})), CanSendResult::kOk);
  can_frame raw{};
  ASSERT_EQ(read(fds[1], &raw, sizeof(raw)), 16);
  EXPECT_EQ(raw.can_id, 0x1234567U | CAN_EFF_FLAG);
  EXPECT_EQ(raw.len, 3);
  EXPECT_EQ(raw.data[0], 1);
  EXPECT_EQ(raw.data[2], 3);

  raw = can_frame{};
  raw.can_id = 0x123 | CAN_RTR_FLAG;
  raw.len = 2;
  ASSERT_EQ(write(fds[1], &raw, sizeof(raw)), 16);
  CanFrame got;
  ASSERT_EQ(ours.receive(got, 1s), CanReceiveResult::kFrame);
  EXPECT_EQ(got.id, 0x123U);
  EXPECT_EQ(got.flags, CanFrame::kRemote);
  EXPECT_EQ(got.dlc, 2);
  close(fds[1]);
}

TEST(SocketCanChannel, MalformedMessagesAreCountedNotDecoded) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  SocketCanChannel ours = SocketCanChannel::fromSocket(fds[0], "ours");
  const char short_message[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(write(fds[1], short_message, sizeof(short_message)), 5);
  can_frame bad_dlc{};
  bad_dlc.can_id = 0x100;
  bad_dlc.len = 9;
  ASSERT_EQ(write(fds[1], &bad_dlc, sizeof(bad_dlc)), 16);
  CanFrame got;
  EXPECT_EQ(ours.receive(got, 1s), CanReceiveResult::kError);
  EXPECT_EQ(ours.receive(got, 1s), CanReceiveResult::kError);
  EXPECT_EQ(ours.malformedFrames(), 2U);
  EXPECT_EQ(ours.counters().io_errors, 2U);
  close(fds[1]);
}

TEST(SocketCanChannel, FramesThatCannotExistAreRefusedBeforeTheSocket) {
  auto pair = SocketCanChannel::socketPair("a", "b");
  EXPECT_EQ(pair.a.send(frame(0x800, 0, {1})), CanSendResult::kError);  // > 11 bits
  EXPECT_EQ(pair.a.send(frame(0x20000000, CanFrame::kExtended, {})), CanSendResult::kError);
  EXPECT_EQ(pair.a.send(frame(0x100, 0, {}, 9)), CanSendResult::kError);
  EXPECT_EQ(pair.a.counters().io_errors, 3U);
  CanFrame got;
  EXPECT_EQ(pair.b.receive(got, 0ns), CanReceiveResult::kTimeout);
}

TEST(SocketCanChannel, ReceiveWaitsNoLongerThanItsTimeout) {
  auto pair = SocketCanChannel::socketPair("a", "b");
  CanFrame got;
  const std::int64_t t0 = monotonicNs();
  EXPECT_EQ(pair.b.receive(got, 30ms), CanReceiveResult::kTimeout);
  const std::int64_t waited = monotonicNs() - t0;
  EXPECT_GE(waited, 30'000'000);
  // Generous upper bound: a bounded wait, not a speed target.
  EXPECT_LT(waited, 2'000'000'000);
  EXPECT_EQ(pair.b.receive(got, 0ns), CanReceiveResult::kTimeout);
}

TEST(SocketCanChannel, AFrameThatArrivesDuringTheWaitEndsIt) {
  auto pair = SocketCanChannel::socketPair("a", "b");
  ASSERT_EQ(pair.a.send(frame(0x80, 0, {})), CanSendResult::kOk);  // SYNC
  CanFrame got;
  EXPECT_EQ(pair.b.receive(got, 10s), CanReceiveResult::kFrame);
  EXPECT_EQ(got.id, 0x80U);
  // CLOCK_MONOTONIC at receive on a socketpair.
  EXPECT_GT(got.timestamp_ns, 0);
  EXPECT_LE(got.timestamp_ns, monotonicNs());
}

TEST(SocketCanChannel, AFullSendBufferIsQueueFullAtOnceAndCounted) {
  auto pair = SocketCanChannel::socketPair("a", "b", 4096);
  const CanFrame f = frame(0x201, 0, {1, 2, 3, 4, 5, 6, 7, 8});
  int sent = 0;
  CanSendResult r = CanSendResult::kOk;
  // Nobody reads b: the peer's queue fills and send must refuse, not wait.
  for (int i = 0; i < 100000 && r == CanSendResult::kOk; ++i) {
    r = pair.a.send(f);
    if (r == CanSendResult::kOk) ++sent;
  }
  ASSERT_EQ(r, CanSendResult::kQueueFull);
  EXPECT_GT(sent, 0);
  EXPECT_EQ(pair.a.send(f), CanSendResult::kQueueFull);
  EXPECT_EQ(pair.a.counters().tx_queue_full, 2U);
  EXPECT_EQ(pair.a.counters().frames_sent, static_cast<std::uint64_t>(sent));
  // Draining one frame makes room again: the queue-full state is not sticky.
  CanFrame got;
  int drained = 0;
  while (pair.b.receive(got, 0ns) == CanReceiveResult::kFrame) ++drained;
  EXPECT_EQ(drained, sent);
  EXPECT_EQ(pair.a.send(f), CanSendResult::kOk);
}

TEST(SocketCanChannel, APeerThatIsGoneIsAnErrorNotAHang) {
  auto pair = SocketCanChannel::socketPair("a", "b");
  { SocketCanChannel gone = std::move(pair.b); }
  CanFrame got;
  EXPECT_EQ(pair.a.receive(got, 5s), CanReceiveResult::kError);
  EXPECT_EQ(pair.a.send(frame(0x100, 0, {})), CanSendResult::kError);
  EXPECT_GE(pair.a.counters().io_errors, 2U);
}

// On this machine the kernel has no AF_CAN: the message must say so and name the interface. On a
// kernel with CAN, a name that does not exist must be reported as such.
TEST(SocketCanChannel, OpenExplainsWhyItCannot) {
  const bool kernel_has_can = [] {
    const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s >= 0) close(s);
    return s >= 0;
  }();
  auto r = SocketCanChannel::open("hybridarm-nx0");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("'hybridarm-nx0'"), std::string::npos) << r.error;
  if (kernel_has_can) {
    EXPECT_NE(r.error.find("does not exist"), std::string::npos) << r.error;
  } else {
    EXPECT_NE(r.error.find("no SocketCAN support"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("AF_CAN"), std::string::npos) << r.error;
    auto can0 = SocketCanChannel::open("can0");
    EXPECT_EQ(can0.error,
              "cannot open CAN interface 'can0': this kernel has no SocketCAN support (AF_CAN is "
              "missing; load the 'can' and 'can_raw' modules: `modprobe can can_raw`)");
  }
}

// The interface checks need no AF_CAN, so they are tested here on any kernel.
TEST(SocketCanChannel, InterfaceProblemsAreNamed) {
  auto missing = canInterfaceProblem("hybridarm-nx0");
  ASSERT_TRUE(missing);
  EXPECT_NE(missing->find("'hybridarm-nx0' does not exist"), std::string::npos) << *missing;
  auto loopback = canInterfaceProblem("lo");
  ASSERT_TRUE(loopback);
  EXPECT_NE(loopback->find("'lo' is not a CAN interface"), std::string::npos) << *loopback;
  auto too_long = canInterfaceProblem("a-name-of-sixteen");
  ASSERT_TRUE(too_long);
  EXPECT_NE(too_long->find("longer than 15"), std::string::npos) << *too_long;
  auto empty = canInterfaceProblem("");
  ASSERT_TRUE(empty);
  EXPECT_NE(empty->find("empty"), std::string::npos);
}

TEST(SocketCanChannel, KernelFrameCodecRoundTripsEveryIdFormat) {
  for (std::uint8_t flags :
       {std::uint8_t{0}, CanFrame::kExtended, CanFrame::kRemote,
        static_cast<std::uint8_t>(CanFrame::kExtended | CanFrame::kRemote), CanFrame::kError}) {
    CanFrame in = frame(0x5A5, flags, {9, 8, 7, 6});
    unsigned char bytes[16];
    ASSERT_TRUE(encodeKernelFrame(in, bytes));
    CanFrame out;
    ASSERT_TRUE(decodeKernelFrame(bytes, out));
    expectSameFrame(in, out);
  }
}

}  // namespace
}  // namespace hybridarm::device::can
