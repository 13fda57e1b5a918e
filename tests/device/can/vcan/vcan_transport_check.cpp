// Guest program #1 of device_can_vcan_test: runs inside a qemu guest whose Debian kernel has
// can, can_raw and vcan loaded, vcan0 up and vcan1 down (scripts/qemu-vcan/run-in-vcan-guest.py).
// Opens two SocketCanChannels on vcan0 through the real SocketCanChannel::open(), sends frames of
// every kind both ways, checks the kernel's receive filters and timestamps and open()'s error
// messages, and writes every frame it sent, in order, to $HYBRIDARM_GUEST_OUT/sent.log (candump
// format) so the host can compare them with candump's independent capture.
// A plain main, not gtest: the guest holds only this binary and its shared libraries.
// Exit status: 0 all checks passed, 1 a check failed (each failure printed), 2 cannot start.

#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "device/can/transport/candump_log.h"
#include "device/can/transport/socketcan_channel.h"

namespace {

using hybridarm::device::can::CanFilter;
using hybridarm::device::can::CanFrame;
using hybridarm::device::can::CanReceiveResult;
using hybridarm::device::can::CanSendResult;
using hybridarm::device::can::SocketCanChannel;
using hybridarm::device::can::SocketCanOptions;
using namespace std::chrono_literals;

int g_failures = 0;
std::vector<std::string> g_sent;

void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++g_failures;
}

std::int64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::uint8_t dlc, std::uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.dlc = dlc;
  if ((flags & CanFrame::kRemote) == 0) {
    for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(seed + 17 * i);
  }
  return f;
}

std::string text(const CanFrame& f) {
  CanFrame untimed = f;
  untimed.timestamp_ns = 0;
  return hybridarm::device::can::formatCandumpLine(untimed, "vcan0").substr(20);
}

bool sendLogged(SocketCanChannel& ch, const CanFrame& f) {
  const bool ok = ch.send(f) == CanSendResult::kOk;
  if (ok) g_sent.push_back(hybridarm::device::can::formatCandumpLine(f, "vcan0"));
  return ok;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.flags == b.flags && a.dlc == b.dlc && a.data == b.data;
}

// Sends `f` on `from` and expects exactly it on `to`, stamped by the kernel at about now.
void roundTrip(SocketCanChannel& from, SocketCanChannel& to, const CanFrame& f) {
  const std::int64_t before = realtimeNs();
  if (!sendLogged(from, f)) {
    check(false, std::string(from.name()) + " sends " + text(f));
    return;
  }
  CanFrame got;
  const CanReceiveResult r = to.receive(got, 2s);
  const std::int64_t after = realtimeNs();
  check(r == CanReceiveResult::kFrame && same(f, got),
        "the other socket receives " + text(f) +
            (r == CanReceiveResult::kFrame ? " (got " + text(got) + ")" : " (nothing)"));
  check(r == CanReceiveResult::kFrame && got.timestamp_ns >= before && got.timestamp_ns <= after,
        "  its kernel timestamp lies between the send and the receive");
}

void expectNothing(SocketCanChannel& ch, const std::string& why) {
  CanFrame got;
  const CanReceiveResult r = ch.receive(got, 100ms);
  check(r == CanReceiveResult::kTimeout,
        why + (r == CanReceiveResult::kFrame ? " (got " + text(got) + ")" : ""));
}

void expectOpenError(const std::string& interface, const std::string& needle) {
  auto r = SocketCanChannel::open(interface);
  check(!r && r.error.find(needle) != std::string::npos &&
            r.error.find("'" + interface + "'") != std::string::npos,
        "open(\"" + interface + "\") fails with \"" + needle + "\": " + r.error);
}

}  // namespace

