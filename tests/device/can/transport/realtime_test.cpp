// What the 1 kHz cycle calls on the CAN link allocates nothing: SocketCanChannel::send/receive,
// CandumpRecorder::record, decodeCanError and the buffer form of formatCandumpLine. This binary
// replaces the global operator new with a counting one, armed per thread only around the calls
// under test, so gtest and the set-up may allocate. A positive control proves the counter works.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "device/can/transport/can_error.h"
#include "device/can/transport/candump_log.h"
#include "device/can/transport/candump_recorder.h"
#include "device/can/transport/socketcan_channel.h"
#include "tests/support/allocation_counter.h"

namespace hybridarm::device::can {
namespace {

using namespace std::chrono_literals;
using hybridarm::test::AllocationWindow;

TEST(TransportRealtime, TheCounterSeesAnAllocation) {
  std::uint64_t seen = 0;
  {
    AllocationWindow window;
    std::string s(100, 'x');  // beyond the small-string buffer
    seen = window.count();
    EXPECT_EQ(s.size(), 100U);
  }
  EXPECT_EQ(seen, 1U);
}

TEST(TransportRealtime, FrameExchangeRecordingAndDecodingAllocateNothing) {
  auto pair = SocketCanChannel::socketPair("master", "node");
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("hybridarm_rt_" + std::to_string(getpid()) + ".log"))
                               .string();
  CandumpRecorder recorder(path, "can0", {.ring_capacity = 4096, .drain_period = 5ms});
  CanFrame tx;
  tx.id = 0x201;
  tx.dlc = 8;
  tx.data = {1, 2, 3, 4, 5, 6, 7, 8};
  CanFrame err;
  err.flags = CanFrame::kError;
  err.id = 0x44;
  err.dlc = 8;
  std::array<char, kCandumpLineMax> line{};
  std::uint64_t allocations = 0;
  int exchanged = 0;
  {
    AllocationWindow window;
    for (int i = 0; i < 1000; ++i) {
      CanFrame rx;
      if (pair.a.send(tx) == CanSendResult::kOk &&
          pair.b.receive(rx, 1s) == CanReceiveResult::kFrame && rx.id == tx.id) {
        ++exchanged;
      }
      (void)recorder.record(rx);
      (void)pair.b.receive(rx, 0ns);  // the timeout path too
      (void)decodeCanError(err);
      (void)formatCandumpLine(rx, "can0", line);
    }
    allocations = window.count();
  }
  EXPECT_EQ(exchanged, 1000);
  EXPECT_EQ(allocations, 0U);
  recorder.stop();
  EXPECT_EQ(recorder.written() + recorder.dropped(), 1000U);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace hybridarm::device::can
