#pragma once
/// A CanChannel over a Linux socket that carries `struct can_frame` (<linux/can.h>, 16 bytes):
/// a CAN_RAW socket bound to a kernel interface (open()), or one end of an
/// AF_UNIX/SOCK_SEQPACKET socketpair carrying the very same bytes (fromSocket(), socketPair()),
/// so the tests exercise the same encode/send/receive/decode path as the real bus.
/// Timestamps: on a CAN_RAW socket with kernel_timestamps, `timestamp_ns` is the kernel's receive
/// time (SO_TIMESTAMPNS, CLOCK_REALTIME, ns since the epoch); otherwise CLOCK_MONOTONIC read just
/// after the frame is dequeued. kernelTimestamped() tells which.
/// Thread: one thread per channel; counters() and the accessors from any thread.
/// Real-time safety: send() and receive() never allocate, never throw, and never wait longer than
/// asked (send() never waits at all: a full queue is kQueueFull, counted).
/// open() reports failure in its result, never throws; socketPair() throws std::system_error.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "device/can/transport/can_channel.h"

struct msghdr;

namespace hybridarm::device::can {

/// One kernel receive filter: a frame passes when (frame_id & mask) == (id & mask). `extended`
/// selects 29-bit frames; standard and extended never match each other's filter.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0x7FF;
  bool extended = false;
};

struct SocketCanOptions {
  /// Receive filters (CAN_RAW_FILTER), e.g. the profile's nodes; empty: receive every frame.
  std::vector<CanFilter> filters;
  /// Receive the controller's error frames (CAN_RAW_ERR_FILTER = CAN_ERR_MASK).
  bool error_frames = true;
  /// Stamp received frames in the kernel (SO_TIMESTAMPNS), read through recvmsg's cmsg.
  bool kernel_timestamps = true;
  /// Other sockets on this host see our frames (CAN_RAW_LOOPBACK; the kernel default is on, and
  /// candump as an independent peer relies on it on vcan).
  bool loopback = true;
  /// This socket sees its own frames too (CAN_RAW_RECV_OWN_MSGS; default off).
  bool receive_own_messages = false;
  /// SO_SNDBUF in bytes; 0 keeps the kernel's default.
  int send_buffer_bytes = 0;
};

struct SocketCanOpenResult;
struct SocketCanPair;

class SocketCanChannel final : public CanChannel {
 public:
  /// Opens a CAN_RAW socket on `interface` (e.g. "can0", "vcan0"). On failure the result holds no
  /// channel and an error naming the interface and the cause: no SocketCAN in this kernel,
  /// no such interface, not a CAN interface, interface down, permission denied.
  [[nodiscard]] static SocketCanOpenResult open(std::string interface,
                                                const SocketCanOptions& options = {});
  /// Adopts `fd`, one end of socketpair(AF_UNIX, SOCK_SEQPACKET, 0) whose messages are exactly a
  /// `struct can_frame` each; makes it non-blocking. The channel closes `fd`.
  [[nodiscard]] static SocketCanChannel fromSocket(int fd, std::string name);
  /// Both ends of a fresh socketpair; throws std::system_error if the kernel refuses it.
  [[nodiscard]] static SocketCanPair socketPair(std::string name_a, std::string name_b,
                                                int send_buffer_bytes = 0);

  SocketCanChannel(SocketCanChannel&& other) noexcept;
  SocketCanChannel& operator=(SocketCanChannel&& other) noexcept;
  ~SocketCanChannel() override;

  [[nodiscard]] std::string_view name() const noexcept override { return name_; }
  CanSendResult send(const CanFrame& frame) noexcept override;
  CanReceiveResult receive(CanFrame& out, std::chrono::nanoseconds timeout) noexcept override;
  [[nodiscard]] CanChannelCounters counters() const noexcept override;

  /// True when received frames carry the kernel's timestamp (a CAN_RAW socket with
  /// kernel_timestamps); false: CLOCK_MONOTONIC at receive.
  [[nodiscard]] bool kernelTimestamped() const noexcept { return kernel_timestamps_; }
  /// Frames whose timestamp came from the kernel's cmsg (a check that the kernel stamps them).
  [[nodiscard]] std::uint64_t kernelStampedFrames() const noexcept {
    return kernel_stamped_.load(std::memory_order_relaxed);
  }
  /// Messages that were not a valid `struct can_frame` (wrong size, dlc > 8), dropped and counted
  /// in io_errors as well.
  [[nodiscard]] std::uint64_t malformedFrames() const noexcept {
    return malformed_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  SocketCanChannel(int fd, std::string name, bool kernel_timestamps) noexcept;
  static void bump(std::atomic<std::uint64_t>& counter) noexcept {
    // Single writer (the channel's thread): a relaxed load+store is enough and never a locked op.
    counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  void closeFd() noexcept;
  enum class Wait : std::uint8_t { kAgain, kTimeout, kError };
  /// Waits until the socket is readable or the deadline passes (monotonic ns).
  [[nodiscard]] Wait waitReadable(std::int64_t deadline_ns) noexcept;
  /// The frame's receive time: the kernel's stamp from `msg`, else now.
  void stamp(msghdr& msg, CanFrame& out) noexcept;

  int fd_ = -1;
  std::string name_;
  bool kernel_timestamps_ = false;
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> queue_full_{0};
  std::atomic<std::uint64_t> error_frames_{0};
  std::atomic<std::uint64_t> io_errors_{0};
  std::atomic<std::uint64_t> kernel_stamped_{0};
  std::atomic<std::uint64_t> malformed_{0};
};

struct SocketCanOpenResult {
  std::optional<SocketCanChannel> channel;  ///< engaged on success
  std::string error;                        ///< empty on success
  explicit operator bool() const noexcept { return channel.has_value(); }
};

struct SocketCanPair {
  SocketCanChannel a;
  SocketCanChannel b;
};

/// Why `interface` cannot carry CAN, checked without AF_CAN (an AF_INET datagram socket and
/// SIOCGIF* ioctls): "does not exist", "is not a CAN interface", "is down"; nullopt when it exists,
/// is a CAN interface and is up. The message starts with the interface name in quotes.
[[nodiscard]] std::optional<std::string> canInterfaceProblem(const std::string& interface);

/// Encodes `frame` into the kernel's 16-byte `struct can_frame` layout; false (nothing written)
/// when dlc > 8 or the identifier does not fit its format. Exposed for the fuzzers and tests.
bool encodeKernelFrame(const CanFrame& frame, void* out16) noexcept;
/// Decodes a `struct can_frame`; false for dlc > 8. Bytes beyond dlc are zeroed in `out`.
bool decodeKernelFrame(const void* in16, CanFrame& out) noexcept;

}  // namespace hybridarm::device::can