int main() {
  const char* out_dir = std::getenv("HYBRIDARM_GUEST_OUT");
  const std::string sent_path = std::string(out_dir != nullptr ? out_dir : "/tmp") + "/sent.log";

  SocketCanOptions a_opts;  // everything, error frames on, kernel timestamps
  auto a_open = SocketCanChannel::open("vcan0", a_opts);
  SocketCanOptions b_opts;
  // b is a "node" that hears only SYNC (0x080), the TPDO1 range 0x180..0x1FF and one extended
  // block 0x1ABCDE00..0x1ABCDEFF.
  b_opts.filters = {CanFilter{0x080, 0x7FF, false}, CanFilter{0x180, 0x780, false},
                    CanFilter{0x1ABCDE00, 0x1FFFFF00, true}};
  auto b_open = SocketCanChannel::open("vcan0", b_opts);
  if (!a_open || !b_open) {
    std::printf("FAIL cannot open vcan0: %s%s\n", a_open.error.c_str(), b_open.error.c_str());
    return 2;
  }
  SocketCanChannel& a = *a_open.channel;
  SocketCanChannel& b = *b_open.channel;
  check(a.kernelTimestamped() && b.kernelTimestamped(), "both sockets ask for kernel timestamps");

  // a → b: every dlc of standard and extended data frames, remote frames, SYNC.
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    roundTrip(a, b, frame(0x181 + dlc, 0, dlc, dlc));
    roundTrip(
        a, b,
        frame(0x1ABCDE00 + dlc, CanFrame::kExtended, dlc, static_cast<std::uint8_t>(0x80 + dlc)));
  }
  roundTrip(a, b, frame(0x080, 0, 0, 0));
  roundTrip(a, b, frame(0x1FF, CanFrame::kRemote, 4, 0));
  roundTrip(a, b, frame(0x1ABCDEFF, CanFrame::kExtended | CanFrame::kRemote, 0, 0));
  // a sent all of these and CAN_RAW_RECV_OWN_MSGS is off: a must have nothing waiting.
  expectNothing(a, "a does not receive its own frames (receive_own_messages off)");

  // Outside b's filter: 0x281 (another node's TPDO), 0x700 heartbeat, extended 0x1ABCDF00, and a
  // standard frame with the same low bits as the extended block. b must not see them; the next
  // in-filter frame must be the very next thing b receives.
  for (const CanFrame& f : {frame(0x281, 0, 8, 1), frame(0x701, 0, 1, 5),
                            frame(0x1ABCDF00, CanFrame::kExtended, 2, 9), frame(0x600, 0, 8, 3)}) {
    check(sendLogged(a, f), "a sends " + text(f) + " (outside b's filter)");
  }
  expectNothing(b, "b's kernel filter drops frames outside it");
  roundTrip(a, b, frame(0x1C0, 0, 3, 42));

  // b → a: a has no filter and receives every kind.
  for (std::uint8_t dlc = 0; dlc <= 8; dlc += 4) {
    roundTrip(b, a, frame(0x2A0 + dlc, 0, dlc, 7));
    roundTrip(b, a, frame(0x10000000 + dlc, CanFrame::kExtended, dlc, 3));
  }
  roundTrip(b, a, frame(0x7FF, 0, 8, 0xF0));
  roundTrip(b, a, frame(0x1FFFFFFF, CanFrame::kExtended, 8, 0x0F));
  roundTrip(b, a, frame(0x601, CanFrame::kRemote, 8, 0));
  // An error frame written by a program is delivered to sockets with an error filter, like one
  // the controller raises (CAN_ERR_BUSOFF | CAN_ERR_CRTL with CAN_ERR_CRTL_TX_PASSIVE).
  roundTrip(b, a, frame(0x40 | 0x04, CanFrame::kError, 8, 0));
  {
    CanFrame got;
    const CanReceiveResult r = b.receive(got, 1s);
    check(r == CanReceiveResult::kTimeout,
          "b, the sender of the error frame, does not get it back (own messages off)");
  }
  check(a.counters().error_frames == 1, "a counted one error frame");
  check(a.kernelStampedFrames() == a.counters().frames_received &&
            b.kernelStampedFrames() == b.counters().frames_received,
        "every received frame carried a kernel timestamp (" +
            std::to_string(a.kernelStampedFrames() + b.kernelStampedFrames()) + " frames)");
  {
    CanFrame got;
    const auto t0 = std::chrono::steady_clock::now();
    const CanReceiveResult r = a.receive(got, 50ms);
    const auto waited = std::chrono::steady_clock::now() - t0;
    check(r == CanReceiveResult::kTimeout && waited >= 50ms && waited < 5s,
          "a receive with nothing on the bus times out after its 50 ms");
  }
  check(a.counters().tx_queue_full == 0 && b.counters().tx_queue_full == 0 &&
            a.counters().io_errors == 0 && b.counters().io_errors == 0,
        "no queue-full and no I/O errors");

  expectOpenError("vcan1", "is down");
  expectOpenError("nonexist0", "does not exist");
  expectOpenError("lo", "is not a CAN interface");

  std::FILE* f = std::fopen(sent_path.c_str(), "w");
  if (f == nullptr) {
    std::printf("FAIL cannot write %s\n", sent_path.c_str());
    return 2;
  }
  for (const std::string& line : g_sent) std::fprintf(f, "%s\n", line.c_str());
  std::fclose(f);
  std::printf("%s: %zu frames sent, %d failed checks\n", g_failures == 0 ? "PASS" : "FAIL",
              g_sent.size(), g_failures);
  return g_failures == 0 ? 0 : 1;
}
